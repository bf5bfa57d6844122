//! What a model file names outside itself: its buffers' and images' URIs, resolved by
//! Shoal under the same rule as every other path (relative to the naming file, inside
//! the project, a regular file, within a size cap), so that `shoal validate` finds a
//! model that reaches outside before anything renders it.

use std::path::Path;

use base64::Engine as _;
use serde_json::Value as Json;

use super::assets::{self, PathProblem};

/// The most bytes a model file, or any one buffer it names, may hold (256 MiB): far
/// above a fish, and a bound on what a hostile model can make Shoal read.
pub const MAX_MODEL_BYTES: u64 = 256 << 20;

/// The bytes a URI inside the model at `model` names: a `data:` URI decoded, or the
/// project file a relative URI names after percent-decoding.
///
/// # Errors
/// Why the bytes cannot be had, as a phrase to follow the URI in a message.
pub fn read_uri(model: &Path, uri: &str) -> Result<Vec<u8>, String> {
    if let Some(rest) = uri.strip_prefix("data:") {
        let (_, payload) = rest
            .split_once(";base64,")
            .ok_or("is a data URI without base64 data")?;
        let cap = usize::try_from(MAX_MODEL_BYTES / 3 * 4).unwrap_or(usize::MAX);
        if payload.len() > cap {
            return Err(format!(
                "is a data URI over the {} MiB limit",
                MAX_MODEL_BYTES >> 20
            ));
        }
        return base64::engine::general_purpose::STANDARD
            .decode(payload)
            .map_err(|e| format!("is a data URI that is not valid base64 ({e})"));
    }
    let file = resolve_uri(model, uri)?;
    crate::read_capped(&file, MAX_MODEL_BYTES).map_err(|e| format!("could not be read ({e})"))
}

/// The project file a non-`data:` URI of the model at `model` names.
///
/// # Errors
/// As [`read_uri`].
pub fn resolve_uri(model: &Path, uri: &str) -> Result<std::path::PathBuf, String> {
    let decoded = percent_encoding::percent_decode_str(uri)
        .decode_utf8()
        .map_err(|_| "is not a valid URI (percent-encoded bytes that are not UTF-8)".to_owned())?;
    assets::resolve(model, &decoded).map_err(|problem| match problem {
        PathProblem::Absolute => {
            "is absolute or names a scheme: it must be relative to the model".to_owned()
        }
        PathProblem::Escapes(_) => "leads outside the project folder".to_owned(),
        PathProblem::Missing(_) => "does not exist".to_owned(),
        PathProblem::NotAFile(_) => "is not a regular file".to_owned(),
    })
}

/// Checks the model at `model` as far as loading needs without decoding meshes: it is a
/// glTF (JSON) or GLB file within the size cap, and every buffer and image URI it names
/// resolves under the project's rule.
///
/// # Errors
/// What is wrong, as a sentence.
pub fn check(model: &Path) -> Result<(), String> {
    let bytes = crate::read_capped(model, MAX_MODEL_BYTES)
        .map_err(|e| format!("the model could not be read ({e})"))?;
    let json = gltf_json(&bytes)
        .ok_or("the model is neither glTF JSON nor a GLB file with a JSON chunk")?;
    for list in ["buffers", "images"] {
        let items = json.get(list).and_then(Json::as_array);
        for (i, item) in items.into_iter().flatten().enumerate() {
            let Some(uri) = item.get("uri").and_then(Json::as_str) else {
                continue;
            };
            if uri.starts_with("data:") {
                continue;
            }
            resolve_uri(model, uri).map_err(|why| {
                let shown: String = uri.chars().take(60).collect();
                format!("the model's {list}[{i}] names `{shown}`, which {why}")
            })?;
        }
    }
    Ok(())
}

/// The JSON of a glTF file, or of a GLB file's first chunk.
fn gltf_json(bytes: &[u8]) -> Option<Json> {
    if !bytes.starts_with(b"glTF") {
        return serde_json::from_slice(bytes).ok();
    }
    let word = |at: usize| -> Option<usize> {
        let b = bytes.get(at..at + 4)?;
        usize::try_from(u32::from_le_bytes([b[0], b[1], b[2], b[3]])).ok()
    };
    let (length, kind) = (word(12)?, word(16)?);
    // The first chunk of a GLB is JSON ("JSON" in ASCII, little-endian).
    if kind != 0x4E4F_534A {
        return None;
    }
    serde_json::from_slice(bytes.get(20..20usize.checked_add(length)?)?).ok()
}

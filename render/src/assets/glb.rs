//! Writing a [`FishMesh`] as a skinned glTF 2.0 binary (`.glb`).

use std::borrow::Cow;

use gltf::binary::{Glb, Header};
use serde_json::json;

use super::mesh::FishMesh;

/// Why a model could not be written.
#[derive(Debug, thiserror::Error)]
pub enum WriteError {
    /// The JSON we built is not a valid glTF document.
    #[error("the generated glTF is invalid: {0}")]
    Json(#[from] gltf::json::Error),
    /// The binary container could not be written.
    #[error("could not write the .glb container: {0}")]
    Glb(#[from] gltf::Error),
}

struct Bin {
    bytes: Vec<u8>,
    views: Vec<serde_json::Value>,
}

impl Bin {
    /// Appends a tightly packed array and returns its buffer-view index.
    fn push(&mut self, data: &[u8], target: Option<u32>) -> usize {
        while !self.bytes.len().is_multiple_of(4) {
            self.bytes.push(0);
        }
        let mut view =
            json!({ "buffer": 0, "byteOffset": self.bytes.len(), "byteLength": data.len() });
        if let Some(t) = target {
            view["target"] = json!(t);
        }
        self.bytes.extend_from_slice(data);
        self.views.push(view);
        self.views.len() - 1
    }
}

fn floats<const N: usize>(v: &[[f32; N]]) -> Vec<u8> {
    v.iter().flatten().flat_map(|f| f.to_le_bytes()).collect()
}

/// Encodes the mesh, its backbone joints and their inverse bind matrices as a `.glb`.
///
/// # Errors
/// Only if the generated document fails glTF validation (a bug).
pub fn encode(mesh: &FishMesh, name: &str) -> Result<Vec<u8>, WriteError> {
    const ARRAY: u32 = 34962;
    const ELEMENTS: u32 = 34963;
    let mut bin = Bin {
        bytes: Vec::new(),
        views: Vec::new(),
    };
    let (lo, hi) = mesh
        .positions
        .iter()
        .fold(([f32::MAX; 3], [f32::MIN; 3]), |(lo, hi), p| {
            (
                [0, 1, 2].map(|k| lo[k].min(p[k])),
                [0, 1, 2].map(|k| hi[k].max(p[k])),
            )
        });
    let count = mesh.positions.len();
    let pos = bin.push(&floats(&mesh.positions), Some(ARRAY));
    let nor = bin.push(&floats(&mesh.normals), Some(ARRAY));
    let col = bin.push(&floats(&mesh.colors), Some(ARRAY));
    let joints: Vec<u8> = mesh
        .joints
        .iter()
        .flatten()
        .flat_map(|j| j.to_le_bytes())
        .collect();
    let jnt = bin.push(&joints, Some(ARRAY));
    let wgt = bin.push(&floats(&mesh.weights), Some(ARRAY));
    let indices: Vec<u8> = mesh.indices.iter().flat_map(|i| i.to_le_bytes()).collect();
    let idx = bin.push(&indices, Some(ELEMENTS));
    let ibm: Vec<[f32; 16]> = mesh
        .joint_x
        .iter()
        .map(|&x| {
            let mut m = [0.0; 16];
            m[0] = 1.0;
            m[5] = 1.0;
            m[10] = 1.0;
            m[15] = 1.0;
            m[12] = -x;
            m
        })
        .collect();
    let inv = bin.push(&floats(&ibm), None);

    let n = mesh.joint_x.len();
    let mut nodes = vec![json!({ "name": name, "mesh": 0, "skin": 0 })];
    for j in 0..n {
        let step = if j == 0 {
            mesh.joint_x[0]
        } else {
            mesh.joint_x[j] - mesh.joint_x[j - 1]
        };
        let mut node = json!({ "name": format!("spine.{j:02}"), "translation": [step, 0.0, 0.0] });
        if j + 1 < n {
            node["children"] = json!([j + 2]);
        }
        nodes.push(node);
    }
    let doc = json!({
        "asset": { "version": "2.0", "generator": "shoal assets" },
        "scene": 0,
        "scenes": [{ "nodes": [0, 1] }],
        "nodes": nodes,
        "skins": [{ "joints": (1..=n).collect::<Vec<_>>(), "skeleton": 1, "inverseBindMatrices": 6 }],
        "meshes": [{ "name": name, "primitives": [{
            "attributes": { "POSITION": 0, "NORMAL": 1, "COLOR_0": 2, "JOINTS_0": 3, "WEIGHTS_0": 4 },
            "indices": 5, "material": 0
        }]}],
        "materials": [{ "name": format!("{name}-skin"), "pbrMetallicRoughness": {
            "baseColorFactor": [1.0, 1.0, 1.0, 1.0], "metallicFactor": 0.0, "roughnessFactor": 0.6
        }, "doubleSided": true }],
        "accessors": [
            { "bufferView": pos, "componentType": 5126, "count": count, "type": "VEC3", "min": lo, "max": hi },
            { "bufferView": nor, "componentType": 5126, "count": count, "type": "VEC3" },
            { "bufferView": col, "componentType": 5126, "count": count, "type": "VEC3" },
            { "bufferView": jnt, "componentType": 5123, "count": count, "type": "VEC4" },
            { "bufferView": wgt, "componentType": 5126, "count": count, "type": "VEC4" },
            { "bufferView": idx, "componentType": 5125, "count": mesh.indices.len(), "type": "SCALAR" },
            { "bufferView": inv, "componentType": 5126, "count": n, "type": "MAT4" }
        ],
        "bufferViews": bin.views,
        "buffers": [{ "byteLength": bin.bytes.len() }]
    });
    // Round-trip through gltf-json's types so what we write is a valid glTF document.
    let root: gltf::json::Root = serde_json::from_value(doc)?;
    let json = root.to_vec()?;
    let glb = Glb {
        header: Header {
            magic: *b"glTF",
            version: 2,
            length: 0,
        },
        json: Cow::Owned(json),
        bin: Some(Cow::Owned(bin.bytes)),
    };
    Ok(glb.to_vec()?)
}

//! The shipped species files, read by the unit tests.

use std::path::{Path, PathBuf};

/// The path and text of the shipped `species/NAME.toml`.
pub fn species_file(name: &str) -> (PathBuf, String) {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("../species/{name}.toml"));
    let text = std::fs::read_to_string(&path).expect("a shipped species");
    (path, text)
}

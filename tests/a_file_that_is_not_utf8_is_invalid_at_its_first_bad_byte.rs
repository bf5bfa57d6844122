//! A species file that is not UTF-8 is an invalid file, not a failure of the tool:
//! `shoal validate` exits 1, counts it as checked, and points at the first bad byte by
//! line and column.

use std::process::Command;

#[test]
fn latin1_text_is_reported_where_the_bad_byte_is() {
    let dir = tempfile::tempdir().expect("a temporary folder");
    let path = dir.path().join("glass_catfish.toml");
    // "café" in Latin-1: the é is the single byte 0xE9, never valid UTF-8 on its own.
    let mut bytes = b"name = \"glass_catfish\"\ndisplay_name = \"caf".to_vec();
    bytes.extend([0xE9, b'"', b'\n']);
    std::fs::write(&path, &bytes).expect("write");
    let out = Command::new(env!("CARGO_BIN_EXE_shoal"))
        .args(["validate", "--format", "json"])
        .arg(&path)
        .output()
        .expect("runs shoal");
    assert_eq!(
        out.status.code(),
        Some(1),
        "an invalid file, not a tool failure"
    );
    let report: serde_json::Value = serde_json::from_slice(&out.stdout).expect("JSON");
    assert_eq!(
        report["files"].as_array().map(Vec::len),
        Some(1),
        "{report}"
    );
    let d = &report["diagnostics"][0];
    assert_eq!(d["code"], "not-utf8", "{report}");
    assert_eq!(
        (d["line"].as_u64(), d["column"].as_u64()),
        (Some(2), Some(20)),
        "{report}"
    );
    assert!(
        d["message"].as_str().is_some_and(|m| m.contains("0xE9")),
        "{report}"
    );
}

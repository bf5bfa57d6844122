//! `shoal sweep` is a reproducible experiment: the same arguments give the same CSV
//! byte for byte, shards merged give exactly the unsharded sweep, and a key that does
//! not exist fails at once, naming it.

mod common;

use std::path::Path;

const SCENE: &str = "species/schooling/scenes/mill.toml";

/// Runs a small sweep into `out` with `extra` arguments; its `sweep.csv`.
fn sweep(out: &Path, extra: &[&str]) -> Vec<u8> {
    let dir = out.to_str().expect("a UTF-8 path");
    let mut args = vec![
        "sweep",
        SCENE,
        "--vary",
        "couzin_mill.behaviours.school.orientation=0:2:1",
        "--vary",
        "couzin_mill.behaviours.school.attraction=4,12",
        "--replicates",
        "2",
        "--steps",
        "60",
        "--out",
        dir,
    ];
    args.extend(extra);
    let (code, _, err) = common::shoal(Path::new(common::ROOT), &args);
    assert_eq!(code, Some(0), "{err}");
    std::fs::read(out.join("sweep.csv")).expect("sweep.csv")
}

#[test]
fn the_same_sweep_twice_gives_the_same_csv() {
    let dir = tempfile::tempdir().expect("a temporary folder");
    let first = sweep(&dir.path().join("a"), &[]);
    let second = sweep(&dir.path().join("b"), &[]);
    let text = String::from_utf8_lossy(&first);
    assert_eq!(
        text.lines().count(),
        1 + 3 * 2 * 2,
        "a header and 12 runs:\n{text}"
    );
    assert!(first == second, "two identical sweeps differ");
}

#[test]
fn shards_merged_equal_the_whole_sweep() {
    let dir = tempfile::tempdir().expect("a temporary folder");
    let whole = sweep(&dir.path().join("whole"), &[]);
    let mut shards = Vec::new();
    for k in 1..=3 {
        let out = dir.path().join(format!("shard{k}"));
        sweep(&out, &["--shard", &format!("{k}/3")]);
        shards.push(out.join("sweep.csv"));
    }
    let merged = dir.path().join("merged.csv");
    let mut args = vec!["sweep", "merge"];
    args.extend(shards.iter().map(|p| p.to_str().expect("UTF-8")));
    args.extend(["--out", merged.to_str().expect("UTF-8")]);
    let (code, _, err) = common::shoal(Path::new(common::ROOT), &args);
    assert_eq!(code, Some(0), "{err}");
    assert!(
        std::fs::read(&merged).expect("merged") == whole,
        "merged shards differ from the whole"
    );
}

#[test]
fn a_key_that_does_not_exist_is_named() {
    let (code, _, err) = common::shoal(
        Path::new(common::ROOT),
        &[
            "sweep",
            SCENE,
            "--vary",
            "couzin_mill.behaviours.school.orientaton=0:1:1",
            "--steps",
            "5",
        ],
    );
    assert_eq!(code, Some(2), "{err}");
    assert!(
        err.contains("orientaton") && err.contains("did you mean `orientation`"),
        "{err}"
    );
    let (code, _, err) = common::shoal(
        Path::new(common::ROOT),
        &[
            "sweep",
            SCENE,
            "--vary",
            "salmon.body.mass=1:2:1",
            "--steps",
            "5",
        ],
    );
    assert_eq!(code, Some(2), "{err}");
    assert!(err.contains("no species `salmon`"), "{err}");
}

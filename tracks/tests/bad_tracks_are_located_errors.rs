//! Tracks a user gets wrong are clear errors naming the file, line, column and key:
//! a missing column, a frame rate of 0, mixed units, an empty file, a bad number.

use std::path::{Path, PathBuf};

use shoal_tracks::{Meta, Unit, read::read};

fn file(dir: &Path, name: &str, text: &str) -> PathBuf {
    let path = dir.join(name);
    std::fs::write(&path, text).expect("write");
    path
}

fn error(path: &Path, meta: Meta) -> String {
    read(path, meta, None)
        .expect_err("must be refused")
        .to_string()
}

fn given(fps: f64) -> Meta {
    Meta::given(Some(fps), Some(Unit::Centimetre), Some(3.0)).expect("meta")
}

#[test]
fn a_missing_column_is_named() {
    let dir = tempfile::tempdir().expect("dir");
    let path = file(dir.path(), "no_y.csv", "frame,id,x\n0,a,1.0\n");
    let e = error(&path, given(30.0));
    assert!(e.contains("no_y.csv:1:1: `y`: no `y` column"), "{e}");
}

#[test]
fn a_frame_rate_of_zero_is_refused_where_it_is_written() {
    let dir = tempfile::tempdir().expect("dir");
    let path = file(dir.path(), "school.csv", "frame,id,x,y\n0,a,1,2\n");
    file(
        dir.path(),
        "school.toml",
        "unit = \"cm\"\nbody_length = 3.0\nframe_rate = 0\n",
    );
    let e = error(&path, Meta::default());
    assert!(
        e.contains("school.toml:3:14: `frame_rate`: the frame rate is 0"),
        "{e}"
    );
    let e = Meta::given(Some(0.0), None, None)
        .expect_err("refused")
        .to_string();
    assert!(
        e.contains("--frame-rate: 0 is not a positive number"),
        "{e}"
    );
}

#[test]
fn mixed_units_are_refused_at_the_column() {
    let dir = tempfile::tempdir().expect("dir");
    let path = file(dir.path(), "mixed.csv", "frame,id,x_cm,y_mm\n0,a,1,2\n");
    let e = error(
        &path,
        Meta::given(Some(30.0), None, Some(3.0)).expect("meta"),
    );
    assert!(
        e.contains("mixed.csv:1:15: `y_mm`: mixed units: `x_cm` is in cm, `y_mm` in mm"),
        "{e}"
    );
    let path = file(dir.path(), "cm.csv", "frame,id,x_cm,y_cm\n0,a,1,2\n");
    let e = error(
        &path,
        Meta::given(Some(30.0), Some(Unit::Millimetre), Some(3.0)).expect("meta"),
    );
    assert!(
        e.contains("cm.csv:1:10: `x_cm`: mixed units: the column is in cm, but `--unit` says mm"),
        "{e}"
    );
}

#[test]
fn an_empty_file_says_so() {
    let dir = tempfile::tempdir().expect("dir");
    let path = file(dir.path(), "empty.csv", "");
    let e = error(&path, given(30.0));
    assert!(e.contains("empty.csv: the file is empty"), "{e}");
    let path = file(dir.path(), "header_only.csv", "frame,id,x,y\n");
    let e = error(&path, given(30.0));
    assert!(
        e.contains("header_only.csv: there are no rows of positions"),
        "{e}"
    );
}

#[test]
fn a_bad_number_is_located_by_line_column_and_key() {
    let dir = tempfile::tempdir().expect("dir");
    let path = file(
        dir.path(),
        "typo.csv",
        "frame,id,x,y\n0,a,1,2\n1,a,1.5,two\n",
    );
    let e = error(&path, given(30.0));
    assert!(
        e.contains("typo.csv:3:9: `y`: `two` is not a number"),
        "{e}"
    );
    let path = file(dir.path(), "twice.csv", "frame,id,x,y\n0,a,1,2\n0,a,1,2\n");
    let e = error(&path, given(30.0));
    assert!(
        e.contains(
            "twice.csv:3:3: `id`: fish `a` has a second row at frame 0 (the first is on line 2)"
        ),
        "{e}"
    );
}

#[test]
fn what_the_file_does_not_say_must_be_given() {
    let dir = tempfile::tempdir().expect("dir");
    let path = file(dir.path(), "bare.csv", "frame,id,x,y\n0,a,1,2\n");
    let e = error(&path, Meta::default());
    assert!(
        e.contains("bare.csv: the coordinates' unit is not given"),
        "{e}"
    );
    let e = error(
        &path,
        Meta::given(None, Some(Unit::Centimetre), Some(3.0)).expect("meta"),
    );
    assert!(e.contains("bare.csv: the frame rate is not given"), "{e}");
    let e = error(
        &path,
        Meta::given(Some(30.0), Some(Unit::Centimetre), None).expect("meta"),
    );
    assert!(
        e.contains("bare.csv: the fish's body length is not given"),
        "{e}"
    );
}

#[test]
fn gaps_stay_gaps_and_units_become_body_lengths() {
    let dir = tempfile::tempdir().expect("dir");
    let path = file(
        dir.path(),
        "gappy.csv",
        "frame,id,x,y\n0,a,3,6\n0,b,0,0\n2,a,,\n3,a,nan,1\n",
    );
    let tracks = read(&path, given(30.0), None).expect("tracks");
    assert_eq!((tracks.frames(), tracks.fish()), (4, 2));
    // 3 cm and 6 cm at a body length of 3 cm; the file's y is Shoal's z.
    assert_eq!(tracks.at(0, 0), Some(glam::DVec3::new(1.0, 0.0, 2.0)));
    assert_eq!(tracks.at(1, 0), None, "a frame with no row is a gap");
    assert_eq!(tracks.at(2, 0), None, "an empty cell is a gap");
    assert_eq!(tracks.at(3, 0), None, "NaN is a gap");
    assert!((tracks.missing_share() - 6.0 / 8.0).abs() < 1e-12);
}

#[test]
fn trex_npz_exports_are_read_one_fish_per_file() {
    use npyz::WriterBuilder as _;
    let dir = tempfile::tempdir().expect("dir");
    for (k, shift) in [(0, 0.0), (1, 6.0)] {
        let path = dir.path().join(format!("school_fish{k}.npz"));
        let mut npz = npyz::npz::NpzWriter::create(&path).expect("npz");
        let options = npyz::zip::write::FileOptions::default();
        let mut put = |name: &str, values: &[f64]| {
            let mut w = npz
                .array::<f64>(name, options)
                .expect("array")
                .default_dtype()
                .shape(&[values.len() as u64])
                .begin_nd()
                .expect("begin");
            w.extend(values.iter().copied()).expect("write");
            w.finish().expect("finish");
        };
        put("frame", &[0.0, 1.0, 2.0]);
        put("X", &[shift, shift + 3.0, f64::INFINITY]);
        put("Y", &[0.0, 0.0, 0.0]);
        put("frame_rate", &[25.0]);
    }
    let tracks = read(
        dir.path(),
        Meta::given(None, None, Some(3.0)).expect("meta"),
        None,
    )
    .expect("tracks");
    assert_eq!(tracks.ids(), ["school_fish0", "school_fish1"]);
    assert!((tracks.frame_rate() - 25.0).abs() < 1e-12);
    assert_eq!(
        tracks.at(1, 1),
        Some(glam::DVec3::new(3.0, 0.0, 0.0)),
        "centimetres over a 3 cm body"
    );
    assert_eq!(tracks.at(2, 0), None, "TRex's inf is a gap");
}

/// idtracker.ai and an uncalibrated TRex write pixels: a `px` column (or `--unit px`)
/// with the body length in pixels gives body lengths like any other unit.
#[test]
fn pixels_are_a_unit_with_the_body_length_in_pixels() {
    let dir = tempfile::tempdir().expect("dir");
    let path = file(dir.path(), "video.csv", "frame,id,x_px,y_px\n0,a,60,120\n");
    let tracks = read(
        &path,
        Meta::given(Some(30.0), None, Some(30.0)).expect("meta"),
        None,
    )
    .expect("pixel tracks");
    assert_eq!(tracks.at(0, 0), Some(glam::DVec3::new(2.0, 0.0, 4.0)));
    assert_eq!(Unit::parse("px"), Some(Unit::Pixel));
}

/// A sidecar's mistakes read as the file writes them: unit names, not the program's own,
/// and no empty key where the mistake is the whole file's syntax.
#[test]
fn sidecar_messages_name_units_and_keys_as_written() {
    let dir = tempfile::tempdir().expect("dir");
    let path = file(dir.path(), "school.csv", "frame,id,x,y\n0,a,1,2\n");
    file(
        dir.path(),
        "school.toml",
        "unit = \"cm\"\nbody_length = 3.0\n",
    );
    let e = error(
        &path,
        Meta::given(Some(30.0), Some(Unit::Metre), None).expect("meta"),
    );
    assert!(
        e.contains("`unit`: mixed descriptions: this says cm, but `--unit` says m"),
        "{e}"
    );
    file(dir.path(), "school.toml", "unit = \"cm\nframe_rate = 30\n");
    let e = error(&path, Meta::default());
    assert!(e.contains("school.toml:1:") && !e.contains("``"), "{e}");
}

/// A `NAME.toml` of the lab's own beside the tracks is not Shoal's (none of its keys):
/// it is passed over, and `without_sidecar` passes over Shoal's own too.
#[test]
fn a_sidecar_that_is_not_shoals_is_passed_over() {
    let dir = tempfile::tempdir().expect("dir");
    let path = file(dir.path(), "trial.csv", "frame,id,x,y\n0,a,3,6\n");
    file(
        dir.path(),
        "trial.toml",
        "experimenter = \"A. Lab\"\ntemperature_c = 26\n",
    );
    assert!(Meta::foreign_sidecar(&path).is_some());
    let tracks = read(&path, given(30.0), None).expect("the lab's notes are not read");
    assert_eq!(tracks.at(0, 0), Some(glam::DVec3::new(1.0, 0.0, 2.0)));
    file(dir.path(), "trial.toml", "frame_rate = 0\n");
    assert!(
        Meta::foreign_sidecar(&path).is_none(),
        "Shoal's key: Shoal's sidecar"
    );
    error(&path, given(30.0));
    read(&path, given(30.0).without_sidecar(), None).expect("not read when told");
}

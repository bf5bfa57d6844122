//! `shoal simulate --events FILE` writes what happened and why: every transition with
//! the guard that fired, every event emitted and who heard it, every catch and item of
//! food. In the guppies' scene a guppy that enters `threatened` emits `alarm`, and the
//! guppies in range hear it from that very fish.

mod common;

use std::collections::HashMap;
use std::path::Path;

/// One `events.csv` row by column name.
type Row = HashMap<String, String>;

fn read_events(path: &Path) -> Vec<Row> {
    let mut reader = csv::Reader::from_path(path).expect("events.csv");
    let header: Vec<String> = reader
        .headers()
        .expect("a header")
        .iter()
        .map(str::to_owned)
        .collect();
    assert_eq!(
        header,
        [
            "step", "time", "event", "fish", "species", "from", "to", "why", "other"
        ]
    );
    reader
        .records()
        .map(|r| {
            let r = r.expect("a row");
            header
                .iter()
                .cloned()
                .zip(r.iter().map(str::to_owned))
                .collect()
        })
        .collect()
}

#[test]
fn the_event_log_holds_transitions_with_their_guards_and_alarms_with_their_hearers() {
    let dir = tempfile::tempdir().expect("a temporary folder");
    let log = dir.path().join("events.csv");
    let (code, _, err) = common::shoal(
        Path::new(common::ROOT),
        &[
            "simulate",
            "species/scenes/guppies.toml",
            "--steps",
            "1800",
            "--events",
            log.to_str().expect("utf-8"),
        ],
    );
    assert_eq!(code, Some(0), "{err}");
    let rows = read_events(&log);
    let of = |kind: &'static str| rows.iter().filter(move |r| r["event"] == kind);
    let guppy = common::species("guppy");
    let guards: Vec<String> = guppy
        .file
        .transitions
        .iter()
        .map(|t| t.when.clone())
        .collect();
    let changes: Vec<&Row> = of("transition").collect();
    assert!(changes.len() > 50, "fish changed state: {}", changes.len());
    for r in changes.iter().filter(|r| r["species"] == "guppy") {
        assert!(
            guards.iter().any(|g| r["why"].ends_with(g.as_str())),
            "a guppy's transition names a guard of its file: {r:?}"
        );
        assert!(!r["from"].is_empty() && !r["to"].is_empty(), "{r:?}");
    }
    // A transition lands on a leaf: `threatened`'s children are `flee` and `freeze`.
    let threatened = |state: &str| guppy.file.states[state].parent.as_deref() == Some("threatened");
    let alarms: Vec<&Row> = of("emitted").filter(|r| r["why"] == "alarm").collect();
    assert!(!alarms.is_empty(), "a threatened guppy raised the alarm");
    for alarm in &alarms {
        assert!(
            changes.iter().any(|c| c["fish"] == alarm["fish"]
                && threatened(&c["to"])
                && c["step"] == alarm["step"]),
            "the alarm was raised as its fish entered `threatened`: {alarm:?}"
        );
    }
    let heard: Vec<&Row> = of("heard").filter(|r| r["why"] == "alarm").collect();
    assert!(!heard.is_empty(), "guppies heard the alarm");
    for h in &heard {
        assert_eq!(
            h["species"], "guppy",
            "only guppies listen for alarms: {h:?}"
        );
        assert!(
            alarms.iter().any(|a| a["fish"] == h["other"]),
            "each hearer names an emitter that raised it: {h:?}"
        );
        assert_ne!(h["fish"], h["other"], "no fish hears itself: {h:?}");
    }
}

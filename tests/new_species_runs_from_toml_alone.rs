//! A species written only in TOML, here in the test and shipped nowhere, runs with its own
//! state machine: no code is needed for a new species.

mod common;

use std::path::Path;

use glam::Vec3;

const LANTERNFISH: &str = r#"
name = "lanternfish"
display_name = "Lanternfish"
tags = ["prey", "glowing"]
initial_state = "drift"
require_exits = true

[body]
radius = 0.1
mass = 0.5
max_force = 3.0
max_speed = 3.0
cruise_speed = 0.8
min_speed = 0.2

[perception]
range = 4.0
fov = 360
sees = ["kin"]

[motivations.restlessness]
model = "decay_topup"
digest_rate = 0.5
appetite = 1.0
initial = 0.0

[behaviours.drift]
kind = "wander"
jitter = 0.2

[behaviours.rise]
kind = "seek"
point = [0.0, 9.0, 0.0]

[behaviours.sink]
kind = "arrive"
point = [0.0, 1.0, 0.0]
slowing_radius = 1.0

[states.drift]
behaviours = { drift = 1.0 }

[states.rise]
behaviours = { rise = 1.0 }

[states.sink]
behaviours = { sink = 1.0 }

# A daily vertical migration, compressed: drift, rise to the top, sink back.
[[transitions]]
from = "drift"
to = "rise"
when = "time_in_state > 2"

[[transitions]]
from = "rise"
to = "sink"
when = "time_in_state > 3"

[[transitions]]
from = "sink"
to = "drift"
when = "time_in_state > 3"
"#;

#[test]
fn lanternfish_migrates_up_and_down() {
    let (report, species) =
        shoal_schema::parse_species(Path::new("tests/lanternfish.toml"), LANTERNFISH);
    let species = species.unwrap_or_else(|| panic!("{}", report.render(false)));
    let mut world = common::open_world(Vec3::new(12.0, 10.0, 12.0), &[species], 4);
    let fish = common::spawn_ball(&mut world, 0, 12, Vec3::new(0.0, 5.0, 0.0), 2.0);
    let mut order = Vec::new();
    let mut top: f32 = 0.0;
    let mut bottom: f32 = 10.0;
    common::run(&mut world, 12.0, |w| {
        let s = w.state_name(fish[0]).to_owned();
        if order.last() != Some(&s) {
            order.push(s.clone());
        }
        let y = w.fish.pos(fish[0]).y;
        if s == "rise" {
            top = top.max(y);
        } else if s == "sink" {
            bottom = bottom.min(y);
        }
    });
    assert_eq!(order[..4], ["drift", "rise", "sink", "drift"], "{order:?}");
    assert!(top > 7.0, "it rose: {top}");
    assert!(bottom < 3.0, "it sank: {bottom}");
}

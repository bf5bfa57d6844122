//! Events: a guppy that is threatened releases an alarm that carries 4 m, and mates that
//! receive it are threatened in turn. With the alarm, fear runs from the side of the school
//! that sees a predator to the far side much faster than by sight alone: measured as the
//! time from the first threatened guppy to 90 % threatened, with the alarm and for a
//! variant (made with `extends`) that ignores it.

mod common;

use glam::Vec3;
use shoal_runtime::World;
use shoal_schema::Species;

/// Guppies that cannot smell the alarm: the inherited transition removed.
const DEAF: &str = r#"
extends = "../species/guppy.toml"
name = "deaf_guppy"

[[transitions]]
from = "any"
to = "threatened"
on = "alarm"
remove = true
"#;

fn deaf() -> Species {
    let path = common::repo("tests/deaf_guppy.toml");
    let (report, species) = shoal_schema::parse_species(&path, DEAF);
    species.unwrap_or_else(|| panic!("{}", report.render(false)))
}

/// Seconds from the first threatened guppy to 90 % of them, or `None` within 20 s.
fn spread(guppy: Species) -> Option<f32> {
    let shark = common::species("bull_shark");
    let mut world = common::open_world(Vec3::new(80.0, 12.0, 30.0), &[guppy, shark], 4);
    // A long school: 60 guppies in a band 30 m long, 0.8 m apart.
    let school: Vec<usize> = (0..60)
        .map(|k| {
            #[expect(clippy::cast_precision_loss, reason = "test layout")]
            let (x, z) = ((k / 2) as f32, (k % 2) as f32);
            world.spawn(0, Vec3::new(-15.0 + x, 6.0, z * 0.8), Vec3::Z * 0.5)
        })
        .collect();
    let shark = world.spawn(1, Vec3::new(-20.0, 6.0, 0.4), Vec3::X * 2.0);
    world.set_motivation(shark, "hunger", 1.0).expect("hunger");
    let threatened = |w: &World| {
        let m = &w.species().next().expect("guppy").machine;
        let t = m.state("threatened").expect("parent");
        school
            .iter()
            .filter(|&&i| w.fish.alive(i) && m.within(w.fish.state(i), t))
            .count()
    };
    let (mut first, mut most) = (None, None);
    for step in 0..1200 {
        world.step(1.0 / 60.0);
        #[expect(clippy::cast_precision_loss, reason = "step counts")]
        let t = step as f32 / 60.0;
        let n = threatened(&world);
        if n > 0 && first.is_none() {
            first = Some(t);
        }
        if n * 10 >= school.len() * 9 {
            most = Some(t);
            break;
        }
    }
    Some(most? - first?)
}

#[test]
fn the_alarm_reaches_the_far_side_of_the_school_first() {
    let with = spread(common::species("guppy")).expect("with the alarm, 90 % were threatened");
    let without = spread(deaf());
    eprintln!("first threatened to 90 %: {with} s with the alarm, {without:?} s without");
    assert!(
        with < 1.0,
        "the alarm crossed the school within a second: {with} s"
    );
    match without {
        None => {}
        Some(without) => assert!(
            with * 3.0 < without,
            "sight alone is slower: {with} s with the alarm, {without} s without"
        ),
    }
}

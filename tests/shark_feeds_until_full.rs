//! A hungry shark hunts, eats, and keeps eating until full (the feeding frenzy), then
//! wanders again; a full shark ignores tetras swimming past.

mod common;

use glam::Vec3;
use shoal_runtime::Event;

#[test]
fn hungry_shark_eats_until_full_then_wanders() {
    let (shark_sp, tetra_sp) = (common::species("bull_shark"), common::species("neon_tetra"));
    let mut world = common::open_world(Vec3::new(24.0, 10.0, 24.0), &[shark_sp, tetra_sp], 5);
    let shark = world.spawn(0, Vec3::new(-6.0, 5.0, 0.0), Vec3::X * 1.4);
    world
        .set_motivation(shark, "hunger", 1.0)
        .expect("sharks are hungry");
    common::spawn_ball(&mut world, 1, 40, Vec3::new(2.0, 5.0, 0.0), 3.0);

    let mut hunted = false;
    let mut meals = 0;
    let mut back_to_wander = None;
    common::run(&mut world, 120.0, |w| {
        hunted |= w.state_name(shark) == "hunt";
        meals += w
            .events()
            .iter()
            .filter(|e| matches!(e, Event::Ate { predator, .. } if *predator as usize == shark))
            .count();
        if hunted && back_to_wander.is_none() && w.state_name(shark) == "wander" {
            back_to_wander = Some((meals, w.motivation_named(shark, "hunger").unwrap_or(1.0)));
        }
    });
    assert!(hunted, "a hungry shark that sees tetras hunts");
    let (eaten, hunger) = back_to_wander.expect("the shark went back to wandering");
    assert!(
        eaten >= 4,
        "feeding frenzy: it kept eating until full, ate {eaten}"
    );
    assert!(
        hunger < 0.05,
        "it stopped hunting because it was full: hunger {hunger}"
    );
}

#[test]
fn full_shark_ignores_passing_tetras() {
    let (shark_sp, tetra_sp) = (common::species("bull_shark"), common::species("neon_tetra"));
    let mut world = common::open_world(Vec3::new(24.0, 10.0, 24.0), &[shark_sp, tetra_sp], 6);
    let shark = world.spawn(0, Vec3::new(-6.0, 5.0, 0.0), Vec3::X * 1.4);
    world
        .set_motivation(shark, "hunger", 0.0)
        .expect("sharks are hungry");
    common::spawn_ball(&mut world, 1, 30, Vec3::new(0.0, 5.0, 0.0), 3.0);
    let mut kills = 0;
    common::run(&mut world, 10.0, |w| {
        assert_eq!(w.state_name(shark), "wander", "a full shark does not hunt");
        kills += w
            .events()
            .iter()
            .filter(|e| matches!(e, Event::Ate { .. }))
            .count();
    });
    assert_eq!(kills, 0);
}

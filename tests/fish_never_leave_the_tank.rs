//! No fish ever leaves the world box (or a round tank's wall) or passes through terrain or rocks, and nothing goes
//! NaN, over long runs with random schema-valid body parameters (property test).

mod common;

use proptest::prelude::*;
use shoal_runtime::World;

fn run_checked(scene: &shoal_schema::Scene, seconds: f32) -> Result<(), TestCaseError> {
    let mut world = World::from_scene(scene).expect("world");
    let (lo, hi) = (world.tank.min, world.tank.max);
    #[expect(
        clippy::cast_possible_truncation,
        clippy::cast_sign_loss,
        reason = "test durations"
    )]
    for _ in 0..(seconds * 60.0) as usize {
        world.step(scene.file.dt);
        for i in 0..world.fish_count() {
            if !world.fish.alive(i) {
                continue;
            }
            let p = world.fish.pos(i);
            prop_assert!(
                p.is_finite() && world.fish.vel(i).is_finite(),
                "fish {i} went NaN"
            );
            prop_assert!(
                p.cmpge(lo).all() && p.cmple(hi).all(),
                "fish {i} left the box: {p}"
            );
            if let Some(round) = world.tank.round {
                prop_assert!(
                    p.x.hypot(p.z) <= round + 1e-3,
                    "fish {i} left the round tank: {p}"
                );
            }
            prop_assert!(
                p.y >= world.tank.floor(p.x, p.z) - 1e-3,
                "fish {i} is under the sand: {p}"
            );
            for rock in &world.tank.rocks {
                prop_assert!(
                    p.distance(rock.center) >= rock.radius - 1e-3,
                    "fish {i} is inside a rock"
                );
            }
        }
    }
    Ok(())
}

#[test]
fn shipped_default_scene_stays_in_the_tank_for_two_minutes() {
    let scene = common::scene("species/scenes/default.toml");
    run_checked(&scene, 120.0).expect("all fish stay in the water");
}

#[test]
fn default_scene_in_a_round_tank_stays_inside_its_wall() {
    let mut scene = common::scene("species/scenes/default.toml");
    let side = scene.file.world.size[0].min(scene.file.world.size[2]);
    scene.file.world.size[0] = side;
    scene.file.world.size[2] = side;
    scene.file.world.shape = shoal_schema::TankShape::Cylinder;
    scene.file.obstacles.clear();
    let world = World::from_scene(&scene).expect("world");
    assert_eq!(world.tank.round, Some(side / 2.0));
    run_checked(&scene, 60.0).expect("all fish stay inside the round wall");
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(12))]

    #[test]
    fn random_bodies_stay_in_the_tank(
        speed in 0.05f32..30.0,
        force in 0.01f32..500.0,
        mass in 0.01f32..200.0,
        radius in 0.01f32..2.0,
        range in 0.1f32..30.0,
        fov in 1.0f32..360.0,
        weight in 0.0f32..20.0,
        seed in 0u64..1000,
    ) {
        let mut scene = common::scene("species/scenes/default.toml");
        scene.file.seed = seed;
        for p in &mut scene.file.population {
            p.count = p.count.min(20);
        }
        for s in &mut scene.species {
            let b = &mut s.file.body;
            b.max_speed = speed;
            b.cruise_speed = speed * 0.5;
            b.min_speed = speed * 0.1;
            b.max_force = force;
            b.mass = mass;
            b.radius = radius;
            s.file.perception.range = range;
            s.file.perception.fov = fov;
            for state in &mut s.machine.states {
                for (_, w) in &mut state.behaviours {
                    *w *= weight;
                }
            }
        }
        run_checked(&scene, 20.0)?;
    }
}

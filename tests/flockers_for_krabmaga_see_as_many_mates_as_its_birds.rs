//! The bench suite's Shoal flockers (`bench/flockers/`) stand for krABMaga's Flockers:
//! 9 square units a bird and a radius of 10 give a bird about π·10²/9 ≈ 35 neighbours.
//! A Shoal fish in the shallow tank should see about as many mates, and move 0.7 units
//! a step, at the scene's size and grown a hundredfold, or the comparison compares
//! different work.

use std::path::Path;

use shoal_bench::{Scaling, scaled_by};
use shoal_runtime::World;

/// Mean visible mates and mean distance a step over `steps` steps after 10.
fn mates_and_stride(fish: usize, steps: u32) -> (f64, f64) {
    let scene = shoal_schema::load_scene(Path::new("bench/flockers/flockers.toml"))
        .expect("the flockers scene loads");
    let grown = scaled_by(&scene, fish, Scaling::Auto);
    assert_eq!(
        grown.scaling,
        Scaling::Area,
        "the shallow tank grows sideways"
    );
    let mut world = World::from_scene(&grown.scene).expect("world");
    let dt = grown.scene.file.dt;
    (0..10).for_each(|_| world.step(dt));
    let (mut mates, mut stride, mut samples) = (0.0, 0.0, 0.0);
    for _ in 0..steps {
        let before: Vec<_> = (0..world.fish_count()).map(|i| world.fish.pos(i)).collect();
        world.step(dt);
        for (i, b) in before.iter().enumerate() {
            let f = world.fish.get(i);
            mates += f64::from(f.crowd);
            stride += f64::from(f.pos.distance(*b));
            samples += 1.0;
        }
    }
    (mates / samples, stride / samples)
}

#[test]
fn a_flocker_sees_about_as_many_mates_as_a_bird_and_moves_as_far() {
    for fish in [1_000, 10_000] {
        let (mates, stride) = mates_and_stride(fish, 5);
        assert!(
            (28.0..50.0).contains(&mates),
            "{fish} flockers see {mates:.1} mates each, not about 35"
        );
        assert!(
            (0.6..0.75).contains(&stride),
            "{fish} flockers move {stride:.2} a step, not 0.7"
        );
    }
}

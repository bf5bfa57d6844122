//! The same scene and seed give bit-identical trajectories on 1 and 2 threads, and twice
//! in a row.

mod common;

use shoal_runtime::World;

fn trajectory(threads: usize, seed: u64) -> Vec<u32> {
    let scene = common::scene("species/scenes/default.toml");
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .expect("pool");
    pool.install(|| {
        let mut world = World::from_scene_with_seed(&scene, seed).expect("world");
        let mut bits = Vec::new();
        for step in 0..900 {
            world.step(scene.file.dt);
            if step % 100 == 99 {
                for i in 0..world.fish_count() {
                    let (p, v) = (world.fish.pos(i), world.fish.vel(i));
                    bits.extend([p.x, p.y, p.z, v.x, v.y, v.z].map(f32::to_bits));
                    bits.push(u32::try_from(world.fish.state(i)).expect("few states"));
                    bits.push(u32::from(world.fish.alive(i)));
                }
            }
        }
        bits
    })
}

#[test]
fn one_and_two_threads_agree_bit_for_bit() {
    let one = trajectory(1, 7);
    let two = trajectory(2, 7);
    assert_eq!(one.len(), two.len());
    assert!(one == two, "trajectories differ between 1 and 2 threads");
}

#[test]
fn twice_in_a_row_agree_and_seeds_matter() {
    assert!(trajectory(2, 9) == trajectory(2, 9));
    assert!(
        trajectory(2, 9) != trajectory(2, 10),
        "a different seed gives a different run"
    );
}

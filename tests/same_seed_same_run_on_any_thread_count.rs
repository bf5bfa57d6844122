//! The same scene and seed give bit-identical runs on 1 and 2 threads, and twice in a
//! row. The crowd is large enough (about 20,000 fish of three species, with eating and
//! respawning) that every parallel loop of a step is split between the threads, so a
//! result that depended on the thread count would show here.

mod common;

use shoal_runtime::{Event, World};

const CROWD: &str = "tests/scenes/crowd_of_twenty_thousand.toml";

/// A crowd with nested states, alarms (events that fish emit to others) and food.
const ALARMS: &str = "tests/scenes/alarms_and_feeding_crowd.toml";

/// What a run did: every fish's bits every 100 steps, and how much eating and respawning
/// it saw.
struct Run {
    bits: Vec<u32>,
    eaten: u64,
    respawned: usize,
    food_eaten: u64,
    alarmed: usize,
}

fn run(threads: usize, seed: u64, steps: usize) -> Run {
    run_scene(CROWD, threads, seed, steps)
}

fn run_scene(scene: &str, threads: usize, seed: u64, steps: usize) -> Run {
    let scene = common::scene(scene);
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .expect("pool");
    pool.install(|| {
        let mut world = World::from_scene_with_seed(&scene, seed).expect("world");
        let (mut bits, mut respawned, mut alarmed) = (Vec::new(), 0, 0);
        for step in 0..steps {
            world.step(scene.file.dt);
            respawned += world
                .events()
                .iter()
                .filter(|e| matches!(e, Event::Respawned { .. }))
                .count();
            if step % 100 == 99 {
                for i in 0..world.fish_count() {
                    let f = world.fish.get(i);
                    bits.extend(
                        [f.pos, f.vel, f.up]
                            .iter()
                            .flat_map(|v| v.to_array().map(f32::to_bits)),
                    );
                    bits.extend(f.motivation_stock.map(f32::to_bits));
                    bits.push(u32::from(f.state));
                    bits.push(u32::from(f.alive));
                    bits.push(f.target);
                    bits.push(f.inbox);
                    bits.extend(f.clocks.map(f32::to_bits));
                    bits.push(f.time_in_state.to_bits());
                }
                bits.extend(
                    world
                        .food()
                        .iter()
                        .flat_map(|f| f.pos.to_array().map(f32::to_bits)),
                );
            }
            alarmed += (0..world.fish_count())
                .filter(|&i| world.fish.get(i).inbox & (1 << 5) != 0)
                .count();
        }
        Run {
            bits,
            eaten: world.stats().eaten.iter().sum(),
            respawned,
            food_eaten: world.food_eaten(),
            alarmed,
        }
    })
}

#[test]
fn one_and_two_threads_agree_bit_for_bit() {
    assert!(
        rayon::ThreadPoolBuilder::new()
            .num_threads(2)
            .build()
            .is_ok(),
        "a pool of two threads"
    );
    let one = run(1, 7, 900);
    let two = run(2, 7, 900);
    assert!(
        one.eaten > 0 && one.respawned > 0,
        "the run must exercise eating ({}) and respawning ({})",
        one.eaten,
        one.respawned
    );
    assert_eq!(one.bits.len(), two.bits.len());
    assert!(
        one.bits == two.bits,
        "the world differs between 1 and 2 threads"
    );
    assert_eq!((one.eaten, one.respawned), (two.eaten, two.respawned));
}

#[test]
fn alarms_and_food_agree_on_one_and_two_threads() {
    let one = run_scene(ALARMS, 1, 3, 600);
    let two = run_scene(ALARMS, 2, 3, 600);
    assert!(
        one.food_eaten > 0 && one.alarmed > 0 && one.eaten > 0,
        "the run must exercise food ({}), alarms ({}) and eating ({})",
        one.food_eaten,
        one.alarmed,
        one.eaten
    );
    assert!(
        one.bits == two.bits,
        "the world differs between 1 and 2 threads"
    );
    assert_eq!(
        (one.food_eaten, one.alarmed, one.eaten),
        (two.food_eaten, two.alarmed, two.eaten)
    );
}

#[test]
fn twice_in_a_row_agree_and_seeds_matter() {
    let a = run(2, 9, 100).bits;
    assert!(a == run(2, 9, 100).bits);
    assert!(
        a != run(2, 10, 100).bits,
        "a different seed gives a different run"
    );
}

/// `shoal simulate --out` with `threads` threads: its trajectories file.
fn simulated(threads: &str, out: &std::path::Path) -> Vec<u8> {
    let status = std::process::Command::new(env!("CARGO_BIN_EXE_shoal"))
        .args(["simulate", CROWD, "--steps", "240", "--out"])
        .arg(out)
        .env("RAYON_NUM_THREADS", threads)
        .current_dir(common::ROOT)
        .stderr(std::process::Stdio::null())
        .stdout(std::process::Stdio::null())
        .status()
        .expect("runs shoal");
    assert!(status.success(), "shoal simulate failed: {status}");
    std::fs::read(out.join("trajectories.csv")).expect("trajectories written")
}

#[test]
fn simulate_writes_the_same_trajectories_on_one_and_two_threads() {
    let dir = tempfile::tempdir().expect("a temporary folder");
    let one = simulated("1", &dir.path().join("one"));
    let two = simulated("2", &dir.path().join("two"));
    assert!(
        one.len() > 1_000_000,
        "a real trajectory file: {} bytes",
        one.len()
    );
    assert!(
        one == two,
        "trajectories.csv differs between 1 and 2 threads"
    );
}

//! Tetras flee a hunting shark inside their comfort zone; the school tightens while the
//! predator is in view, scatters away from the attack point, and regroups after it leaves.

mod common;

use glam::Vec3;
use shoal_runtime::metrics;

#[test]
fn tetras_flee_tighten_scatter_and_regroup() {
    let (tetra_sp, shark_sp) = (common::species("neon_tetra"), common::species("bull_shark"));
    let mut world = common::open_world(Vec3::new(40.0, 12.0, 40.0), &[tetra_sp, shark_sp], 11);
    let tetras = common::spawn_ball(&mut world, 0, 60, Vec3::new(0.0, 6.0, 0.0), 3.0);
    common::run(&mut world, 15.0, |_| {});
    let calm_nn = metrics::mean_nearest_neighbour(&world, &tetras);
    let calm_groups = metrics::groups(&world, &tetras, 2.0).len();
    assert!(
        tetras.iter().all(|&i| world.state_name(i) != "flee"),
        "nothing to fear yet"
    );

    // A starving shark arrives at the school's side, heading for it.
    let school = metrics::centroid(&world, &tetras);
    let attack = school + Vec3::new(-7.0, 0.0, 0.0);
    let shark = world.spawn(
        1,
        attack.clamp(world.tank.min + 1.0, world.tank.max - 1.0),
        Vec3::X * 4.0,
    );
    world.set_motivation(shark, "hunger", 1.0).expect("hunger");
    let alive = |w: &shoal_runtime::World| {
        tetras
            .iter()
            .copied()
            .filter(|&i| w.fish.alive(i))
            .collect::<Vec<_>>()
    };

    let mut most_fled = 0;
    let mut tight_nn = f32::INFINITY;
    let mut shark_hunted = false;
    common::run(&mut world, 4.0, |w| {
        shark_hunted |= w.state_name(shark) == "hunt";
        let live = alive(w);
        let fleeing = live.iter().filter(|&&i| w.state_name(i) == "flee").count();
        most_fled = most_fled.max(fleeing * 100 / live.len().max(1));
        if fleeing * 2 > live.len() {
            tight_nn = tight_nn.min(metrics::mean_nearest_neighbour(w, &live));
        }
    });
    assert!(shark_hunted, "the starving shark hunted");
    assert!(
        most_fled >= 60,
        "most tetras fled a hunting shark: {most_fled}%"
    );
    assert!(
        tight_nn < calm_nn,
        "the school tightened with the predator in view: {tight_nn} vs {calm_nn}"
    );
    let live = alive(&world);
    let spread_from_attack = live
        .iter()
        .map(|&i| world.fish.pos(i).distance(attack))
        .sum::<f32>()
        / f32::from(u16::try_from(live.len()).unwrap_or(u16::MAX));
    assert!(
        spread_from_attack > school.distance(attack),
        "the school moved away from the attack point: {spread_from_attack} vs {}",
        school.distance(attack)
    );

    // The shark leaves; the tetras calm down and regroup.
    world.fish.get_mut(shark).alive = false;
    common::run(&mut world, 30.0, |_| {});
    let live = alive(&world);
    let groups = metrics::groups(&world, &live, 2.0).len();
    let fleeing = live
        .iter()
        .filter(|&&i| world.state_name(i) == "flee")
        .count();
    assert_eq!(fleeing, 0, "fear subsides once the shark is gone");
    assert!(
        groups <= calm_groups.max(1) + 2,
        "regrouped: {groups} groups (before the attack {calm_groups})"
    );
}

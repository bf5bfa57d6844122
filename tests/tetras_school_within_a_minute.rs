//! Tetras alone, from random headings, form polarised schools within a simulated minute,
//! with most fish in one or a few groups.

mod common;

use shoal_runtime::{World, metrics};

#[test]
fn tetras_school_within_a_minute() {
    let scene = common::scene("tests/scenes/tetras_alone.toml");
    let mut world = World::from_scene(&scene).expect("world");
    let tetras = world.members(0);
    let start = metrics::polarisation(&world, &tetras);
    assert!(
        start < 0.4,
        "random headings are not polarised at the start: {start}"
    );
    common::run(&mut world, 60.0, |_| {});
    let schools = metrics::school_polarisation(&world, &tetras, 2.0);
    let groups = metrics::group_members(&world, &tetras, 2.0);
    let in_top_four: usize = groups.iter().take(4).map(Vec::len).sum();
    assert!(
        schools > 0.8,
        "school polarisation after a minute: {schools}"
    );
    assert!(
        in_top_four * 10 >= tetras.len() * 9,
        "90% of the tetras in at most four groups: {:?}",
        groups.iter().map(Vec::len).collect::<Vec<_>>()
    );
    let schooling = tetras
        .iter()
        .filter(|&&i| world.state_name(i) == "school")
        .count();
    assert!(
        schooling * 10 >= tetras.len() * 9,
        "{schooling} of {} in `school`",
        tetras.len()
    );
}

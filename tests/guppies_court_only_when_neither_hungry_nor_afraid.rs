//! The `level` motivation in Tu and Terzopoulos' guppy: libido grows with time and is held
//! down by hunger, and a guppy courts only when neither hungry nor afraid. Measured over a
//! run of the guppies scene, in which hunger rises, a barracuda frightens and food feeds:
//! every fish-step spent courting is counted against the fish's hunger and fear.

mod common;

use shoal_runtime::World;

#[test]
fn guppies_court_only_when_hunger_and_fear_are_low() {
    let scene = common::scene("species/scenes/guppies.toml");
    let mut world = World::from_scene(&scene).expect("world");
    let guppy = world.species_index("guppy").expect("guppies");
    let (mut courting, mut high_drives, mut courting_with_high_drives) = (0_u32, 0_u32, 0_u32);
    let (mut peak_libido, mut libido_reset) = (0.0_f32, false);
    let mut before: Vec<(bool, f32)> = Vec::new();
    for _ in 0..(150 * 60) {
        world.step(scene.file.dt);
        let members = world.members(guppy);
        before.resize(world.fish_count(), (false, 0.0));
        for &i in &members {
            let hunger = world.motivation_named(i, "hunger").expect("hunger");
            let fear = world.motivation_named(i, "fear").expect("fear");
            let libido = world.motivation_named(i, "libido").expect("libido");
            peak_libido = peak_libido.max(libido);
            let court = world.state_name(i) == "court";
            // Leaving `court` is mating: libido back to 0.
            if before[i].0 && !court && before[i].1 > 0.5 {
                libido_reset |= libido < 0.05;
            }
            before[i] = (court, libido);
            let high = hunger > 0.5 || fear > 0.4;
            high_drives += u32::from(high);
            courting += u32::from(court);
            courting_with_high_drives += u32::from(court && high);
        }
    }
    eprintln!(
        "fish-steps: {courting} courting, {high_drives} hungry or afraid, {courting_with_high_drives} both; peak libido {peak_libido}"
    );
    assert!(courting > 600, "guppies courted: {courting} fish-steps");
    assert!(
        high_drives > 6000,
        "the run had hungry or frightened guppies: {high_drives}"
    );
    assert_eq!(
        courting_with_high_drives, 0,
        "no guppy courts while hungry (> 0.5) or afraid (> 0.4)"
    );
    assert!(peak_libido > 0.7, "libido grew: peak {peak_libido}");
    assert!(libido_reset, "mating (leaving court) set libido back to 0");
}

//! The README's "In your game": the twenty lines a Bevy game writes (assets under the
//! repository root here, under `assets/` in a game).
//!
//! `cargo run --release -p bevy_shoal --example in_your_game --features render`

use bevy::core_pipeline::tonemapping::Tonemapping;
use bevy::prelude::*;
use bevy_shoal::{FishCaught, ShoalBody, ShoalCommands, ShoalPlugin};

fn main() {
    let root = concat!(env!("CARGO_MANIFEST_DIR"), "/..").to_owned();
    App::new()
        .add_plugins((
            DefaultPlugins.set(AssetPlugin {
                file_path: root,
                ..default()
            }),
            ShoalPlugin::new("species/scenes/aquarium.toml"),
        ))
        .add_systems(Startup, |mut commands: Commands| {
            // No tonemapping: this workspace builds Bevy without its lookup tables.
            commands.spawn((Camera3d::default(), Tonemapping::None));
            // The player: the scene's `diver` (body.motion = "host"), wherever its
            // Transform is. Tetras flee it, curious dolphins mob it.
            commands.spawn((ShoalBody::new("diver"), Transform::from_xyz(0.0, 5.0, 0.0)));
        })
        .add_systems(
            Update,
            |mut caught: MessageReader<FishCaught>,
             keys: Res<ButtonInput<KeyCode>>,
             mut commands: Commands| {
                for c in caught.read() {
                    info!("{:?} ate {:?} at {}", c.predator, c.prey, c.at); // play a crunch
                }
                if keys.just_pressed(KeyCode::KeyF) {
                    commands.drop_food(Vec3::new(0.0, 10.0, 0.0), 30);
                    commands.spawn_fish("neon_tetra_feeding", Vec3::new(0.0, 6.0, 0.0));
                }
            },
        )
        .run();
}

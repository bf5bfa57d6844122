//! The aquarium: the shipped tank drawn by Bevy's renderer with the project's skinned
//! glTF fish, their backbones bent by the swimming wave; a diver you move (arrow keys,
//! `PageUp`/`PageDown` for depth) whom the tetras flee and the dolphins mob; `F` drops
//! food where the diver is.
//!
//! `cargo run -p bevy_shoal --example aquarium --features render --release
//! [-- --screenshot FILE]`: with `--screenshot` the diver swims by itself and the
//! example saves one frame and quits.

#![expect(
    clippy::needless_pass_by_value,
    reason = "Bevy systems take their resources (`Res`) by value"
)]

use std::path::{Path, PathBuf};

use bevy::asset::AssetPath;
use bevy::core_pipeline::tonemapping::Tonemapping;
use bevy::prelude::*;
use bevy::render::view::screenshot::{Screenshot, save_to_disk};
use bevy_shoal::{
    Fish, FishSpecies, FishSwim, Shoal, ShoalBody, ShoalCommands, ShoalPlugin, ShoalSystems,
};

/// The scene, as an asset path under the repository root.
const SCENE: &str = "species/scenes/aquarium.toml";
/// Joints of the shipped glTF fish: `spine.00` to `spine.07`.
const JOINTS: usize = FishSwim::JOINTS;
/// The diver's speed under the keys, m/s.
const DIVER_SPEED: f32 = 3.0;

/// `--screenshot FILE`: the frame to save, and the frames counted so far.
#[derive(Resource)]
struct Capture {
    file: Option<PathBuf>,
    frames: u32,
}

/// One joint of a fish's skinned backbone.
#[derive(Component)]
struct Joint {
    fish: Entity,
    index: usize,
}

/// Fish whose model is not added yet.
type Undressed = (With<Fish>, Without<Dressed>);

/// A fish whose model was added.
#[derive(Component)]
struct Dressed;

fn main() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let file = std::env::args()
        .skip_while(|a| a != "--screenshot")
        .nth(1)
        .map(PathBuf::from);
    App::new()
        .add_plugins(
            DefaultPlugins
                .set(AssetPlugin {
                    file_path: root.display().to_string(),
                    ..AssetPlugin::default()
                })
                .set(WindowPlugin {
                    primary_window: Some(Window {
                        title: "Shoal aquarium".into(),
                        resolution: (1280, 720).into(),
                        ..Window::default()
                    }),
                    ..WindowPlugin::default()
                }),
        )
        .add_plugins(ShoalPlugin::new(SCENE))
        .insert_resource(ClearColor(Color::srgb(0.05, 0.18, 0.28)))
        .insert_resource(GlobalAmbientLight {
            color: Color::srgb(0.6, 0.8, 1.0),
            brightness: 900.0,
            ..GlobalAmbientLight::default()
        })
        .insert_resource(Capture { file, frames: 0 })
        .add_systems(Startup, setup)
        .add_systems(FixedUpdate, move_diver.before(ShoalSystems::Drive))
        .add_systems(Update, (dress_fish, find_joints, swim, drop_food, capture))
        .run();
}

/// The camera, the light, the sand and the diver.
fn setup(
    mut commands: Commands,
    mut meshes: ResMut<Assets<Mesh>>,
    mut materials: ResMut<Assets<StandardMaterial>>,
) {
    commands.spawn((
        Camera3d::default(),
        Tonemapping::None,
        Transform::from_xyz(0.0, 6.5, 21.0).looking_at(Vec3::new(0.0, 6.0, 0.0), Vec3::Y),
    ));
    commands.spawn((
        DirectionalLight {
            illuminance: 2500.0,
            ..DirectionalLight::default()
        },
        Transform::from_xyz(4.0, 20.0, 8.0).looking_at(Vec3::ZERO, Vec3::Y),
    ));
    commands.spawn((
        Mesh3d(meshes.add(Plane3d::default().mesh().size(30.0, 30.0))),
        MeshMaterial3d(materials.add(StandardMaterial {
            base_color: Color::srgb(0.55, 0.47, 0.32),
            perceptual_roughness: 1.0,
            ..StandardMaterial::default()
        })),
    ));
    // The diver: a yellow capsule the fish see as the scene's `diver`.
    commands.spawn((
        ShoalBody::new("diver"),
        Mesh3d(meshes.add(Capsule3d::new(0.3, 0.8))),
        MeshMaterial3d(materials.add(Color::srgb(0.95, 0.75, 0.1))),
        Transform::from_xyz(-10.0, 5.0, 4.0).with_rotation(Quat::from_rotation_z(1.57)),
    ));
}

/// Moves the diver with the keys, or round the tank when taking a screenshot.
fn move_diver(
    keys: Res<ButtonInput<KeyCode>>,
    time: Res<Time>,
    capture: Res<Capture>,
    mut divers: Query<&mut Transform, With<ShoalBody>>,
) {
    let dt = time.delta_secs();
    for mut t in &mut divers {
        let mut dir = Vec3::ZERO;
        for (key, d) in [
            (KeyCode::ArrowLeft, -Vec3::X),
            (KeyCode::ArrowRight, Vec3::X),
            (KeyCode::ArrowUp, -Vec3::Z),
            (KeyCode::ArrowDown, Vec3::Z),
            (KeyCode::PageUp, Vec3::Y),
            (KeyCode::PageDown, -Vec3::Y),
        ] {
            if keys.pressed(key) {
                dir += d;
            }
        }
        if capture.file.is_some() {
            // A slow circle through the middle of the tank.
            let here = t.translation;
            dir = Vec3::new(-here.z, 0.0, here.x).normalize_or_zero()
                + (Vec3::new(0.0, 5.0, 0.0) - here) * 0.02;
        }
        t.translation += dir.normalize_or_zero() * DIVER_SPEED * dt;
    }
}

/// Gives each new fish its species' glTF model, centred and a body length long.
fn dress_fish(
    mut commands: Commands,
    shoal: Res<Shoal>,
    server: Res<AssetServer>,
    fish: Query<(Entity, &FishSpecies), Undressed>,
) {
    let Some(scene) = shoal.scene() else { return };
    for (entity, species) in &fish {
        let file = &scene.species[species.index].file;
        let length = file.body.radius * 2.0;
        let Some(model) = model_path(
            &scene.file.population[species.index].species,
            file.look.model.as_deref(),
        ) else {
            commands.entity(entity).insert(Dressed);
            continue;
        };
        let child = commands
            .spawn((
                WorldAssetRoot(server.load(GltfAssetLabel::Scene(0).from_asset(model))),
                // The model's nose is at its origin and its tail one unit along +x.
                Transform::from_xyz(-0.5 * length, 0.0, 0.0).with_scale(Vec3::splat(length)),
            ))
            .id();
        commands
            .entity(entity)
            .insert((Dressed, Visibility::default(), FishSwim::default()))
            .add_child(child);
    }
}

/// The asset path of a species' model: `model` relative to the species file, itself
/// relative to the scene.
fn model_path(species: &str, model: Option<&str>) -> Option<AssetPath<'static>> {
    let species = AssetPath::from(SCENE).resolve_embed_str(species).ok()?;
    species.resolve_embed_str(model?).ok()
}

/// Marks each `spine.NN` node of a fish's model with its fish and place.
fn find_joints(
    mut commands: Commands,
    names: Query<(Entity, &Name), Without<Joint>>,
    parents: Query<&ChildOf>,
    fish: Query<(), With<Fish>>,
) {
    for (entity, name) in &names {
        let Some(index) = name
            .as_str()
            .strip_prefix("spine.")
            .and_then(|n| n.parse().ok())
        else {
            continue;
        };
        let owner = parents.iter_ancestors(entity).find(|&a| fish.contains(a));
        if let Some(owner) = owner {
            commands.entity(entity).insert(Joint { fish: owner, index });
        }
    }
}

/// Bends every backbone by its fish's wave (the plugin's [`FishSwim`]: a burst-and-coast
/// fish beats its tail in a kick and glides straight): joint `k` turns by the change of
/// slope from joint `k − 1`, about the fish's up (sideways) or its side (flukes).
fn swim(
    shoal: Res<Shoal>,
    fish: Query<(&FishSwim, &FishSpecies)>,
    mut joints: Query<(&Joint, &mut Transform)>,
) {
    let Some(scene) = shoal.scene() else {
        return;
    };
    for (joint, mut transform) in &mut joints {
        let Ok((swim, species)) = fish.get(joint.fish) else {
            continue;
        };
        let (theta, flukes) = (
            swim.joint_angles,
            scene.species[species.index].file.look.shape.flukes,
        );
        let k = joint.index.min(JOINTS - 1);
        let bend = theta[k] - if k == 0 { 0.0 } else { theta[k - 1] };
        transform.rotation = if flukes {
            Quat::from_rotation_z(bend)
        } else {
            Quat::from_rotation_y(bend)
        };
    }
}

/// `F` drops food at the diver.
fn drop_food(
    mut commands: Commands,
    keys: Res<ButtonInput<KeyCode>>,
    divers: Query<&Transform, With<ShoalBody>>,
) {
    if keys.just_pressed(KeyCode::KeyF) {
        for t in &divers {
            commands.drop_food(t.translation + Vec3::Y, 30);
        }
    }
}

/// With `--screenshot`, saves frame 300 and quits a little later.
fn capture(mut commands: Commands, mut capture: ResMut<Capture>, mut exit: MessageWriter<AppExit>) {
    let Some(file) = capture.file.clone() else {
        return;
    };
    capture.frames += 1;
    if capture.frames == 240 {
        commands.drop_food(Vec3::new(2.0, 9.0, 0.0), 40);
    }
    if capture.frames == 300 {
        commands
            .spawn(Screenshot::primary_window())
            .observe(save_to_disk(file));
    }
    if capture.frames == 340 {
        exit.write(AppExit::Success);
    }
}

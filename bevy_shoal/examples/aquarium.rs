//! The aquarium: the shipped tank drawn by Bevy's renderer with the project's skinned
//! glTF fish, their backbones bent by the swimming wave, in water that fades to blue
//! with distance over sand lit from above; a diver you move (arrow keys,
//! `PageUp`/`PageDown` for depth), followed by the camera, whom the tetras flee and the
//! dolphins mob; `F` drops food where the diver is.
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
/// The water: the colour behind everything and what the fog fades to.
const WATER: Color = Color::srgb(0.05, 0.22, 0.32);
/// Where the camera keeps from the diver: behind and a little above, near enough that
/// a 30 cm tetra a few metres past the diver is about 30 pixels long at 1280×720.
const CAMERA_OFFSET: Vec3 = Vec3::new(0.0, 1.2, 4.5);
/// What the camera looks at, from the diver: a little past and above it, so the water
/// around the diver (where the fish that flee it are) fills the picture.
const CAMERA_AIM: Vec3 = Vec3::new(0.0, 0.6, -2.0);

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
        .insert_resource(ClearColor(WATER))
        .insert_resource(GlobalAmbientLight {
            color: Color::srgb(0.5, 0.75, 1.0),
            brightness: 500.0,
            ..GlobalAmbientLight::default()
        })
        .insert_resource(Capture { file, frames: 0 })
        .add_systems(Startup, setup)
        .add_systems(FixedUpdate, move_diver.before(ShoalSystems::Drive))
        .add_systems(
            Update,
            (
                dress_fish,
                find_joints,
                swim,
                drop_food,
                follow_diver,
                capture,
            ),
        )
        .run();
}

/// Where the diver starts.
const DIVER_START: Vec3 = Vec3::new(-10.0, 5.0, 4.0);

/// The camera in the water's fog, the light from above, the sand and the diver.
fn setup(
    mut commands: Commands,
    mut meshes: ResMut<Assets<Mesh>>,
    mut materials: ResMut<Assets<StandardMaterial>>,
) {
    commands.spawn((
        Camera3d::default(),
        Tonemapping::None,
        Transform::from_translation(DIVER_START + CAMERA_OFFSET)
            .looking_at(DIVER_START + CAMERA_AIM, Vec3::Y),
        // Water takes the colour away with distance: the far side of the tank is a blue haze.
        DistanceFog {
            color: WATER,
            directional_light_color: Color::srgba(0.55, 0.75, 0.85, 0.35),
            directional_light_exponent: 12.0,
            falloff: FogFalloff::Exponential { density: 0.06 },
        },
    ));
    // The sun through the surface: almost straight down, so the sand is bright and the
    // fish cast shadows on it.
    commands.spawn((
        DirectionalLight {
            illuminance: 9000.0,
            shadow_maps_enabled: true,
            ..DirectionalLight::default()
        },
        Transform::from_xyz(3.0, 30.0, 6.0).looking_at(Vec3::ZERO, Vec3::Y),
    ));
    // Sand beyond the tank's walls, so its edge is lost in the fog.
    commands.spawn((
        Mesh3d(meshes.add(Plane3d::default().mesh().size(140.0, 140.0))),
        MeshMaterial3d(materials.add(StandardMaterial {
            base_color: Color::srgb(0.78, 0.68, 0.48),
            perceptual_roughness: 0.95,
            ..StandardMaterial::default()
        })),
    ));
    // The diver: a yellow capsule the fish see as the scene's `diver`.
    commands.spawn((
        ShoalBody::new("diver"),
        Mesh3d(meshes.add(Capsule3d::new(0.3, 0.8))),
        MeshMaterial3d(materials.add(Color::srgb(0.95, 0.75, 0.1))),
        Transform::from_translation(DIVER_START).with_rotation(Quat::from_rotation_z(1.57)),
    ));
}

/// Keeps the camera behind and above the diver, easing after it (so steering the diver
/// steers the view).
fn follow_diver(
    time: Res<Time>,
    divers: Query<&Transform, (With<ShoalBody>, Without<Camera3d>)>,
    mut cameras: Query<&mut Transform, With<Camera3d>>,
) {
    let Some(diver) = divers.iter().next() else {
        return;
    };
    let ease = 1.0 - (-2.0 * time.delta_secs()).exp();
    for mut camera in &mut cameras {
        camera.translation = camera
            .translation
            .lerp(diver.translation + CAMERA_OFFSET, ease);
        camera.look_at(diver.translation + CAMERA_AIM, Vec3::Y);
    }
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

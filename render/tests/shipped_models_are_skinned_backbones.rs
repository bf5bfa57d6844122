//! The shipped `.glb` fish load with the `gltf` crate as skinned meshes over a backbone
//! chain, weights sum to 1, they pose from the runtime's joint angles, and they are up to
//! date with the species files they are baked from.

use std::path::{Path, PathBuf};

use glam::Vec3;
use shoal_render::model::{FishModel, ModelError};
use shoal_runtime::body::swim;

fn repo(rel: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..").join(rel)
}

const SHIPPED: [&str; 3] = ["neon_tetra", "bull_shark", "dolphin"];

#[test]
fn shipped_models_are_skinned_chains_with_normalised_weights() {
    for name in SHIPPED {
        let species = shoal_schema::load_species(&repo(&format!("species/{name}.toml")))
            .expect("valid species");
        let model = FishModel::for_species(&species).expect("loads");
        assert!(model.skinned, "{name} has a skin");
        assert_eq!(
            model.joint_x.len(),
            species.swim.bones as usize,
            "{name}: one joint per bone"
        );
        assert!(
            model.joint_x.windows(2).all(|w| w[1] > w[0]),
            "{name}: joints run along +x"
        );
        for v in &model.vertices {
            let sum: f32 = v.weights.iter().sum();
            assert!((sum - 1.0).abs() < 1e-5, "{name}: weights sum to {sum}");
        }
        assert!(
            model
                .indices
                .iter()
                .all(|&i| (i as usize) < model.vertices.len())
        );
    }
}

#[test]
fn models_pose_from_the_runtime_joint_angles() {
    let species = shoal_schema::load_species(&repo("species/bull_shark.toml")).expect("valid");
    let model = FishModel::for_species(&species).expect("loads");
    let rest = model.pose(&vec![0.0; model.joint_x.len()]);
    for (posed, v) in rest.iter().zip(&model.vertices) {
        assert!(
            posed.distance(Vec3::from(v.position)) < 1e-5,
            "zero angles give the rest pose"
        );
    }
    let mut angles = vec![0.0; model.joint_x.len()];
    swim::joint_angles(&species.swim, 1.3, &mut angles);
    let bent = model.pose(&angles);
    let moved = |lo: f32, hi: f32| {
        model
            .vertices
            .iter()
            .zip(&bent)
            .filter(|(v, _)| (lo..hi).contains(&v.position[0]))
            .map(|(v, p)| (p.z - v.position[2]).abs())
            .fold(0.0_f32, f32::max)
    };
    let (head, tail) = (moved(0.0, 0.2), moved(0.85, 1.01));
    assert!(head < 1e-4, "a carangiform head stays still: {head}");
    assert!(tail > 0.02, "the tail swings sideways: {tail}");
}

#[test]
fn shipped_models_are_up_to_date_with_their_species() {
    for name in SHIPPED {
        let text =
            std::fs::read_to_string(repo(&format!("species/{name}.toml"))).expect("species file");
        let file: shoal_schema::SpeciesFile = toml::from_str(&text).expect("typed");
        let fresh = shoal_render::assets::generate(&file).expect("generates");
        let on_disk = std::fs::read(repo(&format!("assets/{name}.glb"))).expect("shipped model");
        assert!(
            fresh == on_disk,
            "assets/{name}.glb is stale: run `cargo run -- assets`"
        );
    }
}

#[test]
fn bad_models_give_clear_errors() {
    let missing = FishModel::load(&repo("assets/no_such_fish.glb"), 8).expect_err("missing");
    assert!(matches!(missing, ModelError::Read { .. }));
    assert!(missing.to_string().contains("no_such_fish.glb"));
    let tmp = tempfile::tempdir().expect("temp dir");
    let dir = tmp.path();
    let empty = dir.join("empty.gltf");
    std::fs::write(
        &empty,
        r#"{"asset":{"version":"2.0"},"nodes":[{"name":"nothing"}],"scenes":[{"nodes":[0]}]}"#,
    )
    .expect("write");
    let err = FishModel::load(&empty, 8).expect_err("no mesh");
    assert!(matches!(err, ModelError::NoMesh { .. }), "{err}");

    // A triangle skinned to two joints that are siblings, not parent and child.
    let broken = dir.join("not_a_chain.gltf");
    let buffer =
        "data:application/octet-stream;base64,AAAAAAAAAAAAAAAAAACAPwAAAAAAAAAAAAAAAAAAgD8AAAAA";
    let doc = serde_json::json!({
        "asset": { "version": "2.0" },
        "buffers": [{ "byteLength": 36, "uri": buffer }],
        "bufferViews": [{ "buffer": 0, "byteLength": 36 }],
        "accessors": [{ "bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3",
                        "min": [0.0, 0.0, 0.0], "max": [1.0, 1.0, 0.0] }],
        "meshes": [{ "primitives": [{ "attributes": { "POSITION": 0 } }] }],
        "nodes": [
            { "mesh": 0, "skin": 0 },
            { "name": "spine.00" },
            { "name": "spine.01", "translation": [0.5, 0.0, 0.0] }
        ],
        "skins": [{ "joints": [1, 2] }],
        "scenes": [{ "nodes": [0, 1, 2] }]
    });
    std::fs::write(&broken, doc.to_string()).expect("write");
    let err = FishModel::load(&broken, 8).expect_err("not a chain");
    assert!(
        matches!(&err, ModelError::NotAChain { joint, .. } if joint == "spine.01"),
        "{err}"
    );

    // The same triangle without the skin still loads, bent along x by derived weights.
    let mut plain = doc.clone();
    plain["nodes"][0] = serde_json::json!({ "mesh": 0 });
    let unskinned = dir.join("unskinned.gltf");
    std::fs::write(&unskinned, plain.to_string()).expect("write");
    let model = FishModel::load(&unskinned, 4).expect("a mesh without a skin loads");
    assert!(!model.skinned);
    assert_eq!(model.joint_x.len(), 4);
    let posed = model.pose(&[0.0, 0.0, 0.0, 0.5]);
    assert!(posed.iter().any(|p| p.z.abs() > 1e-3), "the tail end bends");
}

#[test]
fn buffers_that_reach_outside_or_do_not_parse_are_errors_not_reads() {
    let project = tempfile::tempdir().expect("a project");
    std::fs::write(project.path().join("shoal.toml"), "").expect("marker");
    let model = project.path().join("fish.gltf");
    for uri in [
        "%FF",
        "/etc/passwd",
        "../../../../etc/passwd",
        "file:///etc/passwd",
    ] {
        let gltf = format!(
            r#"{{"asset":{{"version":"2.0"}},"buffers":[{{"uri":"{uri}","byteLength":1224}}]}}"#
        );
        std::fs::write(&model, gltf).expect("write");
        let err = FishModel::load(&model, 8).expect_err(uri);
        assert!(matches!(err, ModelError::Buffer { .. }), "{uri}: {err}");
        assert!(!err.to_string().contains("1224 bytes"), "{uri}: {err}");
    }
}

//! The default scene renders headless on whatever adapter exists (a software one on CI):
//! each species' fish show their own colours where their projected positions say, the
//! frame has real content, and it matches a golden image within a tolerance.

#![expect(
    clippy::many_single_char_names,
    reason = "pixel maths reads best as x, y, r, g, b"
)]

use std::path::{Path, PathBuf};

use shoal_render::{Camera, Gpu, Overlays, Renderer, snapshot};
use shoal_runtime::World;

fn repo(rel: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..").join(rel)
}

fn world() -> World {
    let scene =
        shoal_schema::load_scene(&repo("species/scenes/default.toml")).expect("default scene");
    let mut world = World::from_scene(&scene).expect("world");
    for _ in 0..300 {
        world.step(scene.file.dt);
    }
    world
}

fn gpu() -> Gpu {
    let gpu = Gpu::headless().expect("a graphics adapter (CI installs Mesa's lavapipe)");
    eprintln!("adapter: {}", gpu.describe());
    gpu
}

/// Distance from `px` to the nearest colour on the segments between palette colours:
/// flat shading shows the palette and the blends between back and belly.
fn palette_distance(px: [u8; 3], palette: &[[u8; 3]]) -> f32 {
    let p = px.map(f32::from);
    let mut best = f32::MAX;
    for a in palette {
        for b in palette {
            let (a, b) = (a.map(f32::from), b.map(f32::from));
            let ab = [b[0] - a[0], b[1] - a[1], b[2] - a[2]];
            let len2 = ab.iter().map(|v| v * v).sum::<f32>().max(1e-6);
            let t = ((0..3).map(|k| (p[k] - a[k]) * ab[k]).sum::<f32>() / len2).clamp(0.0, 1.0);
            let d = (0..3)
                .map(|k| (p[k] - (a[k] + ab[k] * t)).powi(2))
                .sum::<f32>()
                .sqrt();
            best = best.min(d);
        }
    }
    best
}

#[test]
fn each_species_shows_its_colours_where_its_fish_are() {
    let gpu = gpu();
    let world = world();
    let mut renderer = Renderer::new(&gpu.device, &gpu.caps, shoal_render::Frame::COLOR, &world)
        .expect("renderer");
    let flat = Overlays {
        flat: true,
        ..Overlays::default()
    };
    let (w, h) = (320, 180);
    for (s, species) in world.species().enumerate() {
        let look = &species.file.look;
        let palette: Vec<[u8; 3]> = [
            Some(look.back),
            Some(look.belly),
            look.stripe,
            look.rear_belly,
        ]
        .into_iter()
        .flatten()
        .map(|c| c.0)
        .collect();
        let mut matched = 0;
        let members = world.members(s);
        let tried: Vec<usize> = members.iter().copied().take(3).collect();
        for &fish in &tried {
            let camera = Camera::follow(&world, fish, species.file.body.radius * 6.0);
            let image =
                snapshot(&gpu, &mut renderer, &world, &camera, &flat, w, h).expect("renders");
            let (x, y) = camera
                .project(world.fish.pos(fish), w, h)
                .expect("the followed fish is in front");
            let near = (-2..=2)
                .flat_map(|dy| (-2..=2).map(move |dx| (dx, dy)))
                .any(|(dx, dy)| {
                    #[expect(
                        clippy::cast_possible_truncation,
                        clippy::cast_sign_loss,
                        reason = "clamped pixel coordinates"
                    )]
                    let (px, py) = (
                        (x as i64 + dx).clamp(0, i64::from(w) - 1) as u32,
                        (y as i64 + dy).clamp(0, i64::from(h) - 1) as u32,
                    );
                    let [r, g, b, _] = image.get_pixel(px, py).0;
                    palette_distance([r, g, b], &palette) < 12.0
                });
            matched += usize::from(near);
        }
        assert!(
            matched * 3 >= tried.len() * 2,
            "{}: {matched} of {} followed fish showed their colours at their position",
            species.name(),
            tried.len()
        );
    }
}

#[test]
fn the_overview_has_content_and_matches_the_golden_image() {
    let gpu = gpu();
    let world = world();
    let mut renderer = Renderer::new(&gpu.device, &gpu.caps, shoal_render::Frame::COLOR, &world)
        .expect("renderer");
    let image = snapshot(
        &gpu,
        &mut renderer,
        &world,
        &Camera::overview(&world),
        &Overlays::default(),
        320,
        180,
    )
    .expect("renders");
    let mut colours: Vec<[u8; 4]> = image.pixels().map(|p| p.0).collect();
    colours.sort_unstable();
    colours.dedup();
    assert!(
        colours.len() > 200,
        "a real picture, not a blank frame: {} colours",
        colours.len()
    );

    let golden_path = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/golden/default_scene.png");
    if std::env::var_os("UPDATE_GOLDEN").is_some() {
        image.save(&golden_path).expect("write golden");
    }
    let golden = image::open(&golden_path)
        .unwrap_or_else(|e| {
            panic!(
                "{}: {e} (write it with UPDATE_GOLDEN=1)",
                golden_path.display()
            )
        })
        .to_rgba8();
    assert_close(&image, &golden, "the golden image");
}

/// Fails unless two pictures agree within what rasterisers differ by (software Vulkan
/// and GL differ in a few edge pixels).
fn assert_close(image: &image::RgbaImage, other: &image::RgbaImage, what: &str) {
    assert_eq!(other.dimensions(), image.dimensions());
    let (mut total, mut far) = (0_u64, 0_usize);
    for (a, b) in image.pixels().zip(other.pixels()) {
        let d: u32 = (0..3).map(|k| u32::from(a.0[k].abs_diff(b.0[k]))).sum();
        total += u64::from(d);
        far += usize::from(d > 60);
    }
    let n = (image.width() * image.height()) as usize;
    #[expect(clippy::cast_precision_loss, reason = "an average")]
    let mean = total as f64 / (n * 3) as f64;
    assert!(
        mean < 2.0 && far * 100 < n,
        "differs from {what}: mean {mean:.2}, {far} pixels far off"
    );
}

/// The overview on `gpu`, with the renderer's paths chosen from `caps`.
fn overview(
    gpu: &Gpu,
    caps: &shoal_render::Caps,
    world: &shoal_runtime::World,
) -> image::RgbaImage {
    let mut renderer =
        Renderer::new(&gpu.device, caps, shoal_render::Frame::COLOR, world).expect("renderer");
    let frame = shoal_render::Frame::new(&gpu.device, caps, 320, 180).expect("frame");
    renderer
        .render(
            &gpu.device,
            &gpu.queue,
            &frame,
            world,
            &Camera::overview(world),
            &Overlays::default(),
        )
        .expect("renders");
    frame.read(&gpu.device, &gpu.queue).expect("reads back")
}

#[test]
fn a_webgl2_class_device_draws_the_same_picture_from_a_joint_texture() {
    let world = world();
    let full = gpu();
    let limited = Gpu::with_limits(|a| {
        wgpu::Limits::downlevel_webgl2_defaults().using_resolution(a.limits())
    })
    .expect("a device with WebGL2's limits");
    eprintln!("limited: {}", limited.describe());
    assert!(
        !limited.caps.vertex_storage,
        "WebGL2's limits have no storage buffers in the vertex stage"
    );
    let downlevel = overview(&limited, &limited.caps.clone().downlevel(), &world);
    let reference = overview(&full, &full.caps, &world);
    assert_close(
        &downlevel,
        &reference,
        "the picture on the adapter's full limits",
    );
}

#[test]
fn device_errors_are_errors_not_panics() {
    let gpu = gpu();
    // Mapping for reading and binding as storage at once is invalid on every device.
    let refused = gpu
        .caps
        .checked(&gpu.device, "make a forbidden buffer", || {
            gpu.device.create_buffer(&wgpu::BufferDescriptor {
                label: Some("forbidden"),
                size: 256,
                usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::STORAGE,
                mapped_at_creation: false,
            })
        });
    let message = refused.expect_err("a validation error").to_string();
    assert!(message.contains(&gpu.caps.adapter), "{message}");
    assert!(message.contains("make a forbidden buffer"), "{message}");
    let side = gpu.caps.max_texture_side + 1;
    let too_large = shoal_render::Frame::new(&gpu.device, &gpu.caps, side, 10)
        .expect_err("larger than the adapter's textures");
    assert!(
        too_large.to_string().contains("largest texture side"),
        "{too_large}"
    );
}

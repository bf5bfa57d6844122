//! `shoal render [SCENE]`: step a scene headless and write PNG frames or an animated GIF,
//! on whatever graphics adapter exists (a software one on CI).

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::{Context, Result};
use indicatif::{ProgressBar, ProgressStyle};
use shoal_render::{Camera, Gpu, Overlays, Renderer, snapshot};
use shoal_runtime::World;

/// Arguments of `shoal render`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Scene file (default: species/scenes/default.toml).
    scene: Option<PathBuf>,
    /// Steps to simulate before the first frame.
    #[arg(long, default_value_t = 600)]
    steps: u64,
    /// Output: `frame.png`, or with `--frames` a pattern such as `out/frame.png`
    /// (numbered `frame_0000.png`…) or an animated `anim.gif`.
    #[arg(long, default_value = "frame.png")]
    out: PathBuf,
    /// Number of frames (at least 1).
    #[arg(long, default_value_t = 1, value_parser = clap::value_parser!(u32).range(1..=100_000))]
    frames: u32,
    /// Steps between frames (at least 1).
    #[arg(long, default_value_t = 4, value_parser = clap::value_parser!(u64).range(1..))]
    every: u64,
    /// Image width in pixels (at least 1; at most the adapter's largest texture).
    #[arg(long, default_value_t = 1280, value_parser = clap::value_parser!(u32).range(1..=65_536))]
    width: u32,
    /// Image height in pixels (at least 1; at most the adapter's largest texture).
    #[arg(long, default_value_t = 720, value_parser = clap::value_parser!(u32).range(1..=65_536))]
    height: u32,
    /// Follow this fish (by index) instead of the overview camera.
    #[arg(long)]
    follow: Option<usize>,
    /// Seed (default: the scene's).
    #[arg(long)]
    seed: Option<u64>,
    /// Tint fish by their state's colour.
    #[arg(long)]
    state_colors: bool,
    /// Draw velocity lines.
    #[arg(long)]
    velocities: bool,
    /// Draw the box's edges.
    #[arg(long)]
    box_edges: bool,
    /// Draw the perception cone of this fish.
    #[arg(long)]
    perception: Option<usize>,
}

/// Runs the command.
///
/// # Errors
/// An invalid scene, no graphics adapter, or an image that could not be written.
pub fn run(args: &Args) -> Result<ExitCode> {
    let path = super::scene_or_default(args.scene.clone());
    // A refused output fails before any work.
    super::output::check_target(&args.out)?;
    let scene = crate::common::scene::load(&path)?;
    let mut world = World::from_scene_with_seed(&scene, args.seed.unwrap_or(scene.file.seed))
        .context("could not build the world")?;
    let gpu = Gpu::headless().context("could not open a graphics device")?;
    eprintln!("rendering on adapter: {}", gpu.describe());
    gpu.caps.check_size(args.width, args.height)?;
    let mut renderer = Renderer::new(&gpu.device, &gpu.caps, shoal_render::Frame::COLOR, &world)
        .context("could not prepare the renderer")?;
    let overlays = Overlays {
        state_colors: args.state_colors,
        velocities: args.velocities,
        box_edges: args.box_edges,
        flat: false,
        perception_of: args.perception,
    };
    let dt = scene.file.dt;
    for _ in 0..args.steps {
        world.step(dt);
    }
    let camera = |w: &World| match args.follow {
        Some(i) if i < w.fish_count() => Camera::follow(w, i, 4.0),
        _ => Camera::overview(w),
    };
    let gif = args
        .out
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("gif"));
    if let Some(dir) = args.out.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir)
            .with_context(|| format!("could not create `{}`", dir.display()))?;
    }
    let bar = ProgressBar::new(u64::from(args.frames)).with_style(
        ProgressStyle::with_template("{spinner} rendering [{bar:40}] {pos}/{len} frames ({eta})")
            .unwrap_or_else(|_| ProgressStyle::default_bar())
            .progress_chars("=> "),
    );
    let mut images = Vec::new();
    for f in 0..args.frames {
        if f > 0 {
            for _ in 0..args.every {
                world.step(dt);
            }
        }
        let image = snapshot(
            &gpu,
            &mut renderer,
            &world,
            &camera(&world),
            &overlays,
            args.width,
            args.height,
        )?;
        if gif {
            images.push(image);
        } else {
            let out = if args.frames == 1 {
                args.out.clone()
            } else {
                let stem = args
                    .out
                    .file_stem()
                    .and_then(|s| s.to_str())
                    .unwrap_or("frame");
                args.out.with_file_name(format!("{stem}_{f:04}.png"))
            };
            let mut png = std::io::Cursor::new(Vec::new());
            image
                .write_to(&mut png, image::ImageFormat::Png)
                .with_context(|| format!("could not encode `{}`", out.display()))?;
            super::output::write(&out, png.get_ref())?;
        }
        bar.inc(1);
    }
    bar.finish_and_clear();
    if gif {
        let mut gif_bytes = Vec::new();
        let mut encoder = image::codecs::gif::GifEncoder::new_with_speed(&mut gif_bytes, 10);
        encoder.set_repeat(image::codecs::gif::Repeat::Infinite)?;
        let delay =
            image::Delay::from_numer_denom_ms(u32::try_from(args.every).unwrap_or(4) * 1000, 60);
        encoder.encode_frames(
            images
                .into_iter()
                .map(|i| image::Frame::from_parts(i, 0, 0, delay)),
        )?;
        drop(encoder);
        super::output::write(&args.out, &gif_bytes)?;
    }
    eprintln!(
        "wrote {} after {} steps ({:.1} s simulated)",
        args.out.display(),
        world.steps(),
        world.time()
    );
    Ok(ExitCode::SUCCESS)
}

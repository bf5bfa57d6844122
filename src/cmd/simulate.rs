//! `shoal simulate [SCENE]`: run the world headless, summarise, and optionally write
//! per-step metrics and per-fish trajectories for pandas or a spreadsheet.

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::{Context, Result};
use shoal_runtime::World;
use shoal_study::record::{EVENT_COLUMNS, TRAJECTORY_COLUMNS};
use shoal_study::record::{RecordedRun, StepRows};
use shoal_study::{Evasion, group_stats};

use super::output::StagedCsv;

/// Arguments of `shoal simulate`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Scene file (default: species/scenes/default.toml).
    scene: Option<PathBuf>,
    /// Number of steps.
    #[arg(long, default_value_t = 3600)]
    steps: u64,
    /// Step in seconds, in (0, 1] as in scene files (default: the scene's `dt`).
    #[arg(long, value_parser = super::step_seconds)]
    dt: Option<f32>,
    /// Seed (default: the scene's `seed`).
    #[arg(long)]
    seed: Option<u64>,
    /// Folder for `metrics.csv`, `trajectories.csv` and `summary.json`.
    #[arg(long)]
    out: Option<PathBuf>,
    /// Write a trajectory row every this many steps (at least 1).
    #[arg(long, default_value_t = 10, value_parser = clap::value_parser!(u64).range(1..))]
    every: u64,
    /// Write every transition (with the guard that fired) and every event (emitted,
    /// heard, a catch, food eaten, a sighting, a respawn) of every step to this CSV.
    #[arg(long, value_name = "FILE")]
    events: Option<PathBuf>,
}

/// Runs the command.
///
/// # Errors
/// An invalid scene or an output file that could not be written.
pub fn run(args: &Args) -> Result<ExitCode> {
    let path = super::scene_or_default(args.scene.clone());
    let scene = crate::common::scene::load(&path)?;
    let seed = args.seed.unwrap_or(scene.file.seed);
    let dt = args.dt.unwrap_or(scene.file.dt);
    let world = World::from_scene_with_seed(&scene, seed).context("could not build the world")?;
    let mut run = RecordedRun::new(world, dt, args.every);
    let names = run.recorder.names().to_vec();
    let mut csvs = Csvs::open(args, &run)?;
    let bar = super::progress_bar(
        args.steps,
        "{spinner} simulating [{bar:40}] {pos}/{len} steps ({per_sec}, eta {eta})",
    );
    eprintln!(
        "scene `{}`: {} fish of {} species, seed {seed}, dt {dt} s, {} steps ({:.1} s simulated)",
        scene.file.name,
        run.world.fish_count(),
        names.len(),
        args.steps,
        f64::from(dt) * f64::from(u32::try_from(args.steps).unwrap_or(u32::MAX))
    );
    for _ in 0..args.steps {
        let rows = run.step();
        csvs.record(&run, rows)?;
        bar.inc(1);
    }
    bar.finish_and_clear();
    let (world, evasion) = (&run.world, &run.evasion);
    let summary = summary(world, &names, evasion);
    print!("{}", summary.0);
    // The run is complete: only now does any output replace the previous run's.
    csvs.commit()?;
    if let Some(target) = &args.events {
        eprintln!("wrote {}", target.display());
    }
    if let Some(out) = &args.out {
        super::output::write(
            &out.join("trajectories.toml"),
            trajectories_sidecar(world, dt, args.every).as_bytes(),
        )?;
        super::output::write(&out.join("drawn.csv"), &drawn_csv(world, &names)?)?;
        let mut json = serde_json::to_vec_pretty(&summary.1)?;
        json.push(b'\n');
        super::output::write(&out.join("summary.json"), &json)?;
        eprintln!(
            "wrote {}/{{metrics.csv,trajectories.csv,trajectories.toml,drawn.csv,summary.json}}",
            out.display()
        );
    }
    Ok(ExitCode::SUCCESS)
}

/// The CSV files a run writes as it goes: the per-step metrics and the trajectories
/// (with `--out`) and the event log (with `--events`).
struct Csvs {
    metrics: Option<StagedCsv>,
    trajectories: Option<StagedCsv>,
    events: Option<StagedCsv>,
}

impl Csvs {
    /// Stages every file the arguments ask for, with its header, before the run.
    fn open(args: &Args, run: &RecordedRun) -> Result<Self> {
        let (mut metrics, mut trajectories) = (None, None);
        if let Some(out) = &args.out {
            // Every target is checked before the run, so a refused one fails at once.
            super::output::check_target(&out.join("summary.json"))?;
            metrics = Some(StagedCsv::create(
                &out.join("metrics.csv"),
                run.metrics_header(),
            )?);
            trajectories = Some(StagedCsv::create(
                &out.join("trajectories.csv"),
                TRAJECTORY_COLUMNS,
            )?);
        }
        let events = match &args.events {
            Some(target) => Some(StagedCsv::create(target, EVENT_COLUMNS)?),
            None => None,
        };
        Ok(Self {
            metrics,
            trajectories,
            events,
        })
    }

    /// The rows of the step just taken.
    fn record(&mut self, run: &RecordedRun, rows: StepRows) -> Result<()> {
        if let Some(m) = self.metrics.as_mut() {
            m.row(rows.metrics)?;
        }
        if let Some(e) = self.events.as_mut() {
            for row in run.recorder.event_rows(&run.world) {
                e.row(row)?;
            }
        }
        if let Some(t) = self.trajectories.as_mut() {
            for row in rows.trajectories {
                t.row(row)?;
            }
        }
        Ok(())
    }

    /// Renames every file into place.
    fn commit(self) -> Result<()> {
        for csv in [self.metrics, self.trajectories, self.events]
            .into_iter()
            .flatten()
        {
            csv.commit()?;
        }
        Ok(())
    }
}

/// `drawn.csv`: each fish's own value of every key its species draws from a
/// distribution (`fish,species,key,value`, at full precision), so a run's individuals
/// can be told apart; only the header for a scene whose fish are all alike.
fn drawn_csv(world: &World, names: &[String]) -> Result<Vec<u8>> {
    let mut out = csv::Writer::from_writer(Vec::new());
    out.write_record(["fish", "species", "key", "value"])?;
    for i in 0..world.fish_count() {
        for (key, value) in world.drawn(i) {
            out.write_record([
                i.to_string(),
                names[world.fish.species(i)].clone(),
                key,
                value.to_string(),
            ])?;
        }
    }
    out.into_inner()
        .map_err(|e| anyhow::anyhow!("{}", e.error()))
}

/// The description `shoal tracks` reads beside `trajectories.csv`: its frame rate, its
/// unit, and each species' body length (twice its body radius, as drawn).
fn trajectories_sidecar(world: &World, dt: f32, every: u64) -> String {
    use shoal_study::tracks::decimal;
    use std::fmt::Write as _;
    #[expect(clippy::cast_precision_loss, reason = "a step count")]
    let frame_rate = 1.0 / (decimal(dt) * every.max(1) as f64);
    let mut text = format!(
        "# How `shoal tracks` reads trajectories.csv: written by `shoal simulate`.\nframe_rate = {frame_rate}\nunit = \"m\"\n\n[body_length]\n"
    );
    for s in world.species() {
        let _ = writeln!(text, "{} = {}", s.name(), 2.0 * decimal(s.file.body.radius));
    }
    text
}

/// The time spent anywhere inside each state: a leaf's own, a parent's the sum of its
/// descendants' (fish are always in a leaf, so a parent's own time is 0).
fn time_inside(states: &[shoal_schema::CompiledState], own: &[f64]) -> Vec<f64> {
    let mut inside = own.to_vec();
    for (k, time) in own.iter().enumerate() {
        let mut parent = states[k].parent;
        // Nesting is at most MAX_STATE_DEPTH deep; the bound guards a malformed chain.
        for _ in 0..states.len() {
            let Some(p) = parent else { break };
            inside[p] += time;
            parent = states[p].parent;
        }
    }
    inside
}

/// The human summary and its JSON twin.
fn summary(world: &World, names: &[String], evasion: &Evasion) -> (String, serde_json::Value) {
    use std::fmt::Write as _;
    let mut text = String::new();
    let mut json = Vec::new();
    let _ = writeln!(
        text,
        "after {:.1} s ({} steps):",
        world.time(),
        world.steps()
    );
    for (s, species) in world.species().enumerate() {
        let stats = world.stats();
        let g = group_stats(world, s);
        let _ = writeln!(
            text,
            "  {:<12} alive {:>5}  ate {:>4} fish, {:>4} food  eaten {:>4}  P {:.2}  M {:.2}  groups {} (largest {}: P {:.2}, M {:.2})  nearest neighbour {:.2} m",
            names[s],
            g.alive,
            stats.kills[s],
            stats.food[s],
            stats.eaten[s],
            g.polarisation,
            g.rotation,
            g.groups,
            g.largest,
            g.largest_polarisation,
            g.largest_rotation,
            g.nearest_neighbour
        );
        let inside = time_inside(&species.machine.states, &stats.state_time[s]);
        let total: f64 = stats.state_time[s].iter().sum();
        let mut shares = serde_json::Map::new();
        let mut line = String::from("               time in state:");
        for (k, st) in species.machine.states.iter().enumerate() {
            let share = if total > 0.0 { inside[k] / total } else { 0.0 };
            let _ = write!(line, " {} {:.0}%", st.name, share * 100.0);
            shares.insert(st.name.clone(), serde_json::json!(share));
        }
        let _ = writeln!(text, "{line}");
        let attacks = evasion.summary(s);
        if let Some(e) = attacks {
            let _ = writeln!(
                text,
                "               attacks {}: expansion {:+.2} m/s, fountain {:.0}%, split {} (regrouped {}, after {:.1} s), catches {:.2} per attack",
                e.attacks,
                e.expansion_rate,
                e.fountain * 100.0,
                e.split,
                e.regrouped,
                e.regroup_time,
                e.catches_per_attack
            );
        }
        let evasion_json = attacks.map(|e| {
            serde_json::json!({
                "attacks": e.attacks, "expansion_rate": e.expansion_rate, "fountain": e.fountain,
                "split": e.split, "regrouped": e.regrouped, "regroup_time": e.regroup_time,
                "catches_per_attack": e.catches_per_attack,
            })
        });
        json.push(serde_json::json!({
            "evasion": evasion_json,
            "species": names[s], "alive": g.alive, "ate": stats.kills[s], "ate_food": stats.food[s], "eaten": stats.eaten[s],
            "polarisation": g.polarisation, "rotation": g.rotation, "groups": g.groups,
            "largest_group": g.largest, "largest_polarisation": g.largest_polarisation,
            "largest_rotation": g.largest_rotation, "nn_distance": g.nearest_neighbour,
            "time_in_state": shares,
        }));
    }
    (
        text,
        serde_json::json!({ "time": world.time(), "steps": world.steps(), "species": json }),
    )
}

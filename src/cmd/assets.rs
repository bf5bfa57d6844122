//! `shoal assets [--check]`: bakes each shipped species' `look` into its glTF model.

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use anyhow::{Context, Result};
use shoal_schema::SpeciesFile;

/// Arguments of `shoal assets`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Check the models on disk are up to date instead of writing them (for CI).
    #[arg(long)]
    check: bool,
    /// Folder of species files whose `look.model` to generate.
    #[arg(long, default_value = "species")]
    species: PathBuf,
}

/// Every species file in `dir` that names a model, with the model's path and fresh bytes.
///
/// # Errors
/// A species file that cannot be read or typed.
pub fn generated(dir: &Path) -> Result<Vec<(PathBuf, Vec<u8>)>> {
    let mut out = Vec::new();
    let mut files: Vec<PathBuf> = std::fs::read_dir(dir)
        .with_context(|| format!("could not list `{}`", dir.display()))?
        .filter_map(Result::ok)
        .map(|e| e.path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .collect();
    files.sort();
    for file in files {
        let species: SpeciesFile = shoal_schema::merged_species_file(&file)
            .map_err(|e| anyhow::anyhow!("{e}: not a species file (run `shoal validate`)"))?;
        let Some(model) = &species.look.model else {
            continue;
        };
        // A variant that keeps its parent's model has no model of its own to bake.
        let own: toml::Table = std::fs::read_to_string(&file)
            .ok()
            .and_then(|t| toml::from_str(&t).ok())
            .unwrap_or_default();
        let names_model = own.get("look").and_then(|l| l.get("model")).is_some();
        if species.extends.is_some() && !names_model {
            continue;
        }
        let path = file.parent().unwrap_or(Path::new(".")).join(model);
        let bytes = shoal_render::assets::generate(&species)
            .with_context(|| format!("could not generate the model of `{}`", species.name))?;
        out.push((path, bytes));
    }
    Ok(out)
}

/// Runs the command.
///
/// # Errors
/// A species file that cannot be read, or a model that cannot be written.
pub fn run(args: &Args) -> Result<ExitCode> {
    let mut stale = 0;
    for (path, bytes) in generated(&args.species)? {
        let current = std::fs::read(&path).unwrap_or_default();
        if current == bytes {
            continue;
        }
        if args.check {
            eprintln!(
                "error: `{}` is out of date: run `cargo run -- assets`",
                path.display()
            );
            stale += 1;
        } else {
            shoal_schema::write_atomic(&path, &bytes)
                .with_context(|| format!("could not write `{}`", path.display()))?;
            eprintln!("wrote {} ({} bytes)", path.display(), bytes.len());
        }
    }
    if stale > 0 {
        return Ok(ExitCode::from(1));
    }
    if args.check {
        eprintln!("ok: models are up to date");
    }
    Ok(ExitCode::SUCCESS)
}

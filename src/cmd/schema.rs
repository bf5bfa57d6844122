//! `shoal schema`: the JSON Schemas and the species reference, generated from the types.

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use anyhow::{Context, Result};

/// Arguments of `shoal schema`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Check that the files on disk are up to date instead of writing them (for CI).
    #[arg(long)]
    check: bool,
    /// Project folder holding `schema/` and `docs/`.
    #[arg(long, default_value = ".")]
    root: PathBuf,
}

/// Every generated file with its fresh contents.
#[must_use]
pub fn generated() -> Vec<(&'static str, String)> {
    let pretty = |v: &serde_json::Value| {
        serde_json::to_string_pretty(v).map_or_else(|e| e.to_string(), |s| s + "\n")
    };
    vec![
        (
            "schema/species.schema.json",
            pretty(shoal_schema::species_schema()),
        ),
        (
            "schema/scene.schema.json",
            pretty(shoal_schema::scene_schema()),
        ),
        (
            "docs/species-reference.md",
            shoal_schema::reference::markdown(),
        ),
    ]
}

/// Runs the command.
///
/// # Errors
/// A file that could not be written.
pub fn run(args: &Args) -> Result<ExitCode> {
    let mut stale = Vec::new();
    for (rel, text) in generated() {
        let path = args.root.join(rel);
        let current = std::fs::read_to_string(&path).unwrap_or_default();
        if current == text {
            continue;
        }
        if args.check {
            stale.push(rel);
        } else {
            write(&path, &text)?;
            eprintln!("wrote {}", path.display());
        }
    }
    if stale.is_empty() {
        if args.check {
            eprintln!("ok: generated files are up to date");
        }
        Ok(ExitCode::SUCCESS)
    } else {
        for rel in &stale {
            eprintln!("error: `{rel}` is out of date: run `cargo run -- schema`");
        }
        Ok(ExitCode::from(1))
    }
}

fn write(path: &Path, text: &str) -> Result<()> {
    shoal_schema::write_atomic(path, text.as_bytes())
        .with_context(|| format!("could not write `{}`", path.display()))
}

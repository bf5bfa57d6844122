//! `shoal`: validate, document, simulate and benchmark species files from the command line.
//! Its default build has no GPU or GUI crate, so a user's CI (and the pre-commit hook)
//! installs it quickly; the `render` and `editor` features add `render`, `assets` and
//! `edit`.

mod cmd;
mod common;

use std::process::ExitCode;

use clap::{Parser, Subcommand};

/// Fish behaviour as data.
#[derive(Debug, Parser)]
#[command(name = "shoal", version, about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Check species and scene files; exit 0 if valid, 1 on errors, 2 if it could not run.
    Validate(cmd::validate::Args),
    /// Write the JSON Schemas and the species reference (or check they are up to date).
    Schema(cmd::schema::Args),
    /// Run a scene headless and summarise it; write CSV/JSON for analysis with --out.
    Simulate(cmd::simulate::Args),
    /// Open the graph editor with the live preview on a scene.
    #[cfg(feature = "editor")]
    Edit(cmd::edit::Args),
    /// Open the graph editor (not in this build: `--features editor`).
    #[cfg(not(feature = "editor"))]
    Edit(cmd::left_out::Args),
    /// Step a scene and render it to PNG frames or a GIF, headless.
    #[cfg(feature = "render")]
    Render(cmd::render::Args),
    /// Render a scene (not in this build: `--features render`).
    #[cfg(not(feature = "render"))]
    Render(cmd::left_out::Args),
    /// Generate the shipped species' glTF models from their `look` (or check them).
    #[cfg(feature = "render")]
    Assets(cmd::assets::Args),
    /// Generate the glTF models (not in this build: `--features render`).
    #[cfg(not(feature = "render"))]
    Assets(cmd::left_out::Args),
    /// Vary species or scene keys over ranges, run every combination, tabulate the group
    /// measures (and draw a heatmap); `shoal sweep merge` joins shards.
    Sweep(cmd::sweep::Args),
    /// Read tracked fish (or a run's trajectories): their statistics, and data against a
    /// model.
    Tracks(cmd::tracks::Args),
    /// Fit a species' keys to tracked fish; write the fitted species and a report.
    Fit(cmd::fit::Args),
    /// Measure throughput at growing crowd sizes (use a release build).
    Bench(cmd::bench::Args),
    /// A language server for species and scene files, over stdio (for any editor's LSP
    /// client).
    Lsp,
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Validate(args) => cmd::validate::run(&args),
        Command::Schema(args) => cmd::schema::run(&args),
        Command::Simulate(args) => cmd::simulate::run(&args),
        Command::Bench(args) => cmd::bench::run(&args),
        Command::Sweep(args) => cmd::sweep::run(&args),
        Command::Tracks(args) => cmd::tracks::run(&args),
        Command::Fit(args) => cmd::fit::run(&args),
        Command::Lsp => shoal_lsp::run_stdio()
            .map(|()| ExitCode::SUCCESS)
            .map_err(anyhow::Error::from),
        #[cfg(feature = "render")]
        Command::Assets(args) => cmd::assets::run(&args),
        #[cfg(feature = "render")]
        Command::Render(args) => cmd::render::run(&args),
        #[cfg(feature = "editor")]
        Command::Edit(args) => cmd::edit::run(&args),
        #[cfg(not(feature = "render"))]
        Command::Assets(_) => cmd::left_out::run("assets", "render"),
        #[cfg(not(feature = "render"))]
        Command::Render(_) => cmd::left_out::run("render", "render"),
        #[cfg(not(feature = "editor"))]
        Command::Edit(_) => cmd::left_out::run("edit", "editor"),
    };
    match result {
        Ok(code) => code,
        Err(err) => {
            // The chain of causes, without a backtrace: this is a message for a user.
            eprintln!("error: {err}");
            for cause in err.chain().skip(1) {
                eprintln!("  caused by: {cause}");
            }
            ExitCode::from(2)
        }
    }
}

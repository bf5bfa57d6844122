//! `shoal validate PATH...`: located diagnostics for CI.

use std::io::IsTerminal;
use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::{Context, Result};
use shoal_schema::{FileReport, Severity};

/// Arguments of `shoal validate`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Species or scene files, or folders to search for `.toml` files.
    #[arg(required = true)]
    paths: Vec<PathBuf>,
    /// Output format.
    #[arg(long, value_enum, default_value_t = Format::Human)]
    format: Format,
    /// Fail (exit 1) on warnings too.
    #[arg(long)]
    deny_warnings: bool,
}

#[derive(Debug, Clone, Copy, clap::ValueEnum)]
enum Format {
    /// rustc-style text with the source line and a caret.
    Human,
    /// One JSON document with every diagnostic, for CI annotators.
    Json,
    /// GitHub Actions workflow commands: annotations on the pull request's lines.
    Github,
    /// One SARIF 2.1.0 log, for GitHub code scanning and other SARIF viewers.
    Sarif,
    /// GitLab Code Quality JSON, for the merge request's Code Quality report.
    Gitlab,
}

/// Runs the command.
///
/// # Errors
/// Only when it could not run at all (a path that does not exist, an unreadable folder).
pub fn run(args: &Args) -> Result<ExitCode> {
    let checked = shoal_forge::files::check(&args.paths)?;
    for link in &checked.skipped {
        eprintln!(
            "note: skipped `{}`: a link that leads outside the project",
            link.display()
        );
    }
    let unreadable = checked.unreadable.as_slice();
    let reports = checked.loader.reports();
    let count = |s: Severity| {
        reports
            .iter()
            .flat_map(|r| &r.diagnostics)
            .filter(|d| d.severity == s)
            .count()
    };
    let (errors, warnings) = (count(Severity::Error), count(Severity::Warning));
    match args.format {
        Format::Json => print_json(reports, unreadable)?,
        Format::Human => print_human(reports, unreadable, errors, warnings),
        Format::Github | Format::Sarif | Format::Gitlab => {
            print_forge(args.format, reports, unreadable)?;
        }
    }
    let failed = errors > 0 || (args.deny_warnings && warnings > 0);
    Ok(if !unreadable.is_empty() {
        ExitCode::from(2)
    } else if failed {
        ExitCode::from(1)
    } else {
        ExitCode::SUCCESS
    })
}

fn print_human(reports: &[FileReport], unreadable: &[String], errors: usize, warnings: usize) {
    let color = std::io::stderr().is_terminal() && std::env::var_os("NO_COLOR").is_none();
    for report in reports {
        if !report.diagnostics.is_empty() {
            eprint!("{}", report.render(color));
        }
    }
    for line in unreadable {
        eprintln!("error: {line}");
    }
    let files = reports.len();
    if errors == 0 && warnings == 0 && unreadable.is_empty() {
        eprintln!("ok: {files} file(s) valid");
    } else {
        eprintln!("{files} file(s) checked: {errors} error(s), {warnings} warning(s)");
    }
}

/// The findings in a forge's own format, on standard output, paths relative to the
/// working directory.
fn print_forge(format: Format, reports: &[FileReport], unreadable: &[String]) -> Result<()> {
    let cwd = std::env::current_dir().context("could not read the working directory")?;
    let paths: Vec<String> = reports
        .iter()
        .map(|r| shoal_forge::relative_path(&r.path, &cwd))
        .collect();
    let findings = shoal_forge::findings(reports, &paths);
    match format {
        Format::Github => {
            print!("{}", shoal_forge::github::commands(&findings));
            for line in unreadable {
                print!("{}", shoal_forge::github::plain_error(line));
            }
        }
        Format::Sarif => {
            let tool = shoal_forge::sarif::ToolInfo {
                version: env!("CARGO_PKG_VERSION"),
                repository: env!("CARGO_PKG_REPOSITORY"),
                root: &cwd,
            };
            let log = shoal_forge::sarif::log(&findings, unreadable, &tool);
            println!("{}", serde_json::to_string_pretty(&log)?);
        }
        Format::Gitlab => {
            let issues = shoal_forge::gitlab::issues(&findings);
            println!("{}", serde_json::to_string_pretty(&issues)?);
            for line in unreadable {
                eprintln!("error: {line}");
            }
        }
        Format::Human | Format::Json => {}
    }
    Ok(())
}

fn print_json(reports: &[FileReport], unreadable: &[String]) -> Result<()> {
    let diagnostics: Vec<_> = reports.iter().flat_map(FileReport::to_json).collect();
    let doc = serde_json::json!({
        "files": reports.iter().map(|r| r.path.display().to_string()).collect::<Vec<_>>(),
        "diagnostics": diagnostics,
        "unreadable": unreadable,
    });
    println!("{}", serde_json::to_string_pretty(&doc)?);
    Ok(())
}

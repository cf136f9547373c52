//! `walk`: runs a stationarm scenario headless and writes its outputs; `walk sweep` and
//! `walk merge` run and combine Monte Carlo sweeps. A thin binary over the library: every
//! failure is one line, `Error: ...`, and an exit code per class of failure (`exit_code.rs`);
//! a closed standard output ends it quietly with exit code 1.

mod cli;
mod console;
mod exit_code;
mod model_cmd;
mod sweep_cmd;
mod table;
mod walk_cmd;

use std::process::ExitCode;

use clap::Parser;

use cli::{Cli, Command};

fn main() -> ExitCode {
    // A render worker started by this binary's frames pipeline never gets to the CLI.
    if let Some(code) = stationarm::media::run_worker_if_asked() {
        return code;
    }
    stationarm::media::enable_worker_processes();
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) if !e.use_stderr() => {
            // --help and --version.
            return match console::print(&e.render().to_string()) {
                Ok(()) => ExitCode::SUCCESS,
                Err(e) => console::fail(&e.into()),
            };
        }
        Err(e) => {
            console::error_line(&cli::usage_error(&e.render().to_string()));
            return ExitCode::FAILURE;
        }
    };
    if cli.quiet {
        console::set_quiet();
    }
    if cli.verbose {
        console::set_verbose();
    }
    let result = match cli.command {
        Some(Command::Sweep(args)) => sweep_cmd::sweep(args),
        Some(Command::Merge(args)) => sweep_cmd::merge(args),
        Some(Command::Model(cli::ModelCommand::Compose(args))) => model_cmd::compose_cmd(args),
        Some(Command::Completions { shell }) => completions(shell),
        Some(Command::Tag { id, out, cell_px }) => tag(id, out, cell_px),
        None => walk_cmd::walk(cli.walk),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => console::fail(&e),
    }
}

/// Writes tag `id`'s image to `out` (default `tag36h11_<id>.png`), a file it creates.
fn tag(id: u32, out: Option<std::path::PathBuf>, cell_px: u32) -> anyhow::Result<()> {
    use std::io::Write;
    let (side, gray) = stationarm::sensing::tag_image(id, cell_px)?;
    let rgb: Vec<u8> = gray.iter().flat_map(|&g| [g, g, g]).collect();
    let png = stationarm::media::encode_png(&rgb, side, side, png::Compression::High)?;
    let out = out.unwrap_or_else(|| format!("{}_{id}.png", stationarm::model::TAG_FAMILY).into());
    let mut file = std::fs::OpenOptions::new()
        .write(true)
        .create_new(true)
        .open(&out)
        .map_err(|e| {
            anyhow::anyhow!(
                "cannot create {}: {e} (an existing file is never replaced)",
                out.display()
            )
        })?;
    file.write_all(&png)
        .map_err(|e| anyhow::anyhow!("cannot write {}: {e}", out.display()))?;
    console::note_line(&format!("wrote {} ({side} x {side} px)", out.display()));
    Ok(())
}

/// Prints `shell`'s completion script for `walk`.
fn completions(shell: clap_complete::Shell) -> anyhow::Result<()> {
    let mut script = Vec::new();
    clap_complete::generate(
        shell,
        &mut <Cli as clap::CommandFactory>::command(),
        "walk",
        &mut script,
    );
    console::print(&String::from_utf8_lossy(&script))?;
    Ok(())
}

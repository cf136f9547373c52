//! Project automation that plain `cargo` cannot do (see matklad/cargo-xtask).
//!
//! - `cargo xtask provision`: fetch MuJoCo 3.17.0 and the headless GL packages.
//! - `cargo xtask walk [ARGS]`: provision, then run the `walk` binary (release).
//! - `cargo xtask test [ARGS]`: provision, then run every test of the workspace.
//! - `cargo xtask bench`: provision, then print the benchmark figures (release build).

mod provision;

use std::process::{Command, ExitCode};

use anyhow::{bail, Context, Result};

const HELP: &str = "\
cargo xtask <TASK> [ARGS...]

Tasks:
  provision       install what the build needs (MuJoCo 3.17.0, Mesa EGL); idempotent
  walk [ARGS]     provision, then `cargo run --release --bin walk -- ARGS`
  test [ARGS]     provision, then `cargo test --workspace ARGS`
  bench           provision, then `cargo run --release --bin bench`: real-time factor,
                  frames/s and bytes/frame per quality preset, PNG levels, pipelined vs
                  sequential frame writing, IK solves/s
";

fn main() -> ExitCode {
    match run() {
        Ok(()) => ExitCode::SUCCESS,
        Err(err) => {
            eprintln!("Error: {err:#}");
            ExitCode::FAILURE
        }
    }
}

fn run() -> Result<()> {
    let mut args = std::env::args().skip(1);
    let task = args.next();
    let rest: Vec<String> = args.collect();
    match task.as_deref() {
        Some("provision") => provision::provision(),
        Some("walk") => {
            provision::provision()?;
            cargo(&["run", "--release", "--bin", "walk", "--"], &rest)
        }
        Some("test") => {
            provision::provision()?;
            cargo(&["test", "--workspace"], &rest)
        }
        Some("bench") => {
            provision::provision()?;
            cargo(&["run", "--release", "--bin", "bench", "--"], &rest)
        }
        Some("-h" | "--help" | "help") | None => {
            print!("{HELP}");
            Ok(())
        }
        Some(other) => bail!("unknown task `{other}`\n\n{HELP}"),
    }
}

/// Runs `cargo FIXED... EXTRA...` from the workspace root and fails when it fails.
fn cargo(fixed: &[&str], extra: &[String]) -> Result<()> {
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    let status = Command::new(&cargo)
        .current_dir(provision::project_root())
        .args(fixed)
        .args(extra)
        .status()
        .with_context(|| format!("could not start `{cargo}`"))?;
    if !status.success() {
        bail!("`cargo {}` failed ({status})", fixed.join(" "));
    }
    Ok(())
}

//! Project automation that plain `cargo` cannot do (see matklad/cargo-xtask).
//!
//! - `cargo xtask provision`: fetch MuJoCo 3.17.0 and the Debian packages a walk needs.
//! - `cargo xtask walk [--] [ARGS]`: provision, then run the `walk` binary (release).
//! - `cargo xtask test [ARGS]`: provision (with the tests' packages), check the pinned
//!   toolchain, formatting, clippy, the docs, the pure crate's dependencies and `cargo deny`,
//!   then run every test; at the end, the tests skipped for a missing prerequisite and the
//!   task's wall time.
//! - `cargo xtask bench [ARGS]`: provision, then print the benchmark figures (release build).
//! - `cargo xtask oracle [ARGS]`: the clutter benchmark's feasibility oracle (`oracle/`).
//! - `cargo xtask mutants [ARGS]`: mutation testing of the safety-critical files.
//! - `cargo xtask fuzz TARGET [SECONDS]`: one fuzz target under `cargo +nightly fuzz run`
//!   (`cargo xtask test` runs every target's body on its seeds).

mod checks;
mod deny;
mod fuzz;
mod mutants;
mod oracle;
mod provision;
mod summary;
mod toolchain;

use std::path::Path;
use std::process::{Command, ExitCode};
use std::time::Instant;

use anyhow::{bail, Context, Result};
use provision::Purpose;

const HELP: &str = "\
cargo xtask <TASK> [ARGS...]

Tasks:
  provision       install what a walk needs (MuJoCo 3.17.0, Mesa EGL, fonts, ffmpeg); idempotent
  walk [ARGS]     provision, then `cargo run --release --bin walk -- ARGS` (a leading `--` is
                  dropped, so `cargo xtask walk -- --video` and `cargo xtask walk --video` agree)
  test [ARGS]     provision (also Chromium and Slurm for the tests), then check that the
                  compiler is the one rust-toolchain.toml pins, cargo fmt --check, cargo clippy
                  --workspace --all-targets (the fuzz targets too) -D warnings, cargo doc
                  --no-deps with warnings denied, the check that stationarm-kinematics does not
                  depend on mujoco-rs, cargo deny (licences, duplicate versions, sources;
                  installed if missing), a build of every test target, and `cargo test
                  --workspace ARGS`; then prints the tests skipped for a missing prerequisite
                  (Chromium, Slurm, ffmpeg: under CI, with `CI` set, each fails instead) and the
                  task's wall time, whole and per phase, passed or failed
  bench [ARGS]    provision, then `cargo run --release --bin bench -- ARGS` (--quick: shorter):
                  each figure beside its goal, measured in the same run
                  (docs/performance.md says what each line means)
  oracle [--all] [--sample N] [--jobs N]
                  the clutter benchmark's feasibility oracle (oracle/README.md): provisions
                  .deps/oracle-venv (mujoco==3.17.0, ompl==2.0.1), writes the clutter problems
                  (bench --only clutter --export target/oracle/clutter), decides each refused
                  one and a seeded sample of N (20) walked ones (--all: every one) with OMPL
                  and MuJoCo in N (2) processes, and prints how many of the feasible problems
                  each planner walks
  mutants [ARGS]  cargo-mutants (installed if missing) on the safety-critical files
  fuzz TARGET [SECONDS]
                  `cargo +nightly fuzz run --features libfuzzer TARGET` for SECONDS (60),
                  seeded from fuzz/seeds/ (cargo-fuzz installed if missing); `cargo xtask
                  test` runs every target's body on its seeds and clippy checks the targets
";

fn main() -> ExitCode {
    match run() {
        Ok(code) => code,
        Err(err) => {
            eprintln!("Error: {err:#}");
            ExitCode::FAILURE
        }
    }
}

/// The arguments after the task, without a leading `--` (the `cargo run -- ARGS` habit).
fn task_args(rest: Vec<String>) -> Vec<String> {
    match rest.first().map(String::as_str) {
        Some("--") => rest.into_iter().skip(1).collect(),
        _ => rest,
    }
}

fn run() -> Result<ExitCode> {
    let mut args = std::env::args().skip(1);
    let task = args.next();
    let rest = task_args(args.collect());
    if task.as_deref() == Some("test") {
        return Ok(test(&rest));
    }
    other_task(task.as_deref(), &rest).map(|()| ExitCode::SUCCESS)
}

/// The tasks but `test`.
fn other_task(task: Option<&str>, rest: &[String]) -> Result<()> {
    match task {
        Some("provision") => provision::provision(Purpose::Run),
        Some("walk") => {
            provision::provision(Purpose::Run)?;
            cargo(&["run", "--release", "--bin", "walk", "--"], rest)
        }
        Some("bench") => {
            provision::provision(Purpose::Run)?;
            cargo(&["run", "--release", "--bin", "bench", "--"], rest)
        }
        Some("fuzz") => fuzz::run(rest),
        Some("oracle") => oracle::oracle(rest),
        Some("mutants") => {
            provision::provision(Purpose::Test)?;
            mutants::run(rest)
        }
        Some("-h" | "--help" | "help") | None => {
            print!("{HELP}");
            Ok(())
        }
        Some(other) => bail!("unknown task `{other}`\n\n{HELP}"),
    }
}

/// `cargo xtask test ARGS`: provisions, runs the checks and the tests, then reports the skips
/// and the wall time (after the error, if any); the exit code.
fn test(args: &[String]) -> ExitCode {
    let started = Instant::now();
    let skips = summary::skips_file();
    let mut phases: Vec<(&str, std::time::Duration)> = Vec::new();
    let mut timed = |name: &'static str, phase: &dyn Fn() -> Result<()>| {
        let t = Instant::now();
        let outcome = phase();
        phases.push((name, t.elapsed()));
        outcome
    };
    let outcome = summary::clear(&skips)
        .and_then(|()| timed("provision", &|| provision::provision(Purpose::Test)))
        .and_then(|()| timed("checks", &checks::all))
        .and_then(|()| timed("build", &build))
        .and_then(|()| {
            timed("tests", &|| {
                cargo_with(
                    &["test", "--workspace", "--features", TEST_FEATURES],
                    args,
                    &[(summary::SKIPS_VAR, &skips)],
                )
            })
        });
    if let Err(err) = &outcome {
        eprintln!("Error: {err:#}");
    }
    let recorded = std::fs::read_to_string(&skips).unwrap_or_default();
    print!(
        "{}",
        summary::summary(&recorded, outcome.is_ok(), started.elapsed(), &phases)
    );
    if outcome.is_ok() {
        ExitCode::SUCCESS
    } else {
        ExitCode::FAILURE
    }
}

/// The features the tests build with: the live viewer, so `walk --view` is tested too.
pub const TEST_FEATURES: &str = "stationarm/viewer";

/// Builds every target the tests run, in the `test` profile, so the summary times the build
/// and the tests apart.
fn build() -> Result<()> {
    cargo(
        &[
            "build",
            "--workspace",
            "--all-targets",
            "--profile",
            "test",
            "--features",
            TEST_FEATURES,
        ],
        &[],
    )
}

/// Runs `cargo FIXED... EXTRA...` from the workspace root and fails when it fails.
pub fn cargo(fixed: &[&str], extra: &[String]) -> Result<()> {
    cargo_with(fixed, extra, &[])
}

/// [`cargo`] with the variables `env` set for it.
fn cargo_with(fixed: &[&str], extra: &[String], env: &[(&str, &Path)]) -> Result<()> {
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    let mut cmd = Command::new(&cargo);
    cmd.current_dir(provision::project_root())
        .args(fixed)
        .args(extra);
    for (k, v) in env {
        cmd.env(k, v);
    }
    let status = cmd
        .status()
        .with_context(|| format!("could not start `{cargo}`"))?;
    if !status.success() {
        bail!("`cargo {}` failed ({status})", fixed.join(" "));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::task_args;

    #[test]
    fn a_leading_double_dash_is_dropped() {
        let v = |a: &[&str]| a.iter().map(|s| s.to_string()).collect::<Vec<_>>();
        assert_eq!(task_args(v(&["--", "--video"])), v(&["--video"]));
        assert_eq!(task_args(v(&["--video"])), v(&["--video"]));
        assert_eq!(
            task_args(v(&["--video", "--", "x"])),
            v(&["--video", "--", "x"])
        );
    }
}

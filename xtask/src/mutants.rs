//! Mutation testing of the safety-critical code with cargo-mutants: each mutant (a function
//! body replaced, an operator flipped) must make some test fail. Not run by CI (it takes
//! hours on two cores).

use std::process::Command;

use anyhow::{bail, Context, Result};

/// The files whose mutants must be caught.
pub const SAFETY_FILES: &[&str] = &[
    "src/sim/clearance.rs",
    "src/sim/latch.rs",
    "src/sim/simulation.rs",
    "src/exec/monitor.rs",
    "src/exec/dock.rs",
    "src/exec/runner.rs",
    "src/planner/checked.rs",
    "src/planner/route_search.rs",
    "src/output/folder.rs",
    "src/output/confine.rs",
    "src/output/manifest.rs",
    "src/output/lock.rs",
    "src/output/created_paths.rs",
    "src/input_file.rs",
    "src/sweep/provenance.rs",
    "src/media/worker_watch.rs",
    "crates/stationarm-kinematics/src/trajectory/spline.rs",
    "crates/stationarm-kinematics/src/trajectory/profile.rs",
    "crates/stationarm-kinematics/src/trajectory/cartesian.rs",
];

/// Runs cargo-mutants on [`SAFETY_FILES`] (or the files given), installing it when missing.
pub fn run(extra: &[String]) -> Result<()> {
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    let have = Command::new(&cargo)
        .args(["mutants", "--version"])
        .output()
        .is_ok_and(|o| o.status.success());
    if !have {
        eprintln!("xtask: installing cargo-mutants ...");
        let status = Command::new(&cargo)
            .args(["install", "--locked", "cargo-mutants"])
            .status()
            .context("cargo install")?;
        if !status.success() {
            bail!("could not install cargo-mutants ({status})");
        }
    }
    let mut cmd = Command::new(&cargo);
    cmd.current_dir(crate::provision::project_root())
        .args(mutants_args(extra));
    if parallel_jobs(extra) > 1 && std::env::var_os("CARGO_TARGET_DIR").is_some() {
        // Parallel jobs sharing one target folder overwrite each other's test binaries (the
        // copies build the same package to the same file names): each copy builds its own.
        eprintln!("xtask: parallel jobs: CARGO_TARGET_DIR unset for cargo-mutants (each copy builds in its own target folder)");
        cmd.env_remove("CARGO_TARGET_DIR");
    }
    let status = cmd.status().context("cargo mutants")?;
    if !status.success() {
        bail!("cargo mutants found mutants no test catches ({status}); see mutants.out/missed.txt");
    }
    Ok(())
}

/// cargo-mutants' command line: over the whole workspace (without `--workspace` it looks at
/// the root package only, and the kinematics crate's files match no mutant), on
/// [`SAFETY_FILES`] unless `extra` names files.
fn mutants_args(extra: &[String]) -> Vec<String> {
    let mut out = vec!["mutants".to_string(), "--workspace".to_string()];
    if !extra.iter().any(|a| a == "--file" || a == "-f") {
        for f in SAFETY_FILES {
            out.extend(["--file".to_string(), f.to_string()]);
        }
    }
    out.extend(extra.iter().cloned());
    out
}

/// The `-j`/`--jobs` value among cargo-mutants' arguments (1 when not given).
fn parallel_jobs(args: &[String]) -> usize {
    let mut jobs = 1;
    for (i, a) in args.iter().enumerate() {
        let value = match a.as_str() {
            "-j" | "--jobs" => args.get(i + 1).map(String::as_str),
            _ => a
                .strip_prefix("--jobs=")
                .or_else(|| a.strip_prefix("-j").filter(|v| !v.is_empty())),
        };
        if let Some(n) = value.and_then(|v| v.parse().ok()) {
            jobs = n;
        }
    }
    jobs
}

#[cfg(test)]
mod tests {
    use super::{mutants_args, parallel_jobs, SAFETY_FILES};

    fn args(a: &[&str]) -> Vec<String> {
        a.iter().map(|s| s.to_string()).collect()
    }

    #[test]
    fn every_safety_file_is_searched_across_the_workspace_unless_files_are_given() {
        let all = mutants_args(&args(&["-j", "1"]));
        assert_eq!(all[..2], ["mutants", "--workspace"]);
        for f in SAFETY_FILES {
            assert!(all.windows(2).any(|w| w == ["--file", *f]), "{f}");
        }
        assert_eq!(all[all.len() - 2..], ["-j", "1"]);
        let one = mutants_args(&args(&["-f", "src/sim/latch.rs"]));
        assert_eq!(one, ["mutants", "--workspace", "-f", "src/sim/latch.rs"]);
    }

    #[test]
    fn the_job_count_is_read_in_every_spelling() {
        assert_eq!(parallel_jobs(&args(&[])), 1);
        assert_eq!(parallel_jobs(&args(&["-j", "3"])), 3);
        assert_eq!(parallel_jobs(&args(&["-j2"])), 2);
        assert_eq!(parallel_jobs(&args(&["--jobs", "4"])), 4);
        assert_eq!(
            parallel_jobs(&args(&["--jobs=5", "--file", "src/lib.rs"])),
            5
        );
        assert_eq!(parallel_jobs(&args(&["--file", "src/sim/latch.rs"])), 1);
    }
}

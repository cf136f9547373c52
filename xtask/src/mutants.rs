//! Mutation testing of the safety-critical code with cargo-mutants: each mutant (a function
//! body replaced, an operator flipped) must make some test fail. Not run by CI (it takes
//! hours on two cores); the counts are in the closing notes.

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
    "src/output/lock.rs",
    "crates/stationarm-kinematics/src/trajectory/spline.rs",
    "crates/stationarm-kinematics/src/trajectory/profile.rs",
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
        .arg("mutants");
    if extra.iter().any(|a| a == "--file" || a == "-f") {
        cmd.args(extra);
    } else {
        for f in SAFETY_FILES {
            cmd.args(["--file", f]);
        }
        cmd.args(extra);
    }
    let status = cmd.status().context("cargo mutants")?;
    if !status.success() {
        bail!("cargo mutants found mutants no test catches ({status}); see mutants.out/missed.txt");
    }
    Ok(())
}

//! The habits CI keeps: the pinned toolchain, formatting, clippy with warnings denied, the docs
//! building without warnings, the pure crate staying free of MuJoCo, and `cargo deny`.

use std::process::Command;

use anyhow::{bail, Context, Result};

use crate::cargo;

/// Runs every check.
pub fn all() -> Result<()> {
    crate::toolchain::check()?;
    cargo(&["fmt", "--all", "--", "--check"], &[]).context("formatting: run `cargo fmt --all`")?;
    cargo(
        &[
            "clippy",
            "--workspace",
            "--all-targets",
            // The fuzz targets too, type-checked without building libFuzzer; and the viewer.
            "--features",
            "stationarm-fuzz/targets,stationarm/viewer",
            "--",
            "-D",
            "warnings",
        ],
        &[],
    )?;
    doc()?;
    pure_core()?;
    crate::deny::check()
}

/// `cargo doc --no-deps` with rustdoc's warnings denied.
fn doc() -> Result<()> {
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    let status = Command::new(&cargo)
        .current_dir(crate::provision::project_root())
        .args(["doc", "--workspace", "--no-deps"])
        .env("RUSTDOCFLAGS", "-D warnings")
        .status()
        .context("could not run cargo doc")?;
    if !status.success() {
        bail!("`cargo doc --workspace --no-deps` has warnings or errors ({status})");
    }
    Ok(())
}

/// `stationarm-kinematics` must not depend on mujoco-rs, directly or not.
fn pure_core() -> Result<()> {
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    let out = Command::new(&cargo)
        .current_dir(crate::provision::project_root())
        .args([
            "tree",
            "-p",
            "stationarm-kinematics",
            "-e",
            "normal,build",
            "--prefix",
            "none",
        ])
        .output()
        .context("could not run cargo tree")?;
    if !out.status.success() {
        bail!(
            "cargo tree failed: {}",
            String::from_utf8_lossy(&out.stderr)
        );
    }
    let tree = String::from_utf8_lossy(&out.stdout);
    if let Some(line) = tree.lines().find(|l| l.starts_with("mujoco")) {
        bail!("stationarm-kinematics depends on `{line}`: the pure core must not touch MuJoCo");
    }
    println!("xtask: stationarm-kinematics does not depend on mujoco-rs");
    Ok(())
}

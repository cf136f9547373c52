//! `cargo deny`: the dependencies' licences against `deny.toml`'s list, no crate in two versions
//! beyond the ones `deny.toml` names with their reason, crates only from crates.io, and the
//! RustSec advisories where a copy of their database is on this machine (it cannot be fetched
//! without access to GitHub; the check then says it was skipped).

use std::path::PathBuf;
use std::process::Command;

use anyhow::{bail, Context, Result};

/// The version `cargo xtask` installs when `cargo deny` is missing.
const CARGO_DENY_VERSION: &str = "0.22.2";

/// Runs `cargo deny check` on the workspace.
pub fn check() -> Result<()> {
    install_if_missing()?;
    let mut checks = vec!["licenses", "bans", "sources"];
    let advisories = advisory_db().is_some();
    if advisories {
        checks.push("advisories");
    }
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    let status = Command::new(&cargo)
        .current_dir(crate::provision::project_root())
        .args([
            "deny",
            "--workspace",
            "--offline",
            "--all-features",
            "check",
        ])
        .args(&checks)
        .status()
        .context("could not run cargo deny")?;
    if !status.success() {
        bail!("`cargo deny check {}` failed ({status})", checks.join(" "));
    }
    if advisories {
        println!("xtask: cargo deny: licences, duplicate versions, sources and advisories pass");
    } else {
        println!(
            "xtask: cargo deny: licences, duplicate versions and sources pass; advisories \
             skipped: no RustSec database at ~/.cargo/advisory-dbs (it is fetched from GitHub)"
        );
    }
    Ok(())
}

/// The local copy of the RustSec advisory database `cargo deny` would read, if any.
fn advisory_db() -> Option<PathBuf> {
    let home = std::env::var_os("CARGO_HOME")
        .map(PathBuf::from)
        .or_else(|| std::env::var_os("HOME").map(|h| PathBuf::from(h).join(".cargo")))?;
    let dbs = home.join("advisory-dbs");
    let has_one = std::fs::read_dir(&dbs)
        .ok()?
        .filter_map(|e| e.ok())
        .any(|e| e.path().join("crates").is_dir());
    has_one.then_some(dbs)
}

/// `cargo install --locked cargo-deny` when `cargo deny` is not there.
fn install_if_missing() -> Result<()> {
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    let have = Command::new(&cargo)
        .args(["deny", "--version"])
        .output()
        .is_ok_and(|o| o.status.success());
    if have {
        return Ok(());
    }
    eprintln!("xtask: installing cargo-deny {CARGO_DENY_VERSION} ...");
    let status = Command::new(&cargo)
        .args([
            "install",
            "--locked",
            "cargo-deny",
            "--version",
            CARGO_DENY_VERSION,
        ])
        .status()
        .context("could not run cargo install")?;
    if !status.success() {
        bail!("could not install cargo-deny {CARGO_DENY_VERSION} ({status})");
    }
    Ok(())
}

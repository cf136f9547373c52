//! The fuzz targets (`fuzz/`, a workspace member): `cargo xtask test` builds every one on the
//! tests' toolchain so none can rot (libFuzzer links on stable; without coverage a target only
//! runs the inputs it is given); `cargo xtask fuzz TARGET [SECONDS]` fuzzes one with coverage
//! (`cargo +nightly fuzz run`, cargo-fuzz installed if missing).

use std::process::Command;

use anyhow::{bail, Context, Result};

use crate::cargo;

/// Builds every fuzz target, in the `test` profile with the whole workspace's features:
/// the library and its dependencies are then the very artifacts `cargo test --workspace`
/// builds, so this adds only libFuzzer and the targets.
pub fn build() -> Result<()> {
    cargo(
        &["build", "--workspace", "--all-targets", "--profile", "test"],
        &[],
    )
    .context("the fuzz targets must build (fuzz/)")
}

/// `cargo +nightly fuzz run TARGET` for SECONDS (default 60), its corpus in
/// `fuzz/corpus/TARGET` (not in git), seeded from `fuzz/seeds/TARGET` where there is one and,
/// for `scenario`, the shipped scenarios. Remaining arguments go to libFuzzer.
pub fn run(args: &[String]) -> Result<()> {
    let Some(target) = args.first() else {
        bail!("usage: cargo xtask fuzz TARGET [SECONDS] [LIBFUZZER ARGS...] (targets: `cargo fuzz list`)");
    };
    let seconds: u64 = match args.get(1) {
        Some(s) => s
            .parse()
            .with_context(|| format!("SECONDS must be a whole number, got `{s}`"))?,
        None => 60,
    };
    let have = Command::new("cargo")
        .args(["fuzz", "--version"])
        .output()
        .is_ok_and(|o| o.status.success());
    if !have {
        eprintln!("xtask: installing cargo-fuzz ...");
        let status = Command::new("cargo")
            .args(["install", "--locked", "cargo-fuzz"])
            .status()
            .context("cargo install")?;
        if !status.success() {
            bail!("could not install cargo-fuzz ({status})");
        }
    }
    let root = crate::provision::project_root();
    let corpus = root.join("fuzz/corpus").join(target);
    std::fs::create_dir_all(&corpus).with_context(|| format!("{}", corpus.display()))?;
    let mut dirs = vec![corpus, root.join("fuzz/seeds").join(target)];
    if target == "scenario" {
        dirs.push(root.join("scenarios"));
    }
    dirs.retain(|d| d.is_dir());
    // `cargo +nightly` needs rustup's proxy, not the toolchain's own cargo that `$CARGO` names.
    let status = Command::new("cargo")
        .current_dir(&root)
        .args(["+nightly", "fuzz", "run", target])
        .args(&dirs)
        .arg("--")
        .arg(format!("-max_total_time={seconds}"))
        .args(&args[2.min(args.len())..])
        .status()
        .context("could not start `cargo +nightly fuzz run`")?;
    if !status.success() {
        bail!("`cargo fuzz run {target}` failed ({status}): a crash is saved under fuzz/artifacts/{target}/");
    }
    Ok(())
}

//! The fuzz targets (`fuzz/`, a workspace member): each target's body is a function of the
//! fuzz crate's library, which `cargo xtask test` builds and runs on the seeds, and clippy
//! checks the targets themselves (feature `targets`, libFuzzer unbuilt); `cargo xtask fuzz
//! TARGET [SECONDS]` fuzzes one with coverage (`cargo +nightly fuzz run --features libfuzzer`,
//! cargo-fuzz installed if missing).

use std::process::Command;

use anyhow::{bail, Context, Result};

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
        .args(["+nightly", "fuzz", "run", "--features", "libfuzzer", target])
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

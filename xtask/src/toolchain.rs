//! The pinned toolchain: the compiler in use is the one `rust-toolchain.toml` names, and the
//! workspace's `rust-version` is that compiler's version, so the minimum the manifests promise
//! is the version the tests run on (the golden telemetry hash depends on the compiler).

use std::path::Path;
use std::process::Command;

use anyhow::{bail, Context, Result};

/// Checks the compiler against `rust-toolchain.toml` and the workspace's `rust-version`.
pub fn check() -> Result<()> {
    let root = crate::provision::project_root();
    let channel = pinned_channel(&root.join("rust-toolchain.toml"))?;
    let declared = workspace_rust_version(&root.join("Cargo.toml"))?;
    let in_use = rustc_version()?;
    agree(&channel, &declared, &in_use)?;
    println!("xtask: rustc {in_use}, the pinned toolchain; rust-version {declared}");
    Ok(())
}

/// The three versions agree: the compiler is the pinned channel, and `rust-version` is its
/// `MAJOR.MINOR` (or the whole version).
fn agree(channel: &str, declared: &str, in_use: &str) -> Result<()> {
    if in_use != channel {
        bail!(
            "the compiler in use is rustc {in_use}, but rust-toolchain.toml pins {channel} \
             (run through rustup, or install {channel})"
        );
    }
    let minor = channel.splitn(3, '.').take(2).collect::<Vec<_>>().join(".");
    if declared != minor && declared != channel {
        bail!(
            "Cargo.toml's workspace rust-version is {declared}, but the tests run on {channel}: \
             set rust-version = \"{minor}\" (the version that is tested)"
        );
    }
    Ok(())
}

/// `[toolchain] channel` of `rust-toolchain.toml`: a version number, not a moving channel.
fn pinned_channel(path: &Path) -> Result<String> {
    let text = std::fs::read_to_string(path)
        .with_context(|| format!("could not read {}", path.display()))?;
    let doc: toml::Table = text
        .parse()
        .with_context(|| format!("{} is not TOML", path.display()))?;
    let channel = doc
        .get("toolchain")
        .and_then(|t| t.get("channel"))
        .and_then(|c| c.as_str())
        .with_context(|| format!("{} has no [toolchain] channel", path.display()))?;
    if !is_version(channel) {
        bail!(
            "{} pins channel `{channel}`: pin a version such as 1.95.0",
            path.display()
        );
    }
    Ok(channel.to_string())
}

/// `[workspace.package] rust-version` of the root manifest.
fn workspace_rust_version(path: &Path) -> Result<String> {
    let text = std::fs::read_to_string(path)
        .with_context(|| format!("could not read {}", path.display()))?;
    let doc: toml::Table = text
        .parse()
        .with_context(|| format!("{} is not TOML", path.display()))?;
    doc.get("workspace")
        .and_then(|w| w.get("package"))
        .and_then(|p| p.get("rust-version"))
        .and_then(|v| v.as_str())
        .map(str::to_string)
        .with_context(|| format!("{} has no [workspace.package] rust-version", path.display()))
}

/// The version of the `rustc` cargo uses (`$RUSTC`, else `rustc`), e.g. `1.95.0`.
fn rustc_version() -> Result<String> {
    let rustc = std::env::var("RUSTC").unwrap_or_else(|_| "rustc".into());
    let out = Command::new(&rustc)
        .current_dir(crate::provision::project_root())
        .arg("--version")
        .output()
        .with_context(|| format!("could not run `{rustc} --version`"))?;
    if !out.status.success() {
        bail!(
            "`{rustc} --version` failed: {}",
            String::from_utf8_lossy(&out.stderr).trim()
        );
    }
    parse_rustc_version(&String::from_utf8_lossy(&out.stdout))
}

/// `1.95.0` from `rustc 1.95.0 (59807616e 2026-04-14)`.
fn parse_rustc_version(line: &str) -> Result<String> {
    line.split_whitespace()
        .nth(1)
        .filter(|v| is_version(v))
        .map(str::to_string)
        .with_context(|| format!("cannot read a version from `{}`", line.trim()))
}

/// `MAJOR.MINOR.PATCH`, digits only.
fn is_version(s: &str) -> bool {
    let parts: Vec<&str> = s.split('.').collect();
    parts.len() == 3
        && parts
            .iter()
            .all(|p| !p.is_empty() && p.bytes().all(|b| b.is_ascii_digit()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_release_line_gives_its_version_and_a_nightly_line_is_not_a_release() {
        assert_eq!(
            parse_rustc_version("rustc 1.95.0 (59807616e 2026-04-14)\n").unwrap(),
            "1.95.0"
        );
        assert!(parse_rustc_version("rustc 1.97.0-nightly (e50aa6fba 2026-05-19)").is_err());
        assert!(parse_rustc_version("").is_err());
    }

    #[test]
    fn the_compiler_must_be_the_pinned_one_and_rust_version_its_own() {
        assert!(agree("1.95.0", "1.95", "1.95.0").is_ok());
        assert!(agree("1.95.0", "1.95.0", "1.95.0").is_ok());
        let other = agree("1.95.0", "1.95", "1.96.0").unwrap_err().to_string();
        assert!(
            other.contains("rustc 1.96.0") && other.contains("pins 1.95.0"),
            "{other}"
        );
        let stale = agree("1.95.0", "1.80", "1.95.0").unwrap_err().to_string();
        assert!(stale.contains("rust-version is 1.80"), "{stale}");
    }

    #[test]
    fn a_moving_channel_is_not_a_pin() {
        assert!(is_version("1.95.0"));
        for s in ["stable", "nightly", "1.95", "1.95.x", "1..0", ""] {
            assert!(!is_version(s), "{s}");
        }
    }
}

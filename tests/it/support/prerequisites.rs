//! A program a test needs (Chromium, Slurm's daemons, ffmpeg) that is not there. Under CI (the
//! environment variable `CI` set to anything but the empty string) the test fails saying so.
//! Elsewhere it is skipped, never silently: the skip goes to stderr (past libtest's capture)
//! and, as a line `TEST: WHY`, to the file `$STATIONARM_TEST_SKIPS` names, which `cargo xtask
//! test` sets, clears first and lists at its end. A prerequisite provisioning cannot supply (a
//! container tool and network access to pull base images) is recorded the same way but never
//! fails, under CI either.

use std::io::Write;
use std::path::PathBuf;

/// The variable naming the file a skip is recorded in.
pub const SKIPS_FILE_VAR: &str = "STATIONARM_TEST_SKIPS";

/// Call where a prerequisite of this test is missing, `why` saying which and how to get it;
/// the test then returns. Fails the test under CI; records the skip otherwise.
pub fn prerequisite_missing(why: &str) {
    let test = std::thread::current()
        .name()
        .unwrap_or("a test run off libtest's threads")
        .to_string();
    if std::env::var_os("CI").is_some_and(|v| !v.is_empty()) {
        panic!("{test}: a prerequisite is missing, and under CI (`CI` is set) that fails: {why}");
    }
    let _ = writeln!(std::io::stderr(), "SKIPPED {test}: {why}");
    record(&format!(
        "{test}: {}",
        why.lines().next().unwrap_or_default()
    ));
}

/// Call where a prerequisite of this test is missing that `cargo xtask test` does not provision
/// and a CI machine cannot be expected to have (a container tool, network access to a
/// registry), `why` saying which; the test then returns. The skip is recorded as
/// [`prerequisite_missing`] records it, under CI too, and never fails the test.
pub fn prerequisite_not_provisioned(why: &str) {
    let test = std::thread::current()
        .name()
        .unwrap_or("a test run off libtest's threads")
        .to_string();
    let _ = writeln!(std::io::stderr(), "SKIPPED {test}: {why} (not provisioned)");
    record(&format!(
        "{test}: {} (not provisioned)",
        why.lines().next().unwrap_or_default()
    ));
}

/// Appends `line` to the skips file, when one is named.
fn record(line: &str) {
    let Some(path) = std::env::var_os(SKIPS_FILE_VAR).filter(|p| !p.is_empty()) else {
        return;
    };
    let path = PathBuf::from(path);
    std::fs::OpenOptions::new()
        .create(true)
        .append(true)
        .open(&path)
        .and_then(|mut f| f.write_all(format!("{line}\n").as_bytes()))
        .unwrap_or_else(|e| panic!("cannot record the skip in {}: {e}", path.display()));
}

/// The first `tool` on PATH.
pub fn on_path(tool: &str) -> Option<PathBuf> {
    let path = std::env::var_os("PATH")?;
    std::env::split_paths(&path)
        .map(|d| d.join(tool))
        .find(|p| p.is_file())
}

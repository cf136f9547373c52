//! The end of `cargo xtask test`: the tests skipped for a missing prerequisite, each with its
//! reason, and the wall time of the whole task and of each phase it ran, passed or failed. The tests append a line
//! `TEST: WHY` per skip to the file [`SKIPS_VAR`] names (`tests/it/support/prerequisites.rs`);
//! the task empties it first, so the summary is of this run only.

use std::fs;
use std::path::{Path, PathBuf};
use std::time::Duration;

use anyhow::{Context, Result};

/// The variable that names the skips file to the tests.
pub const SKIPS_VAR: &str = "STATIONARM_TEST_SKIPS";

/// The skips file: `test-skips.txt` in the target folder (`$CARGO_TARGET_DIR`, relative to the
/// workspace root as cargo reads it there, else `target/`).
pub fn skips_file() -> PathBuf {
    let target = std::env::var_os("CARGO_TARGET_DIR")
        .filter(|d| !d.is_empty())
        .map_or_else(|| PathBuf::from("target"), PathBuf::from);
    crate::provision::project_root()
        .join(target)
        .join("test-skips.txt")
}

/// Empties the skips file, making its folder if need be.
pub fn clear(path: &Path) -> Result<()> {
    if let Some(dir) = path.parent() {
        fs::create_dir_all(dir).with_context(|| format!("cannot create {}", dir.display()))?;
    }
    fs::write(path, "").with_context(|| format!("cannot empty {}", path.display()))
}

/// The summary printed last: the skips (`skips`, the file's text) or that none was skipped,
/// then whether the task `passed`, how long it `took`, and how long each of the `phases` it
/// ran took.
pub fn summary(skips: &str, passed: bool, took: Duration, phases: &[(&str, Duration)]) -> String {
    let lines: Vec<&str> = skips.lines().filter(|l| !l.trim().is_empty()).collect();
    let mut out = if lines.is_empty() {
        "no test skipped\n".to_string()
    } else {
        let mut s = format!(
            "{} skipped for a missing prerequisite:\n",
            count(lines.len())
        );
        for l in lines {
            s.push_str(&format!("  {l}\n"));
        }
        s
    };
    let verdict = if passed { "passed" } else { "failed" };
    let each: Vec<String> = phases
        .iter()
        .map(|(name, d)| format!("{name} {}", wall_time(*d)))
        .collect();
    let each = if each.is_empty() {
        String::new()
    } else {
        format!(" ({})", each.join(", "))
    };
    out.push_str(&format!(
        "cargo xtask test: {verdict} in {}{each}\n",
        wall_time(took)
    ));
    out
}

/// "1 test" or "N tests".
fn count(n: usize) -> String {
    if n == 1 {
        "1 test".into()
    } else {
        format!("{n} tests")
    }
}

/// A wall time in whole seconds, as "42 s", "6 min 12 s" or "1 h 3 min 5 s".
pub fn wall_time(d: Duration) -> String {
    let s = d.as_secs();
    match (s / 3600, s / 60 % 60, s % 60) {
        (0, 0, sec) => format!("{sec} s"),
        (0, min, sec) => format!("{min} min {sec} s"),
        (h, min, sec) => format!("{h} h {min} min {sec} s"),
    }
}

#[cfg(test)]
mod tests {
    use std::time::Duration;

    use super::{summary, wall_time};

    #[test]
    fn a_wall_time_reads_in_hours_minutes_and_seconds() {
        assert_eq!(wall_time(Duration::from_millis(42_900)), "42 s");
        assert_eq!(wall_time(Duration::from_secs(372)), "6 min 12 s");
        assert_eq!(wall_time(Duration::from_secs(3785)), "1 h 3 min 5 s");
    }

    #[test]
    fn the_summary_lists_each_skip_with_its_reason_then_the_verdict_and_time() {
        let skips = "a::b: no chromium\n\nc::d: not root\n";
        assert_eq!(
            summary(skips, true, Duration::from_secs(372), &[]),
            "2 tests skipped for a missing prerequisite:\n  a::b: no chromium\n  c::d: not root\n\
             cargo xtask test: passed in 6 min 12 s\n"
        );
        assert_eq!(
            summary("a::b: no ffmpeg\n", false, Duration::from_secs(5), &[]),
            "1 test skipped for a missing prerequisite:\n  a::b: no ffmpeg\n\
             cargo xtask test: failed in 5 s\n"
        );
    }

    #[test]
    fn with_no_skip_the_summary_says_so() {
        assert_eq!(
            summary("", false, Duration::from_secs(61), &[]),
            "no test skipped\ncargo xtask test: failed in 1 min 1 s\n"
        );
    }

    #[test]
    fn each_phase_that_ran_is_timed_after_the_whole() {
        let phases = [
            ("provision", Duration::from_secs(3)),
            ("checks", Duration::from_secs(95)),
        ];
        assert_eq!(
            summary("", false, Duration::from_secs(98), &phases),
            "no test skipped\ncargo xtask test: failed in 1 min 38 s \
             (provision 3 s, checks 1 min 35 s)\n"
        );
    }
}

//! Errors say what happened: when the disk fills (here: a file-size limit every write past
//! 16 KiB runs into), the error names the write that failed first, the OS error is said once,
//! and the summary printed afterwards names only files that exist.

use std::os::unix::process::CommandExt;
use std::path::Path;
use std::process::Command;

/// `walk ARGS` with every file it writes limited to `bytes` (writes past it fail with EFBIG,
/// the signal that would kill the process ignored).
fn walk_with_file_limit(bytes: u64, args: &[&str]) -> std::process::Output {
    let mut cmd = Command::new(assert_cmd::cargo::cargo_bin("walk"));
    cmd.args(args);
    // SAFETY: only async-signal-safe calls between fork and exec.
    unsafe {
        cmd.pre_exec(move || {
            libc::signal(libc::SIGXFSZ, libc::SIG_IGN);
            let limit = libc::rlimit {
                rlim_cur: bytes,
                rlim_max: bytes,
            };
            if libc::setrlimit(libc::RLIMIT_FSIZE, &limit) != 0 {
                return Err(std::io::Error::last_os_error());
            }
            Ok(())
        });
    }
    cmd.output().unwrap()
}

/// The paths under `dir` that `stdout` names outside its notes.
fn named_paths(stdout: &str, dir: &Path) -> Vec<String> {
    let prefix = dir.display().to_string();
    stdout
        .lines()
        .filter(|l| !l.starts_with("note: "))
        .flat_map(str::split_whitespace)
        .filter(|w| w.starts_with(&prefix))
        .map(|w| w.trim_end_matches(',').to_string())
        .collect()
}

#[test]
fn a_full_disk_is_reported_at_the_write_that_failed_and_the_summary_names_only_what_exists() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("out");
    let out = walk_with_file_limit(16 << 10, &["--no-render", "-o", dir.to_str().unwrap()]);
    let (stdout, stderr) = (
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr),
    );
    assert_eq!(out.status.code(), Some(5), "{stderr}");
    let error = stderr.lines().last().unwrap();
    assert!(
        error.starts_with("Error: cannot write output") && error.contains("telemetry.csv"),
        "the first failed write is the telemetry's: {error}"
    );
    assert_eq!(error.matches("File too large").count(), 1, "{error}");
    assert!(
        !dir.join("report.html").exists(),
        "the page is over the limit too"
    );
    assert!(!stdout.contains("page: "), "{stdout}");
    assert!(
        stdout.contains("route s0 -> s1 -> s2 (2 steps planned in")
            && stdout.contains("0 walked: s0)"),
        "the planned route and how far the walk got: {stdout}"
    );
    assert!(
        stdout.contains("note: the report was not written either")
            && stdout.contains("report.html"),
        "the page's failed write is said too: {stdout}"
    );
    for path in named_paths(&stdout, &dir) {
        assert!(
            Path::new(&path).exists(),
            "{path} printed but not there: {stdout}"
        );
    }
}

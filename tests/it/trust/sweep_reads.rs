//! What a sweep reads back is read within bounds and never through a link: a `runs.jsonl`
//! ending in NUL bytes (what a crash leaves) resumes, and merge names its line; a line above the
//! record limit, a `sweep.json` above its limit or linked to `/dev/zero`, and a linked
//! `runs.jsonl` are refused by name, never read until memory runs out.

use std::fs;
use std::io::Write;
use std::path::Path;

use crate::support::folders::copy_dir;
use crate::support::{self, fails, walk};

fn sweep(out: &Path, extra: &[&str]) {
    walk()
        .args(["sweep", "--runs", "2", "--threads", "2", "-o"])
        .arg(out)
        .args(extra)
        .arg("--scenario")
        .arg(support::root().join("scenarios/default.toml"))
        .assert()
        .success();
}

fn append(path: &Path, bytes: &[u8]) {
    fs::OpenOptions::new()
        .append(true)
        .open(path)
        .unwrap()
        .write_all(bytes)
        .unwrap();
}

#[test]
fn a_runs_jsonl_ending_in_nul_bytes_resumes_and_merge_names_its_line() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("o");
    sweep(&out, &[]);
    let runs = out.join("runs.jsonl");
    let text = fs::read_to_string(&runs).unwrap();
    let first = text.lines().next().unwrap();
    fs::write(&runs, format!("{first}\n")).unwrap();
    append(&runs, &vec![0u8; 3 << 20]);
    let copy = dir.path().join("copy");
    copy_dir(&out, &copy);
    let err = fails(&[
        "merge",
        copy.to_str().unwrap(),
        "-o",
        dir.path().join("m").to_str().unwrap(),
    ]);
    assert!(err.contains("runs.jsonl, line 2"), "{err}");
    sweep(&out, &["--resume"]);
    let text = fs::read_to_string(&runs).unwrap();
    assert_eq!(text.lines().count(), 2, "{text}");
    assert!(!text.contains('\0'));
}

#[test]
fn a_record_line_above_the_limit_and_a_linked_runs_jsonl_are_refused_by_name() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("o");
    sweep(&out, &[]);
    let long = dir.path().join("long");
    copy_dir(&out, &long);
    append(&long.join("runs.jsonl"), &vec![b' '; 2 << 20]);
    append(&long.join("runs.jsonl"), b"\n");
    let err = fails(&[
        "merge",
        long.to_str().unwrap(),
        "-o",
        dir.path().join("m").to_str().unwrap(),
    ]);
    assert!(
        err.contains("line 3") && err.contains("longer than"),
        "{err}"
    );
    let linked = dir.path().join("linked");
    copy_dir(&out, &linked);
    let target = dir.path().join("elsewhere.jsonl");
    fs::rename(linked.join("runs.jsonl"), &target).unwrap();
    append(&target, b"{\"cut");
    std::os::unix::fs::symlink(&target, linked.join("runs.jsonl")).unwrap();
    let before = fs::read(&target).unwrap();
    let err = fails(&[
        "sweep",
        "--runs",
        "2",
        "--resume",
        "-o",
        linked.to_str().unwrap(),
        "--scenario",
        support::root()
            .join("scenarios/default.toml")
            .to_str()
            .unwrap(),
    ]);
    assert!(
        err.contains("runs.jsonl") && err.contains("symbolic link"),
        "{err}"
    );
    assert_eq!(
        fs::read(&target).unwrap(),
        before,
        "truncated through the link"
    );
    let err = fails(&[
        "merge",
        linked.to_str().unwrap(),
        "-o",
        dir.path().join("m2").to_str().unwrap(),
    ]);
    assert!(err.contains("symbolic link"), "{err}");
}

#[test]
fn a_sweep_json_linked_to_dev_zero_or_above_its_limit_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("o");
    sweep(&out, &[]);
    let zero = dir.path().join("zero");
    copy_dir(&out, &zero);
    fs::remove_file(zero.join("sweep.json")).unwrap();
    std::os::unix::fs::symlink("/dev/zero", zero.join("sweep.json")).unwrap();
    let err = fails(&[
        "merge",
        zero.to_str().unwrap(),
        "-o",
        dir.path().join("m").to_str().unwrap(),
    ]);
    assert!(
        err.contains("sweep.json") && err.contains("symbolic link"),
        "{err}"
    );
    let err = fails(&["--replay", &format!("{}/runs.jsonl:0", zero.display())]);
    assert!(err.contains("sweep.json"), "{err}");
    let big = dir.path().join("big");
    copy_dir(&out, &big);
    let text = fs::read_to_string(big.join("sweep.json")).unwrap();
    fs::write(big.join("sweep.json"), text + &" ".repeat(2 << 20)).unwrap();
    let err = fails(&[
        "merge",
        big.to_str().unwrap(),
        "-o",
        dir.path().join("m2").to_str().unwrap(),
    ]);
    assert!(
        err.contains("sweep.json") && err.contains("larger than"),
        "{err}"
    );
}

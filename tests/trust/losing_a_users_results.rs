//! A user's results are never lost by a command that looks harmless: a sweep that stopped
//! before it finished is not started over without `--force`.

use std::fs;

use crate::common::{self, fails, walk};

#[test]
fn a_killed_sweep_rerun_without_resume_is_refused_and_keeps_its_runs() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("o");
    let scenario = common::root().join("scenarios/default.toml");
    let args = [
        "sweep",
        "--scenario",
        scenario.to_str().unwrap(),
        "--runs",
        "2",
        "--threads",
        "2",
        "-o",
        out.to_str().unwrap(),
    ];
    walk().args(args).assert().success();
    // A finished sweep rerun without flags replaces itself, as it always did.
    walk().args(args).assert().success();
    // As a kill leaves it: the manifest still says running.
    let manifest = out.join(".stationarm/manifest.json");
    let text = fs::read_to_string(&manifest).unwrap();
    assert!(text.contains("\"state\": \"complete\""), "{text}");
    fs::write(
        &manifest,
        text.replace("\"state\": \"complete\"", "\"state\": \"running\""),
    )
    .unwrap();
    let runs = fs::read(out.join("runs.jsonl")).unwrap();
    let err = fails(&args);
    assert!(
        err.contains("stopped before it finished (2 runs on disk)")
            && err.contains("pass --resume to continue it, or --force to start over"),
        "{err}"
    );
    assert_eq!(fs::read(out.join("runs.jsonl")).unwrap(), runs);
    walk().args(args).arg("--force").assert().success();
}

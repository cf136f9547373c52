//! One run per folder: a second run into a held folder fails at once naming the holder and
//! touches nothing; a run killed at any moment leaves a folder the next run recognises and
//! replaces, and its `report.json` is complete or absent.

use std::fs;
use std::time::{Duration, Instant};

use crate::support::{fails, walk};
use stationarm::output::{OutputFolder, RunKind, RunState};

#[test]
fn a_second_walk_into_a_held_folder_fails_at_once_naming_the_holder() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    let mut held = OutputFolder::open(&out, RunKind::Walk, vec!["test".into()], false).unwrap();
    held.declare(vec!["report.json".into()], vec![], vec![], &[])
        .unwrap();
    held.write_atomic("report.json", b"{\"first\": true}")
        .unwrap();
    let started = Instant::now();
    let err = fails(&["--no-render", "-o", out.to_str().unwrap()]);
    assert!(
        err.contains("is in use by another run")
            && err.contains(&format!("pid {}", std::process::id())),
        "{err}"
    );
    assert!(started.elapsed() < Duration::from_secs(20), "it waited");
    assert_eq!(
        fs::read_to_string(out.join("report.json")).unwrap(),
        "{\"first\": true}"
    );
    held.finish(RunState::Complete).unwrap();
    drop(held);
    walk()
        .args(["--no-render", "-o", out.to_str().unwrap()])
        .assert()
        .success();
}

#[test]
fn a_walk_killed_mid_run_leaves_a_folder_the_next_run_replaces() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    let o = out.to_str().unwrap();
    let bin = assert_cmd::cargo::cargo_bin("walk");
    let mut child = std::process::Command::new(&bin)
        .args([
            "--route",
            "s0,s1",
            "--fps",
            "30",
            "--width",
            "64",
            "--height",
            "48",
            "--quality",
            "draft",
            "-o",
            o,
        ])
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::null())
        .spawn()
        .unwrap();
    // Kill it once it has written some frames.
    let deadline = Instant::now() + Duration::from_secs(120);
    while Instant::now() < deadline {
        let frames = fs::read_dir(out.join("frames"))
            .map(|d| d.count())
            .unwrap_or(0);
        if frames > 5 {
            break;
        }
        std::thread::sleep(Duration::from_millis(20));
    }
    child.kill().unwrap();
    child.wait().unwrap();
    // report.json is complete or absent.
    if let Ok(text) = fs::read_to_string(out.join("report.json")) {
        serde_json::from_str::<serde_json::Value>(&text).expect("report.json is complete JSON");
    }
    let manifest: serde_json::Value =
        serde_json::from_str(&fs::read_to_string(out.join(".stationarm/manifest.json")).unwrap())
            .unwrap();
    assert_eq!(
        manifest["state"], "running",
        "the killed run's manifest says it did not finish"
    );
    walk()
        .args([
            "--route",
            "s0,s1",
            "--fps",
            "1",
            "--width",
            "64",
            "--height",
            "48",
            "--quality",
            "draft",
            "-o",
            o,
        ])
        .assert()
        .success()
        .stdout(predicates::str::contains(
            "replacing the outputs of a run that was stopped before it finished",
        ));
    let frames = fs::read_dir(out.join("frames")).unwrap().count();
    let report: serde_json::Value =
        serde_json::from_str(&fs::read_to_string(out.join("report.json")).unwrap()).unwrap();
    assert_eq!(
        report["frames"].as_u64().unwrap() as usize,
        frames,
        "no frame of the killed run left"
    );
}

//! Failures end cleanly: a failing standard output ends with exit code 1 (quietly for a
//! closed pipe), never a panic; MuJoCo's warnings reach the user through our error and no
//! `MUJOCO_LOG.TXT` is written; every error has one form, `Error: ...`.

use std::process::{Command, Stdio};

use crate::support::{self, fails, fails_with_in};

fn bin() -> std::path::PathBuf {
    assert_cmd::cargo::cargo_bin("walk")
}

#[test]
fn stdout_on_a_full_disk_is_an_error_not_a_panic() {
    let full = std::fs::File::options()
        .write(true)
        .open("/dev/full")
        .unwrap();
    let out = Command::new(bin())
        .arg("--list-cameras")
        .stdout(full)
        .output()
        .unwrap();
    let stderr = String::from_utf8(out.stderr).unwrap();
    assert_eq!(out.status.code(), Some(5), "{stderr}");
    assert!(
        stderr.starts_with("Error: cannot write to standard output"),
        "{stderr}"
    );
    assert!(!stderr.contains("panicked"), "{stderr}");
}

#[test]
fn a_closed_pipe_ends_quietly_with_exit_code_1() {
    let mut child = Command::new(bin())
        .arg("--list-cameras")
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    drop(child.stdout.take()); // the reader goes away, as `walk ... | head -0` does
    let out = child.wait_with_output().unwrap();
    let stderr = String::from_utf8(out.stderr).unwrap();
    assert_eq!(out.status.code(), Some(1), "{stderr}");
    assert!(stderr.is_empty(), "a closed pipe is not reported: {stderr}");
}

#[test]
fn argument_errors_have_the_same_form_as_every_other_error() {
    for args in [
        &["--fpss", "3"][..],
        &["--fps"],
        &["sweep", "--runs", "x"],
        &["--quality", "ultra"],
    ] {
        let err = fails(args);
        assert!(!err.starts_with("error:"), "{err}");
    }
}

#[test]
fn a_negative_frame_rate_is_a_range_error_not_an_unexpected_argument() {
    let err = fails(&["--fps", "-1"]);
    assert!(
        err.contains("--fps must be in (0, 1000]") && err.contains("got -1"),
        "{err}"
    );
}

#[test]
fn a_mujoco_warning_is_reported_through_our_error_and_leaves_no_log_file() {
    // The shipped model with servos a billion times too stiff: unstable at the first step.
    let dir = tempfile::tempdir().unwrap();
    let xml = support::shipped_xml().replace("kp=\"40\"", "kp=\"1e9\"");
    assert!(xml.contains("kp=\"1e9\""));
    let model = dir.path().join("unstable.xml");
    std::fs::write(&model, xml).unwrap();
    let err = fails_with_in(
        4,
        Some(dir.path()),
        &[
            "--model",
            model.to_str().unwrap(),
            "--no-render",
            "--route",
            "s0,s1",
            "-o",
            "out",
            "--planning-budget",
            "60",
        ],
    );
    assert!(err.contains("MuJoCo warning"), "{err}");
    assert!(
        !dir.path().join("MUJOCO_LOG.TXT").exists(),
        "MuJoCo wrote its log file into the user's folder"
    );
}

#[test]
fn a_station_perturbed_into_the_arm_is_told_apart_from_a_walk_that_touched_it() {
    // Seed 6 moves s0 by up to 15 mm into the hull under foot A at home: the walk is refused
    // before anything moves, with its own kind (a sweep lists it apart from contacts during a
    // walk) and exit 4.
    let dir = tempfile::tempdir().unwrap();
    let scenario = support::scenario_with(
        dir.path(),
        "[perturb]\nseed = 6\nsocket_position_mm = 15.0\n",
    );
    let err = fails_with_in(
        4,
        None,
        &[
            "--scenario",
            scenario.to_str().unwrap(),
            "--no-render",
            "-o",
            dir.path().join("o").to_str().unwrap(),
        ],
    );
    assert!(
        err.contains(
            "the arm touches the station before anything moves (foot_a_plate and hull_large)"
        ),
        "{err}"
    );
    let cfg = stationarm::config::Scenario::load(&scenario).unwrap().walk;
    let e = stationarm::exec::run_walk(&cfg).unwrap_err();
    assert_eq!(e.kind(), "starts_in_collision");
}

//! A user's results are never lost by a command that looks harmless. A command that is refused
//! changes nothing on disk: every check that can be made without running (camera names, frame
//! sizes against the model's off-screen buffer, every range, the route) comes before the output
//! folder is opened. A sweep that stopped before it finished is not started over without
//! `--force`, and a sweep whose model or route cannot work is refused before it replaces the
//! folder's earlier sweep.

use std::fs;
use std::path::Path;

use crate::support::folders::{earlier_walk, manifest, plant, snapshot, write_manifest};
use crate::support::{self, fails, walk};

/// `walk ARGS -o out` fails naming `needle`, and `out` is as it was, byte for byte.
fn refused_before_the_folder_is_touched(out: &Path, args: &[&str], needle: &str) {
    let before = snapshot(out);
    let mut all = args.to_vec();
    all.extend(["-o", out.to_str().unwrap()]);
    let e = fails(&all);
    assert!(e.contains(needle), "{args:?}: {e}");
    assert_eq!(snapshot(out), before, "{args:?} changed the folder: {e}");
}

#[test]
fn a_typo_in_the_camera_leaves_the_earlier_walk_untouched() {
    let tmp = tempfile::tempdir().unwrap();
    earlier_walk(tmp.path());
    refused_before_the_folder_is_touched(tmp.path(), &["--camera", "sdie"], "sdie");
}

#[test]
fn a_width_beyond_the_models_offscreen_buffer_leaves_the_earlier_walk_untouched() {
    let tmp = tempfile::tempdir().unwrap();
    earlier_walk(tmp.path());
    refused_before_the_folder_is_touched(tmp.path(), &["--width", "4000"], "4000");
    refused_before_the_folder_is_touched(tmp.path(), &["--height", "2000"], "2000");
}

#[test]
fn every_refused_command_leaves_the_earlier_walk_untouched() {
    let tmp = tempfile::tempdir().unwrap();
    earlier_walk(tmp.path());
    for (args, needle) in [
        (&["--fps", "-1"][..], "--fps"),
        (&["--route", "s0,nowhere"], "nowhere"),
        (&["--start", "nowhere"], "nowhere"),
        (&["--scenario", "no_such.toml"], "no_such.toml"),
        (&["--model", "no_such.xml"], "no_such.xml"),
        (&["--max-frames", "1"], "frames"),
    ] {
        refused_before_the_folder_is_touched(tmp.path(), args, needle);
    }
}

#[test]
fn a_killed_sweep_rerun_without_resume_is_refused_and_keeps_its_runs() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("o");
    let scenario = support::root().join("scenarios/default.toml");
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
    let before = snapshot(&out);
    let err = fails(&args);
    assert!(
        err.contains("stopped before it finished (2 runs on disk)")
            && err.contains("pass --resume to continue it, or --force to start over"),
        "{err}"
    );
    assert_eq!(
        snapshot(&out),
        before,
        "the refused sweep changed its folder"
    );
    walk().args(args).arg("--force").assert().success();
}

#[test]
fn with_force_a_users_numbered_frames_are_not_overwritten() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("renders");
    plant(&out, "frames/frame_000000.png", "my own frame");
    let before = snapshot(&out);
    let o = out.to_str().unwrap();
    let e = fails(&["--force", "--width", "64", "--height", "48", "-o", o]);
    assert!(e.contains("holds `frames/frame_000000.png`"), "{e}");
    assert_eq!(snapshot(&out), before, "{e}");
    // Beside an earlier walk that rendered nothing, the frames are still the user's.
    plant(&out, "report.json", "earlier");
    write_manifest(&out, &manifest(&["report.json"], "elsewhere", &[]));
    let before = snapshot(&out);
    let e = fails(&["--force", "--width", "64", "--height", "48", "-o", o]);
    assert!(e.contains("holds `frames/frame_000000.png`"), "{e}");
    assert_eq!(snapshot(&out), before, "{e}");
}

#[test]
fn a_clash_refused_with_force_leaves_no_bookkeeping_behind() {
    let tmp = tempfile::tempdir().unwrap();
    let papers = tmp.path().join("papers");
    plant(&papers, "report.json", "my own report");
    let before = snapshot(&papers);
    let e = fails(&["--no-render", "--force", "-o", papers.to_str().unwrap()]);
    assert!(e.contains("holds `report.json`"), "{e}");
    assert_eq!(snapshot(&papers), before, "no .stationarm left: {e}");
}

#[test]
fn a_refused_run_leaves_the_locks_record_of_the_last_holder() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("out");
    earlier_walk(&out);
    std::fs::write(
        out.join(".stationarm/lock"),
        r#"{"pid":4242,"started":"2026-01-01T00:00:00Z"}"#,
    )
    .unwrap();
    plant(&out, "telemetry.csv", "the user's own, not listed");
    write_manifest(
        &out,
        &manifest(&["report.json"], "frames", &["frames", "plots"]),
    );
    let before = snapshot(&out);
    let e = fails(&["--no-render", "--force", "-o", out.to_str().unwrap()]);
    assert!(e.contains("holds `telemetry.csv`"), "{e}");
    assert_eq!(snapshot(&out), before, "{e}");
}

/// A scenario of its own on the shipped model with `from` replaced by `to`.
fn broken_model_scenario(dir: &Path, from: &str, to: &str) -> std::path::PathBuf {
    let xml = support::shipped_xml();
    assert!(xml.contains(from), "the shipped model has no `{from}`");
    fs::write(dir.join("arm.xml"), xml.replace(from, to)).unwrap();
    let scenario = dir.join("broken.toml");
    fs::write(&scenario, "model = \"arm.xml\"\n").unwrap();
    scenario
}

#[test]
fn a_sweep_of_a_model_that_cannot_work_leaves_the_finished_sweep_in_its_folder() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("o");
    let sweep = |scenario: &Path, extra: &[&str]| {
        let mut args = vec!["sweep", "--scenario", scenario.to_str().unwrap()];
        args.extend(["--runs", "2", "--threads", "2", "-o", out.to_str().unwrap()]);
        args.extend(extra);
        args.iter().map(|a| a.to_string()).collect::<Vec<_>>()
    };
    let shipped = support::root().join("scenarios/default.toml");
    walk().args(sweep(&shipped, &[])).assert().success();
    let before = snapshot(&out);
    let geared = broken_model_scenario(
        dir.path(),
        r#"<position kp="40" kv="2.5" inheritrange="1"/>"#,
        r#"<position kp="40" kv="2.5" inheritrange="1" gear="2"/>"#,
    );
    let args = sweep(&geared, &[]);
    let err = fails(&args.iter().map(String::as_str).collect::<Vec<_>>());
    assert!(err.contains("actuator `shoulder_roll` can hold"), "{err}");
    assert_eq!(
        snapshot(&out),
        before,
        "the refused sweep replaced the finished one"
    );
    let unknown = dir.path().join("unknown.toml");
    let model = support::model_path();
    let text = format!(
        "model = {:?}\n[start]\nsocket = \"nowhere\"\n",
        model.display().to_string()
    );
    fs::write(&unknown, text).unwrap();
    let args = sweep(&unknown, &[]);
    let err = fails(&args.iter().map(String::as_str).collect::<Vec<_>>());
    assert!(err.contains("nowhere"), "{err}");
    assert_eq!(
        snapshot(&out),
        before,
        "the refused sweep replaced the finished one"
    );
}

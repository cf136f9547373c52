//! The `walk` binary as a user runs it: a failure gets one line `Error: ...` and its class's
//! exit code (1 for bad input), no panic and no backtrace; `--no-render` runs the default walk; `--help`, `--list-cameras`,
//! the one-line summary off a terminal; `--video` through a stand-in ffmpeg.

use std::path::Path;

use crate::support::{self, fails, fails_with, walk};
use predicates::prelude::*;

#[test]
fn missing_model_file() {
    let dir = tempfile::tempdir().unwrap();
    let err = fails(&[
        "--model",
        "no/such/model.xml",
        "-o",
        dir.path().join("o").to_str().unwrap(),
    ]);
    assert!(
        err.contains("no/such/model.xml") && err.contains("does not exist"),
        "{err}"
    );
}

#[test]
fn malformed_model_file() {
    let dir = tempfile::tempdir().unwrap();
    let bad = dir.path().join("bad.xml");
    std::fs::write(&bad, "<mujoco><worldbody><body></mujoco>").unwrap();
    let err = fails(&[
        "--model",
        bad.to_str().unwrap(),
        "-o",
        dir.path().join("o").to_str().unwrap(),
    ]);
    assert!(
        err.contains("could not load model") && err.contains("bad.xml"),
        "{err}"
    );
}

#[test]
fn model_without_the_arm() {
    let dir = tempfile::tempdir().unwrap();
    let bare = dir.path().join("bare.xml");
    std::fs::write(
        &bare,
        "<mujoco><worldbody><geom size='1'/></worldbody></mujoco>",
    )
    .unwrap();
    let err = fails(&[
        "--model",
        bare.to_str().unwrap(),
        "-o",
        dir.path().join("o").to_str().unwrap(),
    ]);
    assert!(
        err.contains("model has no keyframe named `home`")
            || err.contains("model has no body named `foot_a`"),
        "{err}"
    );
}

#[test]
fn a_mistyped_option_or_command_is_one_line_with_clap_s_suggestion() {
    let err = fails(&["--noo-render"]);
    assert!(
        err.contains("unexpected argument '--noo-render'")
            && err.contains("a similar argument exists: '--no-render'"),
        "{err}"
    );
    let err = fails(&["sweap"]);
    assert!(
        err.contains("a similar subcommand exists: 'sweep'"),
        "{err}"
    );
}

#[test]
fn unknown_camera() {
    let dir = tempfile::tempdir().unwrap();
    let err = fails(&[
        "--camera",
        "nope",
        "-o",
        dir.path().join("o").to_str().unwrap(),
        "--route",
        "s0,s1",
    ]);
    assert!(
        err.contains("unknown camera `nope`") && err.contains("overview") && err.contains("follow"),
        "{err}"
    );
}

#[test]
fn unknown_socket() {
    let dir = tempfile::tempdir().unwrap();
    let err = fails(&[
        "--route",
        "s0,s9",
        "--no-render",
        "-o",
        dir.path().join("o").to_str().unwrap(),
    ]);
    assert!(
        err.contains("unknown socket `s9`") && err.contains("s0, s1"),
        "{err}"
    );
}

#[test]
fn zero_frame_rate() {
    let err = fails(&["--fps", "0"]);
    assert!(err.contains("--fps must be in (0, 1000]"), "{err}");
}

#[test]
fn not_a_number() {
    let err = fails(&["--fps", "fast"]);
    assert!(
        err.contains("--fps") && err.starts_with("Error: invalid value"),
        "{err}"
    );
}

#[test]
fn output_folder_cannot_be_written() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("a_file");
    std::fs::write(&file, "not a folder").unwrap();
    let err = fails_with(
        5,
        &["--no-render", "-o", file.join("walk").to_str().unwrap()],
    );
    assert!(
        err.contains("cannot write output") && err.contains("a_file"),
        "{err}"
    );
}

#[test]
fn frame_size_beyond_the_offscreen_buffer() {
    let dir = tempfile::tempdir().unwrap();
    let err = fails(&[
        "--width",
        "5000",
        "--route",
        "s0,s1",
        "-o",
        dir.path().join("o").to_str().unwrap(),
    ]);
    assert!(err.contains("frame size 5000x480"), "{err}");
}

#[test]
fn no_render_walk_prints_the_landing_table() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("o");
    walk()
        .args(["--no-render", "-o", out.to_str().unwrap()])
        .assert()
        .success()
        .stdout(predicate::str::contains("s0 -> s1").and(predicate::str::contains("s1 -> s2")))
        .stdout(predicate::str::contains("report:"));
    assert!(out.join("report.json").is_file() && out.join("telemetry.csv").is_file());
    assert!(!out.join("frames").exists());
}

#[test]
fn help_describes_the_options() {
    walk().arg("--help").assert().success().stdout(
        predicate::str::contains("--no-render")
            .and(predicate::str::contains("--camera"))
            .and(predicate::str::contains("--replay"))
            .and(predicate::str::contains(
                "2 planning refused; 3 a step did not dock",
            )),
    );
}

#[test]
fn list_cameras_includes_the_virtual_cameras() {
    walk().arg("--list-cameras").assert().success().stdout(
        predicate::str::contains("overview")
            .and(predicate::str::contains("follow"))
            .and(predicate::str::contains("route"))
            .and(predicate::str::contains("auto")),
    );
}

#[test]
fn not_a_terminal_gets_one_summary_line() {
    let dir = tempfile::tempdir().unwrap();
    let out = walk()
        .args(["--no-render", "-o", dir.path().join("o").to_str().unwrap()])
        .output()
        .unwrap();
    let stderr = String::from_utf8(out.stderr).unwrap();
    assert!(out.status.success());
    assert_eq!(stderr.lines().count(), 1, "{stderr}");
    assert!(stderr.starts_with("walked 2 steps"), "{stderr}");
}

#[test]
fn video_pipes_raw_frames_to_ffmpeg() {
    let dir = tempfile::tempdir().unwrap();
    let fake = support::children::fake_ffmpeg(dir.path());
    let out = dir.path().join("out");
    walk()
        .env("FFMPEG", &fake)
        .args([
            "--route",
            "s0,s1",
            "--fps",
            "2",
            "--width",
            "64",
            "--height",
            "48",
            "--quality",
            "draft",
        ])
        .args(["--video", "--no-plots", "-o", out.to_str().unwrap()])
        .assert()
        .success()
        .stdout(predicate::str::contains("video:"));
    let report: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("report.json")).unwrap()).unwrap();
    let frames = report["frames"].as_u64().unwrap();
    let video = std::fs::metadata(out.join("walk.mp4")).unwrap().len();
    assert_eq!(
        video,
        frames * 64 * 48 * 3,
        "every frame piped once, raw RGB"
    );
    assert!(!out.join("plots").exists());
}

/// `walk --no-render -o DIR/out` on the shipped model with scenario `body` (written in `dir`),
/// which must fail with `code`: its one error line.
fn fails_on_scenario(code: i32, dir: &Path, body: &str) -> String {
    let scenario = support::scenario_with(dir, body);
    let out = dir.join("out");
    let (scenario, out) = (scenario.to_str().unwrap(), out.to_str().unwrap());
    fails_with(code, &["--scenario", scenario, "--no-render", "-o", out])
}

#[test]
fn a_landing_outside_the_capture_tolerance_exits_with_the_docking_code() {
    let dir = tempfile::tempdir().unwrap();
    let err = fails_on_scenario(
        3,
        dir.path(),
        "[capture]\nposition_mm = 0.000001\nretries = 0\n",
    );
    assert!(err.contains("outside the capture tolerance"), "{err}");
}

#[test]
fn no_route_is_reported_before_motion() {
    let walled = "sockets = [\"s0\", \"s3\", \"s4\"]\n[goal]\nsocket = \"s4\"\n";
    let dir = tempfile::tempdir().unwrap();
    let err = fails_on_scenario(2, dir.path(), walled);
    assert!(
        err.contains("no route from s0 to s4") && err.contains("reachable from s0: s0, s3"),
        "{err}"
    );
    let out = dir.path().join("out");
    assert!(!out.exists(), "nothing is written when no route exists");
}

#[test]
fn bad_scenario_names_file_key_and_line() {
    let dir = tempfile::tempdir().unwrap();
    let bad = dir.path().join("bad.toml");
    std::fs::write(&bad, "[output]\nfps = \"fast\"\n").unwrap();
    let err = fails(&["--scenario", bad.to_str().unwrap()]);
    assert!(err.contains("bad.toml, line 2, key `output.fps`"), "{err}");
}

/// `walk FLAG --route s0,s1` into `out`, without frames, plots or page.
fn walk_s0_s1(flag: &str, out: &Path) -> std::process::Output {
    support::walk()
        .args([
            flag,
            "--route",
            "s0,s1",
            "--no-render",
            "--no-plots",
            "--no-page",
        ])
        .args(["-o", out.to_str().unwrap()])
        .output()
        .unwrap()
}

#[test]
fn quiet_writes_only_errors() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    let run = walk_s0_s1("-q", &out);
    assert!(run.status.success(), "{run:?}");
    assert!(run.stdout.is_empty() && run.stderr.is_empty(), "{run:?}");
    assert!(out.join("report.json").is_file());
    // An error is still written, on its one line.
    let err = fails(&["-q", "--route", "s0,s9", "--no-render"]);
    assert!(err.contains("unknown socket `s9`"), "{err}");
}

#[test]
fn verbose_writes_each_phase_as_it_begins_and_each_step_s_details() {
    let dir = tempfile::tempdir().unwrap();
    let run = walk_s0_s1("-v", &dir.path().join("out"));
    assert!(run.status.success(), "{run:?}");
    let err = String::from_utf8_lossy(&run.stderr);
    let phases: Vec<&str> = err.lines().filter(|l| l.starts_with("t = ")).collect();
    for phase in [
        "step 1  transfer",
        "step 1  approach",
        "step 1  settle",
        "step 1  hold",
    ] {
        assert!(
            phases.iter().any(|l| l.ends_with(phase)),
            "no `{phase}` in {err}"
        );
    }
    let times: Vec<f64> = phases
        .iter()
        .map(|l| {
            l[4..]
                .trim_start()
                .split(' ')
                .next()
                .unwrap()
                .parse()
                .unwrap()
        })
        .collect();
    assert!(times.windows(2).all(|w| w[1] >= w[0]), "{err}");
    assert!(err.contains("step 1 s0 -> s1: via "), "{err}");
    // Standard output is what it is without -v.
    let plain = walk_s0_s1("--force", &dir.path().join("plain"));
    let lines = |o: &[u8]| String::from_utf8_lossy(o).lines().count();
    assert_eq!(lines(&run.stdout), lines(&plain.stdout));
    let both = fails(&["-q", "-v"]);
    assert!(both.contains("cannot be used with"), "{both}");
}

#[test]
fn verbose_sweeps_write_a_line_per_run() {
    let dir = tempfile::tempdir().unwrap();
    let run = support::walk()
        .args(["sweep", "--runs", "2", "-v", "-o"])
        .arg(dir.path().join("sweep"))
        .output()
        .unwrap();
    assert!(run.status.success(), "{run:?}");
    let err = String::from_utf8_lossy(&run.stderr);
    for k in 0..2 {
        assert!(
            err.contains(&format!("run {k} (seed ")),
            "no line of run {k}: {err}"
        );
    }
}

#[test]
fn completions_are_printed_for_each_shell() {
    for shell in ["bash", "elvish", "fish", "powershell", "zsh"] {
        let run = support::walk()
            .args(["completions", shell])
            .output()
            .unwrap();
        assert!(run.status.success(), "{shell}: {run:?}");
        let script = String::from_utf8(run.stdout).unwrap();
        // The script knows the subcommands and the options.
        assert!(
            script.contains("sweep") && script.contains("no-render"),
            "{shell}: {script}"
        );
    }
    let err = fails(&["completions", "nushell"]);
    assert!(err.contains("invalid value 'nushell'"), "{err}");
}

#[test]
fn json_puts_the_report_and_the_summary_on_stdout_and_nothing_else() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("walk");
    let run = walk_s0_s1("--json", &out);
    assert!(run.status.success(), "{run:?}");
    let printed: stationarm::output::WalkReport = serde_json::from_slice(&run.stdout).unwrap();
    let written: stationarm::output::WalkReport =
        serde_json::from_str(&std::fs::read_to_string(out.join("report.json")).unwrap()).unwrap();
    assert_eq!(printed.route, ["s0", "s1"]);
    assert_eq!(printed.steps, written.steps);
    let out = dir.path().join("sweep");
    let run = support::walk()
        .args([
            "sweep",
            "--json",
            "--runs",
            "2",
            "-o",
            out.to_str().unwrap(),
        ])
        .output()
        .unwrap();
    assert!(run.status.success(), "{run:?}");
    let printed: serde_json::Value = serde_json::from_slice(&run.stdout).unwrap();
    let written: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert_eq!(printed, written);
    assert_eq!(printed["runs"], 2);
}

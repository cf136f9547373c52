//! The `walk` binary as a user runs it: bad input gets a one-line error naming the problem,
//! exit code 1, no panic and no backtrace; `--no-render` runs the default walk.

mod common;

use assert_cmd::Command;
use predicates::prelude::*;

fn walk() -> Command {
    Command::cargo_bin("walk").unwrap()
}

/// Runs `walk` with `args` and checks the failure shape; returns stderr.
fn fails(args: &[&str]) -> String {
    let out = walk()
        .args(args)
        .env("RUST_BACKTRACE", "1")
        .output()
        .unwrap();
    let stderr = String::from_utf8(out.stderr).unwrap();
    assert_eq!(out.status.code(), Some(1), "args {args:?}: stderr {stderr}");
    assert_eq!(
        stderr.trim_end().lines().count(),
        1,
        "not one line: {stderr}"
    );
    assert!(
        !stderr.contains("panicked") && !stderr.contains("backtrace"),
        "{stderr}"
    );
    stderr
}

#[test]
fn missing_model_file() {
    let dir = tempfile::tempdir().unwrap();
    let err = fails(&[
        "--model",
        "no/such/model.xml",
        "-o",
        dir.path().to_str().unwrap(),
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
        err.contains("model has no joint named `shoulder_roll`"),
        "{err}"
    );
}

#[test]
fn unknown_camera() {
    let dir = tempfile::tempdir().unwrap();
    let err = fails(&["--camera", "nope", "-o", dir.path().to_str().unwrap()]);
    assert!(
        err.contains("unknown camera `nope`") && err.contains("overview"),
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
        dir.path().to_str().unwrap(),
    ]);
    assert!(
        err.contains("unknown socket `s9`") && err.contains("s0, s1"),
        "{err}"
    );
}

#[test]
fn zero_frame_rate() {
    let dir = tempfile::tempdir().unwrap();
    let err = fails(&["--fps", "0", "-o", dir.path().to_str().unwrap()]);
    assert!(err.contains("frame rate must be a positive"), "{err}");
}

#[test]
fn not_a_number() {
    let err = fails(&["--fps", "fast"]);
    assert!(err.contains("--fps"), "{err}");
}

#[test]
fn output_folder_cannot_be_written() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("a_file");
    std::fs::write(&file, "not a folder").unwrap();
    let out = file.join("walk");
    let err = fails(&["--no-render", "-o", out.to_str().unwrap()]);
    assert!(
        err.contains("cannot write output") && err.contains("a_file"),
        "{err}"
    );
}

#[test]
fn frame_size_beyond_the_offscreen_buffer() {
    let dir = tempfile::tempdir().unwrap();
    let err = fails(&["--width", "5000", "-o", dir.path().to_str().unwrap()]);
    assert!(err.contains("frame size 5000x480"), "{err}");
}

#[test]
fn no_render_walk_prints_the_landing_table() {
    let dir = tempfile::tempdir().unwrap();
    walk()
        .args(["--no-render", "-o", dir.path().to_str().unwrap()])
        .assert()
        .success()
        .stdout(predicate::str::contains("s0 -> s1").and(predicate::str::contains("s1 -> s2")))
        .stdout(predicate::str::contains("report:"));
    assert!(dir.path().join("report.json").is_file());
    assert!(dir.path().join("telemetry.csv").is_file());
    assert!(!dir.path().join("frames").exists());
}

#[test]
fn help_describes_the_options() {
    walk()
        .arg("--help")
        .assert()
        .success()
        .stdout(predicate::str::contains("--no-render").and(predicate::str::contains("--camera")));
}

#[test]
fn bad_scenario_names_file_key_and_line() {
    let dir = tempfile::tempdir().unwrap();
    let bad = dir.path().join("bad.toml");
    std::fs::write(&bad, "[output]\nfps = \"fast\"\n").unwrap();
    let err = fails(&["--scenario", bad.to_str().unwrap()]);
    assert!(err.contains("bad.toml, line 2, key `output.fps`"), "{err}");
}

#[test]
fn no_route_is_reported_before_motion() {
    let dir = tempfile::tempdir().unwrap();
    let scenario = dir.path().join("walled.toml");
    let model = common::model_path();
    std::fs::write(
        &scenario,
        format!(
            "model = {:?}\nsockets = [\"s0\", \"s3\", \"s4\"]\n[goal]\nsocket = \"s4\"\n",
            model.display().to_string()
        ),
    )
    .unwrap();
    let out = dir.path().join("out");
    let err = fails(&[
        "--scenario",
        scenario.to_str().unwrap(),
        "--no-render",
        "-o",
        out.to_str().unwrap(),
    ]);
    assert!(
        err.contains("no route from s0 to s4") && err.contains("reachable from s0: s0, s3"),
        "{err}"
    );
    assert!(!out.exists(), "nothing is written when no route exists");
}

#[test]
fn output_folder_with_foreign_files_needs_force() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    std::fs::create_dir_all(&out).unwrap();
    std::fs::write(out.join("notes.txt"), "mine").unwrap();
    let err = fails(&["--no-render", "-o", out.to_str().unwrap()]);
    assert!(
        err.contains("holds `notes.txt`") && err.contains("--force"),
        "{err}"
    );
    assert!(
        out.join("notes.txt").exists(),
        "the user's file is untouched"
    );
    walk()
        .args(["--no-render", "--force", "-o", out.to_str().unwrap()])
        .assert()
        .success();
    assert!(!out.join("notes.txt").exists() && out.join("report.json").exists());
}

#[test]
fn an_earlier_run_is_replaced_cleanly() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    std::fs::create_dir_all(out.join("frames")).unwrap();
    // Leftovers of a longer earlier run.
    std::fs::write(out.join("frames/frame_009999.png"), "old").unwrap();
    std::fs::write(out.join("report.json"), "{}").unwrap();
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
            "-o",
            out.to_str().unwrap(),
        ])
        .assert()
        .success();
    assert!(
        !out.join("frames/frame_009999.png").exists(),
        "stale frame left behind"
    );
    assert!(out.join("frames/frame_000000.png").exists());
    let report = std::fs::read_to_string(out.join("report.json")).unwrap();
    assert!(report.contains("\"steps\""));
}

#[test]
fn video_pipes_raw_frames_to_ffmpeg() {
    use std::os::unix::fs::PermissionsExt;
    let dir = tempfile::tempdir().unwrap();
    // A stand-in ffmpeg: stores what it is fed in the output file (its last argument).
    let fake = dir.path().join("ffmpeg");
    std::fs::write(
        &fake,
        "#!/bin/sh\nfor a; do last=\"$a\"; done\ncat > \"$last\"\n",
    )
    .unwrap();
    std::fs::set_permissions(&fake, std::fs::Permissions::from_mode(0o755)).unwrap();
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

#[test]
fn video_without_ffmpeg_is_a_note_not_an_error() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    walk()
        .env("FFMPEG", dir.path().join("missing"))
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
        .args(["--video", "-o", out.to_str().unwrap()])
        .assert()
        .success()
        .stdout(
            predicate::str::contains("note: no ffmpeg found")
                .and(predicate::str::contains("walk.apng")),
        );
    assert!(std::fs::metadata(out.join("walk.apng")).unwrap().len() > 0);
}

#[test]
fn list_cameras_includes_the_follow_camera() {
    walk()
        .arg("--list-cameras")
        .assert()
        .success()
        .stdout(predicate::str::contains("overview").and(predicate::str::contains("follow")));
}

#[test]
fn not_a_terminal_gets_one_summary_line() {
    let dir = tempfile::tempdir().unwrap();
    let out = walk()
        .args(["--no-render", "-o", dir.path().to_str().unwrap()])
        .output()
        .unwrap();
    let stderr = String::from_utf8(out.stderr).unwrap();
    assert!(out.status.success());
    assert_eq!(stderr.lines().count(), 1, "{stderr}");
    assert!(stderr.starts_with("walked 2 steps"), "{stderr}");
}

#[test]
fn sweep_shards_from_slurm_and_merge() {
    let dir = tempfile::tempdir().unwrap();
    let mut shards = Vec::new();
    for i in 0..2 {
        let out = dir.path().join(format!("shard{i}"));
        walk()
            .args([
                "sweep",
                "--runs",
                "4",
                "--seed",
                "9",
                "--threads",
                "1",
                "-o",
                out.to_str().unwrap(),
            ])
            .env("SLURM_ARRAY_TASK_ID", i.to_string())
            .env("SLURM_ARRAY_TASK_COUNT", "2")
            .assert()
            .success()
            .stdout(predicate::str::contains(format!("shard {i}/2: 2 runs")));
        shards.push(out);
    }
    let merged = dir.path().join("merged");
    walk()
        .arg("merge")
        .args(shards.iter().map(|p| p.to_str().unwrap()))
        .args(["-o", merged.to_str().unwrap()])
        .assert()
        .success()
        .stdout(predicate::str::contains("4 runs: success rate 1.000"));
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(merged.join("summary.json")).unwrap())
            .unwrap();
    assert_eq!(summary["runs"].as_u64(), Some(4));
    assert_eq!(
        std::fs::read_to_string(merged.join("runs.jsonl"))
            .unwrap()
            .lines()
            .count(),
        4
    );
}

#[test]
fn sweep_bad_shard() {
    let err = fails(&["sweep", "--runs", "4", "--shard", "4/4"]);
    assert!(err.contains("shard 4/4"), "{err}");
}

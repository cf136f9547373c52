//! `--video` with ffmpeg at hand writes `walk.mp4`: H.264, yuv420p, one video frame per PNG
//! frame, at the frames' size — decoded by `ffprobe` to check (`cargo xtask test` provisions
//! Debian's ffmpeg); without an ffmpeg it writes `walk.apng`, an animated PNG, and says so.

use std::path::Path;
use std::process::Command;

use stationarm::config::{FrameSettings, Goal, WalkConfig};
use stationarm::exec::run_walk;
use stationarm::media::{find_ffmpeg, Quality};

use crate::support;

/// `ffprobe`'s view of the first video stream: frames decoded, width, height, codec, pixels.
fn probe(ffprobe: &Path, path: &Path) -> (usize, u32, u32, String, String) {
    let out = Command::new(ffprobe)
        .args([
            "-v",
            "error",
            "-select_streams",
            "v:0",
            "-count_frames",
            "-show_entries",
            "stream=nb_read_frames,width,height,codec_name,pix_fmt",
            "-of",
            "default=noprint_wrappers=1",
        ])
        .arg(path)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = String::from_utf8(out.stdout).unwrap();
    let field = |k: &str| {
        text.lines()
            .find_map(|l| l.strip_prefix(&format!("{k}=")))
            .unwrap_or_else(|| panic!("ffprobe gave no {k}: {text}"))
            .to_string()
    };
    (
        field("nb_read_frames").parse().unwrap(),
        field("width").parse().unwrap(),
        field("height").parse().unwrap(),
        field("codec_name"),
        field("pix_fmt"),
    )
}

#[test]
fn video_is_an_h264_mp4_with_one_frame_per_png_frame() {
    let (Some(_), Some(ffprobe)) = (find_ffmpeg(), support::on_path("ffprobe")) else {
        return support::prerequisite_missing(
            "no ffmpeg or no ffprobe on PATH (`cargo xtask provision` installs Debian's ffmpeg)",
        );
    };
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("run");
    let mut cfg = WalkConfig::new(support::model_path());
    cfg.goal = Goal::Route(vec!["s1".into()]);
    cfg.output.dir = Some(out.clone());
    cfg.output.video = true;
    cfg.output.plots = false;
    cfg.output.frames = Some(FrameSettings {
        fps: 4.0,
        width: 96,
        height: 72,
        quality: Some(Quality::Draft),
        ..FrameSettings::default()
    });
    let report = run_walk(&cfg).unwrap();
    assert_eq!(report.video.as_deref(), Some("walk.mp4"));
    assert_eq!(report.animation, None);
    let pngs = std::fs::read_dir(out.join("frames")).unwrap().count();
    assert_eq!(pngs, report.frames);
    let (frames, width, height, codec, pixels) = probe(&ffprobe, &out.join("walk.mp4"));
    assert_eq!(frames, report.frames, "video frames against PNG frames");
    assert_eq!((width, height), (96, 72));
    assert_eq!((codec.as_str(), pixels.as_str()), ("h264", "yuv420p"));
}

#[test]
fn video_without_ffmpeg_falls_back_to_an_animated_png() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("run");
    // `$FFMPEG` naming no file: no ffmpeg, whatever PATH holds (the child's environment only).
    support::walk()
        .env("FFMPEG", dir.path().join("no-ffmpeg"))
        .args([
            "--route", "s0,s1", "--fps", "4", "--width", "96", "--height", "72",
        ])
        .args(["--quality", "draft", "--render-contexts", "1", "--video"])
        .args(["--no-plots", "--no-page", "-o"])
        .arg(&out)
        .assert()
        .success();
    let text = std::fs::read_to_string(out.join("report.json")).unwrap();
    let report: serde_json::Value = serde_json::from_str(&text).unwrap();
    assert_eq!(report["video"], serde_json::Value::Null);
    assert_eq!(report["animation"], "walk.apng");
    let notes = report["notes"].as_array().unwrap();
    assert!(
        notes
            .iter()
            .any(|n| n.as_str().is_some_and(|n| n.contains("no ffmpeg found"))),
        "{notes:?}"
    );
    let bytes = std::fs::read(out.join("walk.apng")).unwrap();
    assert!(bytes.len() > 1000);
    assert!(
        bytes.windows(4).any(|w| w == b"acTL"),
        "walk.apng has no animation chunk"
    );
}

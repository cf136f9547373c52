//! The frames pipeline writes exactly the expected frames, in order, identical pixel for pixel
//! to one-at-a-time writing of the same walk; plots and the video fallback are written.

mod common;

use std::path::Path;

use stationarm::frames::WriteMode;
use stationarm::render::{Quality, RenderSettings};
use stationarm::walk::{run_walk, Goal, WalkConfig};

fn decode(path: &Path) -> Vec<u8> {
    stationarm::render::read_png(path).unwrap().2
}

fn walk(out: &Path, mode: WriteMode, video: bool) -> stationarm::walk::WalkReport {
    let mut cfg = WalkConfig::new(common::model_path());
    cfg.goal = Goal::Route(vec!["s1".into()]);
    cfg.out_dir = Some(out.to_path_buf());
    let settings = RenderSettings {
        width: 96,
        height: 72,
        camera: "follow".into(),
        compression: png::Compression::Fast,
        quality: Some(Quality::Draft),
    };
    cfg.render = Some((settings, 4.0));
    cfg.write_mode = mode;
    cfg.video = video;
    run_walk(&cfg).unwrap()
}

#[test]
fn pipelined_frames_equal_one_at_a_time_frames() {
    let dir = tempfile::tempdir().unwrap();
    let (a, b) = (dir.path().join("pipelined"), dir.path().join("sequential"));
    let ra = walk(
        &a,
        WriteMode::Pipelined {
            workers: 3,
            queue: 2,
        },
        false,
    );
    let rb = walk(&b, WriteMode::Sequential, false);
    let expected = (ra.sim_time_s * 4.0 + 1e-9).floor() as usize + 1;
    assert_eq!(
        ra.frames, expected,
        "one frame per 1/4 s of simulated time, t = 0 included"
    );
    assert_eq!(rb.frames, expected);
    let mut names: Vec<String> = std::fs::read_dir(a.join("frames"))
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .collect();
    names.sort();
    let wanted: Vec<String> = (0..expected).map(stationarm::frames::frame_name).collect();
    assert_eq!(
        names, wanted,
        "exactly the expected frames, numbered in order"
    );
    for name in &names {
        assert_eq!(
            decode(&a.join("frames").join(name)),
            decode(&b.join("frames").join(name)),
            "{name} differs"
        );
    }
    // Plots are written with the run.
    for plot in [
        "plots/step_01_joints.svg",
        "plots/step_01_joints.png",
        "plots/landing.svg",
        "plots/landing.png",
    ] {
        let len = std::fs::metadata(a.join(plot))
            .map(|m| m.len())
            .unwrap_or(0);
        assert!(len > 1000, "{plot} missing or empty ({len} bytes)");
        assert!(
            ra.plots.iter().any(|p| p == plot),
            "{plot} not in the report"
        );
    }
}

#[test]
fn video_without_ffmpeg_falls_back_to_an_animated_png() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("run");
    // Point the search at nothing: $FFMPEG names a missing file.
    std::env::set_var("FFMPEG", dir.path().join("no-ffmpeg"));
    let report = walk(&out, WriteMode::default(), true);
    std::env::remove_var("FFMPEG");
    assert_eq!(report.video, None);
    assert_eq!(report.animation.as_deref(), Some("walk.apng"));
    assert!(
        report.notes.iter().any(|n| n.contains("no ffmpeg found")),
        "{:?}",
        report.notes
    );
    let bytes = std::fs::read(out.join("walk.apng")).unwrap();
    assert!(bytes.len() > 1000);
    // An APNG: a PNG with an animation control chunk.
    assert!(
        bytes.windows(4).any(|w| w == b"acTL"),
        "walk.apng has no animation chunk"
    );
}

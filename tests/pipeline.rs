//! The frames pipeline: rendering in two GL contexts on their own threads writes exactly the
//! frames one context writes, pixel for pixel, numbered in order; frames of an unchanged scene
//! are written without rendering again and equal the rendered ones; plots are written; without
//! an ffmpeg the video falls back to an animated PNG.

mod common;

use std::path::Path;

use stationarm::config::{FrameSettings, Goal, WalkConfig};
use stationarm::exec::run_walk;
use stationarm::media::{frame_name, read_png, Quality};
use stationarm::output::WalkReport;

fn walk(out: &Path, contexts: usize, video: bool) -> WalkReport {
    let mut cfg = WalkConfig::new(common::model_path());
    cfg.goal = Goal::Route(vec!["s1".into()]);
    cfg.output.dir = Some(out.to_path_buf());
    cfg.output.frames = Some(FrameSettings {
        fps: 4.0,
        width: 96,
        height: 72,
        camera: "follow".into(),
        quality: Some(Quality::Draft),
        contexts,
        ..FrameSettings::default()
    });
    cfg.output.video = video;
    run_walk(&cfg).unwrap()
}

#[test]
fn two_contexts_write_the_frames_of_one_pixel_for_pixel() {
    let dir = tempfile::tempdir().unwrap();
    let (a, b) = (dir.path().join("two"), dir.path().join("one"));
    let ra = walk(&a, 2, false);
    let rb = walk(&b, 1, false);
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
    let wanted: Vec<String> = (0..expected).map(frame_name).collect();
    assert_eq!(
        names, wanted,
        "exactly the expected frames, numbered in order"
    );
    for name in &names {
        let (pa, pb) = (
            read_png(&a.join("frames").join(name)).unwrap().2,
            read_png(&b.join("frames").join(name)).unwrap().2,
        );
        assert!(pa == pb, "{name} differs between one and two contexts");
    }
    // Frames skipped as unchanged are the same in both (the unchanged-scene test below shows a
    // skipped frame equals a render).
    assert!(ra.frames_rendered <= ra.frames);
    assert_eq!(ra.frames_rendered, rb.frames_rendered);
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
    std::env::set_var("FFMPEG", dir.path().join("no-ffmpeg"));
    let report = walk(&out, 1, true);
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
    assert!(
        bytes.windows(4).any(|w| w == b"acTL"),
        "walk.apng has no animation chunk"
    );
}

#[test]
fn an_unchanged_scene_is_written_without_rendering_again_and_equals_a_render() {
    use stationarm::media::{
        rounded_state, CameraChoice, FramePipeline, FrameState, PipelineSettings, PngCompression,
        Renderer,
    };
    use stationarm::model::Foot;
    use stationarm::sim::Sim;
    let mut sim = Sim::load(&common::model_path()).unwrap();
    sim.reset_home(Foot::A, 0).unwrap();
    sim.set_visual_quality(0, 0);
    let dir = tempfile::tempdir().unwrap();
    let camera = CameraChoice::Fixed {
        id: 0,
        name: "overview".into(),
    };
    for contexts in [1, 2] {
        let out = dir.path().join(format!("c{contexts}"));
        std::fs::create_dir_all(&out).unwrap();
        let settings = PipelineSettings {
            dir: out.clone(),
            width: 64,
            height: 48,
            camera: camera.clone(),
            compression: PngCompression::Fast,
            contexts,
            reuse_unchanged: true,
        };
        let mut p = FramePipeline::new(sim.model(), settings, None).unwrap();
        let mut q = sim.qpos().to_vec();
        let moved = {
            let mut m = q.clone();
            m[7] += 0.3;
            m
        };
        for state in [&q, &q, &moved, &moved] {
            p.submit(state).unwrap();
        }
        q[7] += 1e-9; // below the state resolution: the same scene
        p.submit(&q).unwrap();
        let stats = p.finish().unwrap();
        assert_eq!(
            (stats.frames, stats.rendered),
            (5, 3),
            "{contexts} contexts"
        );
        let bytes = |k: usize| std::fs::read(out.join(frame_name(k))).unwrap();
        assert_eq!(bytes(0), bytes(1));
        assert_eq!(bytes(2), bytes(3));
        assert_ne!(bytes(0), bytes(2));
        assert_eq!(bytes(0), bytes(4));
        // And a reused frame is exactly what rendering its state gives.
        let mut r = Renderer::new(sim.model(), 64, 48, &camera).unwrap();
        let rendered = r
            .render(&FrameState {
                index: 1,
                qpos: rounded_state(sim.qpos()),
            })
            .unwrap()
            .to_vec();
        assert!(read_png(&out.join(frame_name(1))).unwrap().2 == rendered);
    }
}

//! The frames pipeline: rendering in two GL contexts on their own threads, or in two worker
//! processes of the `walk` binary, writes exactly the frames (and video frames) one context
//! writes, pixel for pixel, numbered in order; a worker that dies stops the walk with an error
//! naming it, without a hang; a worker refuses input that is not a setup; frames of an
//! unchanged scene are written without rendering again and equal the rendered ones; plots are
//! written.

use std::path::Path;

use stationarm::config::{FrameSettings, Goal, WalkConfig};
use stationarm::exec::run_walk;
use stationarm::media::{read_png, Quality};
use stationarm::output::file_names::frame_name;
use stationarm::output::WalkReport;

use crate::support::{self, children};

fn walk(out: &Path, contexts: usize) -> WalkReport {
    let mut cfg = WalkConfig::new(support::model_path());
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
    run_walk(&cfg).unwrap()
}

#[test]
fn two_contexts_write_the_frames_of_one_pixel_for_pixel() {
    let dir = tempfile::tempdir().unwrap();
    let (a, b) = (dir.path().join("two"), dir.path().join("one"));
    let ra = walk(&a, 2);
    let rb = walk(&b, 1);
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
fn an_unchanged_scene_is_written_without_rendering_again_and_equals_a_render() {
    use stationarm::media::{
        rounded_state, CameraChoice, FramePipeline, FrameState, PipelineSettings, PngCompression,
        Renderer,
    };
    use stationarm::model::Foot;
    use stationarm::sim::Sim;
    let mut sim = Sim::load(&support::model_path()).unwrap();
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
            child_timeout: std::time::Duration::from_secs(60),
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

/// The frames of a `walk` run and its report, with `contexts` renderers.
fn walk_binary(out: &Path, contexts: &str, ffmpeg: &Path) -> serde_json::Value {
    support::walk()
        .env("FFMPEG", ffmpeg)
        .args([
            "--route", "s0,s1", "--fps", "4", "--width", "96", "--height", "72",
        ])
        .args([
            "--quality",
            "draft",
            "--camera",
            "follow",
            "--video",
            "--no-plots",
        ])
        .args(["--no-page", "--render-contexts", contexts, "-o"])
        .arg(out)
        .assert()
        .success();
    serde_json::from_str(&std::fs::read_to_string(out.join("report.json")).unwrap()).unwrap()
}

#[test]
fn worker_processes_write_the_frames_and_video_of_one_context_pixel_for_pixel() {
    let dir = tempfile::tempdir().unwrap();
    let ffmpeg = children::fake_ffmpeg(dir.path());
    let (a, b) = (dir.path().join("two"), dir.path().join("one"));
    let ra = walk_binary(&a, "2", &ffmpeg);
    let rb = walk_binary(&b, "1", &ffmpeg);
    let by = ra["frames_rendered_by"].as_str().unwrap();
    // Worker processes on a software rasteriser (or one not recognised), threads on a GPU.
    assert!(
        by.starts_with("2 worker processes")
            || (by.starts_with("2 threads") && !by.contains("llvmpipe")),
        "{by}"
    );
    assert!(
        rb["frames_rendered_by"]
            .as_str()
            .unwrap()
            .starts_with("1 context"),
        "{rb}"
    );
    let frames = ra["frames"].as_u64().unwrap() as usize;
    assert!(frames > 10);
    assert_eq!(rb["frames"].as_u64().unwrap() as usize, frames);
    assert_eq!(ra["frames_rendered"], rb["frames_rendered"]);
    let mut names: Vec<String> = std::fs::read_dir(a.join("frames"))
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .collect();
    names.sort();
    assert_eq!(names, (0..frames).map(frame_name).collect::<Vec<_>>());
    for name in &names {
        let (pa, pb) = (
            std::fs::read(a.join("frames").join(name)).unwrap(),
            std::fs::read(b.join("frames").join(name)).unwrap(),
        );
        assert!(
            pa == pb,
            "{name} differs between worker processes and one context"
        );
    }
    let (va, vb) = (
        std::fs::read(a.join("walk.mp4")).unwrap(),
        std::fs::read(b.join("walk.mp4")).unwrap(),
    );
    assert_eq!(
        va.len(),
        frames * 96 * 72 * 3,
        "every frame piped once, raw RGB"
    );
    assert!(va == vb, "the video frames differ");
}

#[test]
fn a_worker_that_dies_stops_the_walk_with_an_error_naming_it() {
    use std::time::{Duration, Instant};
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("run");
    let mut walk = std::process::Command::new(assert_cmd::cargo::cargo_bin("walk"))
        .args([
            "--width",
            "320",
            "--height",
            "240",
            "--render-contexts",
            "2",
        ])
        .args(["--no-plots", "--no-page", "-o"])
        .arg(&out)
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    // Find a worker of the walk.
    let started = Instant::now();
    let worker = loop {
        let found = children::workers_of(walk.id()).first().copied();
        if let Some(pid) = found {
            break pid;
        }
        assert!(
            walk.try_wait().unwrap().is_none(),
            "the walk ended before a worker was seen"
        );
        assert!(started.elapsed() < Duration::from_secs(60), "no worker");
        std::thread::sleep(Duration::from_millis(20));
    };
    std::thread::sleep(Duration::from_millis(300));
    std::process::Command::new("kill")
        .args(["-9", &worker.to_string()])
        .status()
        .unwrap();
    let deadline = Instant::now() + Duration::from_secs(120);
    let status = loop {
        if let Some(s) = walk.try_wait().unwrap() {
            break s;
        }
        if Instant::now() > deadline {
            let _ = walk.kill();
            panic!("the walk hung after its worker died");
        }
        std::thread::sleep(Duration::from_millis(50));
    };
    let mut stderr = String::new();
    std::io::Read::read_to_string(&mut walk.stderr.take().unwrap(), &mut stderr).unwrap();
    assert_eq!(status.code(), Some(5), "{stderr}");
    let errors: Vec<&str> = stderr
        .lines()
        .filter(|l| l.starts_with("Error: "))
        .collect();
    assert_eq!(errors.len(), 1, "{stderr}");
    assert!(
        errors[0].contains(&format!("(process {worker})")) && errors[0].contains("render worker"),
        "{stderr}"
    );
    assert!(!stderr.contains("panicked"), "{stderr}");
}

#[test]
fn a_worker_refuses_input_that_is_not_a_setup() {
    let out = support::walk()
        .arg(stationarm::media::WORKER_ARG)
        .write_stdin("hello, this is not a setup at all")
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1));
    assert_eq!(out.stdout.first(), Some(&b'E'), "{:?}", out.stdout);
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(text.contains("not a stationarm render setup"), "{text}");
}

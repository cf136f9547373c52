//! Rendering: a short, small render writes PNGs of the requested size that are not blank (the
//! arm's pixels differ from the scene without it) and that change while the arm moves.

mod common;

use std::path::Path;

use stationarm::render::{RenderSettings, Renderer};
use stationarm::sim::{Foot, Sim};
use stationarm::walk::{run_walk, WalkConfig};

fn settings(width: u32, height: u32) -> RenderSettings {
    RenderSettings {
        width,
        height,
        camera: "overview".into(),
        compression: png::Compression::Fast,
        quality: Some(stationarm::render::Quality::Draft),
    }
}

fn read_png(path: &Path) -> (u32, u32, Vec<u8>) {
    stationarm::render::read_png(path).unwrap()
}

fn differing_pixels(a: &[u8], b: &[u8]) -> usize {
    a.chunks(3)
        .zip(b.chunks(3))
        .filter(|(p, q)| p.iter().zip(q.iter()).any(|(x, y)| x.abs_diff(*y) > 8))
        .count()
}

#[test]
fn arm_is_visible_against_the_background() {
    let mut sim = Sim::load(&common::model_path()).unwrap();
    sim.reset_home(Foot::A, 0).unwrap();
    let mut renderer = Renderer::new(&mut sim, &settings(160, 120)).unwrap();
    let with_arm = renderer.render_rgb(&mut sim).unwrap().to_vec();
    renderer.set_geom_group_visible(1, false);
    let without_arm = renderer.render_rgb(&mut sim).unwrap().to_vec();
    assert_eq!(with_arm.len(), 160 * 120 * 3);
    let arm_pixels = differing_pixels(&with_arm, &without_arm);
    assert!(arm_pixels > 100, "only {arm_pixels} pixels show the arm");
}

#[test]
fn walk_frames_have_the_requested_size_and_change_as_the_arm_moves() {
    let out = tempfile::tempdir().unwrap();
    let mut cfg = WalkConfig::new(common::model_path());
    cfg.goal = stationarm::walk::Goal::Route(vec!["s1".into()]);
    cfg.out_dir = Some(out.path().to_path_buf());
    cfg.render = Some((settings(96, 64), 1.0));
    let report = run_walk(&cfg).unwrap();

    let frames = out.path().join("frames");
    let mut names: Vec<String> = std::fs::read_dir(&frames)
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .collect();
    names.sort();
    assert_eq!(names.len(), report.frames);
    let expected = (report.sim_time_s * 1.0 + 1e-9).floor() as usize + 1;
    assert_eq!(
        report.frames, expected,
        "one frame per simulated second, t = 0 included"
    );
    assert_eq!(names[0], "frame_000000.png");
    assert_eq!(
        names.last().unwrap(),
        &format!("frame_{:06}.png", report.frames - 1)
    );

    let images: Vec<Vec<u8>> = names
        .iter()
        .map(|n| {
            let (w, h, px) = read_png(&frames.join(n));
            assert_eq!((w, h), (96, 64));
            px
        })
        .collect();
    let first = &images[0];
    let middle = &images[images.len() / 2];
    assert!(
        differing_pixels(first, middle) > 20,
        "frames do not change while the arm moves"
    );

    // Telemetry and report are written with the frames.
    let telemetry = std::fs::read_to_string(out.path().join("telemetry.csv")).unwrap();
    let header = telemetry.lines().next().unwrap();
    assert_eq!(header.split(',').count(), 1 + 7 + 7 + 1 + 6);
    assert!(telemetry.lines().count() > 100);
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.path().join("report.json")).unwrap())
            .unwrap();
    assert_eq!(json["frames"].as_u64().unwrap() as usize, report.frames);
    assert_eq!(json["steps"][0]["latched"], serde_json::Value::Bool(true));
}

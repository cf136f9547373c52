//! Rendering: a short, small render writes PNGs of the requested size that are not blank (the
//! arm's pixels differ from the scene without it) and that change while the arm moves; the
//! telemetry's columns are named after the model's joints.

use stationarm::config::{FrameSettings, Goal, WalkConfig};
use stationarm::exec::run_walk;
use stationarm::media::{read_png, CameraChoice, FrameState, Quality, Renderer};
use stationarm::model::Foot;
use stationarm::sim::Sim;

use crate::support;

fn differing_pixels(a: &[u8], b: &[u8]) -> usize {
    a.chunks(3)
        .zip(b.chunks(3))
        .filter(|(p, q)| p.iter().zip(q.iter()).any(|(x, y)| x.abs_diff(*y) > 8))
        .count()
}

#[test]
fn arm_is_visible_against_the_background() {
    let mut sim = Sim::load(&support::model_path()).unwrap();
    sim.reset_home(Foot::A, 0).unwrap();
    sim.set_visual_quality(0, 0);
    let camera = CameraChoice::Fixed {
        id: 0,
        name: "overview".into(),
    };
    let mut renderer = Renderer::new(sim.model(), 160, 120, &camera).unwrap();
    let state = FrameState {
        index: 0,
        qpos: sim.qpos().to_vec(),
    };
    let with_arm = renderer.render(&state).unwrap().to_vec();
    renderer.set_geom_group_visible(1, false);
    let without_arm = renderer.render(&state).unwrap().to_vec();
    assert_eq!(with_arm.len(), 160 * 120 * 3);
    let arm_pixels = differing_pixels(&with_arm, &without_arm);
    assert!(arm_pixels > 100, "only {arm_pixels} pixels show the arm");
}

#[test]
fn walk_frames_have_the_requested_size_and_change_as_the_arm_moves() {
    let out = tempfile::tempdir().unwrap();
    let dir = out.path().join("run");
    let mut cfg = WalkConfig::new(support::model_path());
    cfg.goal = Goal::Route(vec!["s1".into()]);
    cfg.output.dir = Some(dir.clone());
    cfg.output.frames = Some(FrameSettings {
        fps: 1.0,
        width: 96,
        height: 64,
        quality: Some(Quality::Draft),
        ..FrameSettings::default()
    });
    let report = run_walk(&cfg).unwrap();
    let frames = dir.join("frames");
    let mut names: Vec<String> = std::fs::read_dir(&frames)
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .collect();
    names.sort();
    assert_eq!(names.len(), report.frames);
    let expected = (report.sim_time_s + 1e-9).floor() as usize + 1;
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
            let (w, h, px) = read_png(&frames.join(n)).unwrap();
            assert_eq!((w, h), (96, 64));
            px
        })
        .collect();
    assert!(
        differing_pixels(&images[0], &images[images.len() / 2]) > 20,
        "frames do not change while the arm moves"
    );
    let telemetry = std::fs::read_to_string(dir.join("telemetry.csv")).unwrap();
    let header = telemetry.lines().next().unwrap();
    // time, step, phase; q, q_cmd, qd, tau per joint; latched; the feet's positions; the
    // latches' force and torque; contacts, the deepest; the two clearances.
    assert_eq!(header.split(',').count(), 3 + 4 * 7 + 1 + 6 + 4 + 2 + 2);
    assert!(
        header.contains("q_shoulder_roll") && header.contains("q_cmd_wrist_roll"),
        "{header}"
    );
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("report.json")).unwrap()).unwrap();
    assert_eq!(json["frames"].as_u64().unwrap() as usize, report.frames);
    assert_eq!(json["steps"][0]["latched"], serde_json::Value::Bool(true));
}

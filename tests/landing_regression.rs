//! The default walk (s0 → s1 → s2, foot A starting on s0), run without rendering, lands every
//! step within 0.5 mm and 0.2 deg, latches every step, keeps the base foot within 0.2 mm of its
//! socket, and never touches the station with anything but the feet on their sockets.

mod common;

use stationarm::sim::Foot;
use stationarm::walk::{run_walk, WalkConfig};

#[test]
fn default_walk_lands_within_tolerance() {
    // The default scenario is the built-in default walk.
    let scenario =
        stationarm::scenario::Scenario::load(&common::root().join("scenarios/default.toml"))
            .unwrap();
    let mut cfg = scenario.walk.clone();
    cfg.out_dir = None;
    cfg.render = None;
    assert_eq!(cfg.goal, WalkConfig::new(common::model_path()).goal);
    let report = run_walk(&cfg).expect("default walk runs");
    assert_eq!(report.steps.len(), 2, "the default walk takes two steps");
    assert_eq!(report.frames, 0, "no frames without rendering");
    let bases: Vec<Foot> = report.steps.iter().map(|s| s.base_foot).collect();
    assert_eq!(bases, [Foot::A, Foot::B], "roles swap at each step");
    for s in &report.steps {
        eprintln!(
            "step {} {} -> {}: {:.6} mm, {:.6} deg, drift {:.6} mm, jump {:.2e} mm",
            s.index,
            s.from,
            s.to,
            s.landing_position_error_mm,
            s.landing_orientation_error_deg,
            s.base_drift_mm,
            s.latch_jump_mm
        );
        assert!(s.latched, "step {} did not latch", s.index);
        assert!(
            s.landing_position_error_mm < 0.5,
            "step {}: {} mm",
            s.index,
            s.landing_position_error_mm
        );
        assert!(
            s.landing_orientation_error_deg < 0.2,
            "step {}: {} deg",
            s.index,
            s.landing_orientation_error_deg
        );
        assert!(
            s.base_drift_mm < 0.2,
            "step {}: base drift {} mm",
            s.index,
            s.base_drift_mm
        );
        assert!(
            s.latch_jump_mm < 0.05,
            "step {}: latching moved the foot {} mm",
            s.index,
            s.latch_jump_mm
        );
        assert_eq!(
            s.unexpected_contacts, 0,
            "step {}: the arm touched the station",
            s.index
        );
        assert!(
            s.min_clearance_mm > 3.0,
            "step {}: clearance {} mm",
            s.index,
            s.min_clearance_mm
        );
    }
    // The first two sockets of the default walk have orthogonal axes.
    let axis = |name: &str| report.sockets.iter().find(|s| s.name == name).unwrap().axis;
    let (a, b) = (axis("s0"), axis("s1"));
    let dot: f64 = a.iter().zip(&b).map(|(x, y)| x * y).sum();
    assert!(
        dot.abs() < 1e-9,
        "s0 and s1 axes are not orthogonal: dot = {dot}"
    );
}

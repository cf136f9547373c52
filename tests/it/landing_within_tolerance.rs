//! Every shipped model's own scenario — the stationarm's default walk (s0 → s1 → s2) and the
//! long-reach arm's — run without rendering, lands every step within 0.5 mm and 0.2 deg,
//! latches every step, keeps the base foot within 0.2 mm of its socket, and never touches the
//! station with anything but the feet on their sockets; and a bare `mj_step` loop replaying
//! its recorded inputs (controls, latches) ends in the walk's final state, bit for bit; on a
//! perturbed station, each look of the closed approach leaves about a tenth of the landing
//! error of the one before.

use stationarm::config::{Scenario, WalkConfig};
use stationarm::exec::run_walk;
use stationarm::model::Foot;
use stationarm::sim::record_physics;

use crate::support;

fn check(scenario: &std::path::Path) -> stationarm::output::WalkReport {
    let mut cfg = Scenario::load(scenario).unwrap().walk;
    cfg.output.dir = None;
    cfg.output.frames = None;
    let (report, log) = record_physics(|| run_walk(&cfg));
    let report = report.unwrap_or_else(|e| panic!("{}: {e}", scenario.display()));
    assert!(log.steps() > 1000, "{}: steps recorded", scenario.display());
    assert!(
        log.replay().unwrap().same_end,
        "{}: the replay of the walk's inputs ends elsewhere",
        scenario.display()
    );
    assert!(
        report.steps.len() >= 2,
        "{}: {} steps",
        scenario.display(),
        report.steps.len()
    );
    for s in &report.steps {
        eprintln!(
            "{} step {} {} -> {}: {:.6} mm, {:.6} deg, drift {:.6} mm, jump {:.2e} mm, clearance {:.1} mm",
            scenario.display(),
            s.index,
            s.from,
            s.to,
            s.landing_position_error_mm,
            s.landing_orientation_error_deg,
            s.base_drift_mm,
            s.latch_jump_mm,
            s.min_clearance_mm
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
    let bases: Vec<Foot> = report.steps.iter().map(|s| s.base_foot).collect();
    assert!(
        bases.windows(2).all(|w| w[0] != w[1]),
        "roles swap at each step: {bases:?}"
    );
    report
}

#[test]
fn every_model_walks_its_scenario_within_tolerance() {
    for scenario in support::model_scenarios() {
        check(&scenario);
    }
}

#[test]
fn the_default_scenario_is_the_default_walk_between_orthogonal_sockets() {
    let scenario = Scenario::load(&support::root().join("scenarios/default.toml")).unwrap();
    assert_eq!(
        scenario.walk.goal,
        WalkConfig::new(support::model_path()).goal
    );
    let report = check(&support::root().join("scenarios/default.toml"));
    assert_eq!(report.steps.len(), 2, "the default walk takes two steps");
    // The report says how much of the run's time was MuJoCo's physics.
    assert!(
        report.physics_time_s > 0.0 && report.physics_time_s < report.wall_time_s,
        "physics {} s of {} s",
        report.physics_time_s,
        report.wall_time_s
    );
    let axis = |name: &str| report.sockets.iter().find(|s| s.name == name).unwrap().axis;
    let (a, b) = (axis("s0"), axis("s1"));
    let dot: f64 = a.iter().zip(&b).map(|(x, y)| x * y).sum();
    assert!(
        dot.abs() < 1e-9,
        "s0 and s1 axes are not orthogonal: dot = {dot}"
    );
}

/// The worst landing error (mm) of the default walk on a station perturbed with seed 7 (the
/// sweep's bounds: sockets 3 mm / 2 deg, encoder bias 0.2 deg, gains 10 %), approaching with
/// `looks` looks, and the looks each step took.
fn perturbed_landing(looks: usize) -> (f64, Vec<usize>) {
    let mut cfg = WalkConfig::new(support::model_path());
    cfg.output.dir = None;
    cfg.output.frames = None;
    cfg.capture.looks = looks;
    cfg.perturb = Some(support::perturbed(7, [3.0, 2.0, 0.2, 0.1]));
    let report = run_walk(&cfg).unwrap();
    assert!(report.steps.iter().all(|s| s.latched));
    let worst = report
        .steps
        .iter()
        .map(|s| s.landing_position_error_mm)
        .fold(0.0, f64::max);
    (worst, report.steps.iter().map(|s| s.looks).collect())
}

#[test]
fn each_look_of_the_closed_approach_leaves_a_tenth_of_the_landing_error() {
    let (one, one_looks) = perturbed_landing(1);
    let (three, three_looks) = perturbed_landing(3);
    assert_eq!(one_looks, [1, 1]);
    assert_eq!(three_looks, [3, 3]);
    // One look corrects once, from 40 mm out: a bias of a fraction of a degree leaves about
    // 0.1 mm. Two more, from 4 mm and 0.4 mm, leave about a hundredth of that.
    assert!(one > 0.05, "one look: {one} mm");
    assert!(
        three < 0.02 && three < one / 20.0,
        "three looks: {three} mm, one: {one} mm"
    );
}

#[test]
fn a_base_socket_off_its_drawing_is_measured_where_the_base_foot_stands() {
    // Seed 1281890470531174 of the sweep's harsher bounds tilts s1 by nearly 3 deg: foot B lands
    // on it, and step 2's lift-off passes the wrist housing by s1 as s1 really is — 8 mm and
    // more — but within 1.6 mm of s1 as drawn, where a planner measuring s1 as drawn refuses.
    let mut cfg = WalkConfig::new(support::model_path());
    cfg.output.dir = None;
    cfg.output.frames = None;
    cfg.perturb = Some(support::perturbed(1281890470531174, [5.0, 3.0, 0.3, 0.15]));
    let report = run_walk(&cfg).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(report.steps.len(), 2);
    for s in &report.steps {
        assert!(s.latched, "step {}", s.index);
        assert!(
            s.min_clearance_mm >= 5.0,
            "step {}: {} mm",
            s.index,
            s.min_clearance_mm
        );
        assert_eq!(s.unexpected_contacts, 0);
    }
}

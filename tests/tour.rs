//! Walking anywhere on the station: the shipped tour (five steps over five sockets, straight
//! steps along the module, steps around its circumference between orthogonal axes) lands every
//! step, never touches the station, and keeps its clearance; the route planner finds the
//! fewest-step route to a socket and reports the reachable sockets when there is none.

mod common;

use stationarm::scenario::Scenario;
use stationarm::walk::{run_walk, Goal, WalkConfig, WalkError};

fn axis_dot(report: &stationarm::walk::WalkReport, a: &str, b: &str) -> f64 {
    let axis = |n: &str| report.sockets.iter().find(|s| s.name == n).unwrap().axis;
    axis(a).iter().zip(axis(b)).map(|(x, y)| x * y).sum()
}

#[test]
fn the_shipped_tour_walks_five_steps_without_touching_the_station() {
    let scenario = Scenario::load(&common::root().join("scenarios/tour.toml")).unwrap();
    let mut cfg = scenario.walk;
    cfg.out_dir = None;
    cfg.render = None;
    let report = run_walk(&cfg).unwrap();
    assert!(
        report.steps.len() >= 5,
        "tour has {} steps",
        report.steps.len()
    );
    let mut sockets = report.route.clone();
    sockets.sort();
    sockets.dedup();
    assert!(sockets.len() >= 4, "tour visits only {sockets:?}");
    let mut orthogonal = 0;
    let mut parallel = 0;
    for s in &report.steps {
        eprintln!(
            "step {} {} -> {}: {:.6} mm {:.6} deg, clearance {:.1} mm, self {:.1} mm, via {:.2} m",
            s.index,
            s.from,
            s.to,
            s.landing_position_error_mm,
            s.landing_orientation_error_deg,
            s.min_clearance_mm,
            s.min_self_clearance_mm,
            s.via_height_m
        );
        assert!(s.latched, "step {} not latched", s.index);
        assert!(s.landing_position_error_mm < 0.5 && s.landing_orientation_error_deg < 0.2);
        assert_eq!(s.unexpected_contacts, 0, "step {} touched", s.index);
        assert!(
            s.min_clearance_mm > 3.0,
            "step {}: clearance {} mm",
            s.index,
            s.min_clearance_mm
        );
        assert!(
            s.min_self_clearance_mm > 0.0,
            "step {}: self clearance {} mm",
            s.index,
            s.min_self_clearance_mm
        );
        let dot = axis_dot(&report, &s.from, &s.to);
        if dot.abs() < 1e-9 {
            orthogonal += 1; // around the circumference, between orthogonal axes
        }
        if (dot - 1.0).abs() < 1e-9 {
            parallel += 1; // straight along the module
        }
    }
    assert!(
        orthogonal >= 1 && parallel >= 1,
        "orthogonal {orthogonal}, straight {parallel}"
    );
}

#[test]
fn route_planner_finds_the_fewest_steps_to_the_underside() {
    let mut cfg = WalkConfig::new(common::model_path());
    cfg.goal = Goal::Socket("s4".into());
    let report = run_walk(&cfg).unwrap();
    assert_eq!(report.route.first().map(String::as_str), Some("s0"));
    assert_eq!(report.route.last().map(String::as_str), Some("s4"));
    // s4 (underside) is not reachable from s0 in one or two steps with this arm.
    assert_eq!(report.steps.len(), 3, "route {:?}", report.route);
    assert!(report
        .steps
        .iter()
        .all(|s| s.latched && s.unexpected_contacts == 0));
}

#[test]
fn no_route_says_what_is_reachable_before_moving() {
    let mut cfg = WalkConfig::new(common::model_path());
    cfg.goal = Goal::Socket("s4".into());
    cfg.sockets = Some(vec!["s0".into(), "s3".into(), "s4".into()]);
    match run_walk(&cfg) {
        Err(e @ WalkError::NoRoute { .. }) => {
            let text = e.to_string();
            assert!(text.contains("no route from s0 to s4"), "{text}");
            assert!(text.contains("reachable from s0: s0, s3"), "{text}");
        }
        other => panic!("expected NoRoute, got {other:?}"),
    }
}

//! Walking anywhere on the station: the shipped tour (five steps over five sockets, straight
//! steps along the module, steps around its circumference between orthogonal axes) lands every
//! step, never touches the station, and keeps its clearance; the route planner finds the
//! fewest-step route to the underside socket — a length proved independently, by a breadth-first
//! search over the steps that plan from each socket — and reports the reachable sockets when
//! there is none; a route that goes back over its sockets walks.

use stationarm::config::{Goal, Scenario, WalkConfig};
use stationarm::exec::{run_walk, WalkError};

use crate::support;

fn axis_dot(report: &stationarm::output::WalkReport, a: &str, b: &str) -> f64 {
    let axis = |n: &str| report.sockets.iter().find(|s| s.name == n).unwrap().axis;
    axis(a).iter().zip(axis(b)).map(|(x, y)| x * y).sum()
}

#[test]
fn the_shipped_tour_walks_five_steps_without_touching_the_station() {
    let mut cfg = Scenario::load(&support::root().join("scenarios/tour.toml"))
        .unwrap()
        .walk;
    cfg.output.dir = None;
    cfg.output.frames = None;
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
    let (mut orthogonal, mut parallel) = (0, 0);
    for s in &report.steps {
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
        orthogonal += usize::from(dot.abs() < 1e-9);
        parallel += usize::from((dot - 1.0).abs() < 1e-9);
    }
    assert!(
        orthogonal >= 1 && parallel >= 1,
        "orthogonal {orthogonal}, straight {parallel}"
    );
}

#[test]
fn route_planner_finds_the_fewest_steps_to_the_underside() {
    let mut cfg = WalkConfig::new(support::model_path());
    cfg.goal = Goal::Socket("s4".into());
    let report = run_walk(&cfg).unwrap();
    assert_eq!(report.route.first().map(String::as_str), Some("s0"));
    assert_eq!(report.route.last().map(String::as_str), Some("s4"));
    assert!(report
        .steps
        .iter()
        .all(|s| s.latched && s.unexpected_contacts == 0));
    // An independent proof of the length: no route of fewer steps exists — each shorter
    // route ending on s4 fails when asked for explicitly, which `route` checks step by step.
    let found = report.steps.len();
    for len in 1..found {
        assert!(
            !explicit_route_of_length_exists(len),
            "a route of {len} steps reaches s4"
        );
    }
}

/// Whether some explicit route of `len` steps from s0 ends on s4, trying every sequence of
/// sockets (the model has seven) with the walk's step planner (planning only, no motion).
fn explicit_route_of_length_exists(len: usize) -> bool {
    let names = ["s0", "s1", "s2", "s3", "s5", "s6"];
    let mut stack: Vec<Vec<&str>> = vec![vec![]];
    while let Some(prefix) = stack.pop() {
        if prefix.len() + 1 == len {
            let mut route: Vec<String> = prefix.iter().map(|s| s.to_string()).collect();
            route.push("s4".into());
            if plans(&route) {
                return true;
            }
            continue;
        }
        for n in names {
            let last = prefix.last().copied().unwrap_or("s0");
            if n != last {
                let mut next = prefix.clone();
                next.push(n);
                if plans(&next.iter().map(|s| s.to_string()).collect::<Vec<_>>()) {
                    stack.push(next);
                }
            }
        }
    }
    false
}

fn plans(route: &[String]) -> bool {
    let mut cfg = WalkConfig::new(support::model_path());
    cfg.goal = Goal::Route(route.to_vec());
    match stationarm::exec::plan_walk(&cfg, &stationarm::planner::SearchPlanner) {
        Ok(_) => true,
        Err(WalkError::Plan { .. }) | Err(WalkError::StepToItself { .. }) => false,
        Err(e) => panic!("{route:?}: {e}"),
    }
}

/// A route may go back over its sockets: after the first step, stepping "back" to the start
/// socket lifts the foot that stayed there and docks it again, and the feet keep taking turns.
#[test]
fn a_route_that_goes_back_and_forth_walks_every_step() {
    let mut cfg = WalkConfig::new(support::model_path());
    cfg.start = "s0".into();
    cfg.goal = Goal::Route(["s1", "s0", "s1"].map(String::from).to_vec());
    let report = run_walk(&cfg).unwrap();
    assert_eq!(report.route, ["s0", "s1", "s0", "s1"]);
    assert_eq!(report.steps.len(), 3);
    for (s, (from, to)) in report
        .steps
        .iter()
        .zip([("s0", "s1"), ("s1", "s0"), ("s0", "s1")])
    {
        assert_eq!(
            (s.from.as_str(), s.to.as_str()),
            (from, to),
            "step {}",
            s.index
        );
        assert!(s.latched, "step {} not latched", s.index);
        assert!(s.landing_position_error_mm < 0.5 && s.landing_orientation_error_deg < 0.2);
        assert_eq!(s.unexpected_contacts, 0, "step {} touched", s.index);
    }
    let swings: Vec<_> = report.steps.iter().map(|s| s.swing_foot).collect();
    assert!(
        swings[0] != swings[1] && swings[1] != swings[2],
        "{swings:?}"
    );
}

#[test]
fn no_route_says_what_is_reachable_before_moving() {
    let mut cfg = WalkConfig::new(support::model_path());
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

#[test]
fn the_seed_reports_walk_lands_every_step_with_parabolic_blends() {
    let mut cfg = Scenario::load(&support::root().join("scenarios/seed.toml"))
        .unwrap()
        .walk;
    cfg.output.dir = None;
    cfg.output.frames = None;
    let report = run_walk(&cfg).unwrap();
    assert_eq!(report.route, ["s0", "s1", "s2", "s3"]);
    // Orthogonal, straight, then diagonal (axis turned and moved along the module).
    assert!(axis_dot(&report, "s0", "s1").abs() < 1e-9);
    assert!((axis_dot(&report, "s1", "s2") - 1.0).abs() < 1e-9);
    assert!(axis_dot(&report, "s2", "s3").abs() < 1e-9);
    for s in &report.steps {
        assert!(s.latched, "step {} not latched", s.index);
        assert!(
            s.landing_position_error_mm < 0.5 && s.landing_orientation_error_deg < 0.2,
            "{s:?}"
        );
        assert_eq!(s.unexpected_contacts, 0, "step {} touched", s.index);
    }
}

//! Property tests: random socket poses near the arm feed the step planner, which gives a plan
//! or a typed error, never a panic; at least half the cases plan (the poses are drawn where a
//! reachable docking exists), and each plan starts where the arm is, ends docked, within
//! limits, with continuous phases; random graphs give the route search a route or the
//! reachable set.

use nalgebra::{Isometry3, Translation3};
use proptest::prelude::*;
use stationarm::config::{SafetySettings, StepSettings};
use stationarm::kinematics::{fixtures, IkOptions, IkSolver};
use stationarm::model::ChainJoints;
use stationarm::planner::route_search::shortest_route;
use stationarm::planner::{plan_geometry, StepQuery};

fn solver() -> IkSolver {
    IkSolver::new(IkOptions {
        max_attempts: 8,
        ..IkOptions::default()
    })
}

/// A query from the identity base, with the default settings.
fn query<'a>(
    chain: &'a stationarm::kinematics::Chain,
    settings: &'a (StepSettings, SafetySettings, IkSolver),
    q: Vec<f64>,
    swing_docked: bool,
    target: Isometry3<f64>,
) -> StepQuery<'a> {
    StepQuery {
        chain,
        base_pose: Isometry3::identity(),
        q: ChainJoints::new(q),
        swing_docked,
        target,
        step: &settings.0,
        safety: &settings.1,
        solver: &settings.2,
        hint: None,
    }
}

fn settings() -> (StepSettings, SafetySettings, IkSolver) {
    (StepSettings::default(), SafetySettings::default(), solver())
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 48, ..ProptestConfig::default() })]

    #[test]
    fn reachable_socket_poses_plan_and_the_rest_are_typed_errors(
        q_target in proptest::collection::vec(-1.2f64..1.2, 7),
        dq in proptest::collection::vec(-0.3f64..0.3, 7),
        docked in any::<bool>(),
    ) {
        let chain = fixtures::stationarm();
        // The target: where a configuration puts the tip, with the socket's axis out of it.
        let mut q_t = q_target.clone();
        q_t[3] = q_t[3].abs().max(0.6); // the elbow bent: the foot away from the base
        let tip = chain.fk(&q_t).unwrap();
        let target = tip * Translation3::new(0.0, 0.0, 0.0);
        let q_start: Vec<f64> = q_t.iter().zip(&dq).map(|(a, d)| a + d).collect();
        let settings = settings();
        let req = query(&chain, &settings, q_start.clone(), docked, target);
        match plan_geometry(&req, None, 0.06) {
            Ok(plan) => {
                let first = plan.phases[0].trajectory.position(0.0);
                for (a, b) in first.iter().zip(&q_start) {
                    prop_assert!((a - b).abs() < 1e-9);
                }
                let mut at = first;
                for phase in &plan.phases {
                    let start = phase.trajectory.position(0.0);
                    prop_assert!(start.iter().zip(&at).all(|(a, b)| (a - b).abs() < 1e-6), "phases join");
                    at = phase.trajectory.position(phase.trajectory.duration());
                }
                let end = chain.fk(&plan.q_goal).unwrap();
                prop_assert!((end.translation.vector - target.translation.vector).norm() < 1e-6);
                prop_assert!(chain.within_limits(&plan.q_goal, 1e-9));
            }
            Err(e) => {
                // Typed, and saying what failed.
                let text = e.to_string();
                prop_assert!(text.contains("unreachable") || text.contains("trajectory"), "{}", text);
            }
        }
    }

    #[test]
    fn any_graph_gives_a_route_or_the_reachable_set(
        edges in proptest::collection::vec((0u8..8, 0u8..8, 0.0f64..5.0), 0..30),
        start in 0u8..8, goal in 0u8..8,
    ) {
        let succ = |s: &u8, _: &()| -> Vec<(u8, f64, ())> {
            edges.iter().filter(|e| e.0 == *s).map(|e| (e.1, e.2, ())).collect()
        };
        match shortest_route(start, (), |s| *s == goal, succ, 10) {
            Ok(route) => {
                prop_assert_eq!(route.states.first().map(|s| s.0), Some(start));
                prop_assert_eq!(route.states.last().map(|s| s.0), Some(goal));
                prop_assert_eq!(route.states.len(), route.steps + 1);
                for w in route.states.windows(2) {
                    prop_assert!(edges.iter().any(|e| e.0 == w[0].0 && e.1 == w[1].0));
                }
            }
            Err(no) => {
                prop_assert!(no.reachable.contains(&start));
                prop_assert!(!no.reachable.contains(&goal));
            }
        }
    }
}

#[test]
fn at_least_half_of_the_drawn_poses_plan() {
    use proptest::strategy::ValueTree;
    let mut runner = proptest::test_runner::TestRunner::deterministic();
    let chain = fixtures::stationarm();
    let (mut ok, n) = (0, 48);
    for _ in 0..n {
        let q: Vec<f64> = proptest::collection::vec(-1.2f64..1.2, 7)
            .new_tree(&mut runner)
            .unwrap()
            .current();
        let mut q_t = q.clone();
        q_t[3] = q_t[3].abs().max(0.6);
        let target = chain.fk(&q_t).unwrap();
        let q_start: Vec<f64> = q_t.iter().map(|a| a + 0.1).collect();
        let settings = settings();
        let req = query(&chain, &settings, q_start, true, target);
        ok += usize::from(plan_geometry(&req, None, 0.06).is_ok());
    }
    eprintln!("{ok}/{n} planned");
    assert!(2 * ok >= n, "only {ok} of {n} reachable poses planned");
}

//! Property tests: random socket layouts and routes fed to the planner give a plan or a typed
//! error, never a panic; plans that come back start where the arm is and end docked.

use nalgebra::{Isometry3, Vector3};
use proptest::prelude::*;
use stationarm::kinematics::{stationarm_chain, IkOptions, IkSolver};
use stationarm::plan::{plan_step, StepRequest, StepSettings};
use stationarm::route::shortest_route;

fn solver() -> IkSolver {
    // Fewer restarts keep unreachable targets cheap; the properties do not depend on them.
    IkSolver::new(IkOptions {
        max_attempts: 8,
        ..IkOptions::default()
    })
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 48, ..ProptestConfig::default() })]

    #[test]
    fn any_socket_pose_gives_a_plan_or_a_typed_error(
        x in -0.8f64..0.8, y in -0.8f64..0.8, z in -0.8f64..0.8,
        rx in -3.2f64..3.2, ry in -3.2f64..3.2, rz in -3.2f64..3.2,
        docked in any::<bool>(),
        q in proptest::collection::vec(-2.5f64..2.5, 7),
    ) {
        let chain = stationarm_chain();
        let target = Isometry3::new(Vector3::new(x, y, z), Vector3::new(rx, ry, rz));
        let q_start: Vec<f64> = q.iter().zip(&chain.joints).map(|(v, j)| v.clamp(j.limits.0, j.limits.1)).collect();
        let req = StepRequest {
            chain: &chain,
            base: Isometry3::identity(),
            q_start: q_start.clone(),
            swing_docked: docked,
            target,
            pre_approach: None,
        };
        if let Ok(plan) = plan_step(&req, &StepSettings::default(), &solver()) {
            let first = plan.phases.first().unwrap().trajectory.position(0.0);
            for (a, b) in first.iter().zip(&q_start) {
                prop_assert!((a - b).abs() < 1e-9);
            }
            let end = chain.fk(&plan.q_goal);
            prop_assert!((end.translation.vector - target.translation.vector).norm() < 1e-5);
            prop_assert!(chain.within_limits(&plan.q_goal, 1e-9));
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

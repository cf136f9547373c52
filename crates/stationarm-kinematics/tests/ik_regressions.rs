//! Regression tests of the numeric IK, each named after the symptom it guards against.

// Test code unwraps: a panic is a failing test with its message.
#![allow(clippy::unwrap_used)]

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use stationarm_kinematics::{fixtures, pose_error, IkError, IkSolver};

/// A pose that failed from q = 0 and from every random start with the default options (best
/// residual 3.0e-4 m after 60 attempts): shoulder and wrist yaw close to their ±120° limits.
const HARD_POSE_Q: [f64; 7] = [
    3.21328, 1.99203, -1.55206, 0.37748, 0.57142, 1.86342, -3.19298,
];

#[test]
fn a_pose_near_the_yaw_limits_no_longer_fails_from_every_start() {
    let chain = fixtures::stationarm();
    let target = chain.fk(&HARD_POSE_Q).unwrap();
    let solver = IkSolver::default();
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    let mut starts = vec![vec![0.0; 7]];
    for _ in 0..5 {
        starts.push(
            chain
                .joints()
                .iter()
                .map(|j| rng.gen_range(j.limits.0..=j.limits.1))
                .collect(),
        );
    }
    for start in &starts {
        let sol = solver.solve(&chain, &target, start).unwrap();
        let e = pose_error(&chain.fk(&sol.q).unwrap(), &target);
        assert!(e.norm() <= 1e-9, "from {start:?}: {e}");
        assert!(chain.within_limits(&sol.q, 0.0));
    }
}

#[test]
fn reruns_of_the_same_call_give_the_same_answer() {
    let chain = fixtures::stationarm();
    let target = chain.fk(&HARD_POSE_Q).unwrap();
    let solver = IkSolver::default();
    let q0 = [0.3, -0.2, 0.1, 0.4, -0.5, 0.6, -0.7];
    let a = solver.solve_all(&chain, &target, &q0, 8);
    let b = solver.solve_all(&chain, &target, &q0, 8);
    assert_eq!(a, b);
}

#[test]
fn inverted_limits_cannot_reach_the_solver() {
    use nalgebra::{Isometry3, Vector3};
    use stationarm_kinematics::{Chain, ChainError, Joint};
    let j = Joint::revolute(
        "j",
        Vector3::z(),
        (1.0, -1.0),
        Isometry3::translation(0.1, 0.0, 0.0),
    );
    let err = Chain::new(Isometry3::identity(), vec![j]).unwrap_err();
    assert!(matches!(err, ChainError::BadLimits { .. }));
}

#[test]
fn wrong_length_joint_vectors_are_typed_errors_in_fk_and_solve() {
    let chain = fixtures::stationarm();
    let target = chain.fk(&[0.0; 7]).unwrap();
    assert!(chain.fk(&[0.0; 6]).is_err());
    assert_eq!(
        IkSolver::default().solve(&chain, &target, &[0.0; 8]),
        Err(IkError::DimensionMismatch {
            expected: 7,
            got: 8
        })
    );
}

#[test]
fn a_solution_on_a_joint_limit_is_found_from_a_nearby_start() {
    // Clamping alone stalled here (every one of these failed from its single start): the other
    // joints kept compensating a wrist-pitch motion the clamp undid.
    let chain = fixtures::stationarm();
    let lim = 150f64.to_radians();
    let solver = IkSolver::default();
    for k in 0..20 {
        let t = k as f64 / 20.0;
        let q_true = [0.3 + t, -0.4, 0.8 - t, 1.2, lim, 0.3 * t, -0.5];
        let start = [0.2 + t, -0.3, 0.9 - t, 1.1, lim - 0.2, 0.3 * t + 0.1, -0.4];
        let target = chain.fk(&q_true).unwrap();
        let sol = solver.track(&chain, &target, &start).unwrap();
        assert!(sol.position_residual <= 1e-9 && sol.orientation_residual <= 1e-9);
        assert!(chain.within_limits(&sol.q, 0.0));
    }
}

#[test]
fn a_position_at_a_singular_configuration_converges_below_a_nanometre() {
    // The seed report's arm folded back (joint 3 at ±π): the damping floor used to stall the
    // descent at ~6e-7 m, accepted but far from 1e-9.
    let chain = fixtures::seed_report();
    let q_true = [
        -0.6509643039850634,
        1.1630217195667685,
        3.138624116916045,
        -0.20756395903431057,
    ];
    let target = chain.fk(&q_true).unwrap();
    let sol = IkSolver::default()
        .solve_task(
            &chain,
            &target,
            stationarm_kinematics::Task::Position,
            &[0.0; 4],
        )
        .unwrap();
    assert!(sol.position_residual <= 1e-9, "{sol:?}");
}

mod any_legal_limits {
    use nalgebra::{Isometry3, Vector3};
    use proptest::prelude::*;
    use stationarm_kinematics::{Chain, IkOptions, IkSolver, Joint, Task};

    /// Legal limits: finite intervals (possibly a single point), half-bounded, continuous.
    fn limits() -> impl Strategy<Value = (f64, f64)> {
        let inf = f64::INFINITY;
        prop_oneof![
            (-10.0..10.0f64, 0.0..20.0f64).prop_map(|(lo, w)| (lo, lo + w)),
            (-3.0..3.0f64).prop_map(|x| (x, x)),
            (-3.0..3.0f64).prop_map(move |x| (-inf, x)),
            (-3.0..3.0f64).prop_map(move |x| (x, inf)),
            Just((-inf, inf)),
            Just((-1e300, 1e300)),
        ]
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(64))]
        #[test]
        fn no_legal_limits_make_the_solver_panic(
            lims in proptest::collection::vec(limits(), 3),
            q0 in proptest::collection::vec(-20.0..20.0f64, 3),
            target in (-0.5..0.5f64, -0.5..0.5f64, -0.5..0.5f64),
        ) {
            let axes = [Vector3::z(), Vector3::y(), Vector3::x()];
            let joints = lims
                .iter()
                .zip(axes)
                .map(|(l, a)| Joint::revolute("j", a, *l, Isometry3::translation(0.2, 0.0, 0.05)))
                .collect();
            let chain = Chain::new(Isometry3::identity(), joints).unwrap();
            let solver = IkSolver::new(IkOptions { max_attempts: 6, ..IkOptions::default() });
            let target = Isometry3::translation(target.0, target.1, target.2);
            for task in [Task::Pose, Task::Position] {
                if let Ok(sol) = solver.solve_task(&chain, &target, task, &q0) {
                    prop_assert!(chain.within_limits(&sol.q, 0.0));
                    prop_assert!(sol.position_residual <= 1e-6);
                }
            }
        }
    }
}

//! The solver's public behaviour on small cases: typed errors, odd limits, tiny chains, and
//! which method a chain gets; the statistical tests are in `ik_success_rate.rs` and
//! `closed_form.rs`.

// Test code unwraps: a panic is a failing test with its message.
#![allow(clippy::unwrap_used)]

use nalgebra::{Isometry3, Vector3};
use stationarm_kinematics::fixtures::stationarm as stationarm_chain;
use stationarm_kinematics::{
    Chain, ChainError, IkError, IkMethod, IkOptions, IkSolver, Joint, Task,
};

fn distance(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).powi(2))
        .sum::<f64>()
        .sqrt()
}

#[test]
fn solves_a_pose_from_a_nearby_start_and_stays_close() {
    let chain = stationarm_chain();
    let q_true = [0.2, 0.3, 0.6, 1.4, 0.5, -0.2, 0.1];
    let target = chain.fk(&q_true).unwrap();
    let start = [0.25, 0.25, 0.55, 1.35, 0.55, -0.15, 0.15];
    let sol = IkSolver::default().solve(&chain, &target, &start).unwrap();
    assert!(sol.position_residual < 1e-9 && sol.orientation_residual < 1e-9);
    // The closest solution on the self-motion manifold is at least as close as q_true.
    assert!(distance(&sol.q, &start) <= distance(&q_true, &start) + 1e-9);
}

#[test]
fn beyond_reach_is_a_typed_error_without_attempts() {
    let chain = stationarm_chain();
    let target = Isometry3::translation(0.0, 0.0, 0.9);
    match IkSolver::default().solve(&chain, &target, &[0.0; 7]) {
        Err(IkError::Unreachable {
            attempts: 0,
            position_residual_m,
            ..
        }) => {
            assert!(position_residual_m > 0.2)
        }
        other => panic!("expected Unreachable, got {other:?}"),
    }
}

#[test]
fn fk_and_solve_refuse_a_wrong_length_vector_alike() {
    let chain = stationarm_chain();
    let solver = IkSolver::default();
    let target = Isometry3::identity();
    let want = IkError::DimensionMismatch {
        expected: 7,
        got: 3,
    };
    assert_eq!(solver.solve(&chain, &target, &[0.0; 3]).unwrap_err(), want);
    assert_eq!(
        solver.solve_all(&chain, &target, &[0.0; 3], 4).unwrap_err(),
        want
    );
    assert_eq!(solver.track(&chain, &target, &[0.0; 3]).unwrap_err(), want);
    let task = Task::Position;
    assert_eq!(
        solver
            .solve_task(&chain, &target, task, &[0.0; 3])
            .unwrap_err(),
        want
    );
    assert_eq!(
        chain.fk(&[0.0; 3]).unwrap_err(),
        ChainError::DimensionMismatch {
            expected: 7,
            got: 3
        }
    );
}

#[test]
fn rotation_weight_zero_does_not_make_every_solve_fail() {
    let chain = stationarm_chain();
    let solver = IkSolver::new(IkOptions {
        rotation_weight: 0.0,
        ..IkOptions::default()
    });
    let q_true = [0.2, 0.3, 0.6, 1.4, 0.5, -0.2, 0.1];
    let target = chain.fk(&q_true).unwrap();
    let sol = solver.solve(&chain, &target, &[0.0; 7]).unwrap();
    assert!(sol.position_residual <= 1e-9, "{sol:?}");
    // An unreachable target reports finite best residuals, not ∞ or NaN.
    let away = Isometry3::translation(0.0, 0.0, 0.61) * chain.fk(&[0.0; 7]).unwrap().rotation;
    let inside = Isometry3::translation(0.0, 0.0, 0.0);
    for target in [away, inside] {
        if let Err(IkError::Unreachable {
            position_residual_m,
            orientation_residual_rad,
            ..
        }) = solver.solve(&chain, &target, &[0.0; 7])
        {
            assert!(position_residual_m.is_finite() && orientation_residual_rad.is_finite());
        }
    }
}

#[test]
fn bad_options_and_tasks_are_typed_errors() {
    let chain = stationarm_chain();
    let target = chain.fk(&[0.1; 7]).unwrap();
    for w in [-1.0, f64::NAN, f64::INFINITY] {
        let solver = IkSolver::new(IkOptions {
            rotation_weight: w,
            ..IkOptions::default()
        });
        let err = solver.solve(&chain, &target, &[0.0; 7]).unwrap_err();
        assert!(matches!(err, IkError::InvalidOptions { .. }), "{err}");
    }
    let task = Task::PositionAxis {
        axis: nalgebra::Unit::new_unchecked(Vector3::new(f64::NAN, 0.0, 1.0)),
    };
    let err = IkSolver::default()
        .solve_task(&chain, &target, task, &[0.0; 7])
        .unwrap_err();
    assert!(matches!(err, IkError::InvalidTask { .. }), "{err}");
}

fn one_joint(limits: (f64, f64)) -> Chain {
    let j = Joint::revolute(
        "j",
        Vector3::z(),
        limits,
        Isometry3::translation(0.3, 0.0, 0.0),
    );
    Chain::new(Isometry3::identity(), vec![j]).unwrap()
}

#[test]
fn continuous_joints_do_not_panic_and_solutions_take_the_nearest_turn() {
    let inf = f64::INFINITY;
    let chain = one_joint((-inf, inf));
    let target = chain.fk(&[2.5]).unwrap();
    let solver = IkSolver::default();
    // Twenty turns away: the answer is the equivalent nearest the current configuration.
    let q0 = 20.0 * std::f64::consts::TAU;
    let sol = solver.solve(&chain, &target, &[q0]).unwrap();
    assert!((sol.q[0] - (2.5 + q0)).abs() < 1e-9, "{:?}", sol.q);
    // Random starts on continuous and half-bounded joints.
    for limits in [(-inf, inf), (-inf, 3.0), (-3.0, inf)] {
        let chain = one_joint(limits);
        let target = chain.fk(&[-2.9]).unwrap();
        let all = solver.solve_all(&chain, &target, &[0.0], 8).unwrap();
        assert!(all.iter().all(|s| chain.within_limits(&s.q, 0.0)));
        assert!(solver
            .solve(&chain, &Isometry3::translation(0.0, 0.0, 0.1), &[0.0])
            .is_err());
    }
}

#[test]
fn fixed_joints_do_not_panic() {
    let chain = one_joint((0.4, 0.4));
    let solver = IkSolver::default();
    let sol = solver
        .solve(&chain, &chain.fk(&[0.4]).unwrap(), &[3.0])
        .unwrap();
    assert_eq!(sol.q, vec![0.4]);
    match solver.solve(&chain, &chain.fk(&[0.5]).unwrap(), &[0.4]) {
        Err(IkError::Unreachable { attempts: 1, .. }) => {}
        other => panic!("expected Unreachable after one attempt, got {other:?}"),
    }
}

#[test]
fn a_chain_of_no_joints_solves_its_own_pose_and_nothing_else() {
    let base = Isometry3::translation(0.1, 0.2, 0.3);
    let chain = Chain::new(base, vec![]).unwrap();
    let solver = IkSolver::default();
    let sol = solver.solve(&chain, &base, &[]).unwrap();
    assert!(sol.q.is_empty() && sol.position_residual == 0.0);
    for task in [Task::Pose, Task::Position, Task::position_and_z_axis()] {
        let far = Isometry3::translation(0.1, 0.2, 0.4);
        let err = solver.solve_task(&chain, &far, task, &[]).unwrap_err();
        assert!(matches!(err, IkError::Unreachable { .. }), "{err}");
    }
}

#[test]
fn the_method_is_the_closed_form_only_for_full_poses_of_a_known_layout() {
    let solver = IkSolver::default();
    for chain in [stationarm_chain(), stationarm_chain().reversed()] {
        assert_eq!(solver.method(&chain), IkMethod::ClosedForm);
        assert_eq!(
            solver.method_task(&chain, Task::Position),
            IkMethod::Numeric
        );
        // The layout detected once serves a clone of the chain and of the solver alike.
        assert_eq!(solver.clone().method(&chain.clone()), IkMethod::ClosedForm);
    }
    let numeric = IkSolver::new(IkOptions {
        closed_form: false,
        ..IkOptions::default()
    });
    assert_eq!(numeric.method(&stationarm_chain()), IkMethod::Numeric);
    let no_rotation = IkSolver::new(IkOptions {
        rotation_weight: 0.0,
        ..IkOptions::default()
    });
    assert_eq!(no_rotation.method(&stationarm_chain()), IkMethod::Numeric);
    let position = IkSolver::new(IkOptions {
        task: Task::Position,
        ..IkOptions::default()
    });
    assert_eq!(position.method(&stationarm_chain()), IkMethod::Numeric);
    let seed = stationarm_kinematics::fixtures::seed_report();
    assert_eq!(solver.method(&seed), IkMethod::Numeric);
    assert_eq!(IkMethod::ClosedForm.to_string(), "closed form");
    assert_eq!(IkMethod::Numeric.to_string(), "numeric");
}

#[test]
fn a_chain_changed_after_a_solve_is_detected_afresh() {
    // The solver remembers layouts by the chain's parameters: one that no longer has the
    // layout (a pitch axis tilted) is numeric, and the original is still the closed form.
    let solver = IkSolver::default();
    let chain = stationarm_chain();
    assert_eq!(solver.method(&chain), IkMethod::ClosedForm);
    let mut joints = chain.joints().to_vec();
    joints[3].axis =
        nalgebra::Unit::new_normalize(joints[3].axis.into_inner() + Vector3::x() * 1e-3);
    let tilted = Chain::new(*chain.base(), joints).unwrap();
    assert_eq!(solver.method(&tilted), IkMethod::Numeric);
    assert_eq!(solver.method(&chain), IkMethod::ClosedForm);
    let q = [0.2, 0.3, 0.6, 1.4, 0.5, -0.2, 0.1];
    let sol = solver.solve(&tilted, &tilted.fk(&q).unwrap(), &q).unwrap();
    assert!(sol.position_residual <= 1e-9 && sol.orientation_residual <= 1e-9);
}

//! IK tasks other than the full pose: position only, position plus a tool axis, weighted rows,
//! and tasks with more equations than the chain has joints.

// Test code unwraps: a panic is a failing test with its message.
#![allow(clippy::unwrap_used)]

use nalgebra::{Isometry3, UnitQuaternion, Vector3};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use stationarm_kinematics::{fixtures, Chain, IkError, IkSolver, Task};

const PI: f64 = std::f64::consts::PI;

fn random_q(chain: &Chain, rng: &mut ChaCha8Rng) -> Vec<f64> {
    chain
        .joints()
        .iter()
        .map(|j| rng.gen_range(j.limits.0.max(-PI)..=j.limits.1.min(PI)))
        .collect()
}

/// The stationarm's first five joints (roll, yaw, pitch, elbow, wrist pitch): its tip is the
/// frame after the wrist pitch, whose z axis all five joints can point.
fn five_joint_arm() -> Chain {
    let arm = fixtures::stationarm();
    Chain::new(*arm.base(), arm.joints()[..5].to_vec()).unwrap()
}

/// Angle between the z axes of two frames (atan2: `Vector3::angle` uses `acos`, which cannot
/// resolve angles below ~1e-8).
fn axis_angle(a: &Isometry3<f64>, b: &Isometry3<f64>) -> f64 {
    let (za, zb) = (a.rotation * Vector3::z(), b.rotation * Vector3::z());
    za.cross(&zb).norm().atan2(za.dot(&zb))
}

#[test]
fn dimensions_of_the_tasks() {
    assert_eq!(Task::Pose.dimension(), 6);
    assert_eq!(Task::Position.dimension(), 3);
    assert_eq!(Task::position_and_z_axis().dimension(), 5);
}

#[test]
fn position_only_on_the_seed_report_arm() {
    let chain = fixtures::seed_report();
    let solver = IkSolver::default();
    let mut rng = ChaCha8Rng::seed_from_u64(21);
    let trials = 10_000;
    let mut solved = 0;
    for _ in 0..trials {
        let target = chain.fk(&random_q(&chain, &mut rng)).unwrap();
        let start = random_q(&chain, &mut rng);
        let Ok(sol) = solver.solve_task(&chain, &target, Task::Position, &start) else {
            continue;
        };
        let tip = chain.fk(&sol.q).unwrap();
        if (tip.translation.vector - target.translation.vector).norm() <= 1e-9 {
            solved += 1;
        }
    }
    let rate = solved as f64 / trials as f64;
    assert!(rate >= 0.999, "solved {solved}/{trials}");
}

#[test]
fn position_and_tool_axis_on_a_five_joint_arm_leave_the_roll_free() {
    let chain = five_joint_arm();
    let solver = IkSolver::default();
    let task = Task::position_and_z_axis();
    let mut rng = ChaCha8Rng::seed_from_u64(22);
    let trials = 300;
    let mut solved = 0;
    for _ in 0..trials {
        // Any roll about the tool axis: the target's rotation about its own z does not matter.
        let roll = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), rng.gen_range(-PI..PI));
        let target = chain.fk(&random_q(&chain, &mut rng)).unwrap() * roll;
        let start = random_q(&chain, &mut rng);
        let Ok(sol) = solver.solve_task(&chain, &target, task, &start) else {
            continue;
        };
        let tip = chain.fk(&sol.q).unwrap();
        let dp = (tip.translation.vector - target.translation.vector).norm();
        assert!(chain.within_limits(&sol.q, 0.0));
        if dp <= 1e-9 && axis_angle(&tip, &target) <= 1e-9 {
            solved += 1;
        }
    }
    assert!(
        solved as f64 >= 0.99 * trials as f64,
        "solved {solved}/{trials}"
    );
}

#[test]
fn position_and_tool_axis_on_the_seven_joint_arm_stays_close_to_the_current_configuration() {
    let chain = fixtures::stationarm();
    let q_true = [0.2, 0.3, 0.6, 1.4, 0.5, -0.2, 0.1];
    let start = [0.25, 0.25, 0.55, 1.35, 0.55, -0.15, 0.15];
    let roll = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), 1.0);
    let target = chain.fk(&q_true).unwrap() * roll;
    let solver = IkSolver::default();
    let sol = solver
        .solve_task(&chain, &target, Task::position_and_z_axis(), &start)
        .unwrap();
    let tip = chain.fk(&sol.q).unwrap();
    assert!((tip.translation.vector - target.translation.vector).norm() <= 1e-9);
    assert!(axis_angle(&tip, &target) <= 1e-9);
    // Two redundant dimensions now: the solution is at least as close as q_true.
    let dist = |a: &[f64], b: &[f64]| {
        a.iter()
            .zip(b)
            .map(|(x, y)| (x - y).powi(2))
            .sum::<f64>()
            .sqrt()
    };
    assert!(dist(&sol.q, &start) <= dist(&q_true, &start) + 1e-9);
}

#[test]
fn a_full_pose_for_a_four_joint_arm_is_unreachable_unless_it_lies_on_the_arm() {
    let chain = fixtures::seed_report();
    let solver = IkSolver::default();
    let q = [0.3, -1.2, 0.8, 2.0];
    let on_arm = chain.fk(&q).unwrap();
    // A pose the arm reaches is solved, 6 equations for 4 joints notwithstanding.
    let sol = solver.solve(&chain, &on_arm, &[0.0; 4]).unwrap();
    let e = stationarm_kinematics::pose_error(&chain.fk(&sol.q).unwrap(), &on_arm);
    assert!(e.norm() <= 1e-9, "{e}");
    // The same position turned about an axis the arm cannot turn about is not.
    let tilted = on_arm * UnitQuaternion::from_axis_angle(&Vector3::x_axis(), 0.5);
    match solver.solve(&chain, &tilted, &[0.0; 4]) {
        Err(IkError::Unreachable {
            position_residual_m,
            orientation_residual_rad,
            attempts,
        }) => {
            assert!(attempts > 0);
            assert!(position_residual_m.is_finite() && orientation_residual_rad.is_finite());
            assert!(orientation_residual_rad > 1e-3);
        }
        other => panic!("expected Unreachable, got {other:?}"),
    }
}

#[test]
fn tasks_on_a_chain_of_no_joints() {
    let base = Isometry3::translation(0.0, 0.0, 0.2);
    let chain = Chain::new(base, vec![]).unwrap();
    let solver = IkSolver::default();
    for task in [Task::Pose, Task::Position, Task::position_and_z_axis()] {
        assert!(solver
            .solve_task(&chain, &base, task, &[])
            .unwrap()
            .q
            .is_empty());
        let off = Isometry3::translation(0.0, 0.05, 0.1);
        let err = solver.solve_task(&chain, &off, task, &[]).unwrap_err();
        assert!(
            matches!(err, IkError::Unreachable { attempts: 1, .. }),
            "{err}"
        );
    }
}

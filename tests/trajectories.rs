//! Trajectories: every sample within the velocity and acceleration limits, starting and ending
//! at rest at the right configuration, for the point-to-point profiles, the spline through via
//! points and the straight Cartesian lines.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use stationarm::kinematics::{stationarm_chain, IkSolver};
use stationarm::trajectory::{
    CartesianLine, CubicSpline, JointLimits, JointTrajectory, PointToPoint, Profile,
};

const DT: f64 = 1e-3;

/// Checks rest-to-rest, end points and limits. `acc_window` is the finite-difference spacing
/// used for acceleration (s).
fn check(
    traj: &dyn JointTrajectory,
    start: &[f64],
    goal: &[f64],
    limits: &[JointLimits],
    acc_window: f64,
) {
    let t_end = traj.duration();
    assert!(t_end > 0.0);
    for (a, b) in traj.position(0.0).iter().zip(start) {
        assert!((a - b).abs() < 1e-9, "starts at {a}, expected {b}");
    }
    for (a, b) in traj.position(t_end).iter().zip(goal) {
        assert!((a - b).abs() < 1e-9, "ends at {a}, expected {b}");
    }
    for v in traj.velocity(0.0).iter().chain(traj.velocity(t_end).iter()) {
        assert!(v.abs() < 1e-9, "not at rest at an end: {v}");
    }
    let n = (t_end / DT).ceil() as usize;
    for k in 0..=n {
        let t = (k as f64 * DT).min(t_end);
        let v = traj.velocity(t);
        for (j, l) in limits.iter().enumerate() {
            assert!(
                v[j].abs() <= l.velocity * (1.0 + 1e-6),
                "joint {j} at {t:.3}s: {} rad/s",
                v[j]
            );
        }
        // Position derivative agrees with the reported velocity.
        if t + DT <= t_end {
            let (p0, p1) = (traj.position(t), traj.position(t + DT));
            for j in 0..limits.len() {
                let fd = (p1[j] - p0[j]) / DT;
                assert!(
                    fd.abs() <= limits[j].velocity * (1.0 + 1e-3),
                    "joint {j}: finite-difference speed {fd}"
                );
            }
        }
        if t + acc_window <= t_end {
            let (v0, v1) = (traj.velocity(t), traj.velocity(t + acc_window));
            for j in 0..limits.len() {
                let a = (v1[j] - v0[j]) / acc_window;
                assert!(
                    a.abs() <= limits[j].acceleration * (1.0 + 1e-3),
                    "joint {j} at {t:.3}s: {a} rad/s^2"
                );
            }
        }
    }
}

fn random_q(rng: &mut ChaCha8Rng) -> Vec<f64> {
    stationarm_chain()
        .joints
        .iter()
        .map(|j| rng.gen_range(j.limits.0 * 0.8..j.limits.1 * 0.8))
        .collect()
}

#[test]
fn point_to_point_moves_are_synchronised_and_within_limits() {
    let mut rng = ChaCha8Rng::seed_from_u64(1);
    for _ in 0..50 {
        let limits: Vec<JointLimits> = (0..7)
            .map(|_| JointLimits {
                velocity: rng.gen_range(0.2..2.0),
                acceleration: rng.gen_range(0.2..4.0),
            })
            .collect();
        let (a, b) = (random_q(&mut rng), random_q(&mut rng));
        for profile in [Profile::Trapezoid, Profile::Quintic] {
            let traj = PointToPoint::new(&a, &b, &limits, profile).unwrap();
            check(&traj, &a, &b, &limits, DT);
            // Synchronised: every joint is on the straight line between a and b.
            let mid = traj.position(0.37 * traj.duration());
            let s: Vec<f64> = (0..7)
                .filter(|&j| (b[j] - a[j]).abs() > 1e-6)
                .map(|j| (mid[j] - a[j]) / (b[j] - a[j]))
                .collect();
            assert!(
                s.windows(2).all(|w| (w[0] - w[1]).abs() < 1e-9),
                "joints out of step: {s:?}"
            );
        }
    }
}

#[test]
fn spline_through_via_points_is_within_limits() {
    let mut rng = ChaCha8Rng::seed_from_u64(2);
    let limits = vec![
        JointLimits {
            velocity: 0.5,
            acceleration: 0.8
        };
        7
    ];
    for waypoints in 2..6 {
        let points: Vec<Vec<f64>> = (0..waypoints).map(|_| random_q(&mut rng)).collect();
        let spline = CubicSpline::through(&points, &limits).unwrap();
        check(&spline, &points[0], points.last().unwrap(), &limits, DT);
        for (t, p) in spline.knot_times().iter().zip(&points) {
            for (a, b) in spline.position(*t).iter().zip(p) {
                assert!((a - b).abs() < 1e-9, "spline misses a via point");
            }
        }
    }
}

#[test]
fn cartesian_line_is_straight_and_within_limits() {
    let chain = stationarm_chain();
    let solver = IkSolver::default();
    let limits = vec![
        JointLimits {
            velocity: 0.5,
            acceleration: 0.8
        };
        7
    ];
    let q0 = [0.3, 0.2, 0.5, 1.6, 0.7, -0.1, 0.4];
    let start = chain.fk(&q0);
    // 4 cm along the foot's own axis: a lift-off.
    let goal = start * nalgebra::Translation3::new(0.0, 0.0, 0.04);
    for profile in [Profile::Trapezoid, Profile::Quintic] {
        let line = CartesianLine::new(&chain, &solver, &q0, &goal, &limits, profile, 0.03, 0.0005)
            .unwrap();
        let goal_q = line.end().to_vec();
        // Acceleration over a 20 ms window: the line is piecewise linear on a 0.5 mm grid.
        check(&line, &q0, &goal_q, &limits, 0.02);
        let dir = (goal.translation.vector - start.translation.vector).normalize();
        let n = (line.duration() / 0.01) as usize;
        for k in 0..=n {
            let tip = chain.fk(&line.position(k as f64 * 0.01));
            let off = tip.translation.vector - start.translation.vector;
            let lateral = (off - dir * off.dot(&dir)).norm();
            assert!(lateral < 1e-6, "foot leaves the line by {lateral} m");
            let turn = (tip.rotation * start.rotation.inverse()).angle();
            assert!(turn < 1e-6, "foot turns by {turn} rad on a straight line");
        }
        let speed_limit_time = 0.04 / 0.03;
        assert!(
            line.duration() >= speed_limit_time,
            "faster than the Cartesian speed limit"
        );
    }
}

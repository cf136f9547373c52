//! Checks shared by the trajectory tests: rest to rest, limits at every sample (from
//! `velocity()`, `acceleration()` and finite differences), `acceleration()` as the derivative
//! of `velocity()`, and synchronised start and stop.

#![allow(dead_code)]

use rand::Rng;
use rand_chacha::ChaCha8Rng;
use stationarm_kinematics::fixtures;
use stationarm_kinematics::trajectory::{JointLimits, JointTrajectory};

/// Samples per trajectory.
pub const SAMPLES: usize = 2000;

/// `n` joints with the same limits (rad/s, rad/s²).
pub fn same_limits(velocity: f64, acceleration: f64, n: usize) -> Vec<JointLimits> {
    vec![
        JointLimits {
            velocity,
            acceleration,
        };
        n
    ]
}

/// Random limits for 7 joints: 0.2–2 rad/s, 0.2–4 rad/s².
pub fn random_limits(rng: &mut ChaCha8Rng) -> Vec<JointLimits> {
    (0..7)
        .map(|_| JointLimits {
            velocity: rng.gen_range(0.2..2.0),
            acceleration: rng.gen_range(0.2..4.0),
        })
        .collect()
}

/// A random configuration of the stationarm, within 80 % of its joint limits (rad).
pub fn random_q(rng: &mut ChaCha8Rng) -> Vec<f64> {
    fixtures::stationarm()
        .joints()
        .iter()
        .map(|j| rng.gen_range(j.limits.0 * 0.8..j.limits.1 * 0.8))
        .collect()
}

/// Sample times `T·(k + 0.37)/SAMPLES`, off any symmetric phase boundary, plus 0 and `T`.
pub fn sample_times(duration: f64) -> Vec<f64> {
    let mut t: Vec<f64> = (0..SAMPLES)
        .map(|k| duration * (k as f64 + 0.37) / SAMPLES as f64)
        .collect();
    t.insert(0, 0.0);
    t.push(duration);
    t
}

fn assert_close(got: &[f64], want: &[f64], tol: f64, what: &str) {
    assert_eq!(got.len(), want.len(), "{what}: wrong length");
    for (j, (g, w)) in got.iter().zip(want).enumerate() {
        assert!((g - w).abs() <= tol, "{what}, joint {j}: {g} != {w}");
    }
}

/// A finite positive duration; exactly `start` at rest at 0 s and `goal` at rest at `T` (rad,
/// within 1e-9), and clamped outside `[0, T]`.
pub fn assert_rest_to_rest(traj: &dyn JointTrajectory, start: &[f64], goal: &[f64]) {
    let t_end = traj.duration();
    assert!(t_end.is_finite() && t_end > 0.0, "duration {t_end} s");
    assert_close(&traj.position(0.0), start, 1e-9, "start");
    assert_close(&traj.position(t_end), goal, 1e-9, "goal");
    assert_close(&traj.position(-1.0), start, 1e-9, "before the start");
    assert_close(&traj.position(t_end + 1.0), goal, 1e-9, "after the end");
    let rest = vec![0.0; start.len()];
    assert_close(&traj.velocity(0.0), &rest, 1e-9, "speed at the start");
    assert_close(&traj.velocity(t_end), &rest, 1e-9, "speed at the end");
    assert_close(
        &traj.velocity(t_end + 1.0),
        &rest,
        1e-9,
        "speed after the end",
    );
}

/// Every sample within the velocity and acceleration limits, by `velocity()` and
/// `acceleration()` (1e-9 relative slack) and by finite differences of `position()` and
/// `velocity()` over one sample spacing (1e-6 relative slack: a difference quotient is a mean
/// of the derivative, so it obeys the same bound).
pub fn assert_within_limits(traj: &dyn JointTrajectory, limits: &[JointLimits]) {
    let t_end = traj.duration();
    let dt = t_end / SAMPLES as f64;
    for t in sample_times(t_end) {
        let (v, a) = (traj.velocity(t), traj.acceleration(t));
        for (j, l) in limits.iter().enumerate() {
            assert!(
                v[j].abs() <= l.velocity * (1.0 + 1e-9),
                "joint {j} at {t} s: {} rad/s > {}",
                v[j],
                l.velocity
            );
            assert!(
                a[j].abs() <= l.acceleration * (1.0 + 1e-9),
                "joint {j} at {t} s: {} rad/s^2 > {}",
                a[j],
                l.acceleration
            );
        }
        if t + dt > t_end {
            continue;
        }
        let (p0, p1) = (traj.position(t), traj.position(t + dt));
        let (v0, v1) = (traj.velocity(t), traj.velocity(t + dt));
        for (j, l) in limits.iter().enumerate() {
            let fd_v = (p1[j] - p0[j]) / dt;
            let fd_a = (v1[j] - v0[j]) / dt;
            assert!(
                fd_v.abs() <= l.velocity * (1.0 + 1e-6),
                "joint {j} at {t} s: finite-difference speed {fd_v} rad/s"
            );
            assert!(
                fd_a.abs() <= l.acceleration * (1.0 + 1e-6),
                "joint {j} at {t} s: finite-difference acceleration {fd_a} rad/s^2"
            );
        }
    }
}

/// `acceleration()` equals the central difference of `velocity()` (window `2·1e-5·T`) and
/// `velocity()` the central difference of `position()`, wherever `acceleration()` does not
/// jump inside the window (by more than 1e-3 of the limit). At least half the samples must be
/// compared, so a trajectory cannot pass by jumping everywhere.
pub fn assert_derivatives_agree(traj: &dyn JointTrajectory, limits: &[JointLimits]) {
    let t_end = traj.duration();
    let h = 1e-5 * t_end;
    let mut compared = 0;
    for t in sample_times(t_end) {
        if t < h || t > t_end - h {
            continue;
        }
        let (a_m, a_0, a_p) = (
            traj.acceleration(t - h),
            traj.acceleration(t),
            traj.acceleration(t + h),
        );
        let jumps = limits
            .iter()
            .enumerate()
            .any(|(j, l)| (a_p[j] - a_m[j]).abs() > 1e-3 * l.acceleration);
        if jumps {
            continue;
        }
        compared += 1;
        let (v_m, v_0, v_p) = (traj.velocity(t - h), traj.velocity(t), traj.velocity(t + h));
        let (p_m, p_p) = (traj.position(t - h), traj.position(t + h));
        for (j, l) in limits.iter().enumerate() {
            let fd_a = (v_p[j] - v_m[j]) / (2.0 * h);
            let fd_v = (p_p[j] - p_m[j]) / (2.0 * h);
            assert!(
                (fd_a - a_0[j]).abs() <= 1e-6 * l.acceleration,
                "joint {j} at {t} s: acceleration() {} but d/dt velocity() {fd_a}",
                a_0[j]
            );
            assert!(
                (fd_v - v_0[j]).abs() <= 1e-6 * l.velocity,
                "joint {j} at {t} s: velocity() {} but d/dt position() {fd_v}",
                v_0[j]
            );
        }
    }
    assert!(
        compared >= SAMPLES / 2,
        "only {compared} of {SAMPLES} samples free of acceleration jumps"
    );
}

/// All joints start and stop together: every joint that moves on the first leg (`first`, rad)
/// is already moving at 0.1 % of the duration, and every joint that moves on the last leg
/// (`last`) is still moving at 99.9 % (a joint on its own, shorter time law would be at rest
/// there). Only "moving" is checked, not the direction: a spline may overshoot and come back.
pub fn assert_synchronised(traj: &dyn JointTrajectory, first: &[f64], last: &[f64]) {
    let t_end = traj.duration();
    let (early, late) = (traj.velocity(1e-3 * t_end), traj.velocity(0.999 * t_end));
    for j in 0..first.len() {
        if first[j] != 0.0 {
            assert!(early[j] != 0.0, "joint {j} has not started at 0.1 %");
        }
        if last[j] != 0.0 {
            assert!(late[j] != 0.0, "joint {j} has stopped before 99.9 %");
        }
    }
}

/// `b − a`, rad.
pub fn diff(a: &[f64], b: &[f64]) -> Vec<f64> {
    b.iter().zip(a).map(|(b, a)| b - a).collect()
}

/// All the checks for a rest-to-rest trajectory through `waypoints`.
pub fn assert_good(traj: &dyn JointTrajectory, waypoints: &[Vec<f64>], limits: &[JointLimits]) {
    let m = waypoints.len();
    assert_rest_to_rest(traj, &waypoints[0], &waypoints[m - 1]);
    assert_within_limits(traj, limits);
    assert_derivatives_agree(traj, limits);
    assert_synchronised(
        traj,
        &diff(&waypoints[0], &waypoints[1]),
        &diff(&waypoints[m - 2], &waypoints[m - 1]),
    );
}

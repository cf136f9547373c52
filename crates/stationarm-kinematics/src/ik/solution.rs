//! What counts as a solution, and how close it is: the one set of measures both solvers use —
//! pose error and residuals, the tolerances, joint-space distance, bringing values inside the
//! joint limits and choosing among full-turn equivalents (limits may be infinite or equal; no
//! legal limit makes these panic) — and [`IkSolution`], what a solve returns.

use nalgebra::{Isometry3, Vector6};

use crate::chain::{Chain, Joint};

const TAU: f64 = std::f64::consts::TAU;

/// A full-pose solution counts when its tip is within this of the target, metres and radians.
pub const POSE_TOLERANCE: f64 = 1e-9;

/// A joint value this far (rad) outside a limit still counts as on it (and is clamped onto it).
pub(crate) const LIMIT_SLACK: f64 = 1e-12;

/// Solutions closer than this (rad, joint-space distance) are the same one.
pub(crate) const DISTINCT: f64 = 1e-3;

/// A converged IK solution.
#[derive(Debug, Clone, PartialEq)]
pub struct IkSolution {
    /// Joint vector, radians, within limits.
    pub q: Vec<f64>,
    /// Final position residual, metres (over the rows the task measures).
    pub position_residual: f64,
    /// Final orientation residual, radians (over the rows the task measures; 0 for
    /// [`Task::Position`](crate::Task::Position)).
    pub orientation_residual: f64,
}

impl IkSolution {
    /// `q` as a solution of the full pose `target`, when it reaches it within
    /// [`POSE_TOLERANCE`] (m and rad) and lies within the joint limits.
    pub(crate) fn of_pose(chain: &Chain, target: &Isometry3<f64>, q: Vec<f64>) -> Option<Self> {
        let (p, r) = residuals(chain, &q, target);
        let ok = p <= POSE_TOLERANCE && r <= POSE_TOLERANCE && chain.within_limits(&q, LIMIT_SLACK);
        ok.then_some(IkSolution {
            q,
            position_residual: p,
            orientation_residual: r,
        })
    }
}

/// Pose error `[p_t − p; log(R_t·Rᵀ)]` of `current` with respect to `target`, both in the same
/// frame: metres for the first three entries, radians (rotation vector) for the last three.
pub fn pose_error(current: &Isometry3<f64>, target: &Isometry3<f64>) -> Vector6<f64> {
    let dp = target.translation.vector - current.translation.vector;
    let dr = (target.rotation * current.rotation.inverse()).scaled_axis();
    Vector6::new(dp.x, dp.y, dp.z, dr.x, dr.y, dr.z)
}

/// Position (m) and orientation (rad) residuals of `q` (one value per joint) for `target`.
pub(crate) fn residuals(chain: &Chain, q: &[f64], target: &Isometry3<f64>) -> (f64, f64) {
    let e = pose_error(&chain.fk_unchecked(q), target);
    (e.fixed_rows::<3>(0).norm(), e.fixed_rows::<3>(3).norm())
}

/// Euclidean distance between joint vectors, radians.
pub(crate) fn distance(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .fold(0.0, |acc, (x, y)| acc + (x - y).powi(2))
        .sqrt()
}

/// Whether `x` (or a full-turn equivalent) lies within the joint's limits.
pub(crate) fn fits(joint: &Joint, x: f64) -> bool {
    nearest_turn(joint.limits.0, joint.limits.1, x, x).is_some()
}

/// Brings every value inside its joint's limits: a value off by whole turns wraps (to the
/// equivalent nearest it), otherwise it clamps to the nearer limit. A non-finite value becomes the limit nearest to zero.
pub(crate) fn clamp_to_limits(chain: &Chain, mut q: Vec<f64>) -> Vec<f64> {
    for (x, joint) in q.iter_mut().zip(chain.joints()) {
        let (lo, hi) = joint.limits;
        *x = match nearest_turn(lo, hi, *x, *x) {
            Some(v) => v,
            None if x.is_nan() => 0.0f64.clamp(lo, hi),
            None => x.clamp(lo, hi),
        };
    }
    q
}

/// The value equal to `x` modulo a full turn within `[lo, hi]` (widened by [`LIMIT_SLACK`] and
/// clamped back into it) closest to `r`; `None` when no equivalent fits.
///
/// The admissible turns are the integers `k` with `lo <= x + 2πk <= hi`, an interval (unbounded
/// for infinite limits); `|x + 2πk − r|` is convex in `k`, so the best one is the unconstrained
/// optimum `round((r − x)/2π)` clamped to that interval.
pub(crate) fn nearest_turn(lo: f64, hi: f64, x: f64, r: f64) -> Option<f64> {
    if lo <= x && x <= hi && (x - r).abs() <= std::f64::consts::PI {
        return Some(x); // the common case, without a division
    }
    if !x.is_finite() || !r.is_finite() {
        return None;
    }
    let k_min = ((lo - LIMIT_SLACK - x) / TAU).ceil();
    let k_max = ((hi + LIMIT_SLACK - x) / TAU).floor();
    if k_min > k_max {
        return None;
    }
    let k = ((r - x) / TAU).round().clamp(k_min, k_max);
    let v = (x + k * TAU).clamp(lo, hi);
    ((v - (x + k * TAU)).abs() <= 2.0 * LIMIT_SLACK).then_some(v)
}

/// [`nearest_turn`] for every joint: the configuration with the same pose, within limits,
/// closest to `q_ref` joint by joint (a value with no equivalent inside is left as it is).
pub(crate) fn nearest_equivalent(chain: &Chain, mut q: Vec<f64>, q_ref: &[f64]) -> Vec<f64> {
    for ((x, joint), r) in q.iter_mut().zip(chain.joints()).zip(q_ref) {
        *x = nearest_turn(joint.limits.0, joint.limits.1, *x, *r).unwrap_or(*x);
    }
    q
}

#[cfg(test)]
mod tests {
    use super::*;

    const INF: f64 = f64::INFINITY;

    #[test]
    fn continuous_joints_wrap_nowhere_and_pick_the_nearest_turn() {
        assert_eq!(nearest_turn(-INF, INF, 123.0, 123.0), Some(123.0));
        let near = nearest_turn(-INF, INF, 0.3 + 40.0 * TAU, 0.1).unwrap();
        assert!((near - 0.3).abs() < 1e-9, "{near}");
        // Half-bounded: the largest equivalent below the upper limit.
        let w = nearest_turn(-INF, 1.0, 1.5, 1.5).unwrap();
        assert!((w - (1.5 - TAU)).abs() < 1e-12);
        let w = nearest_turn(-1.0, INF, -1.5, -1.5).unwrap();
        assert!((w - (-1.5 + TAU)).abs() < 1e-12);
    }

    #[test]
    fn nearest_turn_stays_inside_and_takes_a_hair_outside_as_the_limit() {
        let lim = 170f64.to_radians();
        // In the forbidden gap of a ±170° joint: no equivalent.
        assert_eq!(nearest_turn(-lim, lim, 3.1, 0.0), None);
        assert_eq!(nearest_turn(-lim, lim, lim + 1e-13, 0.0), Some(lim));
        // A ±270° joint: the equivalent nearest the reference, either side of the overlap.
        let wide = 270f64.to_radians();
        let v = nearest_turn(-wide, wide, -3.0, 3.0).unwrap();
        assert!((v - (-3.0 + TAU)).abs() < 1e-12, "{v}");
        assert_eq!(nearest_turn(0.5, 0.5, 0.5, 3.0), Some(0.5));
    }

    #[test]
    fn fixed_and_narrow_joints_clamp_without_panicking() {
        let z = nalgebra::Vector3::z();
        let joint = |l| Joint::revolute("j", z, l, Isometry3::identity());
        let chain = Chain::new(Isometry3::identity(), vec![joint((0.5, 0.5))]).unwrap();
        assert_eq!(clamp_to_limits(&chain, vec![3.0]), vec![0.5]);
        assert_eq!(clamp_to_limits(&chain, vec![f64::NAN]), vec![0.5]);
        let half = Chain::new(Isometry3::identity(), vec![joint((-INF, 1.0))]).unwrap();
        let w = clamp_to_limits(&half, vec![1.5])[0];
        assert!((w - (1.5 - TAU)).abs() < 1e-12, "{w}");
    }
}

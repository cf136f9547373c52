//! Joint limits as the IK sees them: bringing values inside, choosing among full-turn
//! equivalents, and the interval random starts are drawn from.
//!
//! Every joint is revolute, so `q` and `q + 2πk` give the same pose. A joint's limits
//! `(lower, upper)` satisfy `lower <= upper` ([`Chain::new`] refuses anything else); either may
//! be infinite (`(-∞, ∞)` is a continuous joint) and `lower == upper` is a joint fixed in place.
//! Nothing here divides by the width of the limits or draws from an unbounded interval, so no
//! legal limit can make it panic.

use crate::chain::{Chain, Joint};

const TAU: f64 = std::f64::consts::TAU;
const PI: f64 = std::f64::consts::PI;

/// An angle equal to `x` modulo a full turn within `[lo, hi]`, if there is one: `x` itself when
/// it is inside, else the smallest equivalent above `lo` (or, with `lo = -∞`, the largest below
/// `hi`).
pub(crate) fn wrap_into(lo: f64, hi: f64, x: f64) -> Option<f64> {
    if !x.is_finite() {
        return None;
    }
    if lo <= x && x <= hi {
        return Some(x);
    }
    let c = if lo.is_finite() {
        lo + (x - lo).rem_euclid(TAU)
    } else {
        hi - (hi - x).rem_euclid(TAU)
    };
    (lo <= c && c <= hi).then_some(c)
}

/// Brings one value inside its joint's limits: a value off by whole turns wraps, otherwise it
/// clamps to the nearer limit. A non-finite value becomes the limit nearest to zero.
pub(crate) fn clamp_one(joint: &Joint, x: f64) -> f64 {
    let (lo, hi) = joint.limits;
    match wrap_into(lo, hi, x) {
        Some(v) => v,
        None if x.is_nan() => 0.0f64.clamp(lo, hi),
        None => x.clamp(lo, hi),
    }
}

/// [`clamp_one`] for every joint of `chain`.
pub(crate) fn clamp_to_limits(chain: &Chain, mut q: Vec<f64>) -> Vec<f64> {
    for (qi, j) in q.iter_mut().zip(chain.joints()) {
        *qi = clamp_one(j, *qi);
    }
    q
}

/// Whether `x` (or a full-turn equivalent) lies within the joint's limits.
pub(crate) fn fits(joint: &Joint, x: f64) -> bool {
    wrap_into(joint.limits.0, joint.limits.1, x).is_some()
}

/// The value equal to `x` modulo a full turn, within `[lo, hi]`, closest to `r`; `x` when no
/// equivalent is within the limits.
///
/// The admissible turns are the integers `k` with `lo <= x + 2πk <= hi`, an interval (unbounded
/// for infinite limits); `|x + 2πk − r|` is convex in `k`, so the best one is the unconstrained
/// optimum `round((r − x)/2π)` clamped to that interval.
pub(crate) fn nearest_equivalent_one(lo: f64, hi: f64, x: f64, r: f64) -> f64 {
    if !x.is_finite() || !r.is_finite() {
        return x;
    }
    let k_min = ((lo - x) / TAU).ceil();
    let k_max = ((hi - x) / TAU).floor();
    if k_min > k_max {
        return x;
    }
    let k = ((r - x) / TAU).round().clamp(k_min, k_max);
    let cand = x + k * TAU;
    if lo <= cand && cand <= hi {
        cand
    } else {
        x
    }
}

/// [`nearest_equivalent_one`] for every joint: the configuration with the same pose, within
/// limits, closest to `q_ref` joint by joint.
pub(crate) fn nearest_equivalent(chain: &Chain, mut q: Vec<f64>, q_ref: &[f64]) -> Vec<f64> {
    for ((qi, j), r) in q.iter_mut().zip(chain.joints()).zip(q_ref) {
        *qi = nearest_equivalent_one(j.limits.0, j.limits.1, *qi, *r);
    }
    q
}

/// The interval a random start draws joint values from, given the reference value `center`
/// (inside the limits).
///
/// * Finite limits at most two turns wide: the whole range (a joint wider than one turn, such
///   as ±270°, then starts on either side of its overlap).
/// * Otherwise (a continuous or half-bounded joint, or absurdly wide limits): one full turn,
///   `[center − π, center + π]`, slid inside the limits where one of them is finite. One turn
///   holds every angle once, and centring it on the reference keeps the draws near the current
///   configuration's winding rather than many turns away.
pub(crate) fn sample_interval(lo: f64, hi: f64, center: f64) -> (f64, f64) {
    if lo.is_finite() && hi.is_finite() && hi - lo <= 2.0 * TAU {
        return (lo, hi);
    }
    let c = if center.is_finite() { center } else { 0.0 };
    let (mut a, mut b) = (c - PI, c + PI);
    if b > hi {
        (a, b) = (hi - TAU, hi);
    }
    if a < lo {
        (a, b) = (lo, lo + TAU);
    }
    (a, b.min(hi))
}

#[cfg(test)]
mod tests {
    use super::*;

    const INF: f64 = f64::INFINITY;

    #[test]
    fn continuous_joints_wrap_nowhere_and_pick_the_nearest_turn() {
        assert_eq!(wrap_into(-INF, INF, 123.0), Some(123.0));
        let x = 0.3 + 40.0 * TAU;
        let near = nearest_equivalent_one(-INF, INF, x, 0.1);
        assert!((near - 0.3).abs() < 1e-9, "{near}");
        // Half-bounded: the largest equivalent below the upper limit.
        let w = wrap_into(-INF, 1.0, 1.5).unwrap();
        assert!((w - (1.5 - TAU)).abs() < 1e-12);
        let w = wrap_into(-1.0, INF, -1.5).unwrap();
        assert!((w - (-1.5 + TAU)).abs() < 1e-12);
    }

    #[test]
    fn fixed_and_narrow_joints_clamp_without_panicking() {
        let j = Joint::revolute(
            "fixed",
            nalgebra::Vector3::z(),
            (0.5, 0.5),
            nalgebra::Isometry3::identity(),
        );
        assert_eq!(clamp_one(&j, 3.0), 0.5);
        assert_eq!(clamp_one(&j, f64::NAN), 0.5);
        assert_eq!(nearest_equivalent_one(0.5, 0.5, 0.5, 3.0), 0.5);
        assert_eq!(sample_interval(0.5, 0.5, 0.5), (0.5, 0.5));
        // A value in the forbidden gap of a ±170° joint clamps to the nearer limit.
        let lim = 170f64.to_radians();
        assert_eq!(wrap_into(-lim, lim, 3.1), None);
    }

    #[test]
    fn sampling_intervals_are_finite_and_inside_the_limits() {
        for (lo, hi, c) in [
            (-INF, INF, 0.2),
            (-INF, 1.0, 0.9),
            (-1.0, INF, -0.9),
            (-1e300, 1e300, 5.0),
            (-3.0, 3.0, 0.0),
        ] {
            let (a, b) = sample_interval(lo, hi, c);
            assert!(
                a.is_finite() && b.is_finite() && a <= b,
                "{lo} {hi}: {a} {b}"
            );
            assert!(lo <= a && b <= hi);
            assert!(b - a <= 2.0 * TAU + 1e-12);
        }
    }
}

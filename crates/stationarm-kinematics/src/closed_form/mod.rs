//! Closed-form inverse kinematics for UR-type chains and for the stationarm's 7-joint Tianhe
//! layout (a UR-type chain behind one extra roll), for the full 6-D pose.
//!
//! * [`UrLayout`]: a six-joint chain whose axes, read from the chain alone, follow
//!   `axis1 ⟂ axis2 ∥ axis3 ∥ axis4 ⟂ axis5 ⟂ axis6` with axes 5 and 6 meeting (or the same
//!   pattern seen from the tip). [`UrLayout::solve_all`] returns every branch, up to 8, in the
//!   chain's own joint values. The derivation (after Hawkins' UR-5/UR-10 solution, written
//!   with Paden–Kahan subproblems on the chain's own axis lines) is in `ur.rs`.
//! * [`RedundantUr`]: a seven-joint chain whose first and/or last joint, held fixed, leaves a
//!   UR-type chain — the stationarm from either foot, both ways (shoulder roll or wrist roll
//!   held). The held joint is the redundancy parameter: [`RedundantUr::solve`] searches it
//!   (`search.rs`) for the configuration on the self-motion manifold closest to the current
//!   one — what the numeric solver's null-space descent converges to from a start in the
//!   right basin — and [`RedundantUr::branches`] gives the closest point of every branch.
//!   Each parametrisation is ill-conditioned near its own wrist singularity (its wrist roll
//!   parallel to its pitch axes), where the other one is not: the solve asks both unless the
//!   answer is near the current configuration and clear of both singularities.
//!
//! Detection costs a few microseconds and allocates; do it once per chain and keep the result
//! next to the chain ([`crate::Chain::closed_form`] does). The numeric solver
//! ([`crate::IkSolver`]) remains the fallback for every chain that is not detected.

mod family;
mod frame;
mod geom;
mod layout;
mod minimize;
mod polyline;
mod queue;
mod redundant;
mod resolve;
mod search;
mod ur;

use nalgebra::{Isometry3, Matrix6, Vector6};

use crate::chain::Chain;

pub use layout::DETECT_TOLERANCE;
pub use redundant::{RedundantUr, Q7};
pub use ur::{UrLayout, UrParams, Q6};

/// A solution counts when its tip is within this of the target, metres and radians.
pub const POSE_TOLERANCE: f64 = 1e-9;

/// Below this residual (m and rad) a closed-form solution is taken as it is, without Newton
/// polishing.
const POLISH_BELOW: f64 = 1e-12;

/// Newton steps tried when polishing.
const POLISH_STEPS: usize = 4;

/// A joint value this far (rad) outside a limit still counts as at the limit (and is clamped).
const LIMIT_SLACK: f64 = 1e-12;

const TAU: f64 = std::f64::consts::TAU;

/// Euclidean distance between joint vectors, radians.
pub(crate) fn distance(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).powi(2))
        .sum::<f64>()
        .sqrt()
}

/// The value equal to `x` modulo a full turn that lies within `limits` and is closest to
/// `reference`; `None` when no whole-turn shift of `x` fits the limits.
pub(crate) fn nearest_in_limits(x: f64, reference: f64, (lo, hi): (f64, f64)) -> Option<f64> {
    let lo_s = lo - LIMIT_SLACK;
    let hi_s = hi + LIMIT_SLACK;
    let k = ((reference - x) / TAU).round();
    // The whole-turn shift nearest the reference wins when it fits.
    let nearest = x + k * TAU;
    if nearest >= lo && nearest <= hi {
        return Some(nearest);
    }
    // The in-limit shifts nearest the reference bracket it; when the reference lies outside
    // the limits, the shifts nearest the limits are the candidates.
    let mut cands = [
        x + (k - 1.0) * TAU,
        x + k * TAU,
        x + (k + 1.0) * TAU,
        f64::NAN,
        f64::NAN,
    ];
    if lo.is_finite() {
        cands[3] = lo + (x - lo).rem_euclid(TAU);
    }
    if hi.is_finite() {
        cands[4] = hi - (hi - x).rem_euclid(TAU);
    }
    cands
        .into_iter()
        .filter(|v| *v >= lo_s && *v <= hi_s)
        .map(|v| v.clamp(lo, hi))
        .min_by(|a, b| (a - reference).abs().total_cmp(&(b - reference).abs()))
}

/// Brings each value inside its limits as the numeric solver does: whole turns when that fits,
/// else clamping.
pub(crate) fn clamp_to_limits(chain: &Chain, q: &[f64]) -> Vec<f64> {
    q.iter()
        .zip(chain.joints())
        .map(|(&qi, j)| {
            let (lo, hi) = j.limits;
            if qi >= lo && qi <= hi {
                return qi;
            }
            let wrapped = lo + (qi - lo).rem_euclid(TAU);
            if wrapped <= hi {
                wrapped
            } else {
                qi.clamp(lo, hi)
            }
        })
        .collect()
}

/// Pose error `[p_t − p; log(R_t Rᵀ)]`, as the numeric solver measures it.
fn pose_error(current: &Isometry3<f64>, target: &Isometry3<f64>) -> Vector6<f64> {
    let dp = target.translation.vector - current.translation.vector;
    let dr = (target.rotation * current.rotation.inverse()).scaled_axis();
    Vector6::new(dp.x, dp.y, dp.z, dr.x, dr.y, dr.z)
}

/// Position (m) and orientation (rad) residuals of `q` for `target`.
pub(crate) fn residuals(chain: &Chain, q: &[f64], target: &Isometry3<f64>) -> (f64, f64) {
    let e = pose_error(&chain.fk_unchecked(q), target);
    (e.fixed_rows::<3>(0).norm(), e.fixed_rows::<3>(3).norm())
}

/// What a Newton polish works on: a chain, a target, and the joint it must not move (the
/// redundancy parameter of a seven-joint chain; `None` for a six-joint chain).
pub(crate) struct PolishTarget<'a> {
    chain: &'a Chain,
    target: &'a Isometry3<f64>,
    fixed: Option<usize>,
}

impl<'a> PolishTarget<'a> {
    pub(crate) fn new(chain: &'a Chain, target: &'a Isometry3<f64>, fixed: Option<usize>) -> Self {
        Self {
            chain,
            target,
            fixed,
        }
    }

    fn residual(&self, q: &[f64]) -> f64 {
        let (p, r) = residuals(self.chain, q, self.target);
        p.max(r)
    }
}

/// Newton steps on the six free joints (`J Δq = e`) while they reduce the residual, from a
/// closed-form `q` whose residual is above [`POLISH_BELOW`]; returns the final residual
/// (larger of metres and radians). A closed-form solution is exact up to rounding except
/// near singular configurations or on a chain detected within a nonzero tolerance.
pub(crate) fn polish(goal: &PolishTarget, q: &mut [f64]) -> f64 {
    let mut res = goal.residual(q);
    if res <= POLISH_BELOW || q.len() > 8 {
        return res;
    }
    let mut cols = [0usize; 8];
    let mut n = 0;
    for i in (0..q.len()).filter(|&i| Some(i) != goal.fixed) {
        cols[n] = i;
        n += 1;
    }
    if n != 6 {
        return res;
    }
    let mut trial = [0.0f64; 8];
    for _ in 0..POLISH_STEPS {
        if res <= POLISH_BELOW {
            break;
        }
        let (tip, jac) = goal.chain.jacobian_unchecked(q);
        let e = pose_error(&tip, goal.target);
        let m = Matrix6::from_fn(|r, c| jac[(r, cols[c])]);
        let Some(dq) = m.lu().solve(&e) else { break };
        let trial = &mut trial[..q.len()];
        trial.copy_from_slice(q);
        for (k, &c) in cols[..6].iter().enumerate() {
            trial[c] += dq[k];
        }
        let r = goal.residual(trial);
        if r >= res {
            break;
        }
        q.copy_from_slice(trial);
        res = r;
    }
    res
}

//! The numeric core: Levenberg–Marquardt descent on a task's weighted error, joint limits as an
//! active set, and the null-space refinement toward a reference configuration ([the IK
//! guide](crate::ik_guide), §2).

use nalgebra::{DMatrix, DVector, Isometry3, Matrix6, Matrix6xX, Vector6};

use super::options::IkOptions;
use super::solution::{clamp_to_limits, distance, fits, nearest_equivalent, IkSolution};
use super::solution::{residuals, LIMIT_SLACK, POSE_TOLERANCE};
use super::task::{Objective, Residual, Task};
use crate::chain::Chain;

/// Damping floor `λ̄` of the descent.
const LAMBDA_BAR: f64 = 1e-6;
/// Gain of the pull toward the reference: 1 takes the whole null-space part of `q_ref − q` per
/// step (same fixed point as 0.5, reached in fewer steps).
const BETA: f64 = 1.0;

/// Adds `dq` to `q` and brings the result inside the limits.
fn step(chain: &Chain, mut q: Vec<f64>, dq: &DVector<f64>) -> Vec<f64> {
    for (qi, d) in q.iter_mut().zip(dq.iter()) {
        *qi += d;
    }
    clamp_to_limits(chain, q)
}

/// Levenberg–Marquardt from `q`; returns the last iterate and its residuals. Stops early once
/// the task's tolerances are met, or when the step is no longer finite.
pub(crate) fn descend(
    chain: &Chain,
    obj: &Objective,
    opts: &IkOptions,
    mut q: Vec<f64>,
) -> (Vec<f64>, Residual) {
    let (ptol, otol) = (opts.position_tolerance, opts.orientation_tolerance);
    for _ in 0..opts.max_iterations {
        let (tip, jac) = chain.jacobian_unchecked(&q);
        let (e, j, res) = obj.linearize(&tip, jac);
        if obj.accepts(&res, ptol, otol) {
            return (q, res);
        }
        match limited_step(chain, &q, (&e, &j, obj.dims()), opts.scaled_damping) {
            Some(dq) if dq.iter().all(|d| d.is_finite()) => q = step(chain, q, &dq),
            _ => break,
        }
    }
    let res = obj.residual(&chain.fk_unchecked(&q));
    (q, res)
}

/// `q` brought onto the full pose `target` within [`POSE_TOLERANCE`] inside the limits by at
/// most [`POLISH_STEPS`] descent steps (a closed-form answer needs them near singularities or on
/// a chain detected within a tolerance); `None` when it cannot be.
pub(crate) fn polish_pose(chain: &Chain, target: &Isometry3<f64>, q: Vec<f64>) -> Option<Vec<f64>> {
    let (p, r) = residuals(chain, &q, target);
    if p.max(r) <= POSE_TOLERANCE {
        return chain
            .within_limits(&q, LIMIT_SLACK)
            .then(|| clamp_to_limits(chain, q));
    }
    let opts = IkOptions {
        max_iterations: POLISH_STEPS,
        ..IkOptions::default()
    };
    let obj = Objective::new(Task::Pose, target, opts.rotation_weight);
    let (q, _) = descend(chain, &obj, &opts, clamp_to_limits(chain, q));
    IkSolution::of_pose(chain, target, q).map(|s| s.q)
}

/// Descent steps of [`polish_pose`].
const POLISH_STEPS: usize = 8;

/// `J·Jᵀ + v·I` (6 × 6, on the stack).
fn gram(j: &Matrix6xX<f64>, v: f64) -> Matrix6<f64> {
    Matrix6::from_fn(|r, c| j.row(r).dot(&j.row(c)) + if r == c { v } else { 0.0 })
}

/// A linearised task: weighted errors `e_W`, rows `J_W` (six, those left out zero), and the
/// number of rows the task has.
type Linear<'a> = (&'a Vector6<f64>, &'a Matrix6xX<f64>, usize);

/// The damped step with the joints in `blocked` held still, `(JᵀJ + μI)⁻¹Jᵀe = Jᵀ(JJᵀ + μI)⁻¹e`
/// in the smaller form (6 × 6 while the task has fewer rows than the chain has joints, which
/// keeps either full rank), `μ = ½|e|² + λ̄·min(1, |e|)` (`+ λ̄` without
/// [`IkOptions::scaled_damping`]).
fn lm_step((e, j, dims): Linear, blocked: &[bool], scaled: bool) -> Option<DVector<f64>> {
    let held;
    let j = if blocked.contains(&true) {
        let mut jb = j.clone();
        for (c, _) in blocked.iter().enumerate().filter(|(_, b)| **b) {
            jb.column_mut(c).fill(0.0);
        }
        held = jb;
        &held
    } else {
        j
    };
    let norm = e.norm();
    let floor = if scaled {
        LAMBDA_BAR * norm.min(1.0)
    } else {
        LAMBDA_BAR
    };
    let damping = 0.5 * norm * norm + floor;
    let n = j.ncols();
    if dims < n {
        Some(j.tr_mul(&gram(j, damping).cholesky()?.solve(e)))
    } else {
        let h = j.tr_mul(j) + DMatrix::identity(n, n) * damping;
        Some(h.cholesky()?.solve(&j.tr_mul(e)))
    }
}

/// The step with every joint that sits on a limit and would be pushed out of it held still.
fn limited_step(chain: &Chain, q: &[f64], lin: Linear, scaled: bool) -> Option<DVector<f64>> {
    let mut blocked = vec![false; q.len()];
    loop {
        let dq = lm_step(lin, &blocked, scaled)?;
        let mut changed = false;
        for (i, joint) in chain.joints().iter().enumerate() {
            let (lo, hi) = joint.limits;
            let pushes = (q[i] >= hi - LIMIT_SLACK && dq[i] > 0.0)
                || (q[i] <= lo + LIMIT_SLACK && dq[i] < 0.0);
            if !blocked[i] && pushes && !fits(joint, q[i] + dq[i]) {
                blocked[i] = true;
                changed = true;
            }
        }
        if !changed {
            return Some(dq);
        }
    }
}

/// Slides a converged `q_in` toward `q_ref` keeping the task (after the full-turn equivalents
/// closest to `q_ref`; only those without self-motion), with its residuals; the result replaces
/// the input only if acceptable, no worse, and closer to `q_ref`.
pub(crate) fn refine_toward(
    chain: &Chain,
    obj: &Objective,
    opts: &IkOptions,
    q_in: Vec<f64>,
    q_ref: &[f64],
) -> (Vec<f64>, Residual) {
    let q_in = nearest_equivalent(chain, q_in, q_ref);
    let res_in = obj.residual(&chain.fk_unchecked(&q_in));
    if chain.dof() <= obj.dims() {
        return (q_in, res_in);
    }
    let q = slide(chain, obj, opts, q_in.clone(), q_ref);
    let (q, res) = descend(chain, obj, opts, q);
    let acc = opts.accept_tolerance;
    let no_worse = res.position <= res_in.position.max(opts.position_tolerance)
        && res.orientation <= res_in.orientation.max(opts.orientation_tolerance);
    let closer = distance(&q, q_ref) <= distance(&q_in, q_ref) + 1e-12;
    if obj.accepts(&res, acc, acc) && no_worse && closer {
        (q, res)
    } else {
        (q_in, res_in)
    }
}

/// The null-space iterations of [`refine_toward`]. With `J⁺ = Jᵀ(JJᵀ + εI)⁻¹` and the pull
/// `g = β(q_ref − q)`, the step `J⁺e + (I − J⁺J)g` is computed as `g + Jᵀ(JJᵀ + εI)⁻¹(e − Jg)`
/// (one factorisation, no explicit inverse); its null-space part is `g − J⁺Jg`.
fn slide(
    chain: &Chain,
    obj: &Objective,
    opts: &IkOptions,
    mut q: Vec<f64>,
    q_ref: &[f64],
) -> Vec<f64> {
    let n = chain.dof();
    for _ in 0..opts.null_space_iterations {
        let (tip, jac) = chain.jacobian_unchecked(&q);
        let (e, j, _) = obj.linearize(&tip, jac);
        let Some(chol) = gram(&j, 1e-12).cholesky() else {
            break;
        };
        let g = DVector::from_iterator(n, q.iter().zip(q_ref).map(|(a, b)| BETA * (b - a)));
        let jg = &j * &g;
        let dq_null = &g - j.tr_mul(&chol.solve(&jg));
        let dq = &g + j.tr_mul(&chol.solve(&(e - jg)));
        if !dq.iter().all(|d| d.is_finite()) {
            break;
        }
        q = step(chain, q, &dq);
        if dq_null.norm() < 1e-10 {
            break;
        }
    }
    q
}

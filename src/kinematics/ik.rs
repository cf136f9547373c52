//! Inverse kinematics for the full 6-D pose of a chain's tip, with the redundancy resolved.
//!
//! Method:
//! 1. Levenberg–Marquardt on the pose error with Sugihara's damping `λ = E + λ̄`
//!    (T. Sugihara, "Solvability-unconcerned inverse kinematics by the Levenberg–Marquardt
//!    method", IEEE T-RO 27(5), 2011), which converges from far-off starts and quadratically
//!    near a solution. Joint limits are enforced after each step (full-turn joints wrap).
//! 2. Redundancy: once the pose is reached, steps in the Jacobian's null space,
//!    `Δq = J⁺e + (I − J⁺J)·β·(q_ref − q)`, slide along the self-motion manifold to the
//!    configuration closest to the current one (`q_ref`).
//! 3. Several starts (the current configuration, then seeded random ones); among converged
//!    solutions the one closest to the current configuration wins. A target no start reaches
//!    gives [`IkError::Unreachable`] with the best residuals.

use nalgebra::{DMatrix, DVector, Isometry3, Vector6};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use super::chain::Chain;

/// Errors of the IK solver.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum IkError {
    /// No start converged to the target pose.
    #[error(
        "target pose unreachable: best residual {position_residual_m:.3e} m and \
         {orientation_residual_rad:.3e} rad after {attempts} attempts"
    )]
    Unreachable {
        /// Smallest position residual found, metres.
        position_residual_m: f64,
        /// Orientation residual of that same attempt, radians.
        orientation_residual_rad: f64,
        /// Number of starts tried (0 when the target is beyond the chain's reach).
        attempts: usize,
    },
    /// The joint vector does not match the chain.
    #[error("joint vector has {got} values but the chain has {expected} joints")]
    DimensionMismatch {
        /// Joints of the chain.
        expected: usize,
        /// Values given.
        got: usize,
    },
    /// The target pose or the start configuration holds NaN or infinity.
    #[error("target pose or start configuration is not finite")]
    NotFinite,
}

/// Settings of the solver.
#[derive(Debug, Clone, PartialEq)]
pub struct IkOptions {
    /// Levenberg–Marquardt iterations per start.
    pub max_iterations: usize,
    /// Converged when the position error is below this, metres.
    pub position_tolerance: f64,
    /// Converged when the orientation error is below this, radians.
    pub orientation_tolerance: f64,
    /// A start whose iterations run out is still accepted when both errors are below this
    /// (m and rad): near singular configurations the last digits converge slowly.
    pub accept_tolerance: f64,
    /// Extra random starts tried even when the first converges, to compare solutions.
    pub extra_starts: usize,
    /// Total starts allowed when none has converged yet.
    pub max_attempts: usize,
    /// Metres per radian when weighting orientation against position error.
    pub rotation_weight: f64,
    /// Null-space iterations toward the reference configuration.
    pub null_space_iterations: usize,
    /// Seed of the random starts: the same inputs give the same solution.
    pub seed: u64,
}

impl Default for IkOptions {
    fn default() -> Self {
        Self {
            max_iterations: 150,
            position_tolerance: 1e-9,
            orientation_tolerance: 1e-9,
            accept_tolerance: 1e-6,
            extra_starts: 3,
            max_attempts: 60,
            rotation_weight: 0.2,
            null_space_iterations: 60,
            seed: 0x5747_4154_494f_4e41,
        }
    }
}

/// A converged IK solution.
#[derive(Debug, Clone, PartialEq)]
pub struct IkSolution {
    /// Joint vector, radians, within limits.
    pub q: Vec<f64>,
    /// Final position residual, metres.
    pub position_residual: f64,
    /// Final orientation residual, radians.
    pub orientation_residual: f64,
    /// Number of converged candidates compared.
    pub candidates: usize,
}

/// Pose error `[p_t − p; log(R_t·Rᵀ)]` of `current` with respect to `target`, both in the same
/// frame: metres for the first three entries, radians (rotation vector) for the last three.
pub fn pose_error(current: &Isometry3<f64>, target: &Isometry3<f64>) -> Vector6<f64> {
    let dp = target.translation.vector - current.translation.vector;
    let dr = (target.rotation * current.rotation.inverse()).scaled_axis();
    Vector6::new(dp.x, dp.y, dp.z, dr.x, dr.y, dr.z)
}

fn residuals(e: &Vector6<f64>) -> (f64, f64) {
    (e.fixed_rows::<3>(0).norm(), e.fixed_rows::<3>(3).norm())
}

/// The solver, bound to its options.
#[derive(Debug, Clone, Default)]
pub struct IkSolver {
    /// Settings.
    pub options: IkOptions,
}

impl IkSolver {
    /// A solver with the given options.
    pub fn new(options: IkOptions) -> Self {
        Self { options }
    }

    /// Solves for `target` (tip pose in the chain's base frame), preferring the solution closest
    /// to `q_current`. On error nothing is changed: the caller keeps its configuration.
    pub fn solve(
        &self,
        chain: &Chain,
        target: &Isometry3<f64>,
        q_current: &[f64],
    ) -> Result<IkSolution, IkError> {
        let extra = self.options.extra_starts;
        let mut all = self.search(chain, target, q_current, |converged, attempts| {
            converged > 0 && attempts > extra
        })?;
        Ok(all.swap_remove(0))
    }

    /// All distinct solutions found from the current configuration and `starts` random starts,
    /// closest to `q_current` first (solutions closer than 1e-3 rad to one already found are
    /// dropped). Errors as [`IkSolver::solve`] when none converges.
    pub fn solve_all(
        &self,
        chain: &Chain,
        target: &Isometry3<f64>,
        q_current: &[f64],
        starts: usize,
    ) -> Result<Vec<IkSolution>, IkError> {
        self.search(chain, target, q_current, |converged, attempts| {
            attempts > starts && converged > 0
        })
    }

    /// Runs starts until `done(converged, attempts)` or the attempt budget is spent; returns the
    /// distinct converged solutions, closest to `q_current` first.
    fn search(
        &self,
        chain: &Chain,
        target: &Isometry3<f64>,
        q_current: &[f64],
        done: impl Fn(usize, usize) -> bool,
    ) -> Result<Vec<IkSolution>, IkError> {
        let n = chain.dof();
        if q_current.len() != n {
            return Err(IkError::DimensionMismatch {
                expected: n,
                got: q_current.len(),
            });
        }
        let finite = target.to_homogeneous().iter().all(|v| v.is_finite())
            && q_current.iter().all(|v| v.is_finite());
        if !finite {
            return Err(IkError::NotFinite);
        }
        let excess = (target.translation.vector - chain.base.translation.vector).norm()
            - chain.reach_bound();
        if excess > 0.0 {
            return Err(IkError::Unreachable {
                position_residual_m: excess,
                orientation_residual_rad: f64::NAN,
                attempts: 0,
            });
        }

        let o = &self.options;
        let mut rng = ChaCha8Rng::seed_from_u64(o.seed);
        let q_ref: Vec<f64> = clamp_to_limits(chain, q_current.to_vec());
        let mut found: Vec<(f64, IkSolution)> = Vec::new();
        let mut best_residual = (f64::INFINITY, f64::INFINITY);
        let mut converged = 0usize;
        let mut attempts = 0usize;
        while attempts < o.max_attempts && !done(converged, attempts) {
            let start = if attempts == 0 {
                q_ref.clone()
            } else {
                chain
                    .joints
                    .iter()
                    .map(|j| rng.gen_range(j.limits.0..=j.limits.1))
                    .collect()
            };
            attempts += 1;
            let (q, res) = self.descend(chain, target, start);
            if !self.acceptable(res) {
                let weigh = |r: (f64, f64)| r.0 + o.rotation_weight * r.1;
                if weigh(res) < weigh(best_residual) {
                    best_residual = res;
                }
                continue;
            }
            let (q, (pr, or)) = self.refine_toward(chain, target, q, res, &q_ref);
            converged += 1;
            if found.iter().all(|(_, s)| distance(&s.q, &q) > 1e-3) {
                let dist = distance(&q, &q_ref);
                let sol = IkSolution {
                    q,
                    position_residual: pr,
                    orientation_residual: or,
                    candidates: 0,
                };
                found.push((dist, sol));
            }
        }
        if found.is_empty() {
            return Err(IkError::Unreachable {
                position_residual_m: best_residual.0,
                orientation_residual_rad: best_residual.1,
                attempts,
            });
        }
        found.sort_by(|a, b| a.0.total_cmp(&b.0));
        Ok(found
            .into_iter()
            .map(|(_, mut s)| {
                s.candidates = converged;
                s
            })
            .collect())
    }

    /// Follows a target that moves in small increments (e.g. a straight-line approach) from the
    /// previous solution: one start only, no random restarts, null space toward `q_prev`.
    pub fn track(
        &self,
        chain: &Chain,
        target: &Isometry3<f64>,
        q_prev: &[f64],
    ) -> Result<IkSolution, IkError> {
        let tracking = IkSolver::new(IkOptions {
            extra_starts: 0,
            max_attempts: 1,
            ..self.options.clone()
        });
        tracking.solve(chain, target, q_prev)
    }

    fn acceptable(&self, (p, r): (f64, f64)) -> bool {
        let tol = self.options.accept_tolerance;
        p <= tol && r <= tol
    }

    fn converged(&self, (p, r): (f64, f64)) -> bool {
        p <= self.options.position_tolerance && r <= self.options.orientation_tolerance
    }

    /// Levenberg–Marquardt from `q`; returns the last iterate and its residuals.
    fn descend(
        &self,
        chain: &Chain,
        target: &Isometry3<f64>,
        mut q: Vec<f64>,
    ) -> (Vec<f64>, (f64, f64)) {
        let n = chain.dof();
        let w = self.options.rotation_weight;
        let lambda_bar = 1e-6;
        for _ in 0..self.options.max_iterations {
            let (tip, jac) = chain.jacobian(&q);
            let e = pose_error(&tip, target);
            let res = residuals(&e);
            if self.converged(res) {
                return (q, res);
            }
            let mut ew = DVector::from_column_slice(e.as_slice());
            let mut jw = DMatrix::from_column_slice(6, n, jac.as_slice());
            for r in 3..6 {
                ew[r] *= w;
                jw.row_mut(r).scale_mut(w);
            }
            let energy = 0.5 * ew.norm_squared();
            let mut h = jw.transpose() * &jw;
            for i in 0..n {
                h[(i, i)] += energy + lambda_bar;
            }
            let g = jw.transpose() * ew;
            let Some(chol) = h.cholesky() else { break };
            let dq = chol.solve(&g);
            for (qi, d) in q.iter_mut().zip(dq.iter()) {
                *qi += d;
            }
            q = clamp_to_limits(chain, q);
        }
        let e = pose_error(&chain.fk(&q), target);
        (q, residuals(&e))
    }

    /// Slides a converged `q` along the self-motion manifold toward `q_ref`, keeping the pose.
    /// Falls back to the input when the refined configuration loses the pose.
    fn refine_toward(
        &self,
        chain: &Chain,
        target: &Isometry3<f64>,
        q_in: Vec<f64>,
        res_in: (f64, f64),
        q_ref: &[f64],
    ) -> (Vec<f64>, (f64, f64)) {
        let n = chain.dof();
        let q_in = nearest_equivalent(chain, q_in, q_ref);
        let mut q = q_in.clone();
        let beta = 0.5;
        for _ in 0..self.options.null_space_iterations {
            let (tip, jac) = chain.jacobian(&q);
            let e = pose_error(&tip, target);
            let j = DMatrix::from_column_slice(6, n, jac.as_slice());
            let jjt = &j * j.transpose() + DMatrix::identity(6, 6) * 1e-12;
            let Some(chol) = jjt.cholesky() else { break };
            let pinv = j.transpose() * chol.inverse();
            let null = DMatrix::identity(n, n) - &pinv * &j;
            let pull = DVector::from_iterator(n, q.iter().zip(q_ref).map(|(a, b)| beta * (b - a)));
            let dq_null = null * pull;
            let dq = pinv * DVector::from_column_slice(e.as_slice()) + &dq_null;
            for (qi, d) in q.iter_mut().zip(dq.iter()) {
                *qi += d;
            }
            q = clamp_to_limits(chain, q);
            if dq_null.norm() < 1e-10 {
                break;
            }
        }
        // Polish the pose back to tolerance.
        let (q, res) = self.descend(chain, target, q);
        let no_worse = res.0 <= res_in.0.max(self.options.position_tolerance)
            && res.1 <= res_in.1.max(self.options.orientation_tolerance);
        if self.acceptable(res) && no_worse && distance(&q, q_ref) <= distance(&q_in, q_ref) + 1e-12
        {
            (q, res)
        } else {
            (q_in, res_in)
        }
    }
}

/// Euclidean distance between joint vectors, radians.
pub(crate) fn distance(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).powi(2))
        .sum::<f64>()
        .sqrt()
}

const TAU: f64 = std::f64::consts::TAU;

/// Brings each value inside its limits: a value off by whole turns wraps, otherwise clamps.
fn clamp_to_limits(chain: &Chain, mut q: Vec<f64>) -> Vec<f64> {
    for (qi, j) in q.iter_mut().zip(&chain.joints) {
        let (lo, hi) = j.limits;
        if *qi < lo || *qi > hi {
            let wrapped = lo + (*qi - lo).rem_euclid(TAU);
            *qi = if wrapped <= hi {
                wrapped
            } else {
                qi.clamp(lo, hi)
            };
        }
    }
    q
}

/// For each joint, the value equal to `q_i` modulo a full turn, within limits, closest to `q_ref_i`.
fn nearest_equivalent(chain: &Chain, mut q: Vec<f64>, q_ref: &[f64]) -> Vec<f64> {
    for ((qi, j), r) in q.iter_mut().zip(&chain.joints).zip(q_ref) {
        let (lo, hi) = j.limits;
        let mut best = *qi;
        for k in -2..=2 {
            let cand = *qi + k as f64 * TAU;
            if cand >= lo && cand <= hi && (cand - r).abs() < (best - r).abs() {
                best = cand;
            }
        }
        *qi = best;
    }
    q
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kinematics::stationarm_chain;

    #[test]
    fn solves_a_pose_from_a_nearby_start_and_stays_close() {
        let chain = stationarm_chain();
        let q_true = [0.2, 0.3, 0.6, 1.4, 0.5, -0.2, 0.1];
        let target = chain.fk(&q_true);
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
    fn wrong_length_is_rejected() {
        let chain = stationarm_chain();
        let err = IkSolver::default()
            .solve(&chain, &Isometry3::identity(), &[0.0; 3])
            .unwrap_err();
        assert_eq!(
            err,
            IkError::DimensionMismatch {
                expected: 7,
                got: 3
            }
        );
    }
}

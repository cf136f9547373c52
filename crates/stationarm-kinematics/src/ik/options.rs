//! The solver's settings ([`IkOptions`]) and its errors ([`IkError`]).

use super::task::Task;
#[cfg(doc)]
use super::IkSolver;
#[cfg(doc)]
use crate::closed_form::RedundantUr;

/// Errors of the IK solver.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum IkError {
    /// No start converged to the target.
    #[error(
        "target unreachable: best residual {position_residual_m:.3e} m and \
         {orientation_residual_rad:.3e} rad after {attempts} attempts"
    )]
    Unreachable {
        /// Smallest position residual found, metres (beyond the reach bound, by how much).
        position_residual_m: f64,
        /// Orientation residual of that same attempt, radians (NaN when no attempt ran).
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
    /// An option is out of its domain (see [`IkOptions`]).
    #[error("invalid IK options: {reason}")]
    InvalidOptions {
        /// Which option, and what it must be.
        reason: &'static str,
    },
    /// The task cannot be used (see [`Task`]).
    #[error("invalid IK task: {reason}")]
    InvalidTask {
        /// What is wrong with it.
        reason: &'static str,
    },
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
    /// Total starts allowed when none has converged yet (at least one is always tried).
    pub max_attempts: usize,
    /// Metres per radian weighting orientation against position error, finite and `>= 0`;
    /// zero drops the orientation rows (reported, not required, as for [`Task::Position`]).
    pub rotation_weight: f64,
    /// Null-space iterations toward the reference configuration.
    pub null_space_iterations: usize,
    /// Seed of the random starts, mixed with each call's target and start configuration.
    pub seed: u64,
    /// Solve full-pose targets in closed form where [`RedundantUr::detect`] knows the chain,
    /// the numeric solver as the fallback; `false`: numeric only.
    pub closed_form: bool,
    /// Scale the damping floor `λ̄` with the error (`λ̄·min(1, |e|)`): singular configurations
    /// converge below 1e-9 instead of near 1e-7. [`IkSolver::track`] turns it off, or
    /// successive solutions near a singularity drift along the nearly free directions.
    pub scaled_damping: bool,
    /// What [`IkSolver::solve`], [`IkSolver::solve_all`] and [`IkSolver::track`] solve for.
    pub task: Task,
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
            closed_form: true,
            scaled_damping: true,
            task: Task::Pose,
        }
    }
}

impl IkOptions {
    /// Why the options cannot be used, if they cannot.
    pub(super) fn invalid(&self) -> Option<&'static str> {
        let tolerances = [
            self.position_tolerance,
            self.orientation_tolerance,
            self.accept_tolerance,
        ];
        if !(self.rotation_weight.is_finite() && self.rotation_weight >= 0.0) {
            Some("rotation_weight must be finite and >= 0")
        } else {
            // `t >= 0.0` is false for NaN.
            (!tolerances.iter().all(|&t| t >= 0.0)).then_some("tolerances must be >= 0 (not NaN)")
        }
    }
}

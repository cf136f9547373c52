//! Numeric inverse kinematics of a chain's tip for any [`Task`], with the redundancy resolved
//! toward the current configuration: the public API ([`IkSolver`], documented there with the
//! method); `task` (error vectors and Jacobian rows), `numeric` (the descent and null-space
//! refinement), `limits`, `starts` (seeded start configurations) and `search` (the multi-start
//! loop) hold the parts.

mod limits;
mod numeric;
mod search;
mod starts;
mod task;

use nalgebra::Isometry3;

pub use task::{pose_error, Task};

use crate::chain::Chain;
use search::Search;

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
    /// Metres per radian when weighting orientation against position error; finite and
    /// `>= 0`. Zero drops the orientation rows: the orientation is then reported but not
    /// required, as for [`Task::Position`].
    pub rotation_weight: f64,
    /// Null-space iterations toward the reference configuration.
    pub null_space_iterations: usize,
    /// Seed of the random starts. Each call mixes it with its target and start configuration
    /// (see [`IkSolver::solve_task`]), so the same call always gives the same answer.
    pub seed: u64,
    /// Solve full-pose targets in closed form when the chain has a layout the closed-form
    /// solver knows ([`Chain::closed_form`]: the Tianhe layout, from either end), with the
    /// numeric solver as the fallback; `false`: numeric only.
    pub closed_form: bool,
    /// Scale the damping floor `λ̄` with the error (`λ̄·min(1, |e|)`), so solutions at singular
    /// configurations converge below 1e-9 instead of stalling near 1e-7. [`IkSolver::track`]
    /// turns it off: following a moving target near a singularity, the smaller damping would
    /// let successive solutions drift along the nearly free directions, and the path jitter.
    pub scaled_damping: bool,
    /// What [`IkSolver::solve`], [`IkSolver::solve_all`] and [`IkSolver::track`] solve for
    /// (the `_task` variants take theirs explicitly): the full pose by default.
    pub task: Task,
}

/// Starts of the numeric fallback after the closed form found no solution.
pub const CLOSED_FORM_FALLBACK_STARTS: usize = 1;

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
    fn invalid(&self) -> Option<&'static str> {
        let tol_ok = |t: f64| t >= 0.0; // false for NaN
        if !(self.rotation_weight.is_finite() && self.rotation_weight >= 0.0) {
            Some("rotation_weight must be finite and >= 0")
        } else if ![
            self.position_tolerance,
            self.orientation_tolerance,
            self.accept_tolerance,
        ]
        .into_iter()
        .all(tol_ok)
        {
            Some("tolerances must be >= 0 (not NaN)")
        } else {
            None
        }
    }
}

/// A converged IK solution.
#[derive(Debug, Clone, PartialEq)]
pub struct IkSolution {
    /// Joint vector, radians, within limits.
    pub q: Vec<f64>,
    /// Final position residual, metres (over the rows the task measures).
    pub position_residual: f64,
    /// Final orientation residual, radians (over the rows the task measures; 0 for
    /// [`Task::Position`]).
    pub orientation_residual: f64,
    /// Number of converged candidates compared.
    pub candidates: usize,
}

/// The numeric IK solver, bound to its options: inverse kinematics of a chain's tip for any
/// [`Task`] (the full pose, the position only, the position and a tool axis, or weighted
/// components), with the redundancy resolved toward the current configuration.
///
/// Method:
/// 1. The [`Task`] turns the target into a weighted error vector `e_W` and Jacobian rows `J_W`
///    (documented there with the residuals each task reports).
/// 2. Levenberg–Marquardt descends on `|e_W|²` from a start, with Sugihara's damping
///    `μ = ½|e_W|² + λ̄` (T. Sugihara, "Solvability-unconcerned inverse kinematics by the
///    Levenberg–Marquardt method", IEEE T-RO 27(5), 2011), the floor `λ̄ = 1e-6` scaled by
///    `min(1, |e_W|)` so solutions at singular configurations still converge to 1e-12. Joint
///    limits are an active set: a joint on a limit that the step would push out is held and the
///    step recomputed for the others; joints that can turn a full turn back inside wrap.
/// 3. A converged configuration is moved to its full-turn equivalent closest to the current
///    configuration and, when the chain has more joints than the task has equations, slid along
///    the self-motion manifold toward it by null-space steps
///    `Δq = J_W⁺e_W + (I − J_W⁺J_W)·½(q_ref − q)` (Liégeois, IEEE T-SMC 7(12), 1977), so
///    "closest to the current configuration" holds for redundant tasks too.
/// 4. Several starts: the current configuration, then random ones from a generator seeded by a
///    hash of [`IkOptions::seed`], the target, the task and the current configuration (the same
///    call gives the same answer; other calls explore differently). Joints with finite limits
///    at most two turns wide are drawn over their range; continuous (or half-bounded) joints
///    over one turn centred on the current value, slid inside a finite limit. Among the
///    distinct converged solutions the one closest to the current configuration wins; a target
///    no start reaches gives [`IkError::Unreachable`] with the residuals of the best attempt.
///
/// ```
/// use nalgebra::Isometry3;
/// use stationarm_kinematics::{fixtures, IkSolver, Task};
///
/// let chain = fixtures::seed_report(); // 4 joints: positions, not poses
/// let target = chain.fk(&[0.3, -1.2, 0.8, 2.0]).unwrap(); // only its position counts
/// let sol = IkSolver::default()
///     .solve_task(&chain, &target, Task::Position, &[0.0; 4])
///     .unwrap();
/// let tip = chain.fk(&sol.q).unwrap();
/// assert!((tip.translation.vector - target.translation.vector).norm() < 1e-9);
/// ```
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

    /// Solves for `target` (tip pose in the chain's base frame), preferring the solution
    /// closest to `q_current`: [`IkSolver::solve_task`] with the options' task (the full pose
    /// by default).
    pub fn solve(
        &self,
        chain: &Chain,
        target: &Isometry3<f64>,
        q_current: &[f64],
    ) -> Result<IkSolution, IkError> {
        self.solve_task(chain, target, self.options.task, q_current)
    }

    /// Solves `task` toward `target` (in the chain's base frame), preferring the solution
    /// closest to `q_current` (joint-space distance, full turns taken into account). Tries
    /// `q_current` (clamped into the limits), then random starts until one has converged and
    /// [`IkOptions::extra_starts`] more were tried, or [`IkOptions::max_attempts`] are spent.
    /// The random starts are seeded by a hash of the options' seed, `target`, `task` and
    /// `q_current`: reruns of the same call give the same answer, other calls explore
    /// differently. On error nothing is changed: the caller keeps its configuration.
    ///
    /// Errors: [`IkError::DimensionMismatch`] when `q_current` does not have one value per
    /// joint, [`IkError::NotFinite`], [`IkError::InvalidOptions`], [`IkError::InvalidTask`],
    /// and [`IkError::Unreachable`] when no start converges (at once, with 0 attempts, when a
    /// task constraining the position asks beyond [`Chain::reach_bound`]). A task with more
    /// equations than joints (a pose for a 4-joint chain) is solved when the target lies on the
    /// chain's reachable set and is `Unreachable` otherwise.
    pub fn solve_task(
        &self,
        chain: &Chain,
        target: &Isometry3<f64>,
        task: Task,
        q_current: &[f64],
    ) -> Result<IkSolution, IkError> {
        search::check_inputs(chain, &self.options, target, &task, q_current)?;
        if let Some(sol) = self.closed_form_solution(chain, target, task, q_current) {
            return Ok(sol);
        }
        let options = self.fallback_options(chain, task);
        let extra = options.extra_starts;
        let mut all = Search::new(chain, &options, target, task, q_current)?
            .run(|converged, attempts| converged > 0 && attempts > extra)?;
        Ok(all.swap_remove(0))
    }

    /// All distinct solutions found: [`IkSolver::solve_all_task`] with the options' task.
    pub fn solve_all(
        &self,
        chain: &Chain,
        target: &Isometry3<f64>,
        q_current: &[f64],
        starts: usize,
    ) -> Result<Vec<IkSolution>, IkError> {
        self.solve_all_task(chain, target, self.options.task, q_current, starts)
    }

    /// All distinct solutions of `task` found from the current configuration and `starts`
    /// random starts (more, up to [`IkOptions::max_attempts`], while none has converged),
    /// closest to `q_current` first; solutions closer than 1e-3 rad to one already found are
    /// dropped. Errors as [`IkSolver::solve_task`].
    pub fn solve_all_task(
        &self,
        chain: &Chain,
        target: &Isometry3<f64>,
        task: Task,
        q_current: &[f64],
        starts: usize,
    ) -> Result<Vec<IkSolution>, IkError> {
        search::check_inputs(chain, &self.options, target, &task, q_current)?;
        if let Some(cf) = self.closed_form_for(chain, task) {
            let branches: Vec<IkSolution> = cf
                .branches(chain, target, q_current)
                .into_iter()
                .filter_map(|q| solution(chain, target, q))
                .collect();
            if !branches.is_empty() {
                let n = branches.len();
                return Ok(branches
                    .into_iter()
                    .map(|s| IkSolution { candidates: n, ..s })
                    .collect());
            }
        }
        let options = self.fallback_options(chain, task);
        let starts = starts.min(options.max_attempts);
        Search::new(chain, &options, target, task, q_current)?
            .run(|converged, attempts| attempts > starts && converged > 0)
    }

    /// The numeric solver's options for a call: these options, or — after the closed form
    /// found no solution — a short search of [`CLOSED_FORM_FALLBACK_STARTS`] starts, since the
    /// closed form finds every solution the sampled redundancy parameter reaches, and a pose it
    /// misses is almost always out of reach (where the full search would spend its whole
    /// budget in vain).
    fn fallback_options(&self, chain: &Chain, task: Task) -> IkOptions {
        match self.closed_form_for(chain, task) {
            Some(_) => IkOptions {
                max_attempts: self.options.max_attempts.min(CLOSED_FORM_FALLBACK_STARTS),
                extra_starts: 0,
                ..self.options.clone()
            },
            None => self.options.clone(),
        }
    }

    /// The chain's closed-form solver, when this call may use it: a full-pose task with the
    /// option on (the inputs were checked before).
    fn closed_form_for<'c>(
        &self,
        chain: &'c Chain,
        task: Task,
    ) -> Option<&'c crate::closed_form::RedundantUr> {
        let usable =
            self.options.closed_form && task == Task::Pose && self.options.rotation_weight > 0.0;
        usable.then(|| chain.closed_form()).flatten()
    }

    /// The closed-form answer (closest to `q_current` on the self-motion manifold), when the
    /// chain has one and it reaches the target; `None` sends the call to the numeric solver.
    fn closed_form_solution(
        &self,
        chain: &Chain,
        target: &Isometry3<f64>,
        task: Task,
        q_current: &[f64],
    ) -> Option<IkSolution> {
        let cf = self.closed_form_for(chain, task)?;
        solution(chain, target, cf.solve(chain, target, q_current)?)
    }

    /// Follows a target that moves in small increments: [`IkSolver::track_task`] with the
    /// options' task.
    pub fn track(
        &self,
        chain: &Chain,
        target: &Isometry3<f64>,
        q_prev: &[f64],
    ) -> Result<IkSolution, IkError> {
        self.track_task(chain, target, self.options.task, q_prev)
    }

    /// Follows a target that moves in small increments (e.g. a straight-line approach) from the
    /// previous solution: one start only (`q_prev`), no random restarts, null space toward
    /// `q_prev`. Errors as [`IkSolver::solve_task`].
    pub fn track_task(
        &self,
        chain: &Chain,
        target: &Isometry3<f64>,
        task: Task,
        q_prev: &[f64],
    ) -> Result<IkSolution, IkError> {
        // Numeric on purpose: following a moving target needs the local continuation from
        // `q_prev`, which the closed form's global closest point need not be near a limit.
        let tracking = IkSolver::new(IkOptions {
            extra_starts: 0,
            max_attempts: 1,
            closed_form: false,
            scaled_damping: false,
            ..self.options.clone()
        });
        tracking.solve_task(chain, target, task, q_prev)
    }
}

/// `q` as a solution of the full pose `target`, when it reaches it within 1e-9 (m and rad)
/// and lies within the joint limits.
fn solution(chain: &Chain, target: &Isometry3<f64>, q: Vec<f64>) -> Option<IkSolution> {
    let e = pose_error(&chain.fk_unchecked(&q), target);
    let (p, r) = (e.fixed_rows::<3>(0).norm(), e.fixed_rows::<3>(3).norm());
    (p <= 1e-9 && r <= 1e-9 && chain.within_limits(&q, 1e-12)).then_some(IkSolution {
        q,
        position_residual: p,
        orientation_residual: r,
        candidates: 1,
    })
}

/// Euclidean distance between joint vectors, radians.
pub(crate) fn distance(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .fold(0.0, |acc, (x, y)| acc + (x - y).powi(2))
        .sqrt()
}

#[cfg(test)]
mod tests;

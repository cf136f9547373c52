//! [`IkSolver`], the public face of the IK: each call goes to the closed form when it asks for
//! the full pose of a chain whose layout the closed form knows, to the numeric multi-start
//! search otherwise, and to the numeric search as the fallback where the closed form finds no
//! solution. [`IkSolver::method`] says which a chain gets.

use std::sync::Arc;

use nalgebra::Isometry3;

use super::method::{IkMethod, Layouts};
use super::multistart::{check_inputs, MultiStart};
use super::options::{IkError, IkOptions, CLOSED_FORM_FALLBACK_STARTS};
use super::solution::IkSolution;
use super::task::Task;
use crate::chain::Chain;
use crate::closed_form::RedundantUr;

/// The IK solver, bound to its options: inverse kinematics of a chain's tip for any [`Task`]
/// (the full pose, the position only, the position and a tool axis, or weighted components),
/// with the redundancy resolved toward the current configuration.
///
/// A full-pose solve of a chain in the Tianhe layout goes to the closed form
/// ([`RedundantUr::solve`]: a grid over the redundant roll across all closed-form branches, the
/// best minima refined), which is faster and, from a start far from the answer, usually closer
/// than the numeric solver; [`IkSolver::method`] says which a chain gets. The solver remembers
/// the layouts it has detected, keyed by the chain (its clones share that memory).
///
/// The numeric method:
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
///    `Δq = J_W⁺e_W + (I − J_W⁺J_W)(q_ref − q)` (Liégeois, IEEE T-SMC 7(12), 1977), so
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
    /// The closed-form layouts detected so far.
    layouts: Layouts,
}

impl IkSolver {
    /// A solver with the given options.
    pub fn new(options: IkOptions) -> Self {
        Self {
            options,
            layouts: Layouts::default(),
        }
    }

    /// How [`IkSolver::solve`] answers for `chain` with these options (their task):
    /// [`IkSolver::method_task`] with the options' task.
    pub fn method(&self, chain: &Chain) -> IkMethod {
        self.method_task(chain, self.options.task)
    }

    /// How [`IkSolver::solve_task`] and [`IkSolver::solve_all_task`] answer `task` for `chain`:
    /// [`IkMethod::ClosedForm`] for the full pose ([`Task::Pose`]) with
    /// [`IkOptions::closed_form`] on and a positive rotation weight, on a chain whose layout the
    /// closed form knows ([`RedundantUr::detect`]); [`IkMethod::Numeric`] otherwise.
    /// [`IkSolver::track`] is numeric whatever this says (it follows the previous solution).
    pub fn method_task(&self, chain: &Chain, task: Task) -> IkMethod {
        match self.closed_form_for(chain, task) {
            Some(_) => IkMethod::ClosedForm,
            None => IkMethod::Numeric,
        }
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
        check_inputs(chain, &self.options, target, &task, q_current)?;
        let closed_form = self.closed_form_for(chain, task);
        if let Some(ur) = &closed_form {
            let q = ur.solve(chain, target, q_current);
            if let Some(sol) = q.and_then(|q| IkSolution::of_pose(chain, target, q)) {
                return Ok(sol);
            }
        }
        best_numeric(
            chain,
            &fallback(&self.options, closed_form.is_some()),
            target,
            task,
            q_current,
        )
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
        check_inputs(chain, &self.options, target, &task, q_current)?;
        let closed_form = self.closed_form_for(chain, task);
        if let Some(ur) = &closed_form {
            let branches: Vec<IkSolution> = ur
                .branches(chain, target, q_current)
                .into_iter()
                .filter_map(|q| IkSolution::of_pose(chain, target, q))
                .collect();
            if !branches.is_empty() {
                let n = branches.len();
                return Ok(branches
                    .into_iter()
                    .map(|s| IkSolution { candidates: n, ..s })
                    .collect());
            }
        }
        let options = fallback(&self.options, closed_form.is_some());
        let starts = starts.min(options.max_attempts);
        MultiStart::new(chain, &options, target, task, q_current)?
            .run(|converged, attempts| attempts > starts && converged > 0)
    }

    /// The closed form of `chain`, when a call for `task` may use it: a full-pose task with the
    /// option on and the orientation weighted.
    fn closed_form_for(&self, chain: &Chain, task: Task) -> Option<Arc<RedundantUr>> {
        let usable =
            self.options.closed_form && task == Task::Pose && self.options.rotation_weight > 0.0;
        usable.then(|| self.layouts.of(chain)).flatten()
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
        // `q_prev`, which the closed form's grid need not be near a limit.
        check_inputs(chain, &self.options, target, &task, q_prev)?;
        let tracking = IkOptions {
            extra_starts: 0,
            max_attempts: 1,
            closed_form: false,
            scaled_damping: false,
            ..self.options.clone()
        };
        best_numeric(chain, &tracking, target, task, q_prev)
    }
}

/// The numeric solver's options for a call: `options`, or — after the closed form found no
/// solution — a short search of [`CLOSED_FORM_FALLBACK_STARTS`] starts, since a pose the closed
/// form's grid misses is almost always out of reach (where the full search would spend its whole
/// budget in vain).
fn fallback(options: &IkOptions, after_closed_form: bool) -> IkOptions {
    if after_closed_form {
        IkOptions {
            max_attempts: options.max_attempts.min(CLOSED_FORM_FALLBACK_STARTS),
            extra_starts: 0,
            ..options.clone()
        }
    } else {
        options.clone()
    }
}

/// The closest solution of the numeric multi-start search with `options`.
fn best_numeric(
    chain: &Chain,
    options: &IkOptions,
    target: &Isometry3<f64>,
    task: Task,
    q_current: &[f64],
) -> Result<IkSolution, IkError> {
    let extra = options.extra_starts;
    let mut all = MultiStart::new(chain, options, target, task, q_current)?
        .run(|converged, attempts| converged > 0 && attempts > extra)?;
    Ok(all.swap_remove(0))
}

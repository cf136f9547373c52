//! [`IkSolver`], the public face of the IK: each call goes to the closed form when it asks for
//! the full pose of a chain whose layout the closed form knows, to the numeric multi-start
//! search otherwise, and to the numeric search as the fallback where the closed form finds no
//! solution. [`IkSolver::method`] says which a chain gets.

use std::sync::Arc;

use nalgebra::Isometry3;

use super::method::{IkMethod, Layouts};
use super::multistart::{check_inputs, MultiStart};
use super::options::{IkError, IkOptions};
use super::solution::IkSolution;
use super::task::Task;
use crate::chain::Chain;
use crate::closed_form::RedundantUr;

/// The IK solver, bound to its options: inverse kinematics of a chain's tip for any [`Task`]
/// (the full pose, the position only, or the position and a tool axis), with the redundancy
/// resolved toward the current configuration.
///
/// A full-pose solve of a chain in the Tianhe layout goes to the closed form
/// ([`RedundantUr::solve`]: a grid over the redundant roll across all closed-form branches, the
/// best minima refined), which is faster and, from a start far from the answer, usually closer
/// than the numeric solver; [`IkSolver::method`] says which a chain gets. The solver remembers
/// the layouts it has detected, keyed by the chain (its clones share that memory).
///
/// Otherwise the numeric solver answers: Levenberg–Marquardt from the current configuration
/// and seeded random starts, each converged one slid toward the current configuration along the
/// self-motion; the closest distinct solution wins ([the IK guide](crate::ik_guide), §2).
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

    /// How [`IkSolver::solve`] answers for `chain`: [`IkSolver::method_task`] for the options'
    /// task.
    pub fn method(&self, chain: &Chain) -> IkMethod {
        self.method_task(chain, self.options.task)
    }

    /// How [`IkSolver::solve_task`] answers `task` for `chain`:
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

    /// [`IkSolver::solve_task`] for the options' task (the full pose by default).
    pub fn solve(
        &self,
        chain: &Chain,
        target: &Isometry3<f64>,
        q_current: &[f64],
    ) -> Result<IkSolution, IkError> {
        self.solve_task(chain, target, self.options.task, q_current)
    }

    /// Solves `task` toward `target` (in the chain's base frame), preferring the solution
    /// closest to `q_current` (joint-space distance, full turns taken into account). The
    /// numeric search tries `q_current` (clamped into the limits), then seeded random starts
    /// until one has converged and [`IkOptions::extra_starts`] more were tried, or
    /// [`IkOptions::max_attempts`] are spent: the same call always gives the same answer.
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

    /// All distinct solutions of the options' task found from the current configuration and
    /// `starts` random starts (more, up to [`IkOptions::max_attempts`], while none has
    /// converged), closest to `q_current` first; solutions closer than 1e-3 rad to one already
    /// found are dropped. For the closed form: the closest point of every branch
    /// ([`RedundantUr::branches`]). Errors as [`IkSolver::solve_task`].
    pub fn solve_all(
        &self,
        chain: &Chain,
        target: &Isometry3<f64>,
        q_current: &[f64],
        starts: usize,
    ) -> Result<Vec<IkSolution>, IkError> {
        let task = self.options.task;
        check_inputs(chain, &self.options, target, &task, q_current)?;
        let closed_form = self.closed_form_for(chain, task);
        if let Some(ur) = &closed_form {
            let branches: Vec<IkSolution> = ur
                .branches(chain, target, q_current)
                .into_iter()
                .filter_map(|q| IkSolution::of_pose(chain, target, q))
                .collect();
            if !branches.is_empty() {
                return Ok(branches);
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

    /// Follows a target that moves in small increments (a straight-line approach) from the
    /// previous solution, for the options' task: numeric, one start (`q_prev`), null space
    /// toward `q_prev`. Errors as [`IkSolver::solve_task`].
    pub fn track(
        &self,
        chain: &Chain,
        target: &Isometry3<f64>,
        q_prev: &[f64],
    ) -> Result<IkSolution, IkError> {
        let task = self.options.task;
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

/// Starts of the numeric fallback after the closed form found no solution.
const CLOSED_FORM_FALLBACK_STARTS: usize = 1;

/// The numeric solver's options for a call: `options`, or — after the closed form found no
/// solution — [`CLOSED_FORM_FALLBACK_STARTS`] starts: such a pose is almost always out of
/// reach, where the full search would spend its whole budget in vain.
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

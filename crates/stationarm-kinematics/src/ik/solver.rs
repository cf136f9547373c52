//! [`IkSolver`], the public face of the IK: the closed form or the numeric search per call.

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
/// ([`RedundantUr::solve`]), faster and from a far start usually closer than the numeric
/// solver, which answers otherwise and where the closed form finds nothing ([the IK
/// guide](crate::ik_guide), §2–4). [`IkSolver::method`] says which a chain gets; the detected
/// layouts are remembered per chain, shared by the solver's clones.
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

    /// [`IkSolver::method_task`] for the options' task.
    pub fn method(&self, chain: &Chain) -> IkMethod {
        self.method_task(chain, self.options.task)
    }

    /// How [`IkSolver::solve_task`] answers `task` for `chain`: [`IkMethod::ClosedForm`] for
    /// [`Task::Pose`] with [`IkOptions::closed_form`] on and a positive rotation weight, on a
    /// chain [`RedundantUr::detect`] knows; else [`IkMethod::Numeric`] ([`IkSolver::track`]
    /// always is).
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
    /// closest to `q_current` (full turns taken into account). The numeric search tries
    /// `q_current` (clamped into the limits), then seeded random starts until one has
    /// converged and [`IkOptions::extra_starts`] more were tried, or [`IkOptions::max_attempts`]
    /// are spent: the same call always gives the same answer.
    ///
    /// Errors: [`IkError::DimensionMismatch`], [`IkError::NotFinite`],
    /// [`IkError::InvalidOptions`], [`IkError::InvalidTask`], and [`IkError::Unreachable`] when
    /// no start converges (with 0 attempts beyond [`Chain::reach_bound`]; a task with more
    /// equations than joints is solved only on the chain's reachable set).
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

    /// All distinct solutions (1e-3 rad apart) of the options' task from the current
    /// configuration and `starts` random starts (more, up to [`IkOptions::max_attempts`], while
    /// none has converged), closest to `q_current` first; for the closed form, the closest
    /// point of every branch ([`RedundantUr::branches`]). Errors as [`IkSolver::solve_task`].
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

    /// The closed form of `chain`, when a call for `task` may use it.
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

/// The numeric solver's options: `options`, or one start after the closed form found nothing
/// (such a pose is almost always out of reach, where a full search spends its budget in vain).
fn fallback(options: &IkOptions, after_closed_form: bool) -> IkOptions {
    let mut o = options.clone();
    if after_closed_form {
        (o.max_attempts, o.extra_starts) = (o.max_attempts.min(1), 0);
    }
    o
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

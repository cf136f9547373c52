//! The multi-start search: checks the inputs, runs descents from the current configuration and
//! from random starts, refines each converged one toward the current configuration, and keeps
//! the distinct solutions, closest first.

use nalgebra::Isometry3;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

use super::numeric::{descend, refine_toward};
use super::options::{IkError, IkOptions};
use super::solution::{clamp_to_limits, distance, IkSolution, DISTINCT};
use super::starts::{call_seed, random_start};
use super::task::{Objective, Residual, Task};
use crate::chain::Chain;

/// One multi-start search: the inputs, checked, and what has been found so far.
pub(crate) struct MultiStart<'a> {
    chain: &'a Chain,
    opts: &'a IkOptions,
    obj: Objective,
    q_ref: Vec<f64>,
    starts: ChaCha8Rng,
    found: Vec<(f64, IkSolution)>,
    best: Option<Residual>,
    converged: usize,
    attempts: usize,
}

impl<'a> MultiStart<'a> {
    /// Prepares a search of inputs [`check_inputs`] passed, or says why none can run.
    pub fn new(
        chain: &'a Chain,
        opts: &'a IkOptions,
        target: &Isometry3<f64>,
        task: Task,
        q_current: &[f64],
    ) -> Result<Self, IkError> {
        let obj = Objective::new(task, target, opts.rotation_weight);
        check_reach(chain, &obj, target)?;
        Ok(Self {
            chain,
            opts,
            q_ref: clamp_to_limits(chain, q_current.to_vec()),
            starts: ChaCha8Rng::seed_from_u64(call_seed(opts.seed, target, &task, q_current)),
            obj,
            found: Vec::new(),
            best: None,
            converged: 0,
            attempts: 0,
        })
    }

    /// Runs starts until `done(converged, attempts)` or the attempt budget is spent (at least
    /// one start; exactly one when no joint can move); returns the distinct converged
    /// solutions, closest to the current configuration first.
    pub fn run(mut self, done: impl Fn(usize, usize) -> bool) -> Result<Vec<IkSolution>, IkError> {
        let frozen = self.chain.joints().iter().all(|j| j.limits.0 == j.limits.1);
        let budget = if frozen { 1 } else { self.opts.max_attempts };
        while self.attempts < budget.max(1)
            && (self.attempts == 0 || !done(self.converged, self.attempts))
        {
            let start = if self.attempts == 0 {
                self.q_ref.clone()
            } else {
                random_start(&mut self.starts, self.chain, &self.q_ref)
            };
            self.attempts += 1;
            self.attempt(start);
        }
        self.finish()
    }

    /// One descent from `start`, refined and recorded when it converges.
    fn attempt(&mut self, start: Vec<f64>) {
        let (chain, obj, opts) = (self.chain, &self.obj, self.opts);
        let (q, res) = descend(chain, obj, opts, start);
        let acc = opts.accept_tolerance;
        if !obj.accepts(&res, acc, acc) {
            if self.best.is_none_or(|b| res.merit < b.merit) {
                self.best = Some(res);
            }
            return;
        }
        let (q, res) = refine_toward(chain, obj, opts, q, &self.q_ref);
        self.converged += 1;
        if self
            .found
            .iter()
            .all(|(_, s)| distance(&s.q, &q) > DISTINCT)
        {
            let sol = IkSolution {
                position_residual: res.position,
                orientation_residual: res.orientation,
                q,
            };
            self.found.push((distance(&sol.q, &self.q_ref), sol));
        }
    }

    fn finish(mut self) -> Result<Vec<IkSolution>, IkError> {
        if self.found.is_empty() {
            let best = self
                .best
                .expect("at least one start ran and none converged");
            return Err(IkError::Unreachable {
                position_residual_m: best.position,
                orientation_residual_rad: best.orientation,
                attempts: self.attempts,
            });
        }
        self.found.sort_by(|a, b| a.0.total_cmp(&b.0));
        Ok(self.found.into_iter().map(|(_, s)| s).collect())
    }
}

/// Dimensions, finiteness, options and task.
pub(crate) fn check_inputs(
    chain: &Chain,
    opts: &IkOptions,
    target: &Isometry3<f64>,
    task: &Task,
    q_current: &[f64],
) -> Result<(), IkError> {
    if q_current.len() != chain.dof() {
        return Err(IkError::DimensionMismatch {
            expected: chain.dof(),
            got: q_current.len(),
        });
    }
    let finite = target.translation.vector.iter().all(|v| v.is_finite())
        && target.rotation.coords.iter().all(|v| v.is_finite())
        && q_current.iter().all(|v| v.is_finite());
    if !finite {
        return Err(IkError::NotFinite);
    }
    if let Some(reason) = opts.invalid() {
        return Err(IkError::InvalidOptions { reason });
    }
    if let Some(reason) = task.invalid() {
        return Err(IkError::InvalidTask { reason });
    }
    Ok(())
}

/// A target whose position is beyond the chain's reach bound is unreachable without trying.
fn check_reach(chain: &Chain, obj: &Objective, target: &Isometry3<f64>) -> Result<(), IkError> {
    if !obj.constrains_full_position() {
        return Ok(());
    }
    let excess =
        (target.translation.vector - chain.base().translation.vector).norm() - chain.reach_bound();
    if excess > 0.0 {
        return Err(IkError::Unreachable {
            position_residual_m: excess,
            orientation_residual_rad: f64::NAN,
            attempts: 0,
        });
    }
    Ok(())
}

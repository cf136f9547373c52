//! The planner's budget, counted in work: the step plans a route search may spend on other
//! landings (so the same inputs give the same route on any machine), with a wall-clock limit
//! kept only as a safety stop that says so when it cuts planning short; and the progress that
//! planning reports as it goes.

use std::time::Instant;

use super::PlanError;

/// Where planning is, for progress displays.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlanningProgress {
    /// Wall-clock time spent, s.
    pub elapsed_s: f64,
    /// Steps planned and checked so far.
    pub evaluated: usize,
    /// Stances the route search has settled.
    pub settled: usize,
}

/// The work budget, the safety clock and the progress callback of one planning run.
pub struct Budget<'a> {
    start: Instant,
    budget_s: f64,
    max_plans: usize,
    evaluated: usize,
    /// Step plans charged to the budget.
    charged: usize,
    progress: &'a mut dyn FnMut(&PlanningProgress),
}

impl<'a> Budget<'a> {
    /// A budget of `max_plans` step plans, with a safety stop `budget_s` seconds from now,
    /// reporting to `progress` after each step.
    pub fn new(
        max_plans: usize,
        budget_s: f64,
        progress: &'a mut dyn FnMut(&PlanningProgress),
    ) -> Self {
        Self {
            start: Instant::now(),
            budget_s,
            max_plans,
            evaluated: 0,
            charged: 0,
            progress,
        }
    }

    /// Fails once the work is spent, or the safety clock has run out.
    pub(super) fn check(&self) -> Result<(), PlanError> {
        if self.charged >= self.max_plans {
            return Err(PlanError::OutOfWork {
                max_plans: self.max_plans,
            });
        }
        self.check_clock()
    }

    /// Fails once the safety clock has run out.
    pub(super) fn check_clock(&self) -> Result<(), PlanError> {
        if self.start.elapsed().as_secs_f64() > self.budget_s {
            return Err(PlanError::OutOfTime {
                budget_s: self.budget_s,
                evaluated: self.evaluated,
            });
        }
        Ok(())
    }

    /// One step planned and charged to the budget.
    pub(super) fn tick(&mut self, settled: usize) {
        self.charged += 1;
        self.free_tick(settled);
    }

    /// One step planned, not charged (an explicit route's first choices).
    pub(super) fn free_tick(&mut self, settled: usize) {
        self.evaluated += 1;
        (self.progress)(&PlanningProgress {
            elapsed_s: self.start.elapsed().as_secs_f64(),
            evaluated: self.evaluated,
            settled,
        });
    }

    /// Steps evaluated so far.
    pub fn evaluated(&self) -> usize {
        self.evaluated
    }
}

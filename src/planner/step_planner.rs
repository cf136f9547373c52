//! The planner a user can replace: [`StepPlanner`] plans one step from what a real arm knows,
//! and the executor runs whatever it returns only after its own safety checks (the path's
//! clearance measured in MuJoCo, the start matching the arm, joint limits; the magnet's load;
//! then at run time the latch invariant, the capture check and retries, and the contact
//! monitor), whichever planner it is.

use super::clearance_probe::ClearanceProbe;
use super::planned_step::PlannedStep;
use super::step_query::StepQuery;
use super::PlanError;

/// Plans one step.
pub trait StepPlanner {
    /// A short name for reports (`search`, `joint-space`, ...).
    fn name(&self) -> &str;

    /// Plans the step of `query`. `clearance` measures planned configurations in MuJoCo's
    /// probe data (memoised: the executor's check of the returned path reuses what the planner
    /// measured). Nothing moves.
    fn plan_step(
        &self,
        query: &StepQuery<'_>,
        clearance: &mut ClearanceProbe<'_>,
    ) -> Result<PlannedStep, PlanError>;

    /// Other steps for the same query, for a route search whose first choice led nowhere:
    /// steps that land in different configurations, the best first (the first may be the one
    /// [`StepPlanner::plan_step`] returns). The default offers none, and a route then backtracks
    /// over nothing of this step.
    fn plan_alternatives(
        &self,
        query: &StepQuery<'_>,
        clearance: &mut ClearanceProbe<'_>,
    ) -> Vec<PlannedStep> {
        let _ = (query, clearance);
        Vec::new()
    }
}

//! The planner a user can replace: [`StepPlanner`] plans one step from what a real arm knows,
//! and the executor runs whatever it returns only after its own safety checks (the path's
//! clearance measured in MuJoCo, the start matching the arm, joint limits; the magnet's load;
//! then at run time the latch invariant, the capture check and retries, and the contact
//! monitor), whichever planner it is.

use nalgebra::Isometry3;
use stationarm_kinematics::{Chain, IkSolver};

use super::clearance_probe::ClearanceProbe;
use super::step_geometry::StepPlan;
use super::PlanError;
use crate::config::{SafetySettings, StepSettings};

/// What the arm knows when it plans a step. Poses are world poses of latch frames; joint
/// vectors are in chain order (base foot to swing foot).
#[derive(Debug, Clone)]
pub struct StepQuery<'a> {
    /// Chain from the base foot's latch frame to the swing foot's.
    pub chain: &'a Chain,
    /// Where the arm believes its base foot is (dead-reckoned from its joints).
    pub base_pose: Isometry3<f64>,
    /// Joint angles now (encoder readings), chain order, rad.
    pub q: Vec<f64>,
    /// Whether the swing foot starts docked on a socket.
    pub swing_docked: bool,
    /// The target socket's latch pose as the station's drawing gives it.
    pub target: Isometry3<f64>,
    /// Step geometry, timing and joint speed limits (already slowed for the magnet, when it
    /// asked).
    pub step: &'a StepSettings,
    /// Clearance requirements.
    pub safety: &'a SafetySettings,
    /// The IK solver, with the run's options.
    pub solver: &'a IkSolver,
    /// A step planned before for the same move (re-planning from the measured state): the
    /// planner may start from it.
    pub hint: Option<&'a PlannedStep>,
}

/// A step a planner proposes.
#[derive(Debug)]
pub struct PlannedStep {
    /// The trajectories, chain order.
    pub plan: StepPlan,
    /// The IK solution it uses at the pre-approach pose (chain order), rad.
    pub pre_approach_q: Vec<f64>,
    /// Height of its transfer's guide arc, m (0 when it has none).
    pub via_height_m: f64,
}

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
}

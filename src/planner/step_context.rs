//! What planning one step needs besides the planner and the arm's state: the step's settings,
//! the clearance margins, the magnet's capacity, the IK solver and the docking task.

use stationarm_kinematics::IkSolver;

use crate::config::{MagnetSettings, SafetySettings, StepSettings};
use crate::model::ArmTask;

/// What planning one step needs besides the planner.
#[derive(Debug, Clone, Copy)]
pub struct StepContext<'a> {
    /// Step geometry and timing.
    pub step: &'a StepSettings,
    /// Clearance requirements.
    pub safety: &'a SafetySettings,
    /// Latch capacity.
    pub magnet: &'a MagnetSettings,
    /// The IK solver.
    pub solver: &'a IkSolver,
    /// Full pose or position-only docking.
    pub task: ArmTask,
}

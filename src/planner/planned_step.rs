//! A planned step: the joint trajectories of its phases, in chain order (base foot to swing
//! foot), with the choices that made it (the pre-approach configuration, the guide arc's
//! height), which a re-plan from the measured state may start from. What every planner
//! returns and the executor checks.

use stationarm_kinematics::trajectory::JointTrajectory;

use crate::model::ChainJoints;

/// One phase of a step.
#[derive(Debug)]
pub struct Phase {
    /// `lift-off`, `transfer` or `approach`.
    pub name: &'static str,
    /// The joint trajectory, in the chain's joint order.
    pub trajectory: Box<dyn JointTrajectory>,
}

/// A step a planner proposes, in the chain's joint order (base foot to swing foot).
#[derive(Debug)]
pub struct PlannedStep {
    /// Phases in order; the last is the approach.
    pub phases: Vec<Phase>,
    /// Joint vector at the docked pose.
    pub q_goal: ChainJoints,
    /// The IK solution it uses at the pre-approach pose, rad.
    pub pre_approach_q: ChainJoints,
    /// Height of its transfer's guide arc, m (0 when it has none).
    pub via_height_m: f64,
    /// The corners of a transfer found in joint space, the lift-off end first and the
    /// pre-approach configuration last (empty: the transfer follows the guide arc).
    pub transfer_path: Vec<ChainJoints>,
}

impl PlannedStep {
    /// Total duration of the motion, s.
    pub fn duration(&self) -> f64 {
        self.phases.iter().map(|p| p.trajectory.duration()).sum()
    }
}

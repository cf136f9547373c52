//! What the arm knows when it plans a step: its chain from the base foot, where it believes
//! that foot is, its joint readings, the target socket as drawn, the settings and the solver.
//! What every planner is given, and what the step geometry plans from.

use nalgebra::Isometry3;
use stationarm_kinematics::{Chain, IkSolver};

use super::planned_step::PlannedStep;
use crate::config::{SafetySettings, StepSettings};
use crate::model::ChainJoints;

/// What the arm knows when it plans a step. Poses are world poses of latch sites; joint
/// vectors are in chain order (base foot to swing foot).
#[derive(Debug, Clone)]
pub struct StepQuery<'a> {
    /// Chain from the base foot's latch site to the swing foot's.
    pub chain: &'a Chain,
    /// Where the arm believes its base foot is (dead-reckoned from its joints).
    pub base_pose: Isometry3<f64>,
    /// Joint angles now (encoder readings), chain order, rad.
    pub q: ChainJoints,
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

//! Why a step or a route cannot be planned. Nothing has moved when one of these is returned.

use stationarm_kinematics::trajectory::TrajectoryError;
use stationarm_kinematics::IkError;

use crate::sim::SimError;

/// Why a step cannot be planned.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum PlanError {
    /// A waypoint of the step has no IK solution.
    #[error("{waypoint} pose is unreachable")]
    Unreachable {
        /// Which waypoint: pre-approach, via, docked.
        waypoint: &'static str,
        /// The IK error with its residuals.
        source: IkError,
    },
    /// Every candidate path comes closer to the station (or to the arm itself) than allowed.
    #[error(
        "no collision-free path: the best candidate comes within {clearance_mm:.1} mm \
         ({between}) in its {phase} phase, below the {margin_mm:.1} mm margin"
    )]
    NoClearPath {
        /// Smallest distance of the best candidate, mm (negative: penetration).
        clearance_mm: f64,
        /// Required margin, mm.
        margin_mm: f64,
        /// The two geoms involved.
        between: String,
        /// Where on the step: `lift-off`, `transfer` or `approach`.
        phase: &'static str,
    },
    /// Even slowed down, the step would load the base foot's latch beyond its capacity.
    #[error(
        "the latch would have to hold {force_n:.4} N and {torque_nm:.4} N·m (capacity \
         {force_capacity_n:.4} N, {torque_capacity_nm:.4} N·m) even with the step slowed {slowdown:.1}x"
    )]
    MagnetOverload {
        /// Predicted peak force, N.
        force_n: f64,
        /// Predicted peak torque, N·m.
        torque_nm: f64,
        /// Holding force, N.
        force_capacity_n: f64,
        /// Holding torque, N·m.
        torque_capacity_nm: f64,
        /// Slow-down tried last.
        slowdown: f64,
    },
    /// The load prediction failed.
    #[error("latch load prediction failed")]
    Prediction(#[source] SimError),
    /// A trajectory could not be built.
    #[error("{phase} trajectory")]
    Trajectory {
        /// Phase name.
        phase: &'static str,
        /// The error.
        source: TrajectoryError,
    },
    /// The planner returned a step the executor cannot run (a user planner's mistake).
    #[error("the planner's step is unusable: {reason}")]
    Unusable {
        /// What is wrong with it.
        reason: String,
    },
    /// No joint-space path reaches a pre-approach configuration within the search's budget.
    #[error(
        "no collision-free joint-space path to any of {goals} pre-approach configurations \
         whose approach clears ({segments} segments checked)"
    )]
    NoJointSpacePath {
        /// Pre-approach configurations whose approach clears.
        goals: usize,
        /// Segments checked.
        segments: usize,
    },
    /// The planning budget, in work, is spent.
    #[error("planning spent its budget of {max_plans} step plans (planning.max_plans)")]
    OutOfWork {
        /// The budget, steps planned.
        max_plans: usize,
    },
    /// The wall-clock safety stop cut planning short: what it returns then depends on the
    /// machine's speed.
    #[error(
        "planning was cut by time: its {budget_s} s safety stop (planning.budget_s) ran out after \
         evaluating {evaluated} step{} (raise it, or lower planning.max_plans)",
        if *.evaluated == 1 { "" } else { "s" }
    )]
    OutOfTime {
        /// The budget, s.
        budget_s: f64,
        /// Steps evaluated so far.
        evaluated: usize,
    },
}

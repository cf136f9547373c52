//! Step planning, pure: from the base foot's pose, the current joint vector and the target
//! socket's pose, the joint trajectories of one inchworm step.
//!
//! A step is: lift-off straight along the swing foot's own axis (when it starts docked),
//! a transfer through a via point raised above the two sockets (cubic spline in joint space),
//! and a straight approach down the target socket's axis, so the foot docks along the axis
//! instead of sliding in sideways. Every IK problem of the step is solved before the step
//! starts; a target that cannot be reached is a typed error before any motion.

use nalgebra::{Isometry3, Translation3, Vector3};

use crate::kinematics::{Chain, IkError, IkSolver};
use crate::trajectory::{
    CartesianLine, CubicSpline, JointLimits, JointTrajectory, Profile, TrajectoryError,
};

/// Timing and geometry settings of a step.
#[derive(Debug, Clone, PartialEq)]
pub struct StepSettings {
    /// Lift-off distance along the swing foot's axis, m.
    pub lift: f64,
    /// Approach distance along the target socket's axis, m.
    pub approach: f64,
    /// Height of the transfer's via point above the midpoint of lift-off end and approach start,
    /// along the mean of the two socket axes, m.
    pub via_height: f64,
    /// Largest foot speed on the straight lines, m/s.
    pub line_speed: f64,
    /// Time law of the straight lines.
    pub profile: Profile,
    /// Per-joint velocity and acceleration limits (same for all joints), rad/s and rad/s².
    pub joint_limits: JointLimits,
    /// IK grid spacing on the straight lines, m.
    pub grid: f64,
}

impl Default for StepSettings {
    fn default() -> Self {
        Self {
            lift: 0.04,
            approach: 0.04,
            via_height: 0.06,
            line_speed: 0.03,
            profile: Profile::Trapezoid,
            joint_limits: JointLimits {
                velocity: 0.5,
                acceleration: 0.8,
            },
            grid: 0.0005,
        }
    }
}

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
    /// A trajectory could not be built.
    #[error("{phase} trajectory")]
    Trajectory {
        /// Phase name.
        phase: &'static str,
        /// The error.
        source: TrajectoryError,
    },
}

/// One phase of a step.
#[derive(Debug)]
pub struct Phase {
    /// `lift-off`, `transfer` or `approach`.
    pub name: &'static str,
    /// The joint trajectory, in the chain's joint order.
    pub trajectory: Box<dyn JointTrajectory>,
}

/// A planned step, in the chain's joint order (base foot to swing foot).
#[derive(Debug)]
pub struct StepPlan {
    /// Phases in order.
    pub phases: Vec<Phase>,
    /// Joint vector at the docked pose.
    pub q_goal: Vec<f64>,
}

impl StepPlan {
    /// Total duration of the motion, s.
    pub fn duration(&self) -> f64 {
        self.phases.iter().map(|p| p.trajectory.duration()).sum()
    }
}

/// What the planner needs to know about one step. Poses are world poses of latch frames.
#[derive(Debug, Clone)]
pub struct StepRequest<'a> {
    /// Chain from the base foot's latch frame to the swing foot's.
    pub chain: &'a Chain,
    /// Base foot's latch frame in the world (measured, or nominal for a dry run).
    pub base: Isometry3<f64>,
    /// Current joint vector in the chain's order.
    pub q_start: Vec<f64>,
    /// Whether the swing foot starts docked on a socket (then it lifts off along its axis).
    pub swing_docked: bool,
    /// Target socket's latch frame in the world.
    pub target: Isometry3<f64>,
}

/// Pose `offset` metres out along a latch frame's own z axis.
fn along_axis(pose: &Isometry3<f64>, offset: f64) -> Isometry3<f64> {
    pose * Translation3::new(0.0, 0.0, offset)
}

/// Plans one step. All IK is solved here, before any motion.
pub fn plan_step(
    req: &StepRequest<'_>,
    settings: &StepSettings,
    solver: &IkSolver,
) -> Result<StepPlan, PlanError> {
    let chain = req.chain;
    let limits = vec![settings.joint_limits; chain.dof()];
    let to_base = req.base.inverse();
    let target = to_base * req.target;
    let traj_err = |phase: &'static str| move |source| PlanError::Trajectory { phase, source };
    let line = |q: &[f64], goal: &Isometry3<f64>| {
        CartesianLine::new(
            chain,
            solver,
            q,
            goal,
            &limits,
            settings.profile,
            settings.line_speed,
            settings.grid,
        )
    };

    let mut phases = Vec::new();
    let start_pose = chain.fk(&req.q_start);
    let (q_lifted, lifted_pose, lift_axis) = if req.swing_docked && settings.lift > 0.0 {
        let lifted = along_axis(&start_pose, settings.lift);
        let lift = line(&req.q_start, &lifted).map_err(traj_err("lift-off"))?;
        let q = lift.end().to_vec();
        phases.push(Phase {
            name: "lift-off",
            trajectory: Box::new(lift),
        });
        (q, lifted, start_pose.rotation * Vector3::z())
    } else {
        (
            req.q_start.clone(),
            start_pose,
            start_pose.rotation * Vector3::z(),
        )
    };

    let pre_approach = along_axis(&target, settings.approach);
    let q_pre = solver
        .solve(chain, &pre_approach, &q_lifted)
        .map_err(|source| PlanError::Unreachable {
            waypoint: "pre-approach",
            source,
        })?
        .q;

    // Via point: above the midpoint, along the mean of the two axes.
    let target_axis = target.rotation * Vector3::z();
    let mean_axis = lift_axis + target_axis;
    let up = if mean_axis.norm() > 1e-6 {
        mean_axis.normalize()
    } else {
        target_axis
    };
    let mid = lifted_pose.lerp_slerp(&pre_approach, 0.5);
    let via = Isometry3::from_parts(
        Translation3::from(mid.translation.vector + settings.via_height * up),
        mid.rotation,
    );
    let q_mid_guess: Vec<f64> = q_lifted
        .iter()
        .zip(&q_pre)
        .map(|(a, b)| 0.5 * (a + b))
        .collect();
    let q_via = solver
        .solve(chain, &via, &q_mid_guess)
        .map_err(|source| PlanError::Unreachable {
            waypoint: "via",
            source,
        })?
        .q;
    let transfer = CubicSpline::through(&[q_lifted, q_via, q_pre.clone()], &limits)
        .map_err(traj_err("transfer"))?;
    phases.push(Phase {
        name: "transfer",
        trajectory: Box::new(transfer),
    });

    let approach = line(&q_pre, &target).map_err(|e| match e {
        TrajectoryError::LineNotTrackable { source, .. } => PlanError::Unreachable {
            waypoint: "docked",
            source,
        },
        other => PlanError::Trajectory {
            phase: "approach",
            source: other,
        },
    })?;
    let q_goal = approach.end().to_vec();
    phases.push(Phase {
        name: "approach",
        trajectory: Box::new(approach),
    });
    Ok(StepPlan { phases, q_goal })
}

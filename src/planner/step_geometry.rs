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
    /// Height of the transfer's guide arc above the chord from the lift-off end to the approach
    /// start, at its middle, m.
    pub via_height: f64,
    /// Via points on the guide arc.
    pub via_points: usize,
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
            via_points: 3,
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
    /// Every candidate path comes closer to the station (or to the arm itself) than allowed.
    #[error(
        "no collision-free path: the best candidate comes within {clearance_mm:.1} mm \
         ({between}), below the {margin_mm:.1} mm margin"
    )]
    NoClearPath {
        /// Smallest distance of the best candidate, mm (negative: penetration).
        clearance_mm: f64,
        /// Required margin, mm.
        margin_mm: f64,
        /// The two geoms involved.
        between: String,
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
    #[error("latch load prediction failed: {0}")]
    Prediction(String),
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
    /// Joint vector (chain order) to use at the pre-approach pose — one of that pose's IK
    /// solutions, see [`pre_approach_pose`]; `None`: the solution closest to the lifted
    /// configuration.
    pub pre_approach: Option<Vec<f64>>,
}

/// The pose where the final approach starts: `approach` metres out along the target socket's
/// axis, in the base foot's latch frame.
pub fn pre_approach_pose(
    base: &Isometry3<f64>,
    target: &Isometry3<f64>,
    approach: f64,
) -> Isometry3<f64> {
    along_axis(&(base.inverse() * target), approach)
}

/// Unit vector a fraction `s` of the way from `a` to `b` on the great circle (or `b` when they
/// are opposite).
fn slerp_axis(a: &Vector3<f64>, b: &Vector3<f64>, s: f64) -> Vector3<f64> {
    match nalgebra::UnitQuaternion::rotation_between(a, b) {
        Some(r) => nalgebra::UnitQuaternion::identity().slerp(&r, s) * a,
        None => *b,
    }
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
    let q_pre = match &req.pre_approach {
        Some(q) => q.clone(),
        None => {
            solver
                .solve(chain, &pre_approach, &q_lifted)
                .map_err(|source| PlanError::Unreachable {
                    waypoint: "pre-approach",
                    source,
                })?
                .q
        }
    };

    // Via points: on the chord from the lift-off end to the pre-approach pose, pushed out
    // along the swing foot's axis turning from the one to the other (slerp), by
    // `via_height · 4s(1 − s)` — a guide that arcs over a curved hull. Each via's IK starts
    // from the previous one, so the joint path stays on one branch.
    let target_axis = target.rotation * Vector3::z();
    let n = settings.via_points.max(1);
    let mut waypoints = vec![q_lifted.clone()];
    for k in 1..=n {
        let s = k as f64 / (n + 1) as f64;
        let guide = lifted_pose.lerp_slerp(&pre_approach, s);
        let axis = slerp_axis(&lift_axis, &target_axis, s);
        let offset = settings.via_height * 4.0 * s * (1.0 - s);
        let via = Isometry3::from_parts(
            Translation3::from(guide.translation.vector + offset * axis),
            guide.rotation,
        );
        let prev = waypoints
            .last()
            .expect("waypoints start with the lifted configuration");
        let guess: Vec<f64> = prev
            .iter()
            .zip(&q_pre)
            .map(|(a, b)| a + (b - a) / (n + 2 - k) as f64)
            .collect();
        // A single start from the guess first: its answer moves continuously with the inputs,
        // so a re-plan from a slightly different measured state keeps the same path.
        let q_via = match solver.track(chain, &via, &guess) {
            Ok(sol) => sol.q,
            Err(_) => {
                solver
                    .solve(chain, &via, &guess)
                    .map_err(|source| PlanError::Unreachable {
                        waypoint: "via",
                        source,
                    })?
                    .q
            }
        };
        waypoints.push(q_via);
    }
    waypoints.push(q_pre.clone());
    let transfer = CubicSpline::through(&waypoints, &limits).map_err(traj_err("transfer"))?;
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

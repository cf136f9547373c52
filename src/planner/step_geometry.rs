//! One inchworm step's geometry, pure: from the base foot's pose, the current joint vector and
//! the target socket's pose, the joint trajectories of the step.
//!
//! A step is: lift-off straight along the swing foot's own axis (when it starts docked), a
//! transfer through via points on a guide arc raised above the two sockets (a cubic spline in
//! joint space, or linear segments with parabolic blends), and a straight approach down the
//! target socket's axis, so the foot docks along the axis instead of sliding in sideways. Every
//! IK problem of the step is solved here, before any motion; a target that cannot be reached is
//! a typed error.
//!
//! Architecture invariant: nothing here touches MuJoCo, files or the clock.

use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
use stationarm_kinematics::trajectory::{
    CartesianLine, CubicSpline, JointLimits, JointTrajectory, ParabolicBlend, TrajectoryError,
};
use stationarm_kinematics::{Chain, IkSolver};

use super::PlanError;
use crate::config::{StepSettings, Transfer};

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
    /// Phases in order; the last is the approach.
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

/// What the geometry needs to know about one step. Poses are world poses of latch frames.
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
    /// Joint vector (chain order) at the pre-approach pose — one of that pose's IK solutions;
    /// `None`: the one closest to the lifted configuration.
    pub pre_approach: Option<Vec<f64>>,
    /// Height of the transfer's guide arc above the chord, at its middle, m.
    pub via_height_m: f64,
}

/// Per-joint limits of `settings` for `n` joints.
pub fn joint_limits(settings: &StepSettings, n: usize) -> Vec<JointLimits> {
    vec![
        JointLimits {
            velocity: settings.joint_velocity_rad_s,
            acceleration: settings.joint_acceleration_rad_s2,
        };
        n
    ]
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
    match UnitQuaternion::rotation_between(a, b) {
        Some(r) => UnitQuaternion::identity().slerp(&r, s) * a,
        None => *b,
    }
}

/// Pose `offset` metres out along a latch frame's own z axis.
pub fn along_axis(pose: &Isometry3<f64>, offset: f64) -> Isometry3<f64> {
    pose * Translation3::new(0.0, 0.0, offset)
}

/// A straight line of the tip from configuration `from` (chain order) to `goal` (base frame).
pub fn straight_line(
    chain: &Chain,
    solver: &IkSolver,
    settings: &StepSettings,
    from: &[f64],
    goal: &Isometry3<f64>,
) -> Result<CartesianLine, TrajectoryError> {
    let limits = joint_limits(settings, chain.dof());
    CartesianLine::new(
        chain,
        solver,
        from,
        goal,
        &limits,
        settings.profile,
        settings.line_speed_m_s,
        settings.grid_m,
    )
}

/// Where a step's path first leaves the joint limits (or stops being finite), sampled every
/// `dt` seconds of each phase (ends included): `(phase, joint name, time into the phase s)`.
pub fn limit_violation(
    plan: &StepPlan,
    chain: &Chain,
    dt: f64,
) -> Option<(&'static str, String, f64)> {
    for phase in &plan.phases {
        let t = &phase.trajectory;
        let n = (t.duration() / dt).ceil().clamp(1.0, 1e6) as usize;
        for k in 0..=n {
            let time = t.duration() * k as f64 / n as f64;
            let q = t.position(time);
            let bad = q.iter().zip(chain.joints()).find(|(v, j)| {
                !(v.is_finite() && **v >= j.limits.0 - 1e-9 && **v <= j.limits.1 + 1e-9)
            });
            if let Some((_, j)) = bad {
                return Some((phase.name, j.name.clone(), time));
            }
        }
    }
    None
}

/// Plans one step. All IK is solved here, before any motion.
pub fn plan_geometry(
    req: &StepRequest<'_>,
    settings: &StepSettings,
    solver: &IkSolver,
) -> Result<StepPlan, PlanError> {
    let chain = req.chain;
    let target = req.base.inverse() * req.target;
    let traj_err = |phase: &'static str| move |source| PlanError::Trajectory { phase, source };
    let mut phases = Vec::new();
    let start_pose = chain.fk(&req.q_start).map_err(|e| PlanError::Unusable {
        reason: e.to_string(),
    })?;
    let lift_axis = start_pose.rotation * Vector3::z();
    let (q_lifted, lifted_pose) = if req.swing_docked && settings.lift_m > 0.0 {
        let lifted = along_axis(&start_pose, settings.lift_m);
        let lift = straight_line(chain, solver, settings, &req.q_start, &lifted)
            .map_err(traj_err("lift-off"))?;
        let q = lift.end().to_vec();
        phases.push(Phase {
            name: "lift-off",
            trajectory: Box::new(lift),
        });
        (q, lifted)
    } else {
        (req.q_start.clone(), start_pose)
    };
    let pre_approach = along_axis(&target, settings.approach_m);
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
    let guide = Guide {
        from: lifted_pose,
        to: pre_approach,
        from_axis: lift_axis,
        to_axis: target.rotation * Vector3::z(),
        height: req.via_height_m,
    };
    let waypoints = via_waypoints(chain, solver, settings, &guide, &q_lifted, &q_pre)?;
    phases.push(Phase {
        name: "transfer",
        trajectory: transfer(settings, chain.dof(), &waypoints).map_err(traj_err("transfer"))?,
    });
    let approach =
        straight_line(chain, solver, settings, &q_pre, &target).map_err(|e| match e {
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

/// The transfer's guide arc: the chord from the lift-off end to the pre-approach pose, pushed
/// out along the swing foot's axis as it turns from the one to the other (slerp) by
/// `height · 4s(1 − s)`, so it arcs over a curved hull.
struct Guide {
    from: Isometry3<f64>,
    to: Isometry3<f64>,
    from_axis: Vector3<f64>,
    to_axis: Vector3<f64>,
    height: f64,
}

impl Guide {
    fn at(&self, s: f64) -> Isometry3<f64> {
        let chord = self.from.lerp_slerp(&self.to, s);
        let axis = slerp_axis(&self.from_axis, &self.to_axis, s);
        let offset = self.height * 4.0 * s * (1.0 - s);
        Isometry3::from_parts(
            Translation3::from(chord.translation.vector + offset * axis),
            chord.rotation,
        )
    }
}

/// Joint vectors at the via points, the lifted configuration first and the pre-approach one
/// last. Each via's IK starts from a guess between the previous one and the pre-approach
/// solution, so the joint path stays on one branch; a single start first, since its answer
/// moves continuously with the inputs (a re-plan from a slightly different state keeps the
/// same path).
fn via_waypoints(
    chain: &Chain,
    solver: &IkSolver,
    settings: &StepSettings,
    guide: &Guide,
    q_lifted: &[f64],
    q_pre: &[f64],
) -> Result<Vec<Vec<f64>>, PlanError> {
    let n = settings.via_points.max(1);
    let mut waypoints = vec![q_lifted.to_vec()];
    for k in 1..=n {
        let via = guide.at(k as f64 / (n + 1) as f64);
        let prev = &waypoints[waypoints.len() - 1];
        let guess: Vec<f64> = prev
            .iter()
            .zip(q_pre)
            .map(|(a, b)| a + (b - a) / (n + 2 - k) as f64)
            .collect();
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
    waypoints.push(q_pre.to_vec());
    Ok(waypoints)
}

fn transfer(
    settings: &StepSettings,
    n: usize,
    waypoints: &[Vec<f64>],
) -> Result<Box<dyn JointTrajectory>, TrajectoryError> {
    let limits = joint_limits(settings, n);
    Ok(match settings.transfer {
        Transfer::Spline => Box::new(CubicSpline::through(waypoints, &limits)?),
        Transfer::Blend => Box::new(ParabolicBlend::through(
            waypoints,
            &limits,
            settings.blend_acceleration_rad_s2,
        )?),
    })
}

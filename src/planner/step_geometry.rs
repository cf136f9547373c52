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

/// The lift-off of a step: its straight line (when the swing foot starts docked) and where
/// it ends. The same for every candidate of a step, so planners compute it once.
#[derive(Debug, Clone)]
pub struct Lift {
    line: Option<CartesianLine>,
    q: Vec<f64>,
    pose: Isometry3<f64>,
    axis: Vector3<f64>,
}

/// The lift-off of `req`: straight out along the swing foot's axis when it starts docked.
pub fn plan_lift(
    req: &StepRequest<'_>,
    settings: &StepSettings,
    solver: &IkSolver,
) -> Result<Lift, PlanError> {
    let chain = req.chain;
    let start_pose = chain.fk(&req.q_start).map_err(|e| PlanError::Unusable {
        reason: e.to_string(),
    })?;
    let axis = start_pose.rotation * Vector3::z();
    if !(req.swing_docked && settings.lift_m > 0.0) {
        return Ok(Lift {
            line: None,
            q: req.q_start.clone(),
            pose: start_pose,
            axis,
        });
    }
    let lifted = along_axis(&start_pose, settings.lift_m);
    let line = straight_line(chain, solver, settings, &req.q_start, &lifted).map_err(|source| {
        PlanError::Trajectory {
            phase: "lift-off",
            source,
        }
    })?;
    Ok(Lift {
        q: line.end().to_vec(),
        line: Some(line),
        pose: lifted,
        axis,
    })
}

/// The target socket's latch frame in the base foot's.
fn target_in_base(req: &StepRequest<'_>) -> Isometry3<f64> {
    req.base.inverse() * req.target
}

/// The approach of `req` from the pre-approach configuration `q_pre`: straight down the
/// target socket's axis to the docked pose. The same for every via height of a branch.
pub fn plan_approach(
    req: &StepRequest<'_>,
    settings: &StepSettings,
    solver: &IkSolver,
    q_pre: &[f64],
) -> Result<CartesianLine, PlanError> {
    let target = target_in_base(req);
    straight_line(req.chain, solver, settings, q_pre, &target).map_err(|e| match e {
        TrajectoryError::LineNotTrackable { source, .. } => PlanError::Unreachable {
            waypoint: "docked",
            source,
        },
        other => PlanError::Trajectory {
            phase: "approach",
            source: other,
        },
    })
}

/// The step of `req` through its lift-off, a transfer over the guide arc of
/// `req.via_height_m` to `q_pre`, and its approach.
pub fn assemble(
    req: &StepRequest<'_>,
    settings: &StepSettings,
    solver: &IkSolver,
    lift: &Lift,
    q_pre: &[f64],
    approach: &CartesianLine,
) -> Result<StepPlan, PlanError> {
    let chain = req.chain;
    let target = target_in_base(req);
    let guide = Guide {
        from: lift.pose,
        to: along_axis(&target, settings.approach_m),
        from_axis: lift.axis,
        to_axis: target.rotation * Vector3::z(),
        height: req.via_height_m,
    };
    let waypoints = via_waypoints(chain, solver, settings, &guide, &lift.q, q_pre)?;
    let transfer =
        transfer(settings, chain.dof(), &waypoints).map_err(|source| PlanError::Trajectory {
            phase: "transfer",
            source,
        })?;
    let mut phases = Vec::with_capacity(3);
    if let Some(line) = &lift.line {
        phases.push(Phase {
            name: "lift-off",
            trajectory: Box::new(line.clone()),
        });
    }
    phases.push(Phase {
        name: "transfer",
        trajectory: transfer,
    });
    phases.push(Phase {
        name: "approach",
        trajectory: Box::new(approach.clone()),
    });
    Ok(StepPlan {
        phases,
        q_goal: approach.end().to_vec(),
    })
}

/// Plans one step. All IK is solved here, before any motion.
pub fn plan_geometry(
    req: &StepRequest<'_>,
    settings: &StepSettings,
    solver: &IkSolver,
) -> Result<StepPlan, PlanError> {
    let lift = plan_lift(req, settings, solver)?;
    let pre_approach = along_axis(&target_in_base(req), settings.approach_m);
    let q_pre = match &req.pre_approach {
        Some(q) => q.clone(),
        None => {
            solver
                .solve(req.chain, &pre_approach, &lift.q)
                .map_err(|source| PlanError::Unreachable {
                    waypoint: "pre-approach",
                    source,
                })?
                .q
        }
    };
    let approach = plan_approach(req, settings, solver, &q_pre)?;
    assemble(req, settings, solver, &lift, &q_pre, &approach)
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

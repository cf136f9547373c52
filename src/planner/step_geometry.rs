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
    CartesianLine, CubicSpline, JointLimits, JointTrajectory, ParabolicBlend, Polyline,
    TrajectoryError,
};
use stationarm_kinematics::{Chain, IkSolver};

use super::planned_step::{Phase, PlannedStep};
use super::step_query::StepQuery;
use super::PlanError;
use crate::config::{StepSettings, Transfer};
use crate::model::ChainJoints;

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
/// axis, in the base foot's latch site.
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

/// Pose `offset` metres out along a latch site's own z axis.
pub fn along_axis(pose: &Isometry3<f64>, offset: f64) -> Isometry3<f64> {
    pose * Translation3::new(0.0, 0.0, offset)
}

/// A straight line of the tip from configuration `from` (chain order) to `goal` (relative to the base foot's latch site).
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
    plan: &PlannedStep,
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

impl Lift {
    /// The configuration where the lift-off ends (where it starts, without one).
    pub fn end(&self) -> &[f64] {
        &self.q
    }
}

/// The lift-off of `query`: straight out along the swing foot's axis when it starts docked.
pub fn plan_lift(query: &StepQuery<'_>) -> Result<Lift, PlanError> {
    let (chain, settings) = (query.chain, query.step);
    let start_pose = chain.fk(&query.q).map_err(|e| PlanError::Unusable {
        reason: e.to_string(),
    })?;
    let axis = start_pose.rotation * Vector3::z();
    if !(query.swing_docked && settings.lift_m > 0.0) {
        return Ok(Lift {
            line: None,
            q: query.q.to_vec(),
            pose: start_pose,
            axis,
        });
    }
    let lifted = along_axis(&start_pose, settings.lift_m);
    let line =
        straight_line(chain, query.solver, settings, &query.q, &lifted).map_err(|source| {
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

/// The target socket's latch site in the base foot's.
fn target_in_base(query: &StepQuery<'_>) -> Isometry3<f64> {
    query.base_pose.inverse() * query.target
}

/// The approach of `query` from the pre-approach configuration `q_pre`: straight down the
/// target socket's axis to the docked pose. The same for every via height of a branch.
pub fn plan_approach(query: &StepQuery<'_>, q_pre: &[f64]) -> Result<CartesianLine, PlanError> {
    let target = target_in_base(query);
    straight_line(query.chain, query.solver, query.step, q_pre, &target).map_err(|e| match e {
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

/// What a step is made of besides the query: its lift-off, its pre-approach configuration
/// (one of that pose's IK solutions), the approach from there and the height of the
/// transfer's guide arc above the chord at its middle, m.
#[derive(Debug, Clone, Copy)]
pub struct StepPieces<'a> {
    /// The lift-off ([`plan_lift`]).
    pub lift: &'a Lift,
    /// The pre-approach configuration, chain order.
    pub q_pre: &'a [f64],
    /// The approach from it ([`plan_approach`]).
    pub approach: &'a CartesianLine,
    /// The guide arc's height, m.
    pub via_height_m: f64,
}

/// The step of `query` through its lift-off, a transfer over the guide arc to the
/// pre-approach configuration, and its approach.
pub fn assemble(query: &StepQuery<'_>, pieces: &StepPieces<'_>) -> Result<PlannedStep, PlanError> {
    let (chain, settings, solver) = (query.chain, query.step, query.solver);
    let StepPieces {
        lift,
        q_pre,
        approach,
        via_height_m,
    } = *pieces;
    let target = target_in_base(query);
    let guide = Guide {
        from: lift.pose,
        to: along_axis(&target, settings.approach_m),
        from_axis: lift.axis,
        to_axis: target.rotation * Vector3::z(),
        height: via_height_m,
    };
    let waypoints = via_waypoints(chain, solver, settings, &guide, &lift.q, q_pre)?;
    let transfer =
        transfer(settings, chain.dof(), &waypoints).map_err(|source| PlanError::Trajectory {
            phase: "transfer",
            source,
        })?;
    Ok(PlannedStep {
        phases: phases(lift, transfer, approach),
        q_goal: ChainJoints::new(approach.end()),
        pre_approach_q: ChainJoints::new(q_pre),
        via_height_m,
        transfer_path: Vec::new(),
    })
}

/// The phases of a step: its lift-off (when it has one), `transfer` and `approach`.
fn phases(lift: &Lift, transfer: Box<dyn JointTrajectory>, approach: &CartesianLine) -> Vec<Phase> {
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
    phases
}

/// The step of `query` through its lift-off, a transfer along the joint-space polyline
/// `waypoints` (the lift-off end first, the pre-approach configuration last; at rest at each
/// corner, so exactly along the segments) and `approach`.
pub fn assemble_path(
    query: &StepQuery<'_>,
    lift: &Lift,
    waypoints: &[Vec<f64>],
    approach: &CartesianLine,
) -> Result<PlannedStep, PlanError> {
    let limits = joint_limits(query.step, query.chain.dof());
    let transfer = Polyline::through(waypoints, &limits, query.step.profile).map_err(|source| {
        PlanError::Trajectory {
            phase: "transfer",
            source,
        }
    })?;
    let q_pre = waypoints.last().map_or(&[][..], |q| q.as_slice());
    Ok(PlannedStep {
        phases: phases(lift, Box::new(transfer), approach),
        q_goal: ChainJoints::new(approach.end()),
        pre_approach_q: ChainJoints::new(q_pre),
        via_height_m: 0.0,
        transfer_path: waypoints
            .iter()
            .map(|q| ChainJoints::new(q.clone()))
            .collect(),
    })
}

/// Plans one step of `query` over a guide arc of `via_height_m`, through `pre_approach`
/// (one of the pre-approach pose's IK solutions, chain order) or, when `None`, the solution
/// closest to the lifted configuration. All IK is solved here, before any motion.
pub fn plan_geometry(
    query: &StepQuery<'_>,
    pre_approach: Option<&[f64]>,
    via_height_m: f64,
) -> Result<PlannedStep, PlanError> {
    let lift = plan_lift(query)?;
    let pre_approach_pose = along_axis(&target_in_base(query), query.step.approach_m);
    let q_pre = match pre_approach {
        Some(q) => q.to_vec(),
        None => {
            query
                .solver
                .solve(query.chain, &pre_approach_pose, &lift.q)
                .map_err(|source| PlanError::Unreachable {
                    waypoint: "pre-approach",
                    source,
                })?
                .q
        }
    };
    let approach = plan_approach(query, &q_pre)?;
    let pieces = StepPieces {
        lift: &lift,
        q_pre: &q_pre,
        approach: &approach,
        via_height_m,
    };
    assemble(query, &pieces)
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

//! Fitting a step to the magnet: its peak latch load is predicted by simulating it on the
//! nominal model from rest; when it exceeds the capacity the step is planned again slowed down
//! — velocity limits and line speed divided by `k`, accelerations by `k²` (inertial loads fall
//! as `1/k²`) — up to `k = 8`, or refused.

use nalgebra::Isometry3;
use stationarm_kinematics::trajectory::JointTrajectory;

use super::planned_step::PlannedStep;
use super::stance::Stance;
use super::step_context::StepContext;
use super::PlanError;
use crate::config::StepSettings;
use crate::model::ChainJoints;
use crate::sim::{Clearance, Sim};

/// The most a step is slowed to keep its latch load within the magnet's capacity.
pub const MAX_SLOWDOWN: f64 = 8.0;

type Planned = (PlannedStep, Clearance, f64);

/// Plans with `plan` at full speed and, when the magnet is limited, slower until the predicted
/// load fits. Returns the step, its clearance and travel, and the slow-down used.
pub fn fit_to_magnet(
    sim: &mut Sim,
    ctx: &StepContext<'_>,
    stance: &Stance,
    base_pose: &Isometry3<f64>,
    plan: impl Fn(&mut Sim, &StepSettings) -> Result<Planned, PlanError>,
) -> Result<(PlannedStep, Clearance, f64, f64), PlanError> {
    let (mut step, mut clearance, mut travel) = plan(sim, ctx.step)?;
    let Some((force_cap, torque_cap)) = ctx.magnet.capacity() else {
        return Ok((step, clearance, travel, 1.0));
    };
    let mut k = 1.0f64;
    loop {
        let (force, torque) = predict_load(sim, stance, base_pose, &step)?;
        let ratio = (force / force_cap).max(torque / torque_cap);
        if ratio <= 1.0 {
            return Ok((step, clearance, travel, k));
        }
        if k >= MAX_SLOWDOWN {
            return Err(PlanError::MagnetOverload {
                force_n: force,
                torque_nm: torque,
                force_capacity_n: force_cap,
                torque_capacity_nm: torque_cap,
                slowdown: k,
            });
        }
        // Aim a little below the capacity.
        k = (k * (1.1 * ratio.sqrt()).max(1.25)).min(MAX_SLOWDOWN);
        let mut slow = ctx.step.clone();
        slow.joint_velocity_rad_s /= k;
        slow.joint_acceleration_rad_s2 /= k * k;
        slow.blend_acceleration_rad_s2 /= k * k;
        slow.line_speed_m_s /= k;
        (step, clearance, travel) = plan(sim, &slow)?;
    }
}

/// The peak load the step puts on the base foot's latch: `(force N, torque N·m)`.
fn predict_load(
    sim: &mut Sim,
    stance: &Stance,
    base_pose: &Isometry3<f64>,
    step: &PlannedStep,
) -> Result<(f64, f64), PlanError> {
    let dt = sim.timestep();
    let base = stance.base;
    let commands = step.phases.iter().flat_map(move |phase| {
        let traj: &dyn JointTrajectory = phase.trajectory.as_ref();
        let n = (traj.duration() / dt).ceil() as usize;
        (1..=n).map(move |k| ChainJoints::new(traj.position(k as f64 * dt)).into_model(base))
    });
    sim.predict_latch_load(base, base_pose, stance.base_socket, &stance.q, commands)
        .map_err(PlanError::Prediction)
}

//! The probe: a second `MjData` on the nominal (unperturbed) model, never stepped by a walk.
//! Planned configurations are placed in it kinematically to measure their clearance, and a
//! planned motion is simulated on it to predict the latch load before the arm moves. The
//! simulation proper is untouched.
//!
//! A clearance is measured with the base foot's own socket where the base foot is: a foot
//! latched on a socket stands on it, so when the base pose (measured, after a landing on a
//! socket that is not where it is drawn) is off the socket's drawing, the probe draws that
//! socket under the foot for the measurement, and the rest of the station as drawn.

use mujoco_rs::prelude::*;
use nalgebra::{Isometry3, UnitQuaternion, Vector3};

use super::clearance::Clearance;
use super::latch::{weld_in_place, weld_load};
use super::placement::{iso_from, place_on};
use super::{Sim, SimError};
use crate::model::{body_local_pose, ArmTask, Foot, ModelJoints};

/// A data for kinematic probes and load predictions, on the model as drawn.
pub struct Probe {
    data: MjData<Box<MjModel>>,
}

impl Probe {
    pub(super) fn new(model: MjModel) -> Self {
        Self {
            data: MjData::new(Box::new(model)),
        }
    }
}

/// How far from its drawn latch site a base pose may be and still stand on that socket, m.
const SEAT_RANGE_M: f64 = 0.05;

/// Sets a static body's position and MuJoCo quaternion in `data`'s model (the next kinematics
/// places it there).
fn set_body_pose(data: &mut MjData<Box<MjModel>>, body: usize, pos: [f64; 3], quat: [f64; 4]) {
    // SAFETY: a body's position and orientation are plain numbers: writing them changes no
    // sizes or indices, and the next kinematics recomputes everything derived from them.
    let model = unsafe { data.model_mut() };
    model.body_pos_mut()[body] = pos;
    model.body_quat_mut()[body] = quat;
}

impl Sim {
    /// Clearance of a configuration that is only planned: `base` latched at `base_pose`
    /// (world), joints at `q` (model order, true angles). Distances beyond `reach` (m) read as
    /// `reach`.
    pub fn probe_clearance(
        &mut self,
        base: Foot,
        base_pose: &Isometry3<f64>,
        q: &ModelJoints,
        reach: f64,
    ) -> Clearance {
        let seated = self.seat_base_socket(base_pose);
        let (probe, station, pairs) = self.probe_parts();
        place_on(&mut probe.data, &station.arm, base, base_pose, q);
        let c = pairs.measure(&mut probe.data, station.arm.foot(base).body, reach);
        if let Some((body, pos, quat)) = seated {
            set_body_pose(&mut self.probe.data, body, pos, quat);
        }
        c
    }

    /// Draws the socket a base foot at `base_pose` stands on under it in the probe — the
    /// socket whose drawn latch site is nearest, within [`SEAT_RANGE_M`], as far as the arm's
    /// task pins it to the foot — when its drawing is off that at all; returns the socket body
    /// and its drawn position and quaternion, to put back.
    fn seat_base_socket(
        &mut self,
        base_pose: &Isometry3<f64>,
    ) -> Option<(usize, [f64; 3], [f64; 4])> {
        let (s, gap) = (0..self.station.sockets.len())
            .map(|s| {
                let d =
                    self.nominal_socket_pose(s).translation.vector - base_pose.translation.vector;
                (s, d.norm())
            })
            .min_by(|a, b| a.1.total_cmp(&b.1))?;
        let drawn = self.nominal_socket_pose(s);
        // The socket under the foot as far as the arm's task pins it: a `pose` foot lands with
        // the socket's whole pose, a `position_axis` one with its axis (free to turn about it),
        // a `position` one only on its point.
        let rotation = match self.station.arm.task() {
            ArmTask::Pose => base_pose.rotation,
            ArmTask::PositionAxis => {
                let (from, to) = (
                    drawn.rotation * Vector3::z(),
                    base_pose.rotation * Vector3::z(),
                );
                UnitQuaternion::rotation_between(&from, &to).unwrap_or_default() * drawn.rotation
            }
            ArmTask::Position => drawn.rotation,
        };
        let seat = Isometry3::from_parts(base_pose.translation, rotation);
        let turn = (drawn.rotation.inverse() * seat.rotation).angle();
        if gap > SEAT_RANGE_M || (gap <= 1e-9 && turn <= 1e-9) {
            return None;
        }
        let base_pose = &seat;
        let socket = &self.station.sockets[s];
        let data = &mut self.probe.data;
        // The parent's pose as drawn (a data never placed yet has none).
        data.kinematics();
        let model = data.model();
        let (body, site) = (socket.body, socket.site);
        let latch_in_body = body_local_pose(&model.site_pos()[site], &model.site_quat()[site]);
        let parent = model.body_parentid()[body] as usize;
        let parent_pose = iso_from(&data.xpos()[parent], &data.xmat()[parent]);
        let local = parent_pose.inverse() * base_pose * latch_in_body.inverse();
        let drawn = (model.body_pos()[body], model.body_quat()[body]);
        let q = local.rotation;
        let t = local.translation.vector;
        set_body_pose(data, body, [t.x, t.y, t.z], [q.w, q.i, q.j, q.k]);
        Some((body, drawn.0, drawn.1))
    }

    /// The smallest distance from `foot`'s own geoms to the station, with its pair, when its
    /// latch site is at `pose` (world): what no joint angle changes. Distances beyond `reach`
    /// (m) read as `reach`.
    pub fn probe_foot_clearance(
        &mut self,
        foot: Foot,
        pose: &Isometry3<f64>,
        reach: f64,
    ) -> (f64, (usize, usize)) {
        let (probe, station, pairs) = self.probe_parts();
        let q = ModelJoints::new(vec![0.0; station.arm.joints().len()]);
        place_on(&mut probe.data, &station.arm, foot, pose, &q);
        pairs.station_distance_of(&mut probe.data, station.arm.foot(foot).body, reach)
    }

    /// Predicts the peak load on `base`'s latch over a planned motion by simulating it on the
    /// probe: the arm starts at rest at `q_start` (model order) with `base` latched at
    /// `base_pose` on `socket`, and each element of `commands` is one physics step's set-point
    /// (model order). Returns `(peak force N, peak torque N·m)`.
    pub fn predict_latch_load(
        &mut self,
        base: Foot,
        base_pose: &Isometry3<f64>,
        socket: usize,
        q_start: &ModelJoints,
        commands: impl Iterator<Item = ModelJoints>,
    ) -> Result<(f64, f64), SimError> {
        let (probe, station, _) = self.probe_parts();
        let data = &mut probe.data;
        data.reset();
        place_on(data, &station.arm, base, base_pose, q_start);
        let weld = station.sockets[socket].welds[base.index()];
        data.eq_active_mut().iter_mut().for_each(|a| *a = false);
        weld_in_place(
            data,
            weld,
            station.sockets[socket].body,
            station.arm.foot(base).body,
        );
        let (mut force, mut torque) = (0.0f64, 0.0f64);
        for q in commands {
            let ctrl = data.ctrl_mut();
            for (j, v) in station.arm.joints().iter().zip(&q) {
                ctrl[j.servo.actuator] = v * j.servo.gear;
            }
            data.step();
            let (f, t) = weld_load(data, weld);
            if !(f.is_finite() && t.is_finite()) {
                return Err(SimError::PredictionDiverged { time: data.time() });
            }
            force = force.max(f);
            torque = torque.max(t);
        }
        Ok((force, torque))
    }
}

//! The latches: each is a weld from a socket (body1) to a foot (body2), switched on where the
//! foot is (its relative pose set to the measured one, so latching moves nothing) and off only
//! while the other foot's latch is confirmed.
//!
//! Architecture invariant: only this module writes the simulation's `eq_active` / `eq_data`
//! (besides [`Sim::reset_home`], which starts from one latch; a replay writes its own copy's);
//! a foot is released only while the other
//! foot is latched and holding ([`Sim::release`]).

use mujoco_rs::prelude::*;
use nalgebra::{Isometry3, Quaternion, Translation3, UnitQuaternion};

use super::placement::{body_pose_of, quat_wxyz};
use super::{Sim, SimError};
use crate::model::Foot;

/// A latch holds when the foot is within this of where it latched, m.
pub const HOLD_POSITION: f64 = 1e-3;
/// And within this, rad (1 deg).
pub const HOLD_ANGLE: f64 = 0.017_453_292_519_943_295;

/// Latch loads of the last step per foot: `(force N, torque N·m)`, `None` when unlatched.
pub type LatchLoads = [Option<(f64, f64)>; 2];

impl Sim {
    /// The socket each foot is latched to.
    pub fn latched(&self, foot: Foot) -> Option<usize> {
        self.latched[foot.index()]
    }

    /// Latches `foot` to `socket` where it is now.
    pub fn latch(&mut self, foot: Foot, socket: usize) {
        let weld = self.station.sockets[socket].welds[foot.index()];
        let foot_body = self.station.arm.foot(foot).body;
        weld_in_place(
            &mut self.data,
            weld,
            self.station.sockets[socket].body,
            foot_body,
        );
        self.latched[foot.index()] = Some(socket);
    }

    /// Whether `foot`'s latch is on and holds the foot within 1 mm and 1 deg of where it
    /// latched.
    pub fn latch_confirmed(&self, foot: Foot) -> bool {
        let Some(s) = self.latched[foot.index()] else {
            return false;
        };
        let weld = self.station.sockets[s].welds[foot.index()];
        let d = self.data.model().eq_data()[weld];
        let relpose = Isometry3::from_parts(
            Translation3::new(d[3], d[4], d[5]),
            UnitQuaternion::from_quaternion(Quaternion::new(d[6], d[7], d[8], d[9])),
        );
        let socket_body = self.station.sockets[s].body;
        let foot_body = self.station.arm.foot(foot).body;
        let now =
            body_pose_of(&self.data, socket_body).inverse() * body_pose_of(&self.data, foot_body);
        let off = relpose.inverse() * now;
        self.data.eq_active()[weld]
            && off.translation.vector.norm() <= HOLD_POSITION
            && off.rotation.angle() <= HOLD_ANGLE
    }

    /// Releases `foot`. Refused unless the other foot's latch is confirmed.
    pub fn release(&mut self, foot: Foot) -> Result<(), SimError> {
        let other = foot.other();
        if self.latched[other.index()].is_none() {
            return Err(SimError::UnsafeRelease { foot });
        }
        if !self.latch_confirmed(other) {
            return Err(SimError::UnconfirmedLatch { foot: other });
        }
        if let Some(s) = self.latched[foot.index()].take() {
            let weld = self.station.sockets[s].welds[foot.index()];
            self.data.eq_active_mut()[weld] = false;
        }
        Ok(())
    }

    /// Load on each active latch in the last step, from the weld's constraint forces (its three
    /// translational rows, and its three rotational rows, which MuJoCo scales like torques).
    pub fn latch_loads(&self) -> LatchLoads {
        let active = self.data.eq_active();
        let mut out = [None, None];
        for foot in Foot::BOTH {
            let Some(s) = self.latched[foot.index()] else {
                continue;
            };
            let weld = self.station.sockets[s].welds[foot.index()];
            if active[weld] {
                out[foot.index()] = Some(weld_load(&self.data, weld));
            }
        }
        out
    }
}

/// Force (N) and torque (N·m) magnitudes of weld `weld`'s constraint rows in `data`.
pub(crate) fn weld_load(data: &MjData<Box<MjModel>>, weld: usize) -> (f64, f64) {
    let types = data.efc_type();
    let ids = data.efc_id();
    // SAFETY: efc_force holds nefc values once a step has run; it is only read here.
    let forces = unsafe { data.efc_force() };
    let mut rows = [0.0f64; 6];
    let mut n = 0;
    for ((t, id), f) in types.iter().zip(ids).zip(forces) {
        if *t == MjtConstraint::mjCNSTR_EQUALITY && *id as usize == weld && n < 6 {
            rows[n] = *f;
            n += 1;
        }
    }
    if n < 6 {
        return (0.0, 0.0);
    }
    let norm = |r: &[f64]| r.iter().map(|v| v * v).sum::<f64>().sqrt();
    (norm(&rows[0..3]), norm(&rows[3..6]))
}

/// Switches weld `weld` on, holding `foot_body` where it is now relative to `socket_body`.
pub(crate) fn weld_in_place(
    data: &mut MjData<Box<MjModel>>,
    weld: usize,
    socket_body: usize,
    foot_body: usize,
) {
    let rel = body_pose_of(data, socket_body).inverse() * body_pose_of(data, foot_body);
    // SAFETY: eq_data is a plain array of numbers owned by the model; writing the relpose
    // entries of a weld ([3..6] position, [6..10] quaternion) changes no sizes or indices.
    let eq_data = unsafe { data.model_mut().eq_data_mut() };
    eq_data[weld][3..6].copy_from_slice(rel.translation.vector.as_slice());
    eq_data[weld][6..10].copy_from_slice(&quat_wxyz(&rel.rotation));
    data.eq_active_mut()[weld] = true;
}

#[cfg(test)]
mod tests {
    use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};

    use super::{body_pose_of, HOLD_ANGLE, HOLD_POSITION};
    use crate::model::Foot;
    use crate::sim::Sim;
    use crate::test_support::{shipped, shipped_xml};

    /// Foot A on s0 in the home posture, foot B latched where it hangs.
    fn latched_b() -> Sim {
        let mut sim = shipped();
        sim.reset_home(Foot::A, 0).unwrap();
        sim.latch(Foot::B, 1);
        assert!(sim.latch_confirmed(Foot::B));
        sim
    }

    #[test]
    fn the_welds_a_model_starts_with_active_are_its_latches_at_load() {
        let sim = shipped();
        let s0 = sim.socket_index("s0").unwrap();
        assert_eq!(
            (sim.latched(Foot::A), sim.latched(Foot::B)),
            (Some(s0), None)
        );
        // Foot B on s2 instead: the model's one active weld is its start.
        let xml = shipped_xml()
            .replace(r#"active="true""#, r#"active="false""#)
            .replacen(
                r#"<weld name="weld_b_s2" body1="socket_s2" body2="foot_b" relpose="0 0 0 1 0 0 0"
          active="false""#,
                r#"<weld name="weld_b_s2" body1="socket_s2" body2="foot_b" relpose="0 0 0 1 0 0 0"
          active="true""#,
                1,
            );
        let sim = Sim::from_xml_str(&xml, &Default::default()).unwrap();
        let s2 = sim.socket_index("s2").unwrap();
        assert_eq!(
            (sim.latched(Foot::A), sim.latched(Foot::B)),
            (None, Some(s2))
        );
        assert_eq!(sim.station().start, (Foot::B, s2));
    }

    /// The latched arm moved as a whole (joints kept) by `motion` of the world, given foot B's
    /// body origin.
    fn moved(motion: impl Fn(Vector3<f64>) -> Isometry3<f64>) -> Sim {
        let mut sim = latched_b();
        let foot = sim.station.arm.foot(Foot::B).body;
        let origin = body_pose_of(&sim.data, foot).translation.vector;
        let (root, q) = (sim.root_pose(), sim.joint_positions());
        sim.set_configuration(&(motion(origin) * root), &q);
        sim
    }

    fn slid(by: f64) -> Sim {
        moved(|_| Isometry3::translation(0.0, by, 0.0))
    }

    fn turned(by: f64) -> Sim {
        moved(|o| {
            let turn = UnitQuaternion::from_axis_angle(&Vector3::x_axis(), by);
            Translation3::from(o) * turn * Translation3::from(-o)
        })
    }

    #[test]
    fn a_foot_that_slid_out_of_its_latch_without_turning_is_not_held() {
        assert!(slid(0.9 * HOLD_POSITION).latch_confirmed(Foot::B));
        assert!(!slid(1.1 * HOLD_POSITION).latch_confirmed(Foot::B));
    }

    #[test]
    fn a_foot_that_turned_in_its_latch_without_sliding_is_not_held() {
        assert!(turned(0.9 * HOLD_ANGLE).latch_confirmed(Foot::B));
        assert!(!turned(1.1 * HOLD_ANGLE).latch_confirmed(Foot::B));
    }
}

//! How far the arm can have moved between two of its configurations: an upper bound on the
//! displacement of every point of its geoms, from the change of its root pose and joint
//! angles. It lets a clearance watch skip a measurement that cannot give a smaller distance
//! than one already seen (conservative advancement).

use mujoco_rs::prelude::*;

use super::Sim;
use crate::model::Arm;

/// The arm's configuration at one moment: root position, root orientation (w, x, y, z) and
/// joint angles (model order).
#[derive(Debug, Clone, PartialEq)]
pub struct ArmPose {
    root: [f64; 7],
    joints: Vec<f64>,
}

/// Upper bounds on how far points of the arm moved, m.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MotionBound {
    /// Any point, in the world (changes the distance to the station by at most this).
    pub world: f64,
    /// Any point relative to any other link (changes a distance between links by at most
    /// this).
    pub links: f64,
}

/// The largest distance from any joint axis of the arm to any point of its geoms, m: the
/// body offsets along the arm summed, plus the farthest geom surface from its body's origin
/// and the largest joint anchor offset.
pub(super) fn arm_extent(model: &MjModel, arm: &Arm) -> f64 {
    let is_arm = |b: usize| arm.is_arm_body(b);
    let norm = |v: &[f64; 3]| (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
    let bodies: f64 = (0..model.ffi().nbody as usize)
        .filter(|&b| is_arm(b))
        .map(|b| norm(&model.body_pos()[b]))
        .sum();
    let geom = (0..model.ffi().ngeom as usize)
        .filter(|&g| is_arm(model.geom_bodyid()[g] as usize))
        .map(|g| norm(&model.geom_pos()[g]) + model.geom_rbound()[g])
        .fold(0.0, f64::max);
    let anchor = (0..model.ffi().njnt as usize)
        .filter(|&j| is_arm(model.jnt_bodyid()[j] as usize))
        .map(|j| norm(&model.jnt_pos()[j]))
        .fold(0.0, f64::max);
    bodies + geom + anchor
}

/// Rotation angle between unit quaternions `a` and `b` (w, x, y, z), bounded from above:
/// `θ ≤ π·min(|a − b|, |a + b|)`.
fn angle_bound(a: &[f64], b: &[f64]) -> f64 {
    let (mut minus, mut plus) = (0.0, 0.0);
    for (x, y) in a.iter().zip(b) {
        minus += (x - y) * (x - y);
        plus += (x + y) * (x + y);
    }
    std::f64::consts::PI * minus.min(plus).sqrt()
}

impl Sim {
    /// The arm's configuration now.
    pub fn arm_pose(&self) -> ArmPose {
        let qpos = self.data.qpos();
        let adr = self.station.arm.root_qpos();
        let mut root = [0.0; 7];
        root.copy_from_slice(&qpos[adr..adr + 7]);
        let joints = self
            .station
            .arm
            .joints()
            .iter()
            .map(|j| qpos[j.qpos_adr])
            .collect();
        ArmPose { root, joints }
    }

    /// How far points of the arm can have moved since `then`.
    pub fn motion_since(&self, then: &ArmPose) -> MotionBound {
        let now = self.arm_pose();
        let joints: f64 = now
            .joints
            .iter()
            .zip(&then.joints)
            .map(|(a, b)| (a - b).abs())
            .sum();
        let dp = (0..3)
            .map(|i| (now.root[i] - then.root[i]).powi(2))
            .sum::<f64>()
            .sqrt();
        let turn = angle_bound(&now.root[3..], &then.root[3..]);
        MotionBound {
            world: dp + self.arm_extent * (turn + joints),
            links: self.arm_extent * joints,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::angle_bound;

    #[test]
    fn the_angle_bound_is_above_the_rotation_angle() {
        for deg in [0.0f64, 1.0, 30.0, 90.0, 179.0, 270.0] {
            let h = deg.to_radians() / 2.0;
            let (a, b) = ([1.0, 0.0, 0.0, 0.0], [h.cos(), 0.0, h.sin(), 0.0]);
            let angle = deg
                .to_radians()
                .min(std::f64::consts::TAU - deg.to_radians());
            let bound = angle_bound(&a, &b);
            assert!(bound >= angle - 1e-12, "{deg}: {bound} < {angle}");
            assert!(bound <= 2.0 * angle + 1e-12, "{deg}: {bound} loose");
        }
    }
}

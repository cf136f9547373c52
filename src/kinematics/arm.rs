//! The stationarm arm: a symmetric 7-DOF arm in the Tianhe layout, 0.62 m straight span.
//!
//! Joint order from foot A: shoulder roll, yaw, pitch; elbow pitch; wrist pitch, yaw, roll.
//! In the straight configuration every joint lies on foot A's latch z axis, at heights
//! 0.025 (roll), 0.060 (yaw, axis x), 0.095 (pitch, axis y), 0.310 (elbow, axis y),
//! 0.525 (wrist pitch, axis y), 0.560 (wrist yaw, axis x), 0.595 (wrist roll) and 0.620 m
//! (foot B's latch, turned 180° about x). `models/stationarm.xml` builds the same arm; the
//! integration test `fk_matches_mujoco` checks that the two agree to 1e-9.
//!
//! Standard D-H table (frame 0 = foot A's latch frame, tool = foot B's latch frame):
//!
//! | i | joint          | θ offset | d (m) | a (m) | α     |
//! |---|----------------|----------|-------|-------|-------|
//! | 1 | shoulder_roll  |  π/2     | 0.060 | 0     |  π/2  |
//! | 2 | shoulder_yaw   |  π/2     | 0     | 0.035 |  π/2  |
//! | 3 | shoulder_pitch |  0       | 0     | 0.215 |  0    |
//! | 4 | elbow_pitch    |  0       | 0     | 0.215 |  0    |
//! | 5 | wrist_pitch    |  0       | 0     | 0.035 | −π/2  |
//! | 6 | wrist_yaw      |  π/2     | 0     | 0     |  π/2  |
//! | 7 | wrist_roll     |  π/2     | 0.060 | 0     |  π    |

use std::f64::consts::{FRAC_PI_2, PI};

use nalgebra::Isometry3;

use super::chain::Chain;
use super::dh::{DhConvention, DhRow, DhTable};

/// Joint names from foot A to foot B, as in the MJCF model (actuators carry the same names).
pub const JOINT_NAMES: [&str; 7] = [
    "shoulder_roll",
    "shoulder_yaw",
    "shoulder_pitch",
    "elbow_pitch",
    "wrist_pitch",
    "wrist_yaw",
    "wrist_roll",
];

/// The stationarm's standard D-H table, from foot A's latch frame to foot B's.
pub fn stationarm_dh() -> DhTable {
    let deg = |d: f64| d.to_radians();
    // (theta_offset, d, a, alpha, limit in degrees)
    let rows = [
        (FRAC_PI_2, 0.060, 0.0, FRAC_PI_2, 270.0),
        (FRAC_PI_2, 0.0, 0.035, FRAC_PI_2, 120.0),
        (0.0, 0.0, 0.215, 0.0, 150.0),
        (0.0, 0.0, 0.215, 0.0, 160.0),
        (0.0, 0.0, 0.035, -FRAC_PI_2, 150.0),
        (FRAC_PI_2, 0.0, 0.0, FRAC_PI_2, 120.0),
        (FRAC_PI_2, 0.060, 0.0, PI, 270.0),
    ];
    DhTable {
        convention: DhConvention::Standard,
        rows: rows
            .iter()
            .zip(JOINT_NAMES)
            .map(|(&(theta_offset, d, a, alpha, lim), name)| DhRow {
                name: name.to_string(),
                a,
                alpha,
                d,
                theta_offset,
                limits: (-deg(lim), deg(lim)),
            })
            .collect(),
        base: Isometry3::identity(),
        tool: Isometry3::identity(),
    }
}

/// The chain from foot A's latch frame to foot B's latch frame.
pub fn stationarm_chain() -> Chain {
    stationarm_dh().to_chain()
}

/// The same posture with the roles of the feet swapped: `mirrored(q)` (model order, foot A to
/// foot B) puts foot A, seen from foot B, where `q` puts foot B seen from foot A. The arm is
/// symmetric, so this is the order reversed with the two yaw joints negated.
pub fn mirrored(q: &[f64; 7]) -> [f64; 7] {
    let mut m = *q;
    m.reverse();
    m[1] = -m[1];
    m[5] = -m[5];
    m
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn mirrored_posture_seen_from_the_other_foot_is_the_same() {
        let a = stationarm_chain();
        let b = a.reversed();
        let q = [0.3, -0.2, 0.5, 1.1, 0.7, 0.4, -0.9];
        let mut m = mirrored(&q);
        m.reverse(); // chain order for foot B as base
        assert_relative_eq!(
            b.fk(&m).to_homogeneous(),
            a.fk(&q).to_homogeneous(),
            epsilon = 1e-12
        );
        assert_eq!(mirrored(&mirrored(&q)), q);
    }

    #[test]
    fn straight_span_is_62_cm_and_foot_b_faces_foot_a() {
        let tip = stationarm_chain().fk(&[0.0; 7]);
        assert_relative_eq!(
            tip.translation.vector,
            nalgebra::Vector3::new(0.0, 0.0, 0.62),
            epsilon = 1e-12
        );
        // Foot B's latch z axis points back into the arm (-z of foot A).
        let z = tip.rotation * nalgebra::Vector3::z();
        assert_relative_eq!(z, -nalgebra::Vector3::z(), epsilon = 1e-12);
    }
}

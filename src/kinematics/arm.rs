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

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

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

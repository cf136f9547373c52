//! A model element's pose in its body, from the compiled model's position and MuJoCo
//! quaternion (`[w, x, y, z]`).

use nalgebra::{Isometry3, Quaternion, Translation3, UnitQuaternion};

/// The pose of an element at `pos` turned by the MuJoCo quaternion `quat`, in its body.
pub fn body_local_pose(pos: &[f64; 3], quat: &[f64; 4]) -> Isometry3<f64> {
    let q = Quaternion::new(quat[0], quat[1], quat[2], quat[3]);
    Isometry3::from_parts(
        Translation3::new(pos[0], pos[1], pos[2]),
        UnitQuaternion::from_quaternion(q),
    )
}

//! Placing the arm in a data of the model, and poses read from MuJoCo's arrays: the root pose
//! and the joint values written into `qpos`, the arm placed with a latch site on a pose, poses
//! from a position and a rotation matrix. Free functions on any data of the model (the
//! simulation's, the probe's).

use mujoco_rs::prelude::*;
use nalgebra::{Isometry3, Matrix3, Quaternion, Rotation3, Translation3, UnitQuaternion};

use crate::model::{Arm, Foot, ModelJoints};

/// The pose of a position and a row-major rotation matrix (MuJoCo's `xpos`/`xmat`).
pub(crate) fn iso_from(pos: &[f64; 3], mat: &[f64; 9]) -> Isometry3<f64> {
    let m = Matrix3::from_row_slice(mat);
    let rot = UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(m));
    Isometry3::from_parts(Translation3::new(pos[0], pos[1], pos[2]), rot)
}

/// A rotation as MuJoCo's quaternion, `[w, x, y, z]`.
pub(crate) fn quat_wxyz(q: &UnitQuaternion<f64>) -> [f64; 4] {
    [q.w, q.i, q.j, q.k]
}

/// World pose of `body` (as of the last kinematics).
pub(crate) fn body_pose_of(data: &MjData<Box<MjModel>>, body: usize) -> Isometry3<f64> {
    let p = data.xpos()[body];
    let q = data.xquat()[body];
    Isometry3::from_parts(
        Translation3::new(p[0], p[1], p[2]),
        UnitQuaternion::from_quaternion(Quaternion::new(q[0], q[1], q[2], q[3])),
    )
}

/// Writes the root pose and the arm's joint values (model order, true angles) into `qpos`.
pub(crate) fn place(
    data: &mut MjData<Box<MjModel>>,
    arm: &Arm,
    root: &Isometry3<f64>,
    q: &ModelJoints,
) {
    let adr = arm.root_qpos();
    let quat = quat_wxyz(&root.rotation);
    let qpos = data.qpos_mut();
    qpos[adr..adr + 3].copy_from_slice(root.translation.vector.as_slice());
    qpos[adr + 3..adr + 7].copy_from_slice(&quat);
    for (j, v) in arm.joints().iter().zip(q) {
        qpos[j.qpos_adr] = *v;
    }
}

/// Places the arm kinematically with `base`'s latch site at `base_pose` (world), joints at `q`.
/// Updates the poses only (`mj_kinematics`: bodies, geoms, sites), what a distance query or a
/// weld needs; a step or `mj_forward` computes the rest.
pub(crate) fn place_on(
    data: &mut MjData<Box<MjModel>>,
    arm: &Arm,
    base: Foot,
    base_pose: &Isometry3<f64>,
    q: &ModelJoints,
) {
    place(data, arm, &Isometry3::identity(), q);
    data.kinematics();
    let site = arm.foot(base).site;
    let root_to_base = iso_from(&data.site_xpos()[site], &data.site_xmat()[site]);
    place(data, arm, &(base_pose * root_to_base.inverse()), q);
    data.kinematics();
}

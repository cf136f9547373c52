//! Poses read from a compiled model at its reference configuration (`qpos0`): each body's frame
//! is its parent's composed with `body_pos` / `body_quat`, so no simulation data is needed.

use mujoco_rs::prelude::*;
use nalgebra::{Isometry3, UnitQuaternion, Vector3};

use crate::model::body_local_pose;

/// The quaternion w x y z of `rotation`.
pub fn wxyz(rotation: &UnitQuaternion<f64>) -> [f64; 4] {
    let q = rotation.quaternion();
    [q.w, q.i, q.j, q.k]
}

/// Body `b`'s frame in the world at `qpos0`.
pub fn body_pose(model: &MjModel, b: usize) -> Isometry3<f64> {
    let parent = model.body_parentid();
    let mut pose = Isometry3::identity();
    let mut at = b;
    while at != 0 {
        pose = body_local_pose(&model.body_pos()[at], &model.body_quat()[at]) * pose;
        at = parent[at] as usize;
    }
    pose
}

/// Site `s`'s frame in its body's.
pub fn site_in_body(model: &MjModel, s: usize) -> Isometry3<f64> {
    body_local_pose(&model.site_pos()[s], &model.site_quat()[s])
}

/// The bodies from `from` down to `to`, both included, when `to` is below `from`.
pub fn path(model: &MjModel, from: usize, to: usize) -> Option<Vec<usize>> {
    let parent = model.body_parentid();
    let mut up = vec![to];
    let mut at = to;
    while at != from {
        if at == 0 {
            return None;
        }
        at = parent[at] as usize;
        up.push(at);
    }
    up.reverse();
    Some(up)
}

/// The anchors of the joints of `bodies` (in that order, each body's joints in model order),
/// world, at `qpos0`.
pub fn anchors(model: &MjModel, bodies: &[usize]) -> Vec<Vector3<f64>> {
    let jnt_body = model.jnt_bodyid();
    let mut out = Vec::new();
    for &b in bodies {
        for (j, &body) in jnt_body.iter().enumerate() {
            if body as usize == b {
                let p = Vector3::from(model.jnt_pos()[j]);
                out.push((body_pose(model, b) * nalgebra::Point3::from(p)).coords);
            }
        }
    }
    out
}

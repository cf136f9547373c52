//! The feet's cameras, found by the naming convention `foot_<f>_camera`: a fixed perspective
//! camera in the foot's own body that looks out of the foot's latch face, along the foot's
//! axis, toward the socket it approaches (MuJoCo cameras look along their −z, and a foot's
//! latch z points into the foot). A model has a camera on both feet or on neither; without
//! them a walk senses the sockets from the simulation's ground truth and says so.

use mujoco_rs::prelude::*;
use nalgebra::{Isometry3, Vector3};

use super::conventions::FeetNames;
use super::local_pose::body_local_pose;
use super::{Foot, ModelError};

/// Largest angle between a foot camera's viewing direction and the foot's axis, deg.
pub const MAX_CAMERA_TILT_DEG: f64 = 30.0;

/// A foot's camera as the model mounts it.
#[derive(Debug, Clone, PartialEq)]
pub struct FootCamera {
    /// Camera id.
    pub id: usize,
    /// Its name, `foot_<f>_camera`.
    pub name: String,
    /// The camera's pose relative to the foot's latch site (MuJoCo camera axes: it looks along
    /// its −z with its y up in the image).
    pub in_foot: Isometry3<f64>,
    /// Vertical field of view, deg.
    pub fovy_deg: f64,
}

/// Name of `foot`'s camera: `foot_<name>_camera`.
pub fn foot_camera_name(feet: &FeetNames, foot: Foot) -> String {
    format!("{}_camera", feet.body(foot))
}

/// The feet's cameras (foot A, foot B), both `None` when the model has neither. `feet` are the
/// feet's (body, latch site) ids.
pub fn foot_cameras(
    model: &MjModel,
    names: &FeetNames,
    feet: [(usize, usize); 2],
) -> Result<[Option<FootCamera>; 2], ModelError> {
    let found = Foot::BOTH.map(|f| {
        let name = foot_camera_name(names, f);
        model
            .name_to_id(MjtObjBase::mjOBJ_CAMERA, &name)
            .map(|id| (id, name))
    });
    match (&found[0], &found[1]) {
        (None, None) => return Ok([None, None]),
        (Some(_), None) | (None, Some(_)) => {
            let missing =
                foot_camera_name(names, if found[0].is_none() { Foot::A } else { Foot::B });
            return Err(ModelError::BadSensor {
                element: missing,
                reason: "one foot has a camera and the other none; give both feet one, or neither"
                    .into(),
            });
        }
        _ => {}
    }
    let [a, b] = found;
    let (a, b) = (a.expect("checked"), b.expect("checked"));
    Ok([
        Some(camera(model, a, feet[0])?),
        Some(camera(model, b, feet[1])?),
    ])
}

fn camera(
    model: &MjModel,
    (id, name): (usize, String),
    (body, site): (usize, usize),
) -> Result<FootCamera, ModelError> {
    let bad = |reason: String| ModelError::BadSensor {
        element: name.clone(),
        reason,
    };
    if model.cam_bodyid()[id] as usize != body {
        return Err(bad("is not in the foot's body; mount it there".into()));
    }
    if model.cam_mode()[id] != MjtCamLight::mjCAMLIGHT_FIXED
        || model.cam_projection()[id] != MjtProjection::mjPROJ_PERSPECTIVE
    {
        return Err(bad(
            "must be a fixed perspective camera (mode=\"fixed\")".into()
        ));
    }
    if model.cam_sensorsize()[id].iter().any(|s| *s != 0.0) {
        return Err(bad(
            "sets sensorsize; the foot camera's intrinsics come from its fovy".into(),
        ));
    }
    let cam = body_local_pose(&model.cam_pos()[id], &model.cam_quat()[id]);
    let latch = body_local_pose(&model.site_pos()[site], &model.site_quat()[site]);
    let in_foot = latch.inverse() * cam;
    // The camera looks along its −z; toward the socket is the latch's −z.
    let tilt = (in_foot.rotation * Vector3::z())
        .angle(&Vector3::z())
        .to_degrees();
    if tilt > MAX_CAMERA_TILT_DEG {
        return Err(bad(format!(
            "looks {tilt:.1} deg off the foot's axis (at most {MAX_CAMERA_TILT_DEG} deg): it \
             must look out of the latch face, along the foot's −z"
        )));
    }
    Ok(FootCamera {
        id,
        name,
        in_foot,
        fovy_deg: model.cam_fovy()[id],
    })
}

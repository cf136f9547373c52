//! Cameras: the model's own (fixed or tracking), and virtual ones computed from the walk —
//! `follow` keeps the midpoint of the two feet in view, `route` frames every socket of the
//! route with the arm standing on it, and `auto` (the default) takes the model's `overview`
//! camera when it sees the whole route and `route` otherwise.

use mujoco_rs::prelude::*;
use nalgebra::{Matrix3, Vector3};
use serde::{Deserialize, Serialize};

use super::RenderError;

/// The virtual camera that follows the feet's midpoint.
pub const FOLLOW_CAMERA: &str = "follow";
/// The virtual camera that frames the whole route.
pub const ROUTE_CAMERA: &str = "route";
/// Picks `overview` when it covers the route, else `route`.
pub const AUTO_CAMERA: &str = "auto";
/// The fixed camera `auto` prefers.
pub const PREFERRED_CAMERA: &str = "overview";

/// A camera, resolved against a model and a walk.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub enum CameraChoice {
    /// A camera of the model.
    Fixed {
        /// Camera id.
        id: usize,
        /// Its name.
        name: String,
    },
    /// A free camera looking at the feet's midpoint.
    Follow {
        /// Latch sites of the two feet.
        feet_sites: [usize; 2],
        /// Distance from the look-at point, m.
        distance: f64,
    },
    /// A free camera framing the route.
    Route {
        /// Look-at point, world, m.
        lookat: [f64; 3],
        /// Distance, m.
        distance: f64,
    },
}

impl CameraChoice {
    /// The name reports use.
    pub fn name(&self) -> &str {
        match self {
            CameraChoice::Fixed { name, .. } => name,
            CameraChoice::Follow { .. } => FOLLOW_CAMERA,
            CameraChoice::Route { .. } => ROUTE_CAMERA,
        }
    }
}

/// What the walk tells the camera: points that must be in view (world, m) and the feet.
#[derive(Debug, Clone, PartialEq)]
pub struct Framing {
    /// Points to keep in view: the route's sockets and where the arm reaches above them.
    pub points: Vec<Vector3<f64>>,
    /// Latch sites of the two feet.
    pub feet_sites: [usize; 2],
    /// The arm's span, m (sets the follow camera's distance).
    pub span: f64,
    /// Frame width / height.
    pub aspect: f64,
}

/// The model's camera names.
pub fn camera_names(model: &MjModel) -> Vec<String> {
    (0..model.ffi().ncam as usize)
        .filter_map(|i| {
            model
                .id_to_name(MjtObjBase::mjOBJ_CAMERA, i)
                .map(str::to_string)
        })
        .collect()
}

/// Refuses a camera name that is neither the model's nor a virtual camera, naming those
/// there are: checked before a walk opens its folder.
pub fn check_camera_name(name: &str, model: &MjModel) -> Result<(), RenderError> {
    let known = camera_names(model).iter().any(|n| n == name)
        || [FOLLOW_CAMERA, ROUTE_CAMERA, AUTO_CAMERA].contains(&name);
    if known {
        return Ok(());
    }
    Err(unknown_camera(name, model))
}

fn unknown_camera(name: &str, model: &MjModel) -> RenderError {
    RenderError::UnknownCamera {
        name: name.to_string(),
        known: [
            camera_names(model).join(", "),
            format!("{FOLLOW_CAMERA}, {ROUTE_CAMERA}, {AUTO_CAMERA}"),
        ]
        .iter()
        .filter(|s| !s.is_empty())
        .cloned()
        .collect::<Vec<_>>()
        .join(", "),
    }
}

/// Resolves a camera name (a model camera, `follow`, `route` or `auto`).
pub fn resolve_camera(
    name: &str,
    model: &MjModel,
    framing: &Framing,
) -> Result<CameraChoice, RenderError> {
    let names = camera_names(model);
    if let Some(id) = names.iter().position(|n| n == name) {
        return Ok(CameraChoice::Fixed {
            id,
            name: name.to_string(),
        });
    }
    match name {
        FOLLOW_CAMERA => Ok(CameraChoice::Follow {
            feet_sites: framing.feet_sites,
            distance: 1.6 * framing.span.max(0.1),
        }),
        ROUTE_CAMERA => Ok(route_camera(model, framing)),
        AUTO_CAMERA => {
            let preferred = names.iter().position(|n| n == PREFERRED_CAMERA);
            Ok(match preferred {
                Some(id) if fixed_sees(model, id, &framing.points, framing.aspect) => {
                    CameraChoice::Fixed {
                        id,
                        name: PREFERRED_CAMERA.into(),
                    }
                }
                _ => route_camera(model, framing),
            })
        }
        _ => Err(unknown_camera(name, model)),
    }
}

/// Whether fixed camera `id` sees every point within the middle 95 % of a frame of this
/// aspect ratio (MuJoCo's `fovy` is vertical).
fn fixed_sees(model: &MjModel, id: usize, points: &[Vector3<f64>], aspect: f64) -> bool {
    let mut data = MjData::new(model);
    data.forward();
    let pos = Vector3::from(data.cam_xpos()[id]);
    let rot = Matrix3::from_row_slice(&data.cam_xmat()[id]);
    let half = (model.cam_fovy()[id].to_radians() / 2.0).tan();
    let worst = points
        .iter()
        .map(|p| {
            let v = rot.transpose() * (p - pos); // camera coordinates: x right, y up, looking along -z
            let depth = -v.z;
            if depth <= 0.0 {
                f64::INFINITY
            } else {
                (v.x / (depth * half * aspect))
                    .abs()
                    .max((v.y / (depth * half)).abs())
            }
        })
        .fold(0.0, f64::max);
    worst <= 0.95
}

/// A free camera at the model's default azimuth and elevation whose view holds the bounding
/// sphere of the points.
fn route_camera(model: &MjModel, framing: &Framing) -> CameraChoice {
    let pts = &framing.points;
    let (mut lo, mut hi) = (
        Vector3::repeat(f64::INFINITY),
        Vector3::repeat(f64::NEG_INFINITY),
    );
    for p in pts {
        lo = lo.inf(p);
        hi = hi.sup(p);
    }
    let center = if pts.is_empty() {
        Vector3::zeros()
    } else {
        (lo + hi) / 2.0
    };
    let radius = pts.iter().map(|p| (p - center).norm()).fold(0.1, f64::max);
    let fovy = f64::from(model.vis().global.fovy).to_radians();
    // The narrower of the two fields of view sets the distance.
    let half = (fovy / 2.0)
        .tan()
        .min((fovy / 2.0).tan() * framing.aspect)
        .atan();
    CameraChoice::Route {
        lookat: center.into(),
        distance: 1.15 * radius / half.sin(),
    }
}

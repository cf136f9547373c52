//! The arm's side: its spec (URDF or MJCF; fixed links are kept, not fused, so both feet stay
//! bodies), its feet and hinges read from it compiled, and the changes that make it follow the
//! conventions before it is attached: the feet renamed `foot_a` / `foot_b`, a free joint at foot
//! A, the latch sites, the arm's geoms in the arm's collision class, and the arm's own servos and
//! keyframes removed (composing gives its own).

use std::path::Path;

use mujoco_rs::prelude::*;
use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion, Vector3};

use super::kinematics::{anchors, body_pose, path, wxyz};
use super::ComposeError;
use crate::model::{FeetNames, Foot};

/// Points this close to a latch site (m) say nothing about its axis (the load check's rule).
const NEAR: f64 = 1e-3;
/// The arm's geoms collide with the station's (contype 1, conaffinity 2), not with each other.
const ARM_CONTYPE: i32 = 2;
/// See [`ARM_CONTYPE`].
const ARM_CONAFFINITY: i32 = 1;

/// One hinge of the arm.
#[derive(Debug, Clone, PartialEq)]
pub struct Hinge {
    /// Its name.
    pub name: String,
    /// Its range, rad.
    pub range: [f64; 2],
}

/// What composing needs to know of the arm.
#[derive(Debug, Clone)]
pub struct ArmInfo {
    /// The feet's links as the arm names them, foot A first.
    pub links: [String; 2],
    /// The hinges, model order.
    pub hinges: Vec<Hinge>,
    /// Each foot's latch site in its body's frame.
    pub latch_in_foot: [Isometry3<f64>; 2],
    /// Whether foot A already has a free joint.
    pub has_free_joint: bool,
}

/// The arm read.
pub struct ArmPart {
    /// Its spec.
    pub spec: MjSpec,
    /// What composing needs.
    pub info: ArmInfo,
}

/// Reads the arm at `path` with feet `feet` (foot A, foot B), their latch sites at `offset`
/// (m, in each link's frame).
pub fn read(
    path: &Path,
    feet: &[String; 2],
    offset: &[[f64; 3]; 2],
) -> Result<ArmPart, ComposeError> {
    let (spec, model) = super::read_part(path, |spec| {
        spec.compiler_mut().set_fusestatic(false);
    })?;
    let [a, b] = feet_ids(&model, feet)?;
    let down = path_or_err(&model, a, b, feet)?;
    if model.body_parentid()[a] != 0 {
        return Err(ComposeError::Feet {
            message: format!(
                "`{}` is not the arm's root link (its parent is `{}`)",
                feet[0],
                body_name(&model, model.body_parentid()[a] as usize)
            ),
        });
    }
    let mut up = down.clone();
    up.reverse();
    let from_a: Vec<Vector3<f64>> = anchors(&model, &down[1..])
        .into_iter()
        .chain([body_pose(&model, b).translation.vector])
        .collect();
    let from_b: Vec<Vector3<f64>> = anchors(&model, &up[..up.len() - 1])
        .into_iter()
        .chain([body_pose(&model, a).translation.vector])
        .collect();
    let info = ArmInfo {
        links: feet.clone(),
        hinges: hinges(&model)?,
        latch_in_foot: [
            latch_site(&model, a, offset[0], &from_a),
            latch_site(&model, b, offset[1], &from_b),
        ],
        has_free_joint: (0..model.jnt_type().len()).any(|j| {
            model.jnt_type()[j] == MjtJoint::mjJNT_FREE && model.jnt_bodyid()[j] as usize == a
        }),
    };
    Ok(ArmPart { spec, info })
}

fn path_or_err(
    model: &MjModel,
    a: usize,
    b: usize,
    feet: &[String; 2],
) -> Result<Vec<usize>, ComposeError> {
    path(model, a, b).ok_or_else(|| ComposeError::Feet {
        message: format!("`{}` is not below `{}`", feet[1], feet[0]),
    })
}

/// Foot `body`'s latch site at `offset`: the link's orientation, or turned half a turn about x
/// when the first of `along` (world points along the arm from this foot) farther than
/// [`NEAR`] lies on the link's −z side.
fn latch_site(
    model: &MjModel,
    body: usize,
    offset: [f64; 3],
    along: &[Vector3<f64>],
) -> Isometry3<f64> {
    let frame = body_pose(model, body);
    let at = Translation3::new(offset[0], offset[1], offset[2]);
    let local = |p: &Vector3<f64>| frame.inverse() * Point3::from(*p) - Point3::from(at.vector);
    let first = along.iter().map(local).find(|v| v.norm() > NEAR);
    let flip = first.is_some_and(|v| v.z < 0.0);
    let rotation = if flip {
        UnitQuaternion::from_axis_angle(&Vector3::x_axis(), std::f64::consts::PI)
    } else {
        UnitQuaternion::identity()
    };
    Isometry3::from_parts(at, rotation)
}

fn body_name(model: &MjModel, b: usize) -> String {
    crate::model::element_name(model, MjtObjBase::mjOBJ_BODY, b, "body")
}

/// The bodies of links `feet`.
fn feet_ids(model: &MjModel, feet: &[String; 2]) -> Result<[usize; 2], ComposeError> {
    let id = |name: &str| {
        model
            .name_to_id(MjtObjBase::mjOBJ_BODY, name)
            .filter(|&b| b != 0)
            .ok_or_else(|| ComposeError::UnknownLink {
                name: name.to_string(),
                known: (1..model.body_parentid().len())
                    .map(|b| body_name(model, b))
                    .collect::<Vec<_>>()
                    .join(", "),
            })
    };
    Ok([id(&feet[0])?, id(&feet[1])?])
}

/// Every hinge of the arm with its range; one without limits is refused.
fn hinges(model: &MjModel) -> Result<Vec<Hinge>, ComposeError> {
    let mut out = Vec::new();
    for j in 0..model.jnt_type().len() {
        if model.jnt_type()[j] != MjtJoint::mjJNT_HINGE {
            continue;
        }
        let name = crate::model::element_name(model, MjtObjBase::mjOBJ_JOINT, j, "joint");
        if !model.jnt_limited()[j] {
            return Err(ComposeError::Unlimited { joint: name });
        }
        out.push(Hinge {
            name,
            range: model.jnt_range()[j],
        });
    }
    Ok(out)
}

/// Makes the arm's spec follow the conventions: feet renamed, the free joint, the latch sites,
/// `armature` on each hinge without one.
pub fn prepare(spec: &mut MjSpec, info: &ArmInfo, armature: f64) -> Result<(), ComposeError> {
    let names = FeetNames::default();
    remove_servos_and_keys(spec)?;
    for foot in Foot::BOTH {
        let link = &info.links[foot.index()];
        let body = spec
            .body_mut(link)
            .ok_or_else(|| ComposeError::UnknownLink {
                name: link.clone(),
                known: String::new(),
            })?;
        let new_name = names.body(foot);
        if body.name() != new_name {
            body.set_name(&new_name)
                .map_err(|e| spec_error("rename a foot", e))?;
        }
        if foot == Foot::A && !info.has_free_joint {
            body.add_free_joint().with_name("root");
        }
        let site = &info.latch_in_foot[foot.index()];
        let s = body.add_site().with_name(&names.site(foot));
        *s.pos_mut() = site.translation.vector.into();
        *s.quat_mut() = wxyz(&site.rotation);
        s.set_group(3);
    }
    name_geoms(spec);
    for j in spec.joint_iter_mut() {
        if j.type_() == MjtJoint::mjJNT_HINGE && j.armature() == 0.0 {
            j.set_armature(armature);
        }
    }
    for g in spec.geom_iter_mut() {
        if g.contype() != 0 || g.conaffinity() != 0 {
            g.set_contype(ARM_CONTYPE);
            g.set_conaffinity(ARM_CONAFFINITY);
        }
    }
    Ok(())
}

/// Names each unnamed geom after its body (`<body>_geom<k>`, `k` counting the body's geoms),
/// so messages about the arm (a clearance, a contact) name a part a user can find; URDF geoms
/// have no names.
fn name_geoms(spec: &mut MjSpec) {
    let bodies: Vec<String> = spec.body_iter().map(|b| b.name().to_string()).collect();
    for body in bodies.iter().filter(|b| !b.is_empty()) {
        let Some(b) = spec.body_mut(body) else {
            continue;
        };
        for (k, g) in b.geom_iter_mut(false).enumerate() {
            if g.name().is_empty() {
                let _ = g.set_name(&format!("{body}_geom{k}"));
            }
        }
    }
}

fn spec_error(what: &str, e: MjEditError) -> ComposeError {
    ComposeError::Spec {
        what: what.into(),
        message: e.to_string(),
    }
}

/// Deletes the arm's own actuators and keyframes (a keyframe would not fit the free joint).
fn remove_servos_and_keys(spec: &mut MjSpec) -> Result<(), ComposeError> {
    while let Some(a) = spec.actuator_iter_mut().next() {
        // SAFETY: the element is deleted once, through a handle taken just before and not used
        // after; no other handle of the spec is alive meanwhile.
        unsafe { a.delete() }.map_err(|e| spec_error("remove the arm's servos", e))?;
    }
    while let Some(k) = spec.key_iter_mut().next() {
        // SAFETY: as above.
        unsafe { k.delete() }.map_err(|e| spec_error("remove the arm's keyframes", e))?;
    }
    Ok(())
}

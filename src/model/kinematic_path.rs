//! The arm's kinematic chain read from MuJoCo's compiled model: the hinge joints on the body
//! path from foot A's latch site to foot B's, their axes and anchors, and the fixed transforms
//! between them (`body_pos`/`body_quat`, `jnt_pos`/`jnt_axis`, `site_pos`/`site_quat`).
//!
//! MuJoCo places body `b` as `parent · T(body_pos, body_quat)` and then applies its joints in
//! order, a hinge `j` as `T(jnt_pos) · R(jnt_axis, q − qpos0) · T(−jnt_pos)` (mj_kinematics in
//! engine_core_smooth.c). Walking from foot A up to the lowest common ancestor of the two feet
//! inverts those transforms (the axis negated, joints in reverse order); walking down to foot B
//! applies them. The result is a [`Chain`] from foot A's latch site to foot B's whose joint
//! values are MuJoCo's qpos of the same joints, so `chain.fk(q)` equals MuJoCo's relative pose
//! of the two sites (a test checks it to 1e-9 for every shipped model).

use mujoco_rs::prelude::*;
use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
use stationarm_kinematics::{Chain, Joint};

use super::local_pose::body_local_pose;
use super::ModelError;

/// The arm as the model's tree holds it.
#[derive(Debug, Clone)]
pub struct KinematicPath {
    /// Foot A's latch site to foot B's; joint values are MuJoCo's qpos.
    pub chain: Chain,
    /// MuJoCo joint ids, in chain order (foot A to foot B).
    pub joints: Vec<usize>,
    /// The arm's root body (a child of the world, floating on a free joint).
    pub root_body: usize,
    /// qpos address of the root's free joint.
    pub root_qpos: usize,
    /// qvel address of the root's free joint.
    pub root_dof: usize,
    /// Whether each body belongs to the arm (the root's subtree).
    pub arm_body: Vec<bool>,
}

/// Name of an element, or `<kind><id>` when it has none.
pub(crate) fn element_name(model: &MjModel, kind: MjtObjBase, id: usize, label: &str) -> String {
    model
        .id_to_name(kind, id)
        .map_or_else(|| format!("{label}{id}"), str::to_string)
}

/// Bodies from `body` up to the world (body 0), both included.
fn ancestors(model: &MjModel, mut body: usize) -> Vec<usize> {
    let parents = model.body_parentid();
    let mut out = vec![body];
    while body != 0 {
        body = parents[body] as usize;
        out.push(body);
    }
    out
}

/// Joint ids of `body`, in the order MuJoCo applies them.
fn body_joints(model: &MjModel, body: usize) -> std::ops::Range<usize> {
    let adr = model.body_jntadr()[body];
    let num = model.body_jntnum()[body] as usize;
    if adr < 0 {
        0..0
    } else {
        adr as usize..adr as usize + num
    }
}

/// Accumulates fixed transforms and joints into a [`Chain`].
struct ChainBuilder {
    acc: Isometry3<f64>,
    base: Option<Isometry3<f64>>,
    joints: Vec<Joint>,
}

impl ChainBuilder {
    fn fixed(&mut self, t: Isometry3<f64>) {
        self.acc *= t;
    }

    /// Appends `pre · R(axis, q) · post`.
    fn joint(
        &mut self,
        name: String,
        axis: Vector3<f64>,
        limits: (f64, f64),
        pre: Isometry3<f64>,
        post: Isometry3<f64>,
    ) {
        let before = self.acc * pre;
        match self.joints.last_mut() {
            Some(last) => last.then = before,
            None => self.base = Some(before),
        }
        self.joints
            .push(Joint::revolute(name, axis, limits, Isometry3::identity()));
        self.acc = post;
    }

    fn finish(mut self, tip: Isometry3<f64>) -> Result<Chain, ModelError> {
        self.acc *= tip;
        match self.joints.last_mut() {
            Some(last) => last.then = self.acc,
            None => self.base = Some(self.acc),
        }
        Ok(Chain::new(self.base.unwrap_or(self.acc), self.joints)?)
    }
}

/// One hinge crossed on the path: `forward` when walking from parent to child.
fn cross_joint(
    model: &MjModel,
    builder: &mut ChainBuilder,
    j: usize,
    forward: bool,
) -> Result<(), ModelError> {
    let name = element_name(model, MjtObjBase::mjOBJ_JOINT, j, "joint");
    let kind = match model.jnt_type()[j] {
        MjtJoint::mjJNT_HINGE => None,
        MjtJoint::mjJNT_SLIDE => Some("slide"),
        MjtJoint::mjJNT_BALL => Some("ball"),
        _ => Some("free"),
    };
    if let Some(kind) = kind {
        return Err(ModelError::NotAHinge { joint: name, kind });
    }
    let anchor = Vector3::from(model.jnt_pos()[j]);
    let axis = Vector3::from(model.jnt_axis()[j]);
    let reference = model.qpos0()[model.jnt_qposadr()[j] as usize];
    let limits = if model.jnt_limited()[j] {
        let r = model.jnt_range()[j];
        (r[0], r[1])
    } else {
        (f64::NEG_INFINITY, f64::INFINITY)
    };
    let to = Isometry3::translation(anchor.x, anchor.y, anchor.z);
    let back = Isometry3::translation(-anchor.x, -anchor.y, -anchor.z);
    let turn = |a: Vector3<f64>, angle: f64| {
        Isometry3::from_parts(
            Translation3::identity(),
            UnitQuaternion::from_scaled_axis(a.normalize() * angle),
        )
    };
    if forward {
        // T(p) R(a, q - ref) T(-p) = [T(p) R(a, -ref)] R(a, q) [T(-p)]
        builder.joint(name, axis, limits, to * turn(axis, -reference), back);
    } else {
        // T(p) R(-a, q - ref) T(-p) = [T(p)] R(-a, q) [R(a, ref) T(-p)]
        builder.joint(name, -axis, limits, to, turn(axis, reference) * back);
    }
    Ok(())
}

/// Reads the path between two latch sites (foot A's, foot B's) from a compiled model.
pub fn derive_path(
    model: &MjModel,
    site_a: usize,
    site_b: usize,
) -> Result<KinematicPath, ModelError> {
    let site_body = model.site_bodyid();
    let (body_a, body_b) = (site_body[site_a] as usize, site_body[site_b] as usize);
    let up_a = ancestors(model, body_a);
    let up_b = ancestors(model, body_b);
    let lca = up_b.iter().copied().find(|b| up_a.contains(b)).unwrap_or(0);
    if lca == 0 {
        return Err(ModelError::FeetNotConnected {
            a: element_name(model, MjtObjBase::mjOBJ_BODY, body_a, "body"),
            b: element_name(model, MjtObjBase::mjOBJ_BODY, body_b, "body"),
        });
    }
    let site = |s: usize| body_local_pose(&model.site_pos()[s], &model.site_quat()[s]);
    let body = |b: usize| body_local_pose(&model.body_pos()[b], &model.body_quat()[b]);
    let mut builder = ChainBuilder {
        acc: site(site_a).inverse(),
        base: None,
        joints: Vec::new(),
    };
    let mut path_joints = Vec::new();
    for &u in up_a.iter().take_while(|&&b| b != lca) {
        for j in body_joints(model, u).rev() {
            cross_joint(model, &mut builder, j, false)?;
            path_joints.push(j);
        }
        builder.fixed(body(u).inverse());
    }
    let down: Vec<usize> = up_b.iter().copied().take_while(|&b| b != lca).collect();
    for &d in down.iter().rev() {
        builder.fixed(body(d));
        for j in body_joints(model, d) {
            cross_joint(model, &mut builder, j, true)?;
            path_joints.push(j);
        }
    }
    let chain = builder.finish(site(site_b))?;
    let (root_body, (root_qpos, root_dof), arm_body) = check_tree(model, lca, &path_joints)?;
    Ok(KinematicPath {
        chain,
        joints: path_joints,
        root_body,
        root_qpos,
        root_dof,
        arm_body,
    })
}

/// Checks the arm's tree around the path: its root floats on a free joint, every other joint of
/// the tree is on the path, and no equality constraint joins two arm bodies. Returns the root,
/// its free joint's qpos and qvel addresses and the arm-body mask.
#[allow(clippy::type_complexity)]
fn check_tree(
    model: &MjModel,
    lca: usize,
    path: &[usize],
) -> Result<(usize, (usize, usize), Vec<bool>), ModelError> {
    let root = model.body_rootid()[lca] as usize;
    let parents = model.body_parentid();
    let nbody = model.ffi().nbody as usize;
    let mut arm_body = vec![false; nbody];
    for b in 1..nbody {
        arm_body[b] = b == root || arm_body[parents[b] as usize];
    }
    let root_joints = body_joints(model, root);
    let free = root_joints
        .clone()
        .find(|&j| model.jnt_type()[j] == MjtJoint::mjJNT_FREE);
    let Some(free) = free else {
        return Err(ModelError::NotFloating {
            body: element_name(model, MjtObjBase::mjOBJ_BODY, root, "body"),
        });
    };
    for j in 0..model.ffi().njnt as usize {
        let in_arm = arm_body[model.jnt_bodyid()[j] as usize];
        if in_arm && j != free && !path.contains(&j) {
            return Err(ModelError::Branch {
                joint: element_name(model, MjtObjBase::mjOBJ_JOINT, j, "joint"),
            });
        }
    }
    check_loops(model, &arm_body)?;
    Ok((
        root,
        (
            model.jnt_qposadr()[free] as usize,
            model.jnt_dofadr()[free] as usize,
        ),
        arm_body,
    ))
}

/// No equality constraint may join two parts of the arm (a closed loop).
fn check_loops(model: &MjModel, arm_body: &[bool]) -> Result<(), ModelError> {
    let (obj1, obj2, kinds) = (model.eq_obj1id(), model.eq_obj2id(), model.eq_objtype());
    for e in 0..model.ffi().neq as usize {
        let body_of = |id: i32| -> Option<usize> {
            match kinds[e] {
                MjtObjBase::mjOBJ_BODY => usize::try_from(id).ok(),
                MjtObjBase::mjOBJ_SITE => usize::try_from(id)
                    .ok()
                    .map(|s| model.site_bodyid()[s] as usize),
                _ => None,
            }
        };
        let joint_in_arm =
            |id: i32| usize::try_from(id).is_ok_and(|j| arm_body[model.jnt_bodyid()[j] as usize]);
        let closes = match model.eq_type()[e] {
            MjtEq::mjEQ_CONNECT | MjtEq::mjEQ_WELD => match (body_of(obj1[e]), body_of(obj2[e])) {
                (Some(a), Some(b)) => arm_body[a] && arm_body[b],
                _ => false,
            },
            MjtEq::mjEQ_JOINT => joint_in_arm(obj1[e]) || joint_in_arm(obj2[e]),
            _ => false,
        };
        if closes {
            return Err(ModelError::ClosedLoop {
                name: element_name(model, MjtObjBase::mjOBJ_EQUALITY, e, "equality"),
            });
        }
    }
    Ok(())
}

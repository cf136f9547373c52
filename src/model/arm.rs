//! The arm as the model defines it: its chain from either foot, its joints and their servos,
//! its feet, its home posture for either foot as base. Built once at load from MuJoCo's
//! compiled model ([`super::kinematic_path`]), never from names or numbers written in code.

use std::path::PathBuf;

use mujoco_rs::prelude::*;
use stationarm_kinematics::{Chain, IkSolver};

use super::actuators::{servos, Servo};
use super::conventions::FeetNames;
use super::kinematic_path::{self, element_name};
use super::sockets::id;
use super::{dh_check, home_range, latch_site, mirror, servo_reach, Foot, ModelError, ModelJoints};

/// What the harness asks of the arm's inverse kinematics.
#[derive(
    Debug,
    Clone,
    Copy,
    PartialEq,
    Eq,
    Default,
    serde::Serialize,
    serde::Deserialize,
    clap::ValueEnum,
)]
#[serde(rename_all = "lowercase")]
pub enum ArmTask {
    /// The full 6-D pose of the swing foot (needs at least 6 joints).
    #[default]
    Pose,
    /// The swing foot's position only (any number of joints; orientation is not controlled).
    Position,
    /// The swing foot's position and its latch axis along the socket's, free to turn about it
    /// (five joints are enough: a 5-joint tool).
    #[serde(rename = "position_axis")]
    #[value(name = "position_axis")]
    PositionAxis,
}

impl ArmTask {
    /// The IK task it asks for.
    pub fn ik_task(self) -> stationarm_kinematics::Task {
        match self {
            ArmTask::Pose => stationarm_kinematics::Task::Pose,
            ArmTask::Position => stationarm_kinematics::Task::Position,
            ArmTask::PositionAxis => stationarm_kinematics::Task::position_and_z_axis(),
        }
    }
}

/// What a scenario's `[arm]` section says about the arm.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct ArmSpec {
    /// The feet's names in model elements.
    pub feet: FeetNames,
    /// A D-H table to check the model's arm against (`None`: no check).
    pub dh: Option<PathBuf>,
    /// Full pose or position-only targets.
    pub task: ArmTask,
}

/// One joint of the arm.
#[derive(Debug, Clone, PartialEq)]
pub struct ArmJoint {
    /// Name in the model.
    pub name: String,
    /// MuJoCo joint id.
    pub id: usize,
    /// Address in `qpos`.
    pub qpos_adr: usize,
    /// Address in `qvel`.
    pub dof_adr: usize,
    /// Its position servo.
    pub servo: Servo,
}

/// Ids of a foot.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct FootIds {
    /// Body id.
    pub body: usize,
    /// Latch site id.
    pub site: usize,
}

/// The arm read from a model.
#[derive(Debug, Clone)]
pub struct Arm {
    names: FeetNames,
    chains: [Chain; 2],
    joints: Vec<ArmJoint>,
    feet: [FootIds; 2],
    root_qpos: usize,
    root_dof: usize,
    arm_body: Vec<bool>,
    home: [ModelJoints; 2],
    task: ArmTask,
}

impl Arm {
    /// Reads the arm from a compiled model, following `spec`; `home_key` is the `home`
    /// keyframe. Checks a D-H table if the spec names one.
    pub fn from_model(model: &MjModel, spec: &ArmSpec, home_key: usize) -> Result<Arm, ModelError> {
        let foot = |f: Foot| -> Result<FootIds, ModelError> {
            Ok(FootIds {
                body: id(model, "body", MjtObjBase::mjOBJ_BODY, &spec.feet.body(f))?,
                site: id(model, "site", MjtObjBase::mjOBJ_SITE, &spec.feet.site(f))?,
            })
        };
        let feet = [foot(Foot::A)?, foot(Foot::B)?];
        let path = kinematic_path::derive_path(model, feet[0].site, feet[1].site)?;
        if spec.task == ArmTask::Pose && path.chain.dof() < 6 {
            return Err(ModelError::TooFewJoints {
                joints: path.chain.dof(),
            });
        }
        let joints = arm_joints(model, &path.joints)?;
        servo_reach::check(model, &joints)?;
        if let Some(dh) = &spec.dh {
            dh_check::check(&dh_check::read_table(dh)?, dh, &path.chain)?;
        }
        let chain_a = path.chain;
        let nq = model.ffi().nq as usize;
        let key = &model.key_qpos()[home_key * nq..(home_key + 1) * nq];
        let home_a: ModelJoints = joints.iter().map(|j| key[j.qpos_adr]).collect();
        let home_a_chain = home_a.to_chain(Foot::A);
        home_range::check(&chain_a, &home_a_chain)?;
        latch_site::check(&chain_a, &home_a_chain, &spec.feet)?;
        let chain_b = chain_a.reversed();
        let solver = IkSolver::new(stationarm_kinematics::IkOptions {
            task: spec.task.ik_task(),
            ..Default::default()
        });
        let home_b = mirror::home_for_b(&chain_a, &chain_b, &home_a_chain, &solver)?;
        Ok(Arm {
            names: spec.feet.clone(),
            chains: [chain_a, chain_b],
            joints,
            feet,
            root_qpos: path.root_qpos,
            root_dof: path.root_dof,
            arm_body: path.arm_body,
            home: [home_a, home_b],
            task: spec.task,
        })
    }

    /// Number of joints.
    pub fn dof(&self) -> usize {
        self.joints.len()
    }

    /// The chain from `base`'s latch site to the other foot's (joint values in chain order:
    /// model order for foot A, reversed for foot B).
    pub fn chain(&self, base: Foot) -> &Chain {
        &self.chains[base.index()]
    }

    /// The joints, model order (foot A to foot B).
    pub fn joints(&self) -> &[ArmJoint] {
        &self.joints
    }

    /// Joint names, model order.
    pub fn joint_names(&self) -> Vec<String> {
        self.joints.iter().map(|j| j.name.clone()).collect()
    }

    /// Ids of a foot.
    pub fn foot(&self, foot: Foot) -> FootIds {
        self.feet[foot.index()]
    }

    /// The feet's names.
    pub fn feet_names(&self) -> &FeetNames {
        &self.names
    }

    /// qpos address of the root's free joint.
    pub fn root_qpos(&self) -> usize {
        self.root_qpos
    }

    /// The arm's velocity addresses: the root's six, then each joint's.
    pub fn dofs(&self) -> impl Iterator<Item = usize> + '_ {
        (self.root_dof..self.root_dof + 6).chain(self.joints.iter().map(|j| j.dof_adr))
    }

    /// Whether body `b` belongs to the arm.
    pub fn is_arm_body(&self, b: usize) -> bool {
        self.arm_body.get(b).copied().unwrap_or(false)
    }

    /// The arm-body mask, one entry per model body.
    pub fn arm_bodies(&self) -> &[bool] {
        &self.arm_body
    }

    /// The home posture with `base` latched, model order, rad.
    pub fn home(&self, base: Foot) -> &ModelJoints {
        &self.home[base.index()]
    }

    /// Full-pose or position-only targets.
    pub fn task(&self) -> ArmTask {
        self.task
    }
}

fn arm_joints(model: &MjModel, ids: &[usize]) -> Result<Vec<ArmJoint>, ModelError> {
    let servos = servos(model, ids)?;
    Ok(ids
        .iter()
        .zip(servos)
        .map(|(&j, servo)| ArmJoint {
            name: element_name(model, MjtObjBase::mjOBJ_JOINT, j, "joint"),
            id: j,
            qpos_adr: model.jnt_qposadr()[j] as usize,
            dof_adr: model.jnt_dofadr()[j] as usize,
            servo,
        })
        .collect())
}

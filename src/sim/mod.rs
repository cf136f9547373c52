//! The MuJoCo side: loads the model, owns `MjData`, steps it, switches the latches (welds) and
//! measures poses. Nothing else in the crate touches `MjData` (the renderer borrows it for
//! drawing only).
//!
//! Architecture invariant: only this module writes `eq_active` / `eq_data`, and it releases a
//! foot only while the other foot is latched ([`Sim::release`]).

use std::path::{Path, PathBuf};

use mujoco_rs::prelude::*;
use nalgebra::{Isometry3, Matrix3, Quaternion, Rotation3, Translation3, UnitQuaternion, Vector3};

use crate::kinematics::{mirrored, JOINT_NAMES};

mod clearance;

pub use clearance::Clearance;
use clearance::GeomPairs;

/// One end of the arm.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Foot {
    /// The foot at the root of the model's tree (`foot_a`).
    A,
    /// The other foot (`foot_b`).
    B,
}

impl Foot {
    /// The other foot.
    pub fn other(self) -> Foot {
        match self {
            Foot::A => Foot::B,
            Foot::B => Foot::A,
        }
    }

    /// Lower-case letter used in model names (`foot_a`, `weld_a_s0`).
    pub fn letter(self) -> &'static str {
        match self {
            Foot::A => "a",
            Foot::B => "b",
        }
    }

    fn index(self) -> usize {
        match self {
            Foot::A => 0,
            Foot::B => 1,
        }
    }
}

impl std::fmt::Display for Foot {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.letter())
    }
}

/// Errors of the simulation layer.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum SimError {
    /// The model file does not exist.
    #[error("model file {path} does not exist")]
    ModelMissing {
        /// Path given.
        path: PathBuf,
    },
    /// MuJoCo rejected the model.
    #[error("could not load model {path}: {message}")]
    ModelLoad {
        /// Path given (or `<string>`).
        path: PathBuf,
        /// MuJoCo's message.
        message: String,
    },
    /// The model lacks an element the harness relies on.
    #[error("model has no {kind} named `{name}` (see the conventions in models/stationarm.xml)")]
    MissingElement {
        /// Element kind: site, joint, actuator, weld, keyframe, body.
        kind: &'static str,
        /// Name looked for.
        name: String,
    },
    /// The model defines no sockets.
    #[error("model has no sockets (bodies named `socket_<name>`)")]
    NoSockets,
    /// A socket name the model does not define.
    #[error("unknown socket `{name}`; the model has: {known}")]
    UnknownSocket {
        /// Name asked for.
        name: String,
        /// Comma-separated known names.
        known: String,
    },
    /// Releasing this foot would leave the arm unheld.
    #[error("refusing to release foot {foot}: foot {} is not latched", foot.other())]
    UnsafeRelease {
        /// Foot asked to release.
        foot: Foot,
    },
    /// The other foot's latch is not holding as it should.
    #[error("refusing to release: the latch of foot {foot} is not confirmed")]
    UnconfirmedLatch {
        /// The foot whose latch was checked.
        foot: Foot,
    },
    /// No foot is latched: the arm would float away.
    #[error("no foot is latched at t = {time:.3} s")]
    Unheld {
        /// Simulated time, s.
        time: f64,
    },
    /// The simulation state became non-finite.
    #[error("simulation diverged at t = {time:.3} s: {what}")]
    Diverged {
        /// Simulated time, s.
        time: f64,
        /// What was found.
        what: String,
    },
}

/// A base socket of the station.
#[derive(Debug, Clone, PartialEq)]
pub struct Socket {
    /// Name (the body is `socket_<name>`).
    pub name: String,
    body: usize,
    site: usize,
    welds: [usize; 2],
}

#[derive(Debug, Clone)]
struct FootIds {
    body: usize,
    site: usize,
}

/// The simulation: model, data, and the indices the harness needs.
pub struct Sim {
    data: MjData<Box<MjModel>>,
    /// qpos addresses of the seven arm joints, foot A to foot B.
    qpos_adr: [usize; 7],
    /// dof addresses of the seven arm joints.
    dof_adr: [usize; 7],
    /// actuator ids, same order.
    actuators: [usize; 7],
    /// qpos address of the root free joint.
    root_qpos: usize,
    feet: [FootIds; 2],
    sockets: Vec<Socket>,
    /// Socket index each foot is latched to.
    latched: [Option<usize>; 2],
    home_key: usize,
    /// Whether each body belongs to the arm (foot A's subtree).
    arm_body: Vec<bool>,
    /// Geom pairs watched for clearance.
    pairs: GeomPairs,
    /// A second data for kinematic probes of planned paths; never stepped. Its model is the
    /// nominal one (unperturbed).
    probe: MjData<Box<MjModel>>,
    /// Socket latch poses as drawn (before any perturbation), world.
    nominal_sockets: Vec<Isometry3<f64>>,
    /// Encoder bias: measured = true + bias, rad, model order.
    bias: [f64; 7],
    /// MuJoCo's warning counters after the last step.
    warnings: Vec<i32>,
}

/// MuJoCo 3.17's warning kinds, in `mjtWarning` order (mjtype.h).
const WARNING_NAMES: [&str; 7] = [
    "inertia matrix too close to singular",
    "too many contacts",
    "too many constraints",
    "bad qpos",
    "bad qvel",
    "bad qacc",
    "bad ctrl",
];

/// Errors of the simulated world against its drawing, drawn from a seed.
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize)]
pub struct Perturbation {
    /// Seed of the draw.
    pub seed: u64,
    /// Largest socket displacement, m (each socket: random direction, size uniform up to this).
    pub socket_position: f64,
    /// Largest socket tilt, rad (random axis, angle uniform up to this).
    pub socket_angle: f64,
    /// Largest encoder bias per joint, rad (uniform in ±this).
    pub joint_offset: f64,
    /// Largest relative error of each actuator's gain (uniform in ±this).
    pub gain_error: f64,
}

fn iso_from(pos: &[f64; 3], mat: &[f64; 9]) -> Isometry3<f64> {
    let m = Matrix3::from_row_slice(mat);
    let rot = UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(m));
    Isometry3::from_parts(Translation3::new(pos[0], pos[1], pos[2]), rot)
}

fn quat_wxyz(q: &UnitQuaternion<f64>) -> [f64; 4] {
    [q.w, q.i, q.j, q.k]
}

impl Sim {
    /// Loads an MJCF file.
    pub fn load(path: &Path) -> Result<Sim, SimError> {
        if !path.is_file() {
            return Err(SimError::ModelMissing {
                path: path.to_path_buf(),
            });
        }
        let model = MjModel::from_xml(path).map_err(|e| SimError::ModelLoad {
            path: path.to_path_buf(),
            message: one_line(&e.to_string()),
        })?;
        Sim::from_model(model)
    }

    /// Loads MJCF text (for tests and fixtures).
    pub fn from_xml_str(xml: &str) -> Result<Sim, SimError> {
        let model = MjModel::from_xml_string(xml).map_err(|e| SimError::ModelLoad {
            path: PathBuf::from("<string>"),
            message: one_line(&e.to_string()),
        })?;
        Sim::from_model(model)
    }

    fn from_model(model: MjModel) -> Result<Sim, SimError> {
        let id = |kind: &'static str, obj: MjtObjBase, name: &str| {
            model
                .name_to_id(obj, name)
                .ok_or_else(|| SimError::MissingElement {
                    kind,
                    name: name.to_string(),
                })
        };
        let mut qpos_adr = [0; 7];
        let mut dof_adr = [0; 7];
        let mut actuators = [0; 7];
        for (i, name) in JOINT_NAMES.iter().enumerate() {
            let j = id("joint", MjtObjBase::mjOBJ_JOINT, name)?;
            qpos_adr[i] = model.jnt_qposadr()[j] as usize;
            dof_adr[i] = model.jnt_dofadr()[j] as usize;
            actuators[i] = id("actuator", MjtObjBase::mjOBJ_ACTUATOR, name)?;
        }
        let root_joint = id("joint", MjtObjBase::mjOBJ_JOINT, "root")?;
        let root_qpos = model.jnt_qposadr()[root_joint] as usize;
        let foot = |f: Foot| -> Result<FootIds, SimError> {
            Ok(FootIds {
                body: id("body", MjtObjBase::mjOBJ_BODY, &format!("foot_{f}"))?,
                site: id("site", MjtObjBase::mjOBJ_SITE, &format!("foot_{f}_latch"))?,
            })
        };
        let feet = [foot(Foot::A)?, foot(Foot::B)?];

        let mut sockets = Vec::new();
        for b in 0..model.ffi().nbody as usize {
            let Some(body_name) = model.id_to_name(MjtObjBase::mjOBJ_BODY, b) else {
                continue;
            };
            let Some(name) = body_name.strip_prefix("socket_") else {
                continue;
            };
            let site = id(
                "site",
                MjtObjBase::mjOBJ_SITE,
                &format!("socket_{name}_latch"),
            )?;
            let weld = |f: Foot| {
                id(
                    "weld",
                    MjtObjBase::mjOBJ_EQUALITY,
                    &format!("weld_{f}_{name}"),
                )
            };
            sockets.push(Socket {
                name: name.to_string(),
                body: b,
                site,
                welds: [weld(Foot::A)?, weld(Foot::B)?],
            });
        }
        if sockets.is_empty() {
            return Err(SimError::NoSockets);
        }
        let home_key = id("keyframe", MjtObjBase::mjOBJ_KEY, "home")?;

        // The arm's bodies: foot_a's subtree (MuJoCo numbers parents before children).
        let parents = model.body_parentid();
        let mut arm_body = vec![false; model.ffi().nbody as usize];
        for b in 1..arm_body.len() {
            arm_body[b] = b == feet[0].body || arm_body[parents[b] as usize];
        }

        let foot_bodies = [feet[0].body, feet[1].body];
        let socket_bodies: Vec<usize> = sockets.iter().map(|s| s.body).collect();
        let pairs = GeomPairs::new(&model, &arm_body, foot_bodies, &socket_bodies);
        let probe = MjData::new(Box::new(model.clone()));
        let data = MjData::new(Box::new(model));
        let mut sim = Sim {
            data,
            qpos_adr,
            dof_adr,
            actuators,
            root_qpos,
            feet,
            sockets,
            latched: [None, None],
            home_key,
            arm_body,
            pairs,
            probe,
            nominal_sockets: Vec::new(),
            bias: [0.0; 7],
            warnings: Vec::new(),
        };
        sim.data.forward();
        sim.nominal_sockets = (0..sim.sockets.len()).map(|s| sim.socket_pose(s)).collect();
        sim.latched = sim.active_latches();
        sim.warnings = sim.data.warning().iter().map(|w| w.number).collect();
        Ok(sim)
    }

    fn active_latches(&self) -> [Option<usize>; 2] {
        let active = self.data.eq_active();
        let mut out = [None, None];
        for (s, socket) in self.sockets.iter().enumerate() {
            for f in [Foot::A, Foot::B] {
                if active[socket.welds[f.index()]] {
                    out[f.index()] = Some(s);
                }
            }
        }
        out
    }

    /// The sockets, in model order.
    pub fn sockets(&self) -> &[Socket] {
        &self.sockets
    }

    /// Index of the socket called `name`.
    pub fn socket_index(&self, name: &str) -> Result<usize, SimError> {
        self.sockets
            .iter()
            .position(|s| s.name == name)
            .ok_or_else(|| SimError::UnknownSocket {
                name: name.to_string(),
                known: self
                    .sockets
                    .iter()
                    .map(|s| s.name.as_str())
                    .collect::<Vec<_>>()
                    .join(", "),
            })
    }

    /// Puts the arm in its `home` keyframe posture (mirrored for foot B) with `foot` docked and latched on socket
    /// `socket`: the root is placed so the two latch frames coincide, only that weld is active,
    /// velocities are zero and the actuators hold the home angles.
    pub fn reset_home(&mut self, foot: Foot, socket: usize) -> Result<(), SimError> {
        self.data
            .reset_keyframe(self.home_key)
            .map_err(|_| SimError::MissingElement {
                kind: "keyframe",
                name: "home".into(),
            })?;
        // The keyframe is written for foot A as base; foot B gets the same posture mirrored.
        let key_q = {
            let qpos = self.data.qpos();
            self.qpos_adr.map(|a| qpos[a])
        };
        let q_home = match foot {
            Foot::A => key_q,
            Foot::B => mirrored(&key_q),
        };
        let qpos = self.data.qpos_mut();
        for (a, v) in self.qpos_adr.iter().zip(&q_home) {
            qpos[*a] = *v;
        }
        // Root at identity: the foot's latch site pose is then root → foot.
        self.set_root(&Isometry3::identity());
        self.data.forward_kinematics();
        let root_to_foot = self.site_pose(self.feet[foot.index()].site);
        let world_root = self.socket_pose(socket) * root_to_foot.inverse();
        self.set_root(&world_root);
        {
            let qvel = self.data.qvel_mut();
            qvel.iter_mut().for_each(|v| *v = 0.0);
        }
        {
            let ctrl = self.data.ctrl_mut();
            for (a, v) in self.actuators.iter().zip(&q_home) {
                ctrl[*a] = *v;
            }
        }
        self.data
            .eq_active_mut()
            .iter_mut()
            .for_each(|a| *a = false);
        self.latched = [None, None];
        self.data.forward();
        self.latch(foot, socket);
        self.data.forward();
        Ok(())
    }

    /// Places the arm kinematically (no dynamics): root pose and joint angles, then updates
    /// every pose. For cross-checks against the kinematics core.
    pub fn set_configuration(&mut self, root: &Isometry3<f64>, q: &[f64; 7]) {
        self.set_root(root);
        let qpos = self.data.qpos_mut();
        for (a, v) in self.qpos_adr.iter().zip(q) {
            qpos[*a] = *v;
        }
        self.data.forward_kinematics();
    }

    fn set_root(&mut self, pose: &Isometry3<f64>) {
        let adr = self.root_qpos;
        let q = quat_wxyz(&pose.rotation);
        let qpos = self.data.qpos_mut();
        qpos[adr..adr + 3].copy_from_slice(pose.translation.vector.as_slice());
        qpos[adr + 3..adr + 7].copy_from_slice(&q);
    }

    fn body_pose(&self, body: usize) -> Isometry3<f64> {
        body_pose_of(&self.data, body)
    }

    fn site_pose(&self, site: usize) -> Isometry3<f64> {
        iso_from(&self.data.site_xpos()[site], &self.data.site_xmat()[site])
    }

    /// World pose of a foot's latch frame (as of the last step).
    pub fn foot_pose(&self, foot: Foot) -> Isometry3<f64> {
        self.site_pose(self.feet[foot.index()].site)
    }

    /// World pose of a socket's latch frame.
    pub fn socket_pose(&self, socket: usize) -> Isometry3<f64> {
        self.site_pose(self.sockets[socket].site)
    }

    /// A socket's latch pose as drawn in the model, before any perturbation: what a planner
    /// knows. [`Sim::socket_pose`] is where the socket really is.
    pub fn nominal_socket_pose(&self, socket: usize) -> Isometry3<f64> {
        self.nominal_sockets[socket]
    }

    /// Moves the sockets off their drawn poses, biases the joint encoders and changes the
    /// actuator gains, all drawn from `p.seed`. Call before [`Sim::reset_home`].
    pub fn perturb(&mut self, p: &Perturbation) {
        use rand::{Rng, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(p.seed);
        let unit = |rng: &mut rand_chacha::ChaCha8Rng| loop {
            let v = Vector3::new(
                rng.gen_range(-1.0..1.0),
                rng.gen_range(-1.0..1.0),
                rng.gen_range(-1.0..1.0),
            );
            if v.norm() > 1e-3 && v.norm() <= 1.0 {
                return v.normalize();
            }
        };
        let offsets: Vec<(Vector3<f64>, UnitQuaternion<f64>)> = (0..self.sockets.len())
            .map(|_| {
                let d = unit(&mut rng) * rng.gen_range(0.0..=p.socket_position.max(0.0));
                let axis = nalgebra::Unit::new_normalize(unit(&mut rng));
                let r = UnitQuaternion::from_axis_angle(
                    &axis,
                    rng.gen_range(0.0..=p.socket_angle.max(0.0)),
                );
                (d, r)
            })
            .collect();
        self.bias = std::array::from_fn(|_| rng.gen_range(-1.0..=1.0) * p.joint_offset);
        let gains: Vec<f64> = (0..7)
            .map(|_| 1.0 + rng.gen_range(-1.0..=1.0) * p.gain_error)
            .collect();
        let bodies: Vec<usize> = self.sockets.iter().map(|s| s.body).collect();
        let actuators = self.actuators;
        // SAFETY: body_pos/body_quat of bodies whose parent is the world, and the gain and bias
        // parameters of position actuators, are plain numbers: writing them changes no sizes
        // or indices. The sockets are static bodies, so no derived quantity goes stale
        // beyond what the next forward pass recomputes.
        let model = unsafe { self.data.model_mut() };
        for (b, (d, r)) in bodies.iter().zip(&offsets) {
            let pos = &mut model.body_pos_mut()[*b];
            for i in 0..3 {
                pos[i] += d[i];
            }
            let q0 = model.body_quat()[*b];
            let q =
                *r * UnitQuaternion::from_quaternion(Quaternion::new(q0[0], q0[1], q0[2], q0[3]));
            model.body_quat_mut()[*b] = quat_wxyz(&q);
        }
        for (a, g) in actuators.iter().zip(&gains) {
            // SAFETY: see above.
            let gain = unsafe { model.actuator_gainprm_mut() };
            gain[*a][0] *= g;
            let kp = gain[*a][0];
            model.actuator_biasprm_mut()[*a][1] = -kp;
        }
        self.data.forward();
    }

    /// Socket axis (latch z) in world coordinates, unit vector.
    pub fn socket_axis(&self, socket: usize) -> Vector3<f64> {
        self.socket_pose(socket).rotation * Vector3::z()
    }

    /// Measured joint angles (encoder readings, bias included), radians, foot A to foot B.
    pub fn joint_positions(&self) -> [f64; 7] {
        let qpos = self.data.qpos();
        let mut q = self.qpos_adr.map(|a| qpos[a]);
        for (v, b) in q.iter_mut().zip(&self.bias) {
            *v += b;
        }
        q
    }

    /// Measured joint rates, rad/s.
    pub fn joint_velocities(&self) -> [f64; 7] {
        let qvel = self.data.qvel();
        self.dof_adr.map(|a| qvel[a])
    }

    /// Commanded joint angles, in encoder terms like [`Sim::joint_positions`], radians.
    pub fn command(&self) -> [f64; 7] {
        let ctrl = self.data.ctrl();
        let mut q = self.actuators.map(|a| ctrl[a]);
        for (v, b) in q.iter_mut().zip(&self.bias) {
            *v += b;
        }
        q
    }

    /// Sets the position actuators' set-points, in encoder terms, radians: the servo brings
    /// the encoder reading (not the true angle) to `q`.
    pub fn set_command(&mut self, q: &[f64]) {
        let bias = self.bias;
        let ctrl = self.data.ctrl_mut();
        for ((a, v), b) in self.actuators.iter().zip(q).zip(&bias) {
            ctrl[*a] = *v - b;
        }
    }

    /// Simulated time, s.
    pub fn time(&self) -> f64 {
        self.data.time()
    }

    /// Physics time step, s.
    pub fn timestep(&self) -> f64 {
        self.data.model().opt().timestep
    }

    /// Advances one physics step. Fails when the state stops being finite, when MuJoCo raises
    /// a warning, or when no foot is latched (the arm would drift away).
    pub fn step(&mut self) -> Result<(), SimError> {
        if self.latched.iter().all(Option::is_none) {
            return Err(SimError::Unheld { time: self.time() });
        }
        self.data.step();
        if !self
            .data
            .qpos()
            .iter()
            .chain(self.data.qvel())
            .all(|v| v.is_finite())
        {
            return Err(SimError::Diverged {
                time: self.time(),
                what: "non-finite qpos or qvel".into(),
            });
        }
        let counts: Vec<i32> = self.data.warning().iter().map(|w| w.number).collect();
        for (i, (now, before)) in counts.iter().zip(&self.warnings).enumerate() {
            if now > before {
                let what = WARNING_NAMES.get(i).copied().unwrap_or("unknown warning");
                self.warnings = counts.clone();
                return Err(SimError::Diverged {
                    time: self.time(),
                    what: format!("MuJoCo warning: {what}"),
                });
            }
        }
        Ok(())
    }

    /// The socket each foot is latched to.
    pub fn latched(&self, foot: Foot) -> Option<usize> {
        self.latched[foot.index()]
    }

    /// Latches `foot` to `socket` where it is now: the weld's relative pose is set to the
    /// current relative pose of the two bodies, so switching it on moves nothing.
    pub fn latch(&mut self, foot: Foot, socket: usize) {
        let weld = self.sockets[socket].welds[foot.index()];
        weld_in_place(
            &mut self.data,
            weld,
            self.sockets[socket].body,
            self.feet[foot.index()].body,
        );
        self.latched[foot.index()] = Some(socket);
    }

    /// Releases `foot`. Refused unless the other foot's latch is confirmed: its weld is on and
    /// holds the foot within 1 mm and 1 deg of where it latched.
    pub fn release(&mut self, foot: Foot) -> Result<(), SimError> {
        let other = foot.other();
        let Some(s) = self.latched[other.index()] else {
            return Err(SimError::UnsafeRelease { foot });
        };
        let weld = self.sockets[s].welds[other.index()];
        let data = self.data.model().eq_data()[weld];
        let relpose = Isometry3::from_parts(
            Translation3::new(data[3], data[4], data[5]),
            UnitQuaternion::from_quaternion(Quaternion::new(data[6], data[7], data[8], data[9])),
        );
        let now = self.body_pose(self.sockets[s].body).inverse()
            * self.body_pose(self.feet[other.index()].body);
        let off = relpose.inverse() * now;
        if !self.data.eq_active()[weld]
            || off.translation.vector.norm() > 1e-3
            || off.rotation.angle() > 1f64.to_radians()
        {
            return Err(SimError::UnconfirmedLatch { foot: other });
        }
        if let Some(s) = self.latched[foot.index()].take() {
            let weld = self.sockets[s].welds[foot.index()];
            self.data.eq_active_mut()[weld] = false;
        }
        Ok(())
    }

    /// Clearance of the arm now: smallest distance from the arm to the station (the geoms of
    /// `base`, the latched foot, excluded; feet to sockets never counted) and between
    /// non-neighbouring links of the arm. Distances beyond `reach` (m) read as `reach`.
    pub fn clearance_now(&mut self, base: Foot, reach: f64) -> Clearance {
        let base_body = self.feet[base.index()].body;
        self.pairs.measure(&mut self.data, base_body, reach)
    }

    /// Clearance of a configuration that is only planned: `base` latched at `base_pose` (world),
    /// joints at `q` (model order). Computed kinematically on a separate data; the simulation is untouched.
    pub fn probe_clearance(
        &mut self,
        base: Foot,
        base_pose: &Isometry3<f64>,
        q: &[f64; 7],
        reach: f64,
    ) -> Clearance {
        self.place_probe(base, base_pose, q);
        self.pairs
            .measure(&mut self.probe, self.feet[base.index()].body, reach)
    }

    /// Places the arm in the probe data kinematically: joints at `q` (model order, true
    /// angles), the root chosen so that `base`'s latch site lies at `base_pose`.
    fn place_probe(&mut self, base: Foot, base_pose: &Isometry3<f64>, q: &[f64; 7]) {
        let (qpos_adr, root_qpos) = (self.qpos_adr, self.root_qpos);
        let set = |probe: &mut MjData<Box<MjModel>>, root: &Isometry3<f64>| {
            let qpos = probe.qpos_mut();
            qpos[root_qpos..root_qpos + 3].copy_from_slice(root.translation.vector.as_slice());
            qpos[root_qpos + 3..root_qpos + 7].copy_from_slice(&quat_wxyz(&root.rotation));
            for (a, v) in qpos_adr.iter().zip(q) {
                qpos[*a] = *v;
            }
            probe.forward_kinematics();
        };
        set(&mut self.probe, &Isometry3::identity());
        let site = self.feet[base.index()].site;
        let root_to_base = iso_from(&self.probe.site_xpos()[site], &self.probe.site_xmat()[site]);
        set(&mut self.probe, &(base_pose * root_to_base.inverse()));
    }

    /// Load on each active latch in the last step: `(foot, force N, torque N·m)`, from the
    /// weld's constraint forces (its three translational rows, and its three rotational rows,
    /// which MuJoCo scales like torques).
    pub fn latch_loads(&self) -> Vec<(Foot, f64, f64)> {
        let active = self.data.eq_active();
        let mut out = Vec::new();
        for foot in [Foot::A, Foot::B] {
            let Some(s) = self.latched[foot.index()] else {
                continue;
            };
            let weld = self.sockets[s].welds[foot.index()];
            if active[weld] {
                let (f, t) = weld_load(&self.data, weld);
                out.push((foot, f, t));
            }
        }
        out
    }

    /// Predicts the peak load on `base`'s latch over a planned motion, by simulating it on the
    /// probe data (the nominal model): the arm starts at rest at `q_start` (model order) with
    /// `base` latched at `base_pose`, and each element of `commands` is one physics step's
    /// set-point. Returns `(peak force N, peak torque N·m)`. The simulation is untouched.
    pub fn predict_latch_load(
        &mut self,
        base: Foot,
        base_pose: &Isometry3<f64>,
        socket: usize,
        q_start: &[f64; 7],
        commands: impl Iterator<Item = [f64; 7]>,
    ) -> Result<(f64, f64), SimError> {
        // Place the arm kinematically, at rest, its base foot on the believed pose.
        self.probe.reset();
        self.place_probe(base, base_pose, q_start);
        let base_body = self.feet[base.index()].body;
        // Latch the base where it is, in the probe, and nothing else.
        let weld = self.sockets[socket].welds[base.index()];
        self.probe
            .eq_active_mut()
            .iter_mut()
            .for_each(|a| *a = false);
        weld_in_place(&mut self.probe, weld, self.sockets[socket].body, base_body);
        let actuators = self.actuators;
        let (mut force, mut torque) = (0.0f64, 0.0f64);
        for q in commands {
            let ctrl = self.probe.ctrl_mut();
            for (a, v) in actuators.iter().zip(&q) {
                ctrl[*a] = *v;
            }
            self.probe.step();
            let (f, t) = weld_load(&self.probe, weld);
            force = force.max(f);
            torque = torque.max(t);
            if !f.is_finite() {
                return Err(SimError::Diverged {
                    time: self.probe.time(),
                    what: "load prediction".into(),
                });
            }
        }
        Ok((force, torque))
    }

    /// Names of the geom pairs (arm, other) in contact in the last step that are not a foot on
    /// a socket: touches of the station, which a correct walk never makes.
    pub fn unexpected_contact_pairs(&self) -> Vec<(usize, usize)> {
        let geom_body = self.data.model().geom_bodyid();
        self.data
            .contact()
            .iter()
            .filter_map(|c| {
                let (g0, g1) = (c.geom[0] as usize, c.geom[1] as usize);
                let a = self.arm_body[geom_body[g0] as usize];
                let b = self.arm_body[geom_body[g1] as usize];
                (a != b).then_some(if a { (g0, g1) } else { (g1, g0) })
            })
            .collect()
    }

    /// Name of geom `id` (or `geom<id>`).
    pub fn geom_name(&self, id: usize) -> String {
        self.data
            .model()
            .id_to_name(MjtObjBase::mjOBJ_GEOM, id)
            .map_or_else(|| format!("geom{id}"), str::to_string)
    }

    /// The model.
    pub fn model(&self) -> &MjModel {
        self.data.model()
    }

    /// Mutable access to the data, for the renderer's scene update only.
    pub(crate) fn data_mut(&mut self) -> &mut MjData<Box<MjModel>> {
        &mut self.data
    }

    /// Sets the model's off-screen multisampling and shadow map size (`<visual><quality>`),
    /// read when a renderer is created. Changes no physics.
    pub fn set_visual_quality(&mut self, offsamples: i32, shadowsize: i32) {
        let quality = &mut self.data.model_vis_mut().quality;
        quality.offsamples = offsamples;
        quality.shadowsize = shadowsize;
    }

    /// Camera names in the model.
    pub fn cameras(&self) -> Vec<String> {
        let model = self.data.model();
        (0..model.ffi().ncam as usize)
            .filter_map(|i| {
                model
                    .id_to_name(MjtObjBase::mjOBJ_CAMERA, i)
                    .map(str::to_string)
            })
            .collect()
    }
}

/// Force (N) and torque (N·m) magnitudes of weld `weld`'s constraint rows in `data`.
fn weld_load(data: &MjData<Box<MjModel>>, weld: usize) -> (f64, f64) {
    let types = data.efc_type();
    let ids = data.efc_id();
    // SAFETY: efc_force holds nefc values once a step has run; it is only read here.
    let forces = unsafe { data.efc_force() };
    let rows: Vec<f64> = types
        .iter()
        .zip(ids)
        .zip(forces)
        .filter(|((t, id), _)| **t == MjtConstraint::mjCNSTR_EQUALITY && **id as usize == weld)
        .map(|(_, f)| *f)
        .collect();
    if rows.len() < 6 {
        return (0.0, 0.0);
    }
    let norm = |r: &[f64]| r.iter().map(|v| v * v).sum::<f64>().sqrt();
    (norm(&rows[0..3]), norm(&rows[3..6]))
}

/// Switches weld `weld` on, holding `foot_body` where it is now relative to `socket_body`: its
/// relative pose is set to the current one, so switching it on moves nothing.
fn weld_in_place(
    data: &mut MjData<Box<MjModel>>,
    weld: usize,
    socket_body: usize,
    foot_body: usize,
) {
    let rel = body_pose_of(data, socket_body).inverse() * body_pose_of(data, foot_body);
    // SAFETY: eq_data is a plain array of numbers owned by the model; writing the relpose
    // entries of a weld ([3..6] position, [6..10] quaternion) changes no sizes or indices.
    let eq_data = unsafe { data.model_mut().eq_data_mut() };
    eq_data[weld][3..6].copy_from_slice(rel.translation.vector.as_slice());
    eq_data[weld][6..10].copy_from_slice(&quat_wxyz(&rel.rotation));
    data.eq_active_mut()[weld] = true;
}

fn body_pose_of(data: &MjData<Box<MjModel>>, body: usize) -> Isometry3<f64> {
    let p = data.xpos()[body];
    let q = data.xquat()[body];
    Isometry3::from_parts(
        Translation3::new(p[0], p[1], p[2]),
        UnitQuaternion::from_quaternion(Quaternion::new(q[0], q[1], q[2], q[3])),
    )
}

/// MuJoCo's multi-line messages folded into one line.
fn one_line(text: &str) -> String {
    text.split_whitespace().collect::<Vec<_>>().join(" ")
}

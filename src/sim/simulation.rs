//! `Sim`: owns the model's `MjData`, places and steps the arm, measures poses. Latching lives
//! in [`super::latch`], planned-configuration probes in [`super::probe`], the joints in encoder
//! terms in [`super::encoders`], placing the arm in a data in [`super::placement`].
//!
//! Architecture invariant: nothing outside `sim` holds the simulation's `MjData`; the probe and
//! a replayed physics log (`physics_log.rs`) step data of their own on copies of the model, renderers draw
//! recorded states on theirs.

use std::path::Path;
use std::time::{Duration, Instant};

use mujoco_rs::prelude::*;
use nalgebra::{Isometry3, Quaternion, Translation3, UnitQuaternion, Vector3};

use super::clearance::{Clearance, GeomPairs};
use super::encoder_model::EncoderModel;
use super::perturb::{rotate_quat, Perturbation};
use super::placement::{iso_from, place, place_on};
use super::probe::Probe;
use super::SimError;
use crate::model::{
    load_mjcf, load_mjcf_str, Arm, ArmSpec, Foot, ModelJoints, Socket, StationModel,
};

/// MuJoCo 3.17's warning kinds, in `mjtWarning` order (mjtype.h).
pub(crate) const WARNING_NAMES: [&str; 7] = [
    "inertia matrix too close to singular",
    "too many contacts",
    "too many constraints",
    "bad qpos",
    "bad qvel",
    "bad qacc",
    "bad ctrl",
];

/// The simulation: model, data, the conventions resolved, and the latch state.
pub struct Sim {
    pub(super) data: MjData<Box<MjModel>>,
    pub(super) station: StationModel,
    /// Socket index each foot is latched to.
    pub(super) latched: [Option<usize>; 2],
    pub(super) pairs: GeomPairs,
    pub(super) probe: Probe,
    /// Socket latch poses as drawn (before any perturbation), world.
    nominal_sockets: Vec<Isometry3<f64>>,
    /// Encoder bias: measured = true + bias, rad, model order.
    pub(super) bias: Vec<f64>,
    /// The encoders' noise and resolution.
    pub(super) encoder: EncoderModel,
    /// Per joint, what the servo's last update read beyond the biased true angle (the noise and
    /// the rounding to a count; 0 with ideal encoders), rad, model order.
    pub(super) servo_offset: Vec<f64>,
    /// MuJoCo's warning counters after the last step.
    warnings: [i32; WARNING_NAMES.len()],
    /// Largest distance from a joint axis to a point of the arm's geoms, m.
    pub(super) arm_extent: f64,
    /// Wall-clock time spent inside `mj_step` by [`Sim::step_physics`] so far.
    physics: Duration,
    /// This simulation's identity among the process's (for [`super::record_physics`]).
    id: u64,
}

impl Sim {
    /// Loads an MJCF file with the default conventions (feet `a` and `b`, full-pose targets).
    pub fn load(path: &Path) -> Result<Sim, SimError> {
        Sim::load_with(path, &ArmSpec::default())
    }

    /// Loads an MJCF file, the arm read as `spec` says.
    pub fn load_with(path: &Path, spec: &ArmSpec) -> Result<Sim, SimError> {
        Sim::from_model(load_mjcf(path)?, spec)
    }

    /// Loads MJCF text (tests and fixtures).
    pub fn from_xml_str(xml: &str, spec: &ArmSpec) -> Result<Sim, SimError> {
        Sim::from_model(load_mjcf_str(xml)?, spec)
    }

    /// A simulation of a model already compiled (a composed one), checked as [`Sim::load`]
    /// checks a file's.
    pub fn from_compiled(model: MjModel, spec: &ArmSpec) -> Result<Sim, SimError> {
        Sim::from_model(model, spec)
    }

    fn from_model(model: MjModel, spec: &ArmSpec) -> Result<Sim, SimError> {
        let station = StationModel::new(&model, spec)?;
        let socket_bodies: Vec<usize> = station.sockets.iter().map(|s| s.body).collect();
        let pairs = GeomPairs::new(&model, &station.arm, &socket_bodies);
        let arm_extent = super::motion::arm_extent(&model, &station.arm);
        let probe = Probe::new(model.clone());
        let data = MjData::new(Box::new(model));
        let bias = vec![0.0; station.arm.dof()];
        let servo_offset = bias.clone();
        let mut sim = Sim {
            data,
            station,
            latched: [None, None],
            pairs,
            probe,
            nominal_sockets: Vec::new(),
            bias,
            encoder: EncoderModel::default(),
            servo_offset,
            warnings: [0; WARNING_NAMES.len()],
            arm_extent,
            physics: Duration::ZERO,
            id: super::physics_log::new_id(),
        };
        sim.data.forward();
        sim.nominal_sockets = (0..sim.station.sockets.len())
            .map(|s| sim.socket_pose(s))
            .collect();
        sim.latched = sim.active_latches();
        sim.warnings = sim.warning_counts();
        let (foot, socket) = sim.station.start;
        sim.check_home_clear(foot, socket)?;
        Ok(sim)
    }

    fn warning_counts(&self) -> [i32; WARNING_NAMES.len()] {
        let w = self.data.warning();
        std::array::from_fn(|i| w.get(i).map_or(0, |x| x.number))
    }

    fn active_latches(&self) -> [Option<usize>; 2] {
        let active = self.data.eq_active();
        let mut out = [None, None];
        for (s, socket) in self.station.sockets.iter().enumerate() {
            for f in Foot::BOTH {
                if active[socket.welds[f.index()]] {
                    out[f.index()] = Some(s);
                }
            }
        }
        out
    }

    /// The model's conventions resolved: arm, sockets.
    pub fn station(&self) -> &StationModel {
        &self.station
    }

    /// The arm.
    pub fn arm(&self) -> &Arm {
        &self.station.arm
    }

    /// The sockets, in model order.
    pub fn sockets(&self) -> &[Socket] {
        &self.station.sockets
    }

    /// Index of the socket called `name`.
    pub fn socket_index(&self, name: &str) -> Result<usize, SimError> {
        Ok(self.station.socket_index(name)?)
    }

    /// Puts the arm in its `home` posture for `foot` as base, docked and latched on `socket`:
    /// the root is placed so the two latch sites coincide, only that weld is active, the arm
    /// is at rest and the servos hold the home angles. The rest of the model starts as the
    /// `home` keyframe says (a free body may drift, as debris). Refused, changing nothing, when
    /// the posture on that socket (as drawn) touches the station or the arm itself.
    pub fn reset_home(&mut self, foot: Foot, socket: usize) -> Result<(), SimError> {
        self.check_home_clear(foot, socket)?;
        self.data
            .reset_keyframe(self.station.home_key)
            .map_err(|_| crate::model::ModelError::MissingElement {
                kind: "keyframe",
                name: crate::model::HOME_KEY.into(),
            })?;
        let q_home = self.station.arm.home(foot).clone();
        self.data.forward_kinematics(); // the reset cleared every pose
        let target = self.socket_pose(socket);
        place_on(&mut self.data, &self.station.arm, foot, &target, &q_home);
        // The arm at rest; anything else (free debris) moves as the keyframe says.
        let dofs: Vec<usize> = self.station.arm.dofs().collect();
        let qvel = self.data.qvel_mut();
        for d in dofs {
            qvel[d] = 0.0;
        }
        self.command_true(&q_home);
        self.data
            .eq_active_mut()
            .iter_mut()
            .for_each(|a| *a = false);
        self.latched = [None, None];
        self.data.forward();
        self.latch(foot, socket);
        self.data.forward();
        self.warnings = self.warning_counts();
        Ok(())
    }

    /// Places the arm kinematically (no dynamics): root pose and joint angles (model order),
    /// then updates every pose. For cross-checks against the kinematics core.
    pub fn set_configuration(&mut self, root: &Isometry3<f64>, q: &ModelJoints) {
        place(&mut self.data, &self.station.arm, root, q);
        self.data.forward_kinematics();
    }

    /// Pose of the arm's root body (its free joint), world.
    pub fn root_pose(&self) -> Isometry3<f64> {
        let adr = self.station.arm.root_qpos();
        let q = &self.data.qpos()[adr..adr + 7];
        Isometry3::from_parts(
            Translation3::new(q[0], q[1], q[2]),
            UnitQuaternion::from_quaternion(Quaternion::new(q[3], q[4], q[5], q[6])),
        )
    }

    fn site_pose(&self, site: usize) -> Isometry3<f64> {
        iso_from(&self.data.site_xpos()[site], &self.data.site_xmat()[site])
    }

    /// World pose of a foot's latch site (as of the last step).
    pub fn foot_pose(&self, foot: Foot) -> Isometry3<f64> {
        self.site_pose(self.station.arm.foot(foot).site)
    }

    /// World pose of a socket's latch site (where it really is).
    pub fn socket_pose(&self, socket: usize) -> Isometry3<f64> {
        self.site_pose(self.station.sockets[socket].site)
    }

    /// A socket's latch pose as drawn in the model, before any perturbation: what a planner
    /// knows. [`Sim::socket_pose`] is where the socket really is.
    pub fn nominal_socket_pose(&self, socket: usize) -> Isometry3<f64> {
        self.nominal_sockets[socket]
    }

    /// Socket axis (latch z) in world coordinates, unit vector.
    pub fn socket_axis(&self, socket: usize) -> Vector3<f64> {
        self.socket_pose(socket).rotation * Vector3::z()
    }

    /// Moves the sockets off their drawn poses, biases the joint encoders, changes the servo
    /// gains and moves the feet's cameras on their mounts, all drawn from `p.seed`. Call before [`Sim::reset_home`].
    pub fn perturb(&mut self, p: &Perturbation) {
        let draw = p.draw(self.station.sockets.len(), self.station.arm.dof());
        self.bias = draw.bias;
        let bodies: Vec<usize> = self.station.sockets.iter().map(|s| s.body).collect();
        let actuators: Vec<usize> = self
            .station
            .arm
            .joints()
            .iter()
            .map(|j| j.servo.actuator)
            .collect();
        // SAFETY: body_pos/body_quat of the sockets (static bodies) and the gain and bias
        // parameters of position actuators are plain numbers: writing them changes no sizes or
        // indices, and the next forward pass recomputes everything derived from them.
        let model = unsafe { self.data.model_mut() };
        for (b, (d, r)) in bodies.iter().zip(&draw.sockets) {
            let pos = &mut model.body_pos_mut()[*b];
            for i in 0..3 {
                pos[i] += d[i];
            }
            let q0 = model.body_quat()[*b];
            model.body_quat_mut()[*b] = rotate_quat(r, q0);
        }
        for (camera, (d, r)) in self.station.cameras.iter().zip(&draw.cameras) {
            let Some(camera) = camera else { continue };
            // A camera of a foot's body: the error in the body's axes, the tilt about itself.
            let pos = &mut model.cam_pos_mut()[camera.id];
            for i in 0..3 {
                pos[i] += d[i];
            }
            let q0 = model.cam_quat()[camera.id];
            model.cam_quat_mut()[camera.id] = rotate_quat(r, q0);
        }
        for (a, g) in actuators.iter().zip(&draw.gains) {
            // SAFETY: see above.
            let gain = unsafe { model.actuator_gainprm_mut() };
            gain[*a][0] *= g;
            let kp = gain[*a][0];
            model.actuator_biasprm_mut()[*a][1] = -kp;
        }
        self.data.forward();
    }

    /// Limits each arm servo's torque on its joint to ±`nm` N·m (MuJoCo's `forcerange`, the
    /// gear applied), whatever the model says. Changes the simulated servos only.
    pub fn limit_servo_torques(&mut self, nm: f64) {
        let servos: Vec<(usize, f64)> = self
            .station
            .arm
            .joints()
            .iter()
            .map(|j| (j.servo.actuator, j.servo.gear.abs().max(1e-12)))
            .collect();
        // SAFETY: the force limit flag and range of position actuators are plain numbers:
        // writing them changes no sizes or indices; the next step reads them.
        let model = unsafe { self.data.model_mut() };
        for (a, gear) in servos {
            model.actuator_forcelimited_mut()[a] = true;
            model.actuator_forcerange_mut()[a] = [-nm / gear, nm / gear];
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

    /// Advances one physics step. Fails when no foot is latched (the arm would drift away),
    /// when the state stops being finite, or when MuJoCo raises a warning; the error's time is
    /// the simulated time the step reached (MuJoCo may reset its data after a warning). Inside
    /// [`record_physics`](super::record_physics) the step's inputs are recorded.
    pub fn step_physics(&mut self) -> Result<(), SimError> {
        if self.latched.iter().all(Option::is_none) {
            return Err(SimError::Unheld { time: self.time() });
        }
        let time = self.time() + self.timestep();
        super::physics_log::before_step(self.id, &self.data);
        let started = Instant::now();
        self.data.step();
        self.physics += started.elapsed();
        super::physics_log::after_step(self.id, &self.data);
        let counts = self.warning_counts();
        if let Some(i) = (0..counts.len()).find(|&i| counts[i] > self.warnings[i]) {
            self.warnings = counts;
            return Err(SimError::Warning {
                time,
                kind: WARNING_NAMES[i],
                message: crate::model::take_warning(),
            });
        }
        let finite = self
            .data
            .qpos()
            .iter()
            .chain(self.data.qvel())
            .all(|v| v.is_finite());
        if !finite {
            return Err(SimError::NonFinite { time });
        }
        Ok(())
    }

    /// Wall-clock seconds [`Sim::step_physics`] has spent inside MuJoCo's `mj_step` since the
    /// simulation was loaded: the physics' share of a run's time.
    pub fn physics_time(&self) -> f64 {
        self.physics.as_secs_f64()
    }

    /// Clearance of the arm now: smallest distance from the arm to the station (the geoms of
    /// `base`, the latched foot, excluded; feet to sockets never counted) and between
    /// non-neighbouring links of the arm. Distances beyond `reach` (m) read as `reach`.
    pub fn clearance_now(&mut self, base: Foot, reach: f64) -> Clearance {
        let base_body = self.station.arm.foot(base).body;
        self.pairs.measure(&mut self.data, base_body, reach)
    }

    /// Calls `f(arm geom, other geom)` for every contact of the last step between the arm and
    /// anything else that is not a foot on a socket: touches of the station, which a correct
    /// walk never makes. No allocation.
    pub fn for_each_unexpected_contact(&self, mut f: impl FnMut(usize, usize)) {
        for (arm, other, _) in self.unexpected() {
            f(arm, other);
        }
    }

    /// The unexpected contacts of the last step (as [`Sim::for_each_unexpected_contact`]): how
    /// many, and the deepest one's penetration, m (0 without any).
    pub fn unexpected_contacts(&self) -> (usize, f64) {
        self.unexpected()
            .fold((0, 0.0f64), |(n, deepest), (_, _, depth)| {
                (n + 1, deepest.max(depth))
            })
    }

    /// The contacts of the last step between the arm and anything else (the exclusions keep a
    /// foot on a socket out of them): (arm geom, other geom, penetration m).
    fn unexpected(&self) -> impl Iterator<Item = (usize, usize, f64)> + '_ {
        let geom_body = self.data.model().geom_bodyid();
        let arm = &self.station.arm;
        self.data.contact().iter().filter_map(move |c| {
            let (g0, g1) = (c.geom[0] as usize, c.geom[1] as usize);
            let a = arm.is_arm_body(geom_body[g0] as usize);
            let b = arm.is_arm_body(geom_body[g1] as usize);
            match (a, b) {
                (true, false) => Some((g0, g1, -c.dist)),
                (false, true) => Some((g1, g0, -c.dist)),
                _ => None,
            }
        })
    }

    /// Name of geom `id` (or `geom<id>`).
    pub fn geom_name(&self, id: usize) -> String {
        crate::model::element_name(self.data.model(), MjtObjBase::mjOBJ_GEOM, id, "geom")
    }

    /// The model.
    pub fn model(&self) -> &MjModel {
        self.data.model()
    }

    /// The whole `qpos` (for recording a frame's state).
    pub fn qpos(&self) -> &[f64] {
        self.data.qpos()
    }

    /// Sets the model's off-screen multisampling and shadow map size (`<visual><quality>`),
    /// read when a renderer is created. Changes no physics.
    pub fn set_visual_quality(&mut self, offsamples: i32, shadowsize: i32) {
        let quality = &mut self.data.model_vis_mut().quality;
        quality.offsamples = offsamples;
        quality.shadowsize = shadowsize;
    }

    /// The probe: a second data on the nominal model for planned configurations.
    pub(super) fn probe_parts(&mut self) -> (&mut Probe, &StationModel, &GeomPairs) {
        (&mut self.probe, &self.station, &self.pairs)
    }
}

#[cfg(test)]
mod tests {
    use nalgebra::{Quaternion, UnitQuaternion, Vector3};

    use super::Sim;
    use crate::model::Foot;
    use crate::sim::SimError;
    use crate::test_support::{perturbation, shipped};

    fn servo_gains(sim: &Sim) -> Vec<(f64, f64)> {
        let m = sim.model();
        let acts = sim.arm().joints().iter().map(|j| j.servo.actuator);
        acts.map(|a| (m.actuator_gainprm()[a][0], m.actuator_biasprm()[a][1]))
            .collect()
    }

    #[test]
    fn a_perturbation_moves_each_socket_by_its_draw_and_scales_each_servo_gain() {
        let mut sim = shipped();
        let p = perturbation();
        let bodies: Vec<usize> = sim.station.sockets.iter().map(|s| s.body).collect();
        let before: Vec<Vector3<f64>> = bodies
            .iter()
            .map(|&b| Vector3::from(sim.data.xpos()[b]))
            .collect();
        let gains = servo_gains(&sim);
        sim.perturb(&p);
        let draw = p.draw(bodies.len(), sim.arm().dof());
        for (k, &b) in bodies.iter().enumerate() {
            let parent = sim.model().body_parentid()[b] as usize;
            let q = sim.data.xquat()[parent];
            let frame = UnitQuaternion::from_quaternion(Quaternion::new(q[0], q[1], q[2], q[3]));
            let moved = Vector3::from(sim.data.xpos()[b]) - before[k];
            let drawn = frame * draw.sockets[k].0;
            assert!(
                (moved - drawn).norm() < 1e-12,
                "socket {k}: {moved} vs {drawn}"
            );
        }
        for (((kp, bias), (kp0, _)), g) in servo_gains(&sim).iter().zip(&gains).zip(&draw.gains) {
            assert!((kp - kp0 * g).abs() < 1e-12, "kp {kp} vs {kp0} x {g}");
            assert_eq!(*bias, -kp, "the servo's bias follows its gain");
        }
        let qpos = sim.data.qpos();
        for ((j, b), read) in sim
            .arm()
            .joints()
            .iter()
            .zip(&draw.bias)
            .zip(sim.joint_positions())
        {
            assert!((read - qpos[j.qpos_adr] - b).abs() < 1e-15, "{}", j.name);
        }
    }

    #[test]
    fn the_physics_time_is_what_the_steps_spent_inside_mj_step_and_nothing_else() {
        let mut sim = shipped();
        sim.reset_home(Foot::A, 0).unwrap();
        assert_eq!(sim.physics_time(), 0.0, "no step yet");
        let t = std::time::Instant::now();
        for _ in 0..200 {
            sim.step_physics().unwrap();
        }
        let (loop_s, after) = (t.elapsed().as_secs_f64(), sim.physics_time());
        assert!(
            after > 0.0 && after <= loop_s,
            "{after} s of a {loop_s} s loop"
        );
        // Work outside the steps is not physics.
        for _ in 0..200 {
            sim.clearance_now(Foot::A, 1.0);
        }
        assert_eq!(sim.physics_time(), after);
        sim.step_physics().unwrap();
        assert!(sim.physics_time() > after, "it accumulates");
    }

    #[test]
    fn an_arm_sunk_into_the_hull_has_unexpected_contacts_counted_with_their_depth() {
        let mut sim = shipped();
        sim.reset_home(Foot::A, 0).unwrap();
        sim.step_physics().unwrap();
        assert_eq!(sim.unexpected_contacts(), (0, 0.0), "home touches nothing");
        // The whole arm 30 mm down its base socket's axis, into the hull.
        let down = sim.socket_axis(0) * -0.03;
        let root = nalgebra::Translation3::from(down) * sim.root_pose();
        let q = sim.joint_positions();
        sim.set_configuration(&root, &q);
        sim.step_physics().unwrap();
        let (n, deepest) = sim.unexpected_contacts();
        let mut each = 0;
        sim.for_each_unexpected_contact(|_, _| each += 1);
        assert!(n > 0 && n == each, "{n} contacts, {each} listed");
        assert!(deepest > 0.0 && deepest < 0.05, "deepest {deepest} m");
    }

    #[test]
    fn stepping_with_no_foot_latched_is_refused() {
        // A model loads with exactly one latch and no public call releases the last one, so
        // only the state itself can be cleared here.
        let mut sim = shipped();
        sim.reset_home(Foot::A, 0).unwrap();
        sim.latched = [None, None];
        let t = sim.time();
        match sim.step_physics() {
            Err(SimError::Unheld { time }) => assert_eq!(time, t),
            other => panic!("expected Unheld, got {other:?}"),
        }
        assert_eq!(sim.time(), t, "the refused step did not run");
    }

    #[test]
    fn the_visual_quality_is_written_into_the_model_the_renderers_read() {
        let mut sim = shipped();
        sim.set_visual_quality(2, 512);
        let q = &sim.model().vis().quality;
        assert_eq!((q.offsamples, q.shadowsize), (2, 512));
    }
}

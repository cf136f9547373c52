//! The arm's joints as a real arm's controller sees them: encoder readings (true angles plus
//! the perturbation's bias, with the encoders' noise and resolution), rates and accelerations,
//! and the servos' set-points in the same encoder terms (the gear applied): a servo closes its
//! loop on the reading, so it brings the reading, not the true angle, to its set-point.

use super::encoder_model::EncoderModel;
use super::simulation::Sim;
use crate::model::ModelJoints;

impl Sim {
    /// Measured joint angles (encoder readings: bias, noise and resolution included), radians,
    /// model order.
    pub fn joint_positions(&self) -> ModelJoints {
        let qpos = self.data.qpos();
        let tick = self.physics_tick();
        self.station
            .arm
            .joints()
            .iter()
            .zip(&self.bias)
            .enumerate()
            .map(|(k, (j, b))| {
                let biased = qpos[j.qpos_adr] + b;
                if self.encoder.is_ideal() {
                    biased
                } else {
                    self.encoder.read(biased, tick, k)
                }
            })
            .collect()
    }

    /// Physics steps taken since time 0.
    fn physics_tick(&self) -> u64 {
        (self.data.time() / self.timestep()).round().max(0.0) as u64
    }

    /// Sets the encoders' noise and resolution (ideal by default).
    pub fn set_encoder_model(&mut self, encoder: EncoderModel) {
        self.encoder = encoder;
    }

    /// Measured joint rates, rad/s, model order.
    pub fn joint_velocities(&self) -> ModelJoints {
        let qvel = self.data.qvel();
        self.station
            .arm
            .joints()
            .iter()
            .map(|j| qvel[j.dof_adr])
            .collect()
    }

    /// The servos' torques on the joints (MuJoCo's actuator force in joint space), N·m, model
    /// order.
    pub fn joint_torques(&self) -> ModelJoints {
        let qfrc = self.data.qfrc_actuator();
        self.station
            .arm
            .joints()
            .iter()
            .map(|j| qfrc[j.dof_adr])
            .collect()
    }

    /// Joint accelerations of the last step, rad/s², model order.
    pub fn joint_accelerations(&self) -> ModelJoints {
        let qacc = self.data.qacc();
        self.station
            .arm
            .joints()
            .iter()
            .map(|j| qacc[j.dof_adr])
            .collect()
    }

    /// Commanded joint angles, in encoder terms like [`Sim::joint_positions`], radians.
    pub fn command(&self) -> ModelJoints {
        let ctrl = self.data.ctrl();
        self.station
            .arm
            .joints()
            .iter()
            .zip(self.bias.iter().zip(&self.servo_offset))
            .map(|(j, (b, o))| ctrl[j.servo.actuator] / j.servo.gear + b + o)
            .collect()
    }

    /// Sets the servos' set-points, in encoder terms, radians (model order): the servo brings
    /// the encoder reading (not the true angle) to `q`, reading the encoders now.
    pub fn set_command(&mut self, q: &ModelJoints) {
        if !self.encoder.is_ideal() {
            let true_q: Vec<f64> = {
                let qpos = self.data.qpos();
                let joints = self.station.arm.joints();
                joints.iter().map(|j| qpos[j.qpos_adr]).collect()
            };
            let read = self.joint_positions();
            for (k, o) in self.servo_offset.iter_mut().enumerate() {
                *o = read[k] - true_q[k] - self.bias[k];
            }
        }
        let ctrl = self.data.ctrl_mut();
        let joints = self.station.arm.joints().iter().zip(q);
        for ((j, v), (b, o)) in joints.zip(self.bias.iter().zip(&self.servo_offset)) {
            ctrl[j.servo.actuator] = (v - b - o) * j.servo.gear;
        }
    }

    /// Sets the set-points in true joint angles (no encoder bias).
    pub(super) fn command_true(&mut self, q: &ModelJoints) {
        let ctrl = self.data.ctrl_mut();
        for (j, v) in self.station.arm.joints().iter().zip(q) {
            ctrl[j.servo.actuator] = v * j.servo.gear;
        }
    }
}

#[cfg(test)]
mod tests {
    use crate::model::{Foot, ModelJoints};
    use crate::sim::Sim;
    use crate::test_support::{perturbation, shipped_xml};

    #[test]
    fn the_servos_bring_the_encoder_readings_to_the_command() {
        // Geared servos, so that the gear's side of each conversion matters.
        let xml = shipped_xml().replace(
            r#"<position kp="40" kv="2.5" inheritrange="1"/>"#,
            r#"<position kp="10" kv="1.25" gear="2"/>"#,
        );
        let mut sim = Sim::from_xml_str(&xml, &Default::default()).unwrap();
        sim.perturb(&perturbation());
        let s0 = sim.socket_index("s0").unwrap();
        sim.reset_home(Foot::A, s0).unwrap();
        // At home the servos hold where the arm is.
        let (held, read) = (sim.command(), sim.joint_positions());
        assert!(
            held.iter().zip(&read).all(|(a, b)| (a - b).abs() < 1e-12),
            "{held:?}"
        );
        let target: ModelJoints = read.iter().map(|q| q + 0.05).collect();
        sim.set_command(&target);
        let back = sim.command();
        assert!(
            target.iter().zip(&back).all(|(a, b)| (a - b).abs() < 1e-12),
            "{back:?}"
        );
        let mut fastest = 0.0f64;
        for _ in 0..3000 {
            sim.step_physics().unwrap();
            let (qvel, qacc) = (sim.data.qvel(), sim.data.qacc());
            for (j, (v, a)) in sim
                .arm()
                .joints()
                .iter()
                .zip(sim.joint_velocities().iter().zip(sim.joint_accelerations()))
            {
                assert_eq!((*v, a), (qvel[j.dof_adr], qacc[j.dof_adr]), "{}", j.name);
            }
            fastest = fastest.max(
                sim.joint_velocities()
                    .iter()
                    .fold(0.0, |m, v| m.max(v.abs())),
            );
        }
        assert_eq!(sim.joint_velocities().len(), sim.arm().dof());
        assert!(fastest > 0.01, "the arm moved ({fastest} rad/s)");
        let read = sim.joint_positions();
        let worst = read
            .iter()
            .zip(&target)
            .fold(0.0f64, |m, (r, t)| m.max((r - t).abs()));
        assert!(
            worst < 1e-3,
            "encoder readings {worst} rad from the command"
        );
    }
}

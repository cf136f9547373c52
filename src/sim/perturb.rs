//! Errors of the simulated world against its drawing, drawn from a seed: socket poses, encoder
//! biases, actuator gains. Planning keeps seeing the station as drawn (the probe's model).

use nalgebra::{Quaternion, UnitQuaternion, Vector3};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// How far the simulated station, encoders and actuators are from the drawing.
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize, serde::Deserialize)]
pub struct Perturbation {
    /// Seed of the draw (below 2^53, so it fits JSON numbers and TOML integers).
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

/// One draw of a [`Perturbation`].
pub(crate) struct Draw {
    /// Per socket: displacement (m, world) and tilt.
    pub sockets: Vec<(Vector3<f64>, UnitQuaternion<f64>)>,
    /// Encoder bias per joint, rad, model order.
    pub bias: Vec<f64>,
    /// Gain factor per joint.
    pub gains: Vec<f64>,
}

fn unit(rng: &mut ChaCha8Rng) -> Vector3<f64> {
    loop {
        let v = Vector3::new(
            rng.gen_range(-1.0..1.0),
            rng.gen_range(-1.0..1.0),
            rng.gen_range(-1.0..1.0),
        );
        if v.norm() > 1e-3 && v.norm() <= 1.0 {
            return v.normalize();
        }
    }
}

impl Perturbation {
    /// Draws the errors for `sockets` sockets and `joints` joints.
    pub(crate) fn draw(&self, sockets: usize, joints: usize) -> Draw {
        let mut rng = ChaCha8Rng::seed_from_u64(self.seed);
        let sockets = (0..sockets)
            .map(|_| {
                let d = unit(&mut rng) * rng.gen_range(0.0..=self.socket_position.max(0.0));
                let axis = nalgebra::Unit::new_normalize(unit(&mut rng));
                let r = UnitQuaternion::from_axis_angle(
                    &axis,
                    rng.gen_range(0.0..=self.socket_angle.max(0.0)),
                );
                (d, r)
            })
            .collect();
        let bias = (0..joints)
            .map(|_| rng.gen_range(-1.0..=1.0) * self.joint_offset)
            .collect();
        let gains = (0..joints)
            .map(|_| 1.0 + rng.gen_range(-1.0..=1.0) * self.gain_error)
            .collect();
        Draw {
            sockets,
            bias,
            gains,
        }
    }
}

impl Perturbation {
    /// The displacement (m, world) this perturbation gives each of `sockets` sockets, in model
    /// order: what [`super::Sim::perturb`] applies.
    pub fn socket_offsets(&self, sockets: usize) -> Vec<Vector3<f64>> {
        self.draw(sockets, 0)
            .sockets
            .into_iter()
            .map(|(d, _)| d)
            .collect()
    }
}

/// `r · q` for a MuJoCo quaternion (w, x, y, z).
pub(crate) fn rotate_quat(r: &UnitQuaternion<f64>, q: [f64; 4]) -> [f64; 4] {
    let out = r * UnitQuaternion::from_quaternion(Quaternion::new(q[0], q[1], q[2], q[3]));
    [out.w, out.i, out.j, out.k]
}

//! Errors of the simulated world against its drawing, drawn from a seed: socket poses, encoder
//! biases, actuator gains, the feet's camera mountings, the cameras' pixel noise. Planning keeps
//! seeing the station as drawn (the probe's model), sensing the cameras as mounted in the
//! drawing.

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
    /// Largest error of each foot camera's mounting position, m (random direction, size uniform
    /// up to this).
    #[serde(default, skip_serializing_if = "is_zero")]
    pub camera_position: f64,
    /// Largest error of its mounting angle, rad (random axis, angle uniform up to this).
    #[serde(default, skip_serializing_if = "is_zero")]
    pub camera_angle: f64,
    /// Standard deviation of the noise on each pixel of the foot cameras' images, gray levels
    /// of 255 (each look its own draw).
    #[serde(default, skip_serializing_if = "is_zero")]
    pub pixel_noise: f64,
}

/// Whether a bound is 0 (serde leaves such a field out, so records of sweeps without it stay
/// as they were).
pub(crate) fn is_zero(v: &f64) -> bool {
    *v == 0.0
}

/// One draw of a [`Perturbation`].
pub(crate) struct Draw {
    /// Per socket: displacement (m, world) and tilt.
    pub sockets: Vec<(Vector3<f64>, UnitQuaternion<f64>)>,
    /// Encoder bias per joint, rad, model order.
    pub bias: Vec<f64>,
    /// Gain factor per joint.
    pub gains: Vec<f64>,
    /// Per foot (A, B): its camera's mounting error, displacement (m, the foot's axes) and
    /// tilt.
    pub cameras: [(Vector3<f64>, UnitQuaternion<f64>); 2],
}

/// A displacement of random direction and size uniform up to `position`, and a tilt about a
/// random axis of angle uniform up to `angle`.
fn offset(rng: &mut ChaCha8Rng, position: f64, angle: f64) -> (Vector3<f64>, UnitQuaternion<f64>) {
    let d = unit(rng) * rng.gen_range(0.0..=position.max(0.0));
    let axis = nalgebra::Unit::new_normalize(unit(rng));
    (
        d,
        UnitQuaternion::from_axis_angle(&axis, rng.gen_range(0.0..=angle.max(0.0))),
    )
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
            .map(|_| offset(&mut rng, self.socket_position, self.socket_angle))
            .collect();
        let bias = (0..joints)
            .map(|_| rng.gen_range(-1.0..=1.0) * self.joint_offset)
            .collect();
        let gains = (0..joints)
            .map(|_| 1.0 + rng.gen_range(-1.0..=1.0) * self.gain_error)
            .collect();
        // Drawn last, so the draws above are what they were before cameras had errors.
        let cameras =
            std::array::from_fn(|_| offset(&mut rng, self.camera_position, self.camera_angle));
        Draw {
            sockets,
            bias,
            gains,
            cameras,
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

#[cfg(test)]
mod tests {
    use super::Perturbation;

    #[test]
    fn camera_errors_leave_every_other_draw_of_a_seed_as_it_was() {
        let p = Perturbation {
            seed: 11,
            socket_position: 0.003,
            socket_angle: 0.03,
            joint_offset: 0.003,
            gain_error: 0.1,
            ..Default::default()
        };
        let with = Perturbation {
            camera_position: 0.002,
            camera_angle: 0.02,
            ..p
        };
        let (a, b) = (p.draw(7, 7), with.draw(7, 7));
        assert_eq!((a.sockets, a.bias, a.gains), (b.sockets, b.bias, b.gains));
        assert!(a
            .cameras
            .iter()
            .all(|(d, r)| d.norm() == 0.0 && r.angle() == 0.0));
        for (d, r) in b.cameras {
            assert!(d.norm() > 0.0 && d.norm() <= 0.002 && r.angle() <= 0.02 + 1e-12);
        }
    }
}

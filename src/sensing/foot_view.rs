//! What a foot's camera sees: the walk's station rendered off-screen through the foot's
//! camera at the simulation's state, the socket's tag found in it, and from the tag's pose the
//! socket's pose relative to the foot — through the camera's and the tag's mounting as the
//! model draws them, whatever the simulated station's errors.
//!
//! A view owns a renderer (its GL context, used only by the thread that made it) on a copy of
//! the simulated model: perturbed sockets are rendered where they are. The copy draws without
//! shadows or multisampling, with the near clipping plane 1 mm from the camera.

use mujoco_rs::prelude::*;
use nalgebra::{Isometry3, UnitQuaternion, Vector3};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use super::intrinsics::Intrinsics;
use super::tag_detector::{TagDetector, TagSighting};
use super::{LostTag, SensingError};
use crate::media::{CameraChoice, FrameState, Renderer};
use crate::model::{Foot, FootCamera, SocketTag, StationModel};

/// Nearest distance the foot camera renders, m.
const NEAR_M: f64 = 0.001;

/// A look through a foot's camera at a socket.
#[derive(Debug, Clone, PartialEq)]
pub struct Sighting {
    /// The socket's latch site relative to the foot's, as estimated from the image.
    pub socket_in_foot: Isometry3<f64>,
    /// The tag as found (its corners, its pose in the camera, the reprojection error).
    pub tag: TagSighting,
}

/// The feet's cameras, rendered on demand.
pub struct FootView {
    renderer: Renderer,
    detector: TagDetector,
    cameras: [FootCamera; 2],
    tags: Vec<Option<SocketTag>>,
    socket_names: Vec<String>,
    bound: usize,
    noise: Option<PixelNoise>,
}

/// Gaussian noise on each pixel of the images a view looks at, drawn from a seeded stream (each
/// look its own draw).
struct PixelNoise {
    sigma: f64,
    rng: ChaCha8Rng,
}

impl PixelNoise {
    /// `rgb` with noise of standard deviation `sigma` (gray levels) on each pixel, the same on
    /// its three channels (so its gray level gets all of it).
    fn apply(&mut self, rgb: &mut [u8]) {
        for px in rgb.chunks_exact_mut(3) {
            // Box–Muller: a standard normal from two uniforms.
            let (u1, u2): (f64, f64) = (self.rng.gen_range(f64::EPSILON..1.0), self.rng.gen());
            let n = self.sigma * (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos();
            for v in px {
                *v = (f64::from(*v) + n).round().clamp(0.0, 255.0) as u8;
            }
        }
    }
}

impl FootView {
    /// A view of `model` (the simulated one, errors included) whose conventions `station`
    /// resolved, rendering `width` × `height` px.
    pub fn new(
        model: &MjModel,
        station: &StationModel,
        width: u32,
        height: u32,
    ) -> Result<Self, SensingError> {
        let [Some(a), Some(b)] = station.cameras.clone() else {
            return Err(SensingError::NoCameras);
        };
        let renderer = Renderer::new(&view_model(model, width, height), width, height, &fixed(&a))
            .map_err(SensingError::Render)?;
        Ok(Self {
            renderer,
            detector: TagDetector::new()?,
            bound: a.id,
            cameras: [a, b],
            tags: station.sockets.iter().map(|s| s.tag.clone()).collect(),
            socket_names: station.socket_names(),
            noise: None,
        })
    }

    /// Adds Gaussian noise of standard deviation `sigma` (gray levels of 255) to every pixel
    /// of the images [`FootView::look`] looks at, drawn from `seed`; 0 turns it off.
    pub fn set_pixel_noise(&mut self, sigma: f64, seed: u64) {
        self.noise = (sigma > 0.0).then(|| PixelNoise {
            sigma,
            // Its own stream: the perturbation's other draws do not move with the looks.
            rng: ChaCha8Rng::seed_from_u64(seed ^ 0x6e6f_6973_655f_7078),
        });
    }

    /// Image size, px.
    pub fn size(&self) -> (u32, u32) {
        self.renderer.size()
    }

    /// What `foot`'s camera sees with the simulation at `qpos`: RGB, rows from the top (without
    /// the pixel noise a look adds).
    pub fn image(&mut self, qpos: &[f64], foot: Foot) -> Result<Vec<u8>, SensingError> {
        let camera = &self.cameras[foot.index()];
        if self.bound != camera.id {
            self.renderer.use_camera(&fixed(camera));
            self.bound = camera.id;
        }
        let state = FrameState {
            index: 0,
            qpos: qpos.to_vec(),
        };
        Ok(self
            .renderer
            .render(&state)
            .map_err(SensingError::Render)?
            .to_vec())
    }

    /// `foot` looks at socket `socket` with the simulation at `qpos`: the socket relative to the
    /// foot as its tag shows it. A tag out of view, hidden or unreadable is
    /// [`SensingError::TagLost`].
    ///
    pub fn look(
        &mut self,
        qpos: &[f64],
        foot: Foot,
        socket: usize,
    ) -> Result<Sighting, SensingError> {
        let mut rgb = self.image(qpos, foot)?;
        if let Some(noise) = &mut self.noise {
            noise.apply(&mut rgb);
        }
        self.find(&rgb, foot, socket)
    }

    /// Socket `socket`'s tag in `rgb`, an image from `foot`'s camera.
    pub fn find(
        &mut self,
        rgb: &[u8],
        foot: Foot,
        socket: usize,
    ) -> Result<Sighting, SensingError> {
        let name = &self.socket_names[socket];
        let tag = self.tags[socket]
            .clone()
            .ok_or_else(|| SensingError::NoTag {
                socket: name.clone(),
            })?;
        let (width, height) = self.size();
        let camera = &self.cameras[foot.index()];
        let k = Intrinsics::from_fovy(camera.fovy_deg, width, height);
        let found = self.detector.find(rgb, width, height, &k, |id| {
            (id == tag.id).then_some(tag.edge_m)
        })?;
        let Some(seen) = found.into_iter().next() else {
            return Err(SensingError::TagLost(LostTag {
                socket: name.clone(),
                tag: tag.id,
                camera: camera.name.clone(),
            }));
        };
        Ok(Sighting {
            socket_in_foot: camera.in_foot * optical() * seen.pose * tag.in_socket.inverse(),
            tag: seen,
        })
    }
}

/// A camera's optical axes (x right, y down, z forward) in MuJoCo's camera axes (x right, y up,
/// looking along −z): a half turn about x.
fn optical() -> Isometry3<f64> {
    Isometry3::from_parts(
        nalgebra::Translation3::identity(),
        UnitQuaternion::from_axis_angle(&Vector3::x_axis(), std::f64::consts::PI),
    )
}

fn fixed(camera: &FootCamera) -> CameraChoice {
    CameraChoice::Fixed {
        id: camera.id,
        name: camera.name.clone(),
    }
}

/// The copy of `model` a foot camera renders: no shadows, no multisampling, an off-screen
/// buffer of at least `width` × `height`, the near plane at [`NEAR_M`].
fn view_model(model: &MjModel, width: u32, height: u32) -> MjModel {
    let mut copy = model.clone();
    let extent = copy.stat().extent.max(1e-9);
    let vis = copy.vis_mut();
    vis.quality.shadowsize = 0;
    vis.quality.offsamples = 0;
    vis.global.offwidth = vis.global.offwidth.max(width as i32);
    vis.global.offheight = vis.global.offheight.max(height as i32);
    vis.map.znear = (NEAR_M / extent) as f32;
    copy
}

#[cfg(test)]
mod tests {
    use nalgebra::{Isometry3, Translation3, Unit, UnitQuaternion, Vector3};

    use super::FootView;
    use crate::model::Foot;
    use crate::sensing::{LostTag, SensingError};
    use crate::sim::Sim;
    use crate::test_support::shipped;

    /// Foot A placed `stand_off` m out along socket s0's axis, moved `lateral` m along the
    /// socket's x, turned `tilt_deg` about a skew axis; the socket's pose relative to the foot.
    fn hover(sim: &mut Sim, stand_off: f64, lateral: f64, tilt_deg: f64) -> Isometry3<f64> {
        let s0 = sim.socket_index("s0").unwrap();
        let axis = Unit::new_normalize(Vector3::new(1.0, 0.5, 0.2));
        let turn = UnitQuaternion::from_axis_angle(&axis, tilt_deg.to_radians());
        let foot = sim.socket_pose(s0)
            * Translation3::new(lateral, 0.0, stand_off)
            * Isometry3::from_parts(Translation3::identity(), turn);
        let q = sim.arm().home(Foot::A).clone();
        sim.set_configuration(&foot, &q);
        sim.foot_pose(Foot::A).inverse() * sim.socket_pose(s0)
    }

    /// Position (mm) and angle (deg) between two poses.
    fn apart(a: &Isometry3<f64>, b: &Isometry3<f64>) -> (f64, f64) {
        let d = (a.translation.vector - b.translation.vector).norm() * 1000.0;
        (d, (a.rotation.inverse() * b.rotation).angle().to_degrees())
    }

    #[test]
    fn the_estimate_is_within_its_bound_at_every_distance_offset_and_tilt_of_a_grid() {
        let mut sim = shipped();
        let mut view = FootView::new(sim.model(), sim.station(), 320, 240).unwrap();
        let s0 = sim.socket_index("s0").unwrap();
        // Bounds (mm, deg) by stand-off: the closing looks are the ones a landing follows.
        let cells = [
            (0.0004, 0.35, 0.7),
            (0.004, 0.35, 0.7),
            (0.02, 0.6, 1.0),
            (0.04, 3.0, 4.5),
        ];
        let mut near_errors = Vector3::zeros();
        let mut near = 0;
        for (stand_off, mm_max, deg_max) in cells {
            for (lateral, tilt) in [(0.0, 0.0), (0.003, 0.0), (0.0, 2.0), (-0.003, 3.0)] {
                let truth = hover(&mut sim, stand_off, lateral, tilt);
                let seen = view.look(sim.qpos(), Foot::A, s0).unwrap();
                let (mm, deg) = apart(&seen.socket_in_foot, &truth);
                let cell = format!("{stand_off} m out, {lateral} m aside, {tilt} deg");
                assert!(
                    mm <= mm_max && deg <= deg_max,
                    "{cell}: {mm:.3} mm {deg:.3} deg"
                );
                assert!(
                    seen.tag.reprojection_px < 0.5,
                    "{cell}: {}",
                    seen.tag.reprojection_px
                );
                if stand_off < 0.01 {
                    near_errors +=
                        seen.socket_in_foot.translation.vector - truth.translation.vector;
                    near += 1;
                }
            }
        }
        // No bias: the errors of the near looks are not one offset repeated.
        let bias_mm = near_errors.norm() / f64::from(near) * 1000.0;
        assert!(bias_mm < 0.1, "mean error {bias_mm:.3} mm");
    }

    #[test]
    fn the_estimate_follows_the_rendered_socket_not_the_drawn_one() {
        // The same hover over a socket moved 2 mm and tilted 1.5 deg in the simulation: the
        // estimate sees the move.
        let (mut sim, s0) = (0..)
            .map(|seed| {
                let mut sim = shipped();
                sim.perturb(&crate::sim::Perturbation {
                    seed,
                    socket_position: 0.002,
                    socket_angle: 1.5f64.to_radians(),
                    ..Default::default()
                });
                let s0 = sim.socket_index("s0").unwrap();
                (sim, s0)
            })
            .find(|(sim, s0)| {
                let (mm, deg) = apart(&sim.socket_pose(*s0), &sim.nominal_socket_pose(*s0));
                mm > 1.0 && deg > 0.5
            })
            .unwrap();
        let mut view = FootView::new(sim.model(), sim.station(), 320, 240).unwrap();
        let truth = hover(&mut sim, 0.004, 0.0, 0.0);
        let seen = view.look(sim.qpos(), Foot::A, s0).unwrap();
        let (mm, deg) = apart(&seen.socket_in_foot, &truth);
        assert!(mm < 0.35 && deg < 0.7, "{mm:.3} mm {deg:.3} deg");
    }

    #[test]
    fn a_tag_out_of_view_is_lost_naming_the_socket_its_tag_and_the_camera() {
        let mut sim = shipped();
        let mut view = FootView::new(sim.model(), sim.station(), 320, 240).unwrap();
        hover(&mut sim, 0.004, 0.0, 0.0);
        let s1 = sim.socket_index("s1").unwrap();
        match view.look(sim.qpos(), Foot::A, s1) {
            Err(SensingError::TagLost(lost)) => assert_eq!(
                lost,
                LostTag {
                    socket: "s1".into(),
                    tag: 1,
                    camera: "foot_a_camera".into()
                }
            ),
            other => panic!("{other:?}"),
        }
    }

    #[test]
    fn a_camera_mounted_off_its_drawing_misleads_the_estimate_by_its_mounting_error() {
        // Only the cameras' mounts are off, by up to 2 mm: the estimate, which takes the camera
        // as drawn, is off by about the camera's displacement.
        let p = crate::sim::Perturbation {
            seed: 5,
            camera_position: 0.002,
            ..Default::default()
        };
        let mut sim = shipped();
        let nominal = sim.station().cameras[0].clone().unwrap();
        sim.perturb(&p);
        let m = sim.model();
        let moved = (nalgebra::Vector3::from(m.cam_pos()[nominal.id])
            - nominal_camera_pos(&nominal))
        .norm()
            * 1000.0;
        assert!(moved > 0.5, "the draw moved the camera {moved} mm");
        let mut view = FootView::new(sim.model(), sim.station(), 320, 240).unwrap();
        let s0 = sim.socket_index("s0").unwrap();
        let truth = hover(&mut sim, 0.004, 0.0, 0.0);
        let seen = view.look(sim.qpos(), Foot::A, s0).unwrap();
        let (mm, _) = apart(&seen.socket_in_foot, &truth);
        assert!(
            (mm - moved).abs() < 0.35,
            "{mm:.3} mm off, the camera {moved:.3} mm"
        );
    }

    /// Where the model draws `camera` in its foot's body (the shipped foot's body is its latch).
    fn nominal_camera_pos(camera: &crate::model::FootCamera) -> nalgebra::Vector3<f64> {
        camera.in_foot.translation.vector
    }

    #[test]
    fn pixel_noise_is_drawn_from_its_seed_and_the_tag_is_still_found() {
        let mut sim = shipped();
        let s0 = sim.socket_index("s0").unwrap();
        let truth = hover(&mut sim, 0.004, 0.0, 0.0);
        let look = |sigma: f64, seed: u64| {
            let mut view = FootView::new(sim.model(), sim.station(), 320, 240).unwrap();
            view.set_pixel_noise(sigma, seed);
            view.look(sim.qpos(), Foot::A, s0).unwrap().socket_in_foot
        };
        let (a, b, c) = (look(6.0, 1), look(6.0, 1), look(6.0, 2));
        assert_eq!(a, b, "the same seed, the same look");
        assert_ne!(a, c, "another seed, other noise");
        assert_ne!(a, look(0.0, 1), "the noise changed what was seen");
        for seen in [a, c] {
            let (mm, deg) = apart(&seen, &truth);
            assert!(mm < 0.5 && deg < 1.0, "{mm:.3} mm {deg:.3} deg");
        }
    }
}

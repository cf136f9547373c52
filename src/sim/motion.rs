//! How far the arm can have moved between two of its configurations: an upper bound on the
//! displacement of every point of its geoms, from the change of its root pose and joint
//! angles. It lets a clearance watch skip a measurement that cannot give a smaller distance
//! than one already seen (conservative advancement).

use mujoco_rs::prelude::*;

use super::Sim;
use crate::model::Arm;

/// The arm's configuration at one moment: root position, root orientation (w, x, y, z) and
/// joint angles (model order).
#[derive(Debug, Clone, PartialEq)]
pub struct ArmPose {
    root: [f64; 7],
    joints: Vec<f64>,
}

/// Upper bounds on how far points of the arm moved, m.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MotionBound {
    /// Any point, in the world (changes the distance to the station by at most this).
    pub world: f64,
    /// Any point relative to any other link (changes a distance between links by at most
    /// this).
    pub links: f64,
}

/// The largest distance from any joint axis of the arm to any point of its geoms, m: the
/// body offsets along the arm summed, plus the farthest geom surface from its body's origin
/// and the largest joint anchor offset.
pub(super) fn arm_extent(model: &MjModel, arm: &Arm) -> f64 {
    let is_arm = |b: usize| arm.is_arm_body(b);
    let norm = |v: &[f64; 3]| (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
    let bodies: f64 = (0..model.ffi().nbody as usize)
        .filter(|&b| is_arm(b))
        .map(|b| norm(&model.body_pos()[b]))
        .sum();
    let geom = (0..model.ffi().ngeom as usize)
        .filter(|&g| is_arm(model.geom_bodyid()[g] as usize))
        .map(|g| norm(&model.geom_pos()[g]) + model.geom_rbound()[g])
        .fold(0.0, f64::max);
    let anchor = (0..model.ffi().njnt as usize)
        .filter(|&j| is_arm(model.jnt_bodyid()[j] as usize))
        .map(|j| norm(&model.jnt_pos()[j]))
        .fold(0.0, f64::max);
    bodies + geom + anchor
}

/// Rotation angle between unit quaternions `a` and `b` (w, x, y, z), bounded from above:
/// `θ ≤ π·min(|a − b|, |a + b|)`.
fn angle_bound(a: &[f64], b: &[f64]) -> f64 {
    let (mut minus, mut plus) = (0.0, 0.0);
    for (x, y) in a.iter().zip(b) {
        minus += (x - y) * (x - y);
        plus += (x + y) * (x + y);
    }
    std::f64::consts::PI * minus.min(plus).sqrt()
}

impl Sim {
    /// The largest distance from any joint axis of the arm to any point of its geoms, m: turning
    /// the joints by `Δq` moves no point of the arm (in the world, with the base held, or
    /// relative to another link) by more than this times `Σ|Δqᵢ|`.
    pub fn arm_extent(&self) -> f64 {
        self.arm_extent
    }

    /// The arm's configuration now.
    pub fn arm_pose(&self) -> ArmPose {
        let qpos = self.data.qpos();
        let adr = self.station.arm.root_qpos();
        let mut root = [0.0; 7];
        root.copy_from_slice(&qpos[adr..adr + 7]);
        let joints = self
            .station
            .arm
            .joints()
            .iter()
            .map(|j| qpos[j.qpos_adr])
            .collect();
        ArmPose { root, joints }
    }

    /// How far points of the arm can have moved since `then`.
    pub fn motion_since(&self, then: &ArmPose) -> MotionBound {
        let now = self.arm_pose();
        let joints: f64 = now
            .joints
            .iter()
            .zip(&then.joints)
            .map(|(a, b)| (a - b).abs())
            .sum();
        let dp = (0..3)
            .map(|i| (now.root[i] - then.root[i]).powi(2))
            .sum::<f64>()
            .sqrt();
        let turn = angle_bound(&now.root[3..], &then.root[3..]);
        MotionBound {
            world: dp + self.arm_extent * (turn + joints),
            links: self.arm_extent * joints,
        }
    }
}

#[cfg(test)]
mod tests {
    use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
    use rand::{Rng, SeedableRng};

    use super::angle_bound;
    use crate::model::ModelJoints;
    use crate::sim::Sim;
    use crate::test_support::{shipped, shipped_xml};

    /// A bent posture (no joint at zero, so sums and differences of angles differ).
    const Q: [f64; 7] = [0.3, -0.2, 0.5, 1.0, -0.4, 0.2, 0.1];

    /// The arm's geoms (id, world centre) and its joint anchors (world).
    type ArmPoints = (Vec<(usize, Vector3<f64>)>, Vec<Vector3<f64>>);

    /// World positions of the arm's geom centres and joint anchors.
    fn arm_points(sim: &Sim) -> ArmPoints {
        let (m, arm) = (sim.model(), sim.arm());
        let geoms = (0..m.ffi().ngeom as usize)
            .filter(|&g| arm.is_arm_body(m.geom_bodyid()[g] as usize))
            .map(|g| (g, Vector3::from(sim.data.geom_xpos()[g])))
            .collect();
        let anchors = (0..m.ffi().njnt as usize)
            .filter(|&j| arm.is_arm_body(m.jnt_bodyid()[j] as usize))
            .map(|j| Vector3::from(sim.data.xanchor()[j]))
            .collect();
        (geoms, anchors)
    }

    #[test]
    fn a_shift_of_the_whole_arm_moves_points_by_its_length_and_links_not_at_all() {
        let mut sim = shipped();
        let root = Isometry3::translation(0.1, 0.2, 0.3);
        sim.set_configuration(&root, &ModelJoints::new(Q));
        let then = sim.arm_pose();
        sim.set_configuration(
            &(Translation3::new(0.03, -0.04, 0.0) * root),
            &ModelJoints::new(Q),
        );
        let moved = sim.motion_since(&then);
        assert!((moved.world - 0.05).abs() < 1e-12, "{moved:?}");
        assert_eq!(moved.links, 0.0);
    }

    #[test]
    fn turning_joints_bounds_both_motions_by_the_extent_times_the_angles_turned() {
        let mut sim = shipped();
        let root = Isometry3::translation(0.1, 0.2, 0.3);
        sim.set_configuration(&root, &ModelJoints::new(Q));
        let then = sim.arm_pose();
        let mut q = ModelJoints::new(Q);
        q[1] += 0.01;
        q[3] -= 0.02;
        sim.set_configuration(&root, &q);
        let moved = sim.motion_since(&then);
        let expected = sim.arm_extent * 0.03;
        assert!((moved.links - expected).abs() < 1e-12, "{moved:?}");
        assert!((moved.world - expected).abs() < 1e-12, "{moved:?}");
    }

    #[test]
    fn the_motion_bound_is_above_how_far_every_geom_moved() {
        // Random pairs of configurations, root turned and shifted, joints turned: no geom centre
        // moved farther than `world`, no distance between two of them changed by more than
        // `links`.
        let mut sim = shipped();
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
        for _ in 0..200 {
            let scale = rng.gen_range(0.001..0.5);
            let draw = |rng: &mut rand_chacha::ChaCha8Rng, r: f64| -> Vec<f64> {
                (0..7).map(|_| rng.gen_range(-r..r)).collect()
            };
            let q0 = ModelJoints::new(draw(&mut rng, 2.0));
            let dq = draw(&mut rng, scale);
            let q1: ModelJoints = q0.iter().zip(&dq).map(|(a, b)| a + b).collect();
            let r0 = Isometry3::new(
                Vector3::from_iterator(draw(&mut rng, 0.3).into_iter().take(3)),
                Vector3::from_iterator(draw(&mut rng, 3.0).into_iter().take(3)),
            );
            let turn = UnitQuaternion::from_scaled_axis(Vector3::from_iterator(
                draw(&mut rng, scale).into_iter().take(3),
            ));
            let shift = Translation3::from(Vector3::from_iterator(
                draw(&mut rng, scale).into_iter().take(3),
            ));
            let joints_only = rng.gen_bool(0.5);
            let r1 = if joints_only {
                r0
            } else {
                shift * Isometry3::from_parts(r0.translation, turn * r0.rotation)
            };
            sim.set_configuration(&r0, &q0);
            let then = sim.arm_pose();
            let (g0, _) = arm_points(&sim);
            sim.set_configuration(&r1, &q1);
            let moved = sim.motion_since(&then);
            let (g1, _) = arm_points(&sim);
            for ((ga, a0), (_, a1)) in g0.iter().zip(&g1) {
                let d = (a1 - a0).norm();
                assert!(d <= moved.world + 1e-12, "geom {ga}: {d} > {moved:?}");
                for ((gb, b0), (_, b1)) in g0.iter().zip(&g1) {
                    let change = ((a1 - b1).norm() - (a0 - b0).norm()).abs();
                    assert!(
                        change <= moved.links + 1e-12,
                        "geoms {ga}, {gb}: {change} > {moved:?}"
                    );
                }
            }
        }
    }

    /// The shipped arm with an elbow out of line: the elbow link offset (0.06, -0.09, 0.18) from
    /// the shoulder pitch (0.21 m), the upper boom's centre at (0.03, 0.04, 0.12) (0.13 m), the
    /// elbow joint's anchor at (0.003, 0.004, 0.012) in its link (0.013 m).
    fn skewed() -> Sim {
        let xml = shipped_xml();
        let edits = [
            (
                r#"<body name="elbow_link" pos="0 0 0.215">"#,
                r#"<body name="elbow_link" pos="0.06 -0.09 0.18">"#,
            ),
            (
                r#"name="upper_boom" class="boom" fromto="0 0 0.015 0 0 0.2""#,
                r#"name="upper_boom" class="boom" fromto="0.03 0.04 0.0275 0.03 0.04 0.2125""#,
            ),
            (
                r#"<joint name="elbow_pitch""#,
                r#"<joint name="elbow_pitch" pos="0.003 0.004 0.012""#,
            ),
        ];
        let xml = edits.iter().fold(xml, |x, (from, to)| {
            assert!(x.contains(from), "{from}");
            x.replace(from, to)
        });
        Sim::from_xml_str(&xml, &Default::default()).unwrap()
    }

    #[test]
    fn the_extent_is_the_offsets_summed_with_the_farthest_geom_and_anchor() {
        // Body offsets of foot A (0.115, from the world) and its chain: 0.025 + 0.035 + 0.035 +
        // 0.21 + 0.215 + 0.035 + 0.035 + 0.025; the farthest geom surface: the upper boom's
        // centre plus its bounding radius (a cylinder 0.011 m in radius, 0.0925 m in half
        // length); the one joint anchor off its axis origin.
        let bodies = 0.115 + 0.025 + 0.035 + 0.035 + 0.21 + 0.215 + 0.035 + 0.035 + 0.025;
        let expected = bodies + (0.13 + 0.011f64.hypot(0.0925)) + 0.013;
        let sim = skewed();
        assert!(
            (sim.arm_extent - expected).abs() < 1e-9,
            "{} != {expected}",
            sim.arm_extent
        );
    }

    #[test]
    fn the_extent_reaches_every_geom_surface_from_every_joint_anchor() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
        for mut sim in [shipped(), skewed()] {
            let rbound = sim.model().geom_rbound().to_vec();
            let mut farthest = 0.0f64;
            for k in 0..100 {
                let q: ModelJoints = if k == 0 {
                    ModelJoints::new([0.0; 7])
                } else {
                    (0..7).map(|_| rng.gen_range(-2.5..2.5)).collect()
                };
                sim.set_configuration(&Isometry3::identity(), &q);
                let (geoms, anchors) = arm_points(&sim);
                for x in &anchors {
                    for (g, p) in &geoms {
                        farthest = farthest.max((p - x).norm() + rbound[*g]);
                    }
                }
            }
            assert!(
                farthest <= sim.arm_extent,
                "{farthest} > {}",
                sim.arm_extent
            );
        }
    }

    #[test]
    fn the_angle_bound_is_above_the_rotation_angle() {
        for deg in [0.0f64, 1.0, 30.0, 90.0, 179.0, 270.0] {
            let h = deg.to_radians() / 2.0;
            let (a, b) = ([1.0, 0.0, 0.0, 0.0], [h.cos(), 0.0, h.sin(), 0.0]);
            let angle = deg
                .to_radians()
                .min(std::f64::consts::TAU - deg.to_radians());
            let bound = angle_bound(&a, &b);
            assert!(bound >= angle - 1e-12, "{deg}: {bound} < {angle}");
            assert!(bound <= 2.0 * angle + 1e-12, "{deg}: {bound} loose");
        }
    }
}

//! Forward kinematics from the D-H table agrees with MuJoCo's own poses of the latch sites,
//! from either foot as base, for many random joint vectors.

mod common;

use nalgebra::{Isometry3, Vector3};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use stationarm::kinematics::{pose_error, stationarm_chain};
use stationarm::sim::{Foot, Sim};

#[test]
fn fk_matches_mujoco() {
    let mut sim = Sim::load(std::path::Path::new(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/models/stationarm.xml"
    )))
    .unwrap();
    let a_to_b = stationarm_chain();
    let b_to_a = a_to_b.reversed();
    let mut rng = ChaCha8Rng::seed_from_u64(42);
    let mut worst: f64 = 0.0;
    for _ in 0..500 {
        let q: [f64; 7] = std::array::from_fn(|i| {
            let (lo, hi) = a_to_b.joints[i].limits;
            rng.gen_range(lo..hi)
        });
        let root = Isometry3::new(
            Vector3::new(
                rng.gen_range(-1.0..1.0),
                rng.gen_range(-1.0..1.0),
                rng.gen_range(-1.0..1.0),
            ),
            Vector3::new(
                rng.gen_range(-2.0..2.0),
                rng.gen_range(-2.0..2.0),
                rng.gen_range(-2.0..2.0),
            ),
        );
        sim.set_configuration(&root, &q);
        let (pa, pb) = (sim.foot_pose(Foot::A), sim.foot_pose(Foot::B));
        let mut q_rev = q;
        q_rev.reverse();
        for (measured, predicted) in [
            (pa.inverse() * pb, a_to_b.fk(&q)),
            (pb.inverse() * pa, b_to_a.fk(&q_rev)),
        ] {
            let e = pose_error(&predicted, &measured);
            let (p, r) = (e.fixed_rows::<3>(0).norm(), e.fixed_rows::<3>(3).norm());
            assert!(
                p < 1e-9 && r < 1e-9,
                "FK differs from MuJoCo by {p:e} m, {r:e} rad at q = {q:?}"
            );
            worst = worst.max(p).max(r);
        }
    }
    eprintln!("worst FK disagreement: {worst:.2e}");
}

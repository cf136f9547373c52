//! The chain read from the model agrees with MuJoCo's own poses of the latch sites, from either
//! foot as base, for many random joint vectors — for every shipped model; the stationarm's
//! documented D-H table agrees with the chain read from its model.

use nalgebra::{Isometry3, Vector3};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use stationarm::kinematics::{pose_error, DhTable};
use stationarm::model::{Foot, ModelJoints};
use stationarm::sim::Sim;

use crate::support;

fn check_model(path: &std::path::Path, spec: &stationarm::model::ArmSpec) -> f64 {
    let mut sim = Sim::load_with(path, spec).unwrap();
    let a_to_b = sim.arm().chain(Foot::A).clone();
    let b_to_a = sim.arm().chain(Foot::B).clone();
    let mut rng = ChaCha8Rng::seed_from_u64(42);
    let mut worst: f64 = 0.0;
    for _ in 0..500 {
        let q: ModelJoints = a_to_b
            .joints()
            .iter()
            .map(|j| rng.gen_range(j.limits.0.max(-3.0)..j.limits.1.min(3.0)))
            .collect();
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
        for (measured, predicted) in [
            (pa.inverse() * pb, a_to_b.fk(&q.to_chain(Foot::A)).unwrap()),
            (pb.inverse() * pa, b_to_a.fk(&q.to_chain(Foot::B)).unwrap()),
        ] {
            let e = pose_error(&predicted, &measured);
            let (p, r) = (e.fixed_rows::<3>(0).norm(), e.fixed_rows::<3>(3).norm());
            assert!(
                p < 1e-9 && r < 1e-9,
                "{}: FK differs from MuJoCo by {p:e} m, {r:e} rad at q = {q:?}",
                path.display()
            );
            worst = worst.max(p).max(r);
        }
    }
    worst
}

#[test]
fn fk_matches_mujoco_for_every_shipped_model() {
    for (model, spec) in support::models() {
        let worst = check_model(&model, &spec);
        eprintln!("{}: worst FK disagreement {worst:.2e}", model.display());
    }
}

#[test]
fn dh_table_matches_model() {
    let sim = Sim::load(&support::model_path()).unwrap();
    let table = DhTable::from_toml_str(stationarm::kinematics::fixtures::STATIONARM_DH).unwrap();
    let chain = table.to_chain().unwrap();
    let samples: Vec<Vec<f64>> = (0..50)
        .map(|k| {
            (0..7)
                .map(|j| ((k * 7 + j) as f64 * 0.37).sin() * 2.0)
                .collect()
        })
        .collect();
    let (dp, dr) = chain
        .disagreement(sim.arm().chain(Foot::A), &samples)
        .unwrap();
    assert!(dp < 1e-9 && dr < 1e-9, "{dp:e} m {dr:e} rad");
}

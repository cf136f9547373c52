//! IK round trip on every shipped arm, both feet as base: random reachable poses (FK of random
//! joint vectors within limits), solved from other random joint vectors; ≥ 99.9 % solved with
//! residuals ≤ 1e-9 within limits; an unreachable pose is a typed error.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use stationarm::kinematics::{pose_error, Chain, IkError, IkSolver};
use stationarm::model::Foot;
use stationarm::sim::Sim;

use crate::support;

const TRIALS: usize = 1000;

fn sample(chain: &Chain, rng: &mut ChaCha8Rng) -> Vec<f64> {
    chain
        .joints()
        .iter()
        .map(|j| rng.gen_range(j.limits.0.max(-3.1)..j.limits.1.min(3.1)))
        .collect()
}

#[test]
fn ik_round_trip_success_rate_on_every_model() {
    let solver = IkSolver::default();
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    for (model, spec) in support::models() {
        let sim = Sim::load_with(&model, &spec).unwrap();
        for base in Foot::BOTH {
            let chain = sim.arm().chain(base);
            let (mut solved, mut worst) = (0, 0.0f64);
            let t0 = std::time::Instant::now();
            for _ in 0..TRIALS {
                let (q_true, q_start) = (sample(chain, &mut rng), sample(chain, &mut rng));
                let target = chain.fk(&q_true).unwrap();
                if let Ok(sol) = solver.solve(chain, &target, &q_start) {
                    assert!(chain.within_limits(&sol.q, 1e-12));
                    let e = pose_error(&chain.fk(&sol.q).unwrap(), &target);
                    let (p, r) = (e.fixed_rows::<3>(0).norm(), e.fixed_rows::<3>(3).norm());
                    assert!(p <= 1e-9 && r <= 1e-9, "residual {p} m {r} rad");
                    worst = worst.max(p).max(r);
                    solved += 1;
                }
            }
            let rate = solved as f64 / TRIALS as f64;
            eprintln!(
                "{} from foot {base}: {solved}/{TRIALS} ({:.2}%), worst residual {worst:.1e}, {:.0} us/solve",
                model.display(),
                rate * 100.0,
                t0.elapsed().as_secs_f64() * 1e6 / TRIALS as f64
            );
            assert!(rate >= 0.999, "{}: IK success rate {rate}", model.display());
        }
    }
}

#[test]
fn unreachable_pose_is_a_typed_error() {
    let sim = Sim::load(&support::model_path()).unwrap();
    let chain = sim.arm().chain(Foot::A);
    // Within the reach bound but pointing the foot where the arm cannot turn it.
    let target = nalgebra::Isometry3::new(
        nalgebra::Vector3::new(0.0, 0.0, 0.6),
        nalgebra::Vector3::new(std::f64::consts::FRAC_PI_2, 0.0, 0.0),
    );
    match IkSolver::default().solve(chain, &target, &[0.0; 7]) {
        Err(IkError::Unreachable {
            position_residual_m,
            orientation_residual_rad,
            attempts,
        }) => {
            assert!(attempts > 0);
            assert!(position_residual_m > 1e-6 || orientation_residual_rad > 1e-6);
        }
        other => panic!("expected Unreachable, got {other:?}"),
    }
}

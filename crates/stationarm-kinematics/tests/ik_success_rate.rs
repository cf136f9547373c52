//! Statistical quality of the numeric IK on the stationarm: random reachable poses (FK of
//! random joint vectors within limits) solved for the full 6-D pose from other random joint
//! vectors, with the default options, from either end of the arm.

// Test code unwraps: a panic is a failing test with its message.
#![allow(clippy::unwrap_used)]

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use stationarm_kinematics::{fixtures, pose_error, Chain, IkSolver};

const TRIALS: usize = 2000;

fn random_q(chain: &Chain, rng: &mut ChaCha8Rng) -> Vec<f64> {
    chain
        .joints()
        .iter()
        .map(|j| rng.gen_range(j.limits.0..=j.limits.1))
        .collect()
}

/// Fraction of `TRIALS` random poses solved to 1e-9 m and 1e-9 rad within limits.
fn success_rate(chain: &Chain, seed: u64) -> f64 {
    let solver = IkSolver::default();
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut solved = 0;
    for _ in 0..TRIALS {
        let q_true = random_q(chain, &mut rng);
        let q_start = random_q(chain, &mut rng);
        let target = chain.fk(&q_true).unwrap();
        let Ok(sol) = solver.solve(chain, &target, &q_start) else {
            continue;
        };
        let e = pose_error(&chain.fk(&sol.q).unwrap(), &target);
        let (p, r) = (e.fixed_rows::<3>(0).norm(), e.fixed_rows::<3>(3).norm());
        if p <= 1e-9 && r <= 1e-9 && chain.within_limits(&sol.q, 0.0) {
            solved += 1;
        }
    }
    solved as f64 / TRIALS as f64
}

#[test]
fn full_pose_success_rate_from_foot_a() {
    let rate = success_rate(&fixtures::stationarm(), 11);
    assert!(rate >= 0.999, "success rate {rate}");
}

#[test]
fn full_pose_success_rate_from_foot_b() {
    let rate = success_rate(&fixtures::stationarm().reversed(), 12);
    assert!(rate >= 0.999, "success rate {rate}");
}

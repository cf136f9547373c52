//! IK round trip: random reachable poses (FK of random joint vectors within limits), solved
//! from other random joint vectors, from either foot as base.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use stationarm::kinematics::{stationarm_chain, IkError, IkSolver};

const TRIALS: usize = 2000;

#[test]
fn ik_round_trip_success_rate() {
    let solver = IkSolver::default();
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    for chain in [stationarm_chain(), stationarm_chain().reversed()] {
        let mut solved = 0;
        let mut worst = (0.0f64, 0.0f64);
        let t0 = std::time::Instant::now();
        for _ in 0..TRIALS {
            let q_true: Vec<f64> = chain
                .joints
                .iter()
                .map(|j| rng.gen_range(j.limits.0..j.limits.1))
                .collect();
            let q_start: Vec<f64> = chain
                .joints
                .iter()
                .map(|j| rng.gen_range(j.limits.0..j.limits.1))
                .collect();
            let target = chain.fk(&q_true);
            if let Ok(sol) = solver.solve(&chain, &target, &q_start) {
                assert!(chain.within_limits(&sol.q, 1e-12));
                let e = stationarm::kinematics::pose_error(&chain.fk(&sol.q), &target);
                let (p, r) = (e.fixed_rows::<3>(0).norm(), e.fixed_rows::<3>(3).norm());
                assert!(p <= 1e-6 && r <= 1e-6, "residual {p} m {r} rad");
                worst = (worst.0.max(p), worst.1.max(r));
                solved += 1;
            }
        }
        let rate = solved as f64 / TRIALS as f64;
        eprintln!("IK solved {solved}/{TRIALS} ({:.2}%), worst residual {:.1e} m {:.1e} rad, {:.0} us/solve",
            rate * 100.0, worst.0, worst.1, t0.elapsed().as_secs_f64() * 1e6 / TRIALS as f64);
        assert!(rate >= 0.999, "IK success rate {rate}");
    }
}

#[test]
fn unreachable_pose_is_a_typed_error() {
    let chain = stationarm_chain();
    // Within the reach bound but pointing the foot where the arm cannot turn it: the tip
    // 0.6 m straight up yet facing sideways.
    let target = nalgebra::Isometry3::new(
        nalgebra::Vector3::new(0.0, 0.0, 0.6),
        nalgebra::Vector3::new(std::f64::consts::FRAC_PI_2, 0.0, 0.0),
    );
    match IkSolver::default().solve(&chain, &target, &[0.0; 7]) {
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

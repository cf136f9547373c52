//! The home posture with the roles of the feet swapped: for foot B as base, the configuration
//! that puts foot A, seen from foot B, where the `home` keyframe puts foot B seen from foot A.
//!
//! Derived, never hard-coded: first from the arm's symmetry — a sign per joint such that
//! `chain_b.fk(s ⊙ q) == chain_a.fk(q)` for random `q` (chain B's joint `i` is the model's joint
//! `n−1−i`), verified to 1e-9 — and, for an arm that is not symmetric, by IK from that guess.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use stationarm_kinematics::{Chain, IkSolver};

use super::{ChainJoints, Foot, ModelError, ModelJoints};

/// Largest pose disagreement accepted, m and rad.
const TOLERANCE: f64 = 1e-9;

fn pose_gap(a: &nalgebra::Isometry3<f64>, b: &nalgebra::Isometry3<f64>) -> f64 {
    let dp = (a.translation.vector - b.translation.vector).norm();
    dp.max((a.rotation.inverse() * b.rotation).angle())
}

fn sample(chain: &Chain, rng: &mut ChaCha8Rng) -> Vec<f64> {
    chain
        .joints()
        .iter()
        .map(|j| {
            let (lo, hi) = (j.limits.0.max(-3.0), j.limits.1.min(3.0));
            if lo < hi {
                rng.gen_range(lo..hi)
            } else {
                lo
            }
        })
        .collect()
}

/// Signs `s` with `chain_b.fk(s ⊙ q) == chain_a.fk(q)` for all `q`, if the arm has them
/// (checked on 8 random configurations; arms of up to 12 joints).
pub fn symmetry_signs(chain_a: &Chain, chain_b: &Chain) -> Option<Vec<f64>> {
    let n = chain_a.dof();
    if n > 12 || chain_b.dof() != n {
        return None;
    }
    let mut rng = ChaCha8Rng::seed_from_u64(0x4d49_5252);
    let samples: Vec<Vec<f64>> = (0..8).map(|_| sample(chain_a, &mut rng)).collect();
    let targets: Vec<_> = samples
        .iter()
        .map(|q| chain_a.fk(q).ok())
        .collect::<Option<_>>()?;
    (0u32..1 << n).find_map(|mask| {
        let signs: Vec<f64> = (0..n)
            .map(|i| if mask >> i & 1 == 1 { -1.0 } else { 1.0 })
            .collect();
        let fits = samples.iter().zip(&targets).all(|(q, t)| {
            let x: Vec<f64> = q.iter().zip(&signs).map(|(v, s)| v * s).collect();
            chain_b.fk(&x).is_ok_and(|p| pose_gap(&p, t) <= TOLERANCE)
        });
        fits.then_some(signs)
    })
}

/// The home posture for foot B as base, model order (foot A to foot B), from the keyframe's
/// `home_a` (chain order from foot A). `solver` is used only for an arm without symmetry; its task says
/// which components of the pose the mirrored posture must match.
pub fn home_for_b(
    chain_a: &Chain,
    chain_b: &Chain,
    home_a: &ChainJoints,
    solver: &IkSolver,
) -> Result<ModelJoints, ModelError> {
    let target = chain_a.fk(home_a)?;
    let guess: Vec<f64> = match symmetry_signs(chain_a, chain_b) {
        Some(signs) => home_a.iter().zip(&signs).map(|(v, s)| v * s).collect(),
        None => home_a.to_vec(),
    };
    let in_b_order = match chain_b.fk(&guess) {
        Ok(p) if pose_gap(&p, &target) <= TOLERANCE && chain_b.within_limits(&guess, 1e-12) => {
            guess
        }
        _ => {
            let sol = solver
                .solve(chain_b, &target, &guess)
                .map_err(|e| ModelError::Mirror {
                    reason: format!(
                        "the arm is not symmetric and IK found no mirrored posture ({e})"
                    ),
                })?;
            // Judged on what the arm's task asks for: a 5-joint arm with a position-and-axis
            // task leaves the roll about the axis free.
            let gap = sol.position_residual.max(sol.orientation_residual);
            if gap > TOLERANCE {
                return Err(ModelError::Mirror {
                    reason: format!("the best mirrored posture is {gap:.1e} off"),
                });
            }
            sol.q
        }
    };
    Ok(ChainJoints::new(in_b_order).into_model(Foot::B))
}

#[cfg(test)]
mod tests {
    use super::*;
    use stationarm_kinematics::fixtures;

    #[test]
    fn the_stationarm_is_symmetric_with_its_two_yaws_negated() {
        let a = fixtures::stationarm();
        let signs = symmetry_signs(&a, &a.reversed()).unwrap();
        assert_eq!(signs, [1.0, -1.0, 1.0, 1.0, 1.0, -1.0, 1.0]);
    }

    #[test]
    fn the_mirrored_home_puts_the_feet_where_they_were() {
        let a = fixtures::stationarm();
        let b = a.reversed();
        use std::f64::consts::PI;
        let home = ChainJoints::new([0.0, 0.0, PI / 6.0, 1.7453293, 0.8726646, 0.0, 0.0]);
        let m = home_for_b(&a, &b, &home, &IkSolver::default()).unwrap();
        let from_b = m.to_chain(Foot::B);
        assert!(pose_gap(&b.fk(&from_b).unwrap(), &a.fk(&home).unwrap()) < 1e-12);
    }
}

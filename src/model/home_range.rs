//! The `home` keyframe checked against the joints' ranges: a posture outside them would first
//! show as a planner failure mid-route. Continuous joints take any angle.

use stationarm_kinematics::Chain;

use super::ModelError;

/// How far past a limit a keyframe value may lie, rad (a range written in degrees and a value
/// written in radians to seven decimals differ by a few 1e-8).
pub const TOLERANCE: f64 = 1e-6;

/// Checks `home` (model order, rad) against the ranges of `chain` (foot A's, model order).
pub fn check(chain: &Chain, home: &[f64]) -> Result<(), ModelError> {
    for (joint, &q) in chain.joints().iter().zip(home) {
        let (lo, hi) = joint.limits;
        if !(q >= lo - TOLERANCE && q <= hi + TOLERANCE) {
            return Err(ModelError::HomeOutsideRange {
                joint: joint.name.clone(),
                value_deg: q.to_degrees(),
                range: (lo.to_degrees(), hi.to_degrees()),
            });
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use stationarm_kinematics::fixtures;

    use super::{check, TOLERANCE};
    use crate::model::ModelError;

    #[test]
    fn a_value_at_a_limit_is_within_and_one_past_it_is_named() {
        let chain = fixtures::stationarm();
        let mut q = vec![0.0; chain.dof()];
        let (_, hi) = chain.joints()[3].limits;
        q[3] = hi + 0.5 * TOLERANCE;
        check(&chain, &q).unwrap();
        q[3] = hi + 2.0 * TOLERANCE;
        match check(&chain, &q) {
            Err(e @ ModelError::HomeOutsideRange { .. }) => {
                assert!(
                    e.to_string()
                        .contains(&format!("`{}`", chain.joints()[3].name)),
                    "{e}"
                )
            }
            other => panic!("{other:?}"),
        }
        q[3] = f64::NAN;
        assert!(check(&chain, &q).is_err(), "NaN is in no range");
    }
}

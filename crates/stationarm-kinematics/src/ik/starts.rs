//! Start configurations of the multi-start search: the current configuration first, then
//! random ones drawn from a generator seeded by a hash of the call itself ([the IK
//! guide](crate::ik_guide), §2).

use nalgebra::Isometry3;
use rand::Rng;
use rand_chacha::ChaCha8Rng;

use super::task::Task;
use crate::chain::Chain;

const PI: f64 = std::f64::consts::PI;
const TAU: f64 = std::f64::consts::TAU;

/// SplitMix64's finaliser (Steele, Lea, Flood, "Fast splittable pseudorandom number
/// generators", OOPSLA 2014).
fn mix(mut z: u64) -> u64 {
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^ (z >> 31)
}

/// Folds 64-bit words into a hash, order-sensitive.
fn fold(h: u64, words: impl IntoIterator<Item = u64>) -> u64 {
    words
        .into_iter()
        .fold(h, |h, w| mix(h.wrapping_add(0x9e37_79b9_7f4a_7c15) ^ w))
}

/// The 64-bit words that identify a task.
fn task_words(task: &Task) -> Vec<u64> {
    match task {
        Task::Pose => vec![0],
        Task::Position => vec![1],
        Task::PositionAxis { axis } => {
            let mut w = vec![2];
            w.extend(axis.iter().map(|v| v.to_bits()));
            w
        }
    }
}

/// The seed of one call's random starts.
pub(crate) fn call_seed(seed: u64, target: &Isometry3<f64>, task: &Task, q: &[f64]) -> u64 {
    let pose = target
        .translation
        .vector
        .iter()
        .chain(target.rotation.coords.iter())
        .map(|v| v.to_bits());
    let h = fold(mix(seed), pose);
    let h = fold(h, task_words(task));
    fold(h, q.iter().map(|v| v.to_bits()))
}

/// The finite interval a random start draws a joint's value from: its whole range when that
/// is finite and at most two turns wide, else one turn `[center − π, center + π]` around the
/// reference value (every angle once, near the current winding), slid inside a finite limit.
fn sample_interval(lo: f64, hi: f64, center: f64) -> (f64, f64) {
    if lo.is_finite() && hi.is_finite() && hi - lo <= 2.0 * TAU {
        return (lo, hi);
    }
    let c = if center.is_finite() { center } else { 0.0 };
    let (mut a, mut b) = (c - PI, c + PI);
    if b > hi {
        (a, b) = (hi - TAU, hi);
    }
    if a < lo {
        (a, b) = (lo, lo + TAU);
    }
    (a, b.min(hi))
}

/// A random configuration within limits: each joint uniform on
/// [`sample_interval`]`(lower, upper, q_ref_i)`.
pub(crate) fn random_start(rng: &mut ChaCha8Rng, chain: &Chain, q_ref: &[f64]) -> Vec<f64> {
    let joints = chain.joints().iter().zip(q_ref);
    joints
        .map(|(j, &c)| match sample_interval(j.limits.0, j.limits.1, c) {
            (a, b) if a < b => rng.gen_range(a..=b),
            (a, _) => a,
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_seed_depends_on_every_input() {
        let t = Isometry3::translation(0.1, 0.2, 0.3);
        let base = call_seed(1, &t, &Task::Pose, &[0.0, 1.0]);
        assert_eq!(base, call_seed(1, &t, &Task::Pose, &[0.0, 1.0]));
        assert_ne!(base, call_seed(2, &t, &Task::Pose, &[0.0, 1.0]));
        assert_ne!(
            base,
            call_seed(
                1,
                &Isometry3::translation(0.1, 0.2, 0.31),
                &Task::Pose,
                &[0.0, 1.0]
            )
        );
        assert_ne!(base, call_seed(1, &t, &Task::Position, &[0.0, 1.0]));
        assert_ne!(base, call_seed(1, &t, &Task::Pose, &[0.0, 1.5]));
        assert_ne!(base, call_seed(1, &t, &Task::Pose, &[1.0, 0.0]));
    }

    #[test]
    fn sampling_intervals_are_finite_and_inside_the_limits() {
        let inf = f64::INFINITY;
        for (lo, hi, c) in [
            (-inf, inf, 0.2),
            (-inf, 1.0, 0.9),
            (-1.0, inf, -0.9),
            (-1e300, 1e300, 5.0),
            (-3.0, 3.0, 0.0),
            (0.5, 0.5, 0.5),
        ] {
            let (a, b) = sample_interval(lo, hi, c);
            assert!(
                a.is_finite() && b.is_finite() && a <= b,
                "{lo} {hi}: {a} {b}"
            );
            assert!(lo <= a && b <= hi && b - a <= 2.0 * TAU + 1e-12);
        }
    }
}

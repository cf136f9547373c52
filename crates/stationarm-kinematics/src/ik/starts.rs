//! Start configurations of the multi-start search: the current configuration first, then
//! random ones drawn from a generator seeded by the call itself.
//!
//! The seed is a hash of [`IkOptions::seed`](super::IkOptions::seed), the target pose's bits,
//! the task and the start configuration's bits (SplitMix64 finalisers chained over the 64-bit
//! words; fixed here, so it does not change with the Rust toolchain as `std`'s hasher may). So
//! the same call always gives the same answer, while a caller that retries a failed target from
//! another configuration, or solves a neighbouring target, draws other starts: a pose that one
//! set of starts misses is not missed the same way by every call.

use nalgebra::Isometry3;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use super::limits::sample_interval;
use super::task::Task;
use crate::chain::Chain;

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
        Task::Weighted(ws) => std::iter::once(3)
            .chain(ws.iter().map(|v| v.to_bits()))
            .collect(),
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

/// Random start configurations for one call.
#[derive(Debug, Clone)]
pub(crate) struct Starts {
    rng: ChaCha8Rng,
}

impl Starts {
    /// The generator of the call with seed `seed` (see [`call_seed`]).
    pub fn new(seed: u64) -> Self {
        Self {
            rng: ChaCha8Rng::seed_from_u64(seed),
        }
    }

    /// A random configuration within limits: each joint uniform on
    /// [`sample_interval`]`(lower, upper, q_ref_i)`.
    pub fn random(&mut self, chain: &Chain, q_ref: &[f64]) -> Vec<f64> {
        chain
            .joints()
            .iter()
            .zip(q_ref)
            .map(|(j, &c)| {
                let (a, b) = sample_interval(j.limits.0, j.limits.1, c);
                if a < b {
                    self.rng.gen_range(a..=b)
                } else {
                    a
                }
            })
            .collect()
    }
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
}

//! Per-run seeds: SplitMix64 of the sweep's seed and the run index, kept below 2^53 so a seed
//! fits a JSON number exactly and a TOML integer (`[perturb] seed`), and every run can be
//! replayed as one walk.

use crate::config::bounds::MAX_SEED;

/// The perturbation seed of run `run` of a sweep seeded `seed`, the same whatever the sharding.
pub fn run_seed(seed: u64, run: u64) -> u64 {
    let mut z = seed ^ run.wrapping_mul(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    (z ^ (z >> 31)) & MAX_SEED
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn run_seeds_fit_toml_and_json_and_differ_between_runs() {
        let seeds: Vec<u64> = (0..10_000).map(|r| run_seed(2026, r)).collect();
        assert!(seeds.iter().all(|&s| s <= MAX_SEED));
        let mut sorted = seeds.clone();
        sorted.sort_unstable();
        sorted.dedup();
        assert_eq!(sorted.len(), seeds.len(), "seeds repeat");
        assert_ne!(run_seed(1, 2), run_seed(2, 2));
        assert!(
            seeds.iter().any(|&s| s > 1 << 52),
            "the top bit below 2^53 is used"
        );
    }
}

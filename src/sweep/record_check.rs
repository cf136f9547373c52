//! A sweep's records checked against the sweep: each run's index within `0..runs` and in its
//! file's shard, recorded once, its seed the one derived from (sweep seed, index), and its
//! `success` what its own numbers give at the sweep's tolerances. `--resume`, `merge` and
//! `--replay` refuse a record that fails any of these, naming the file and the line.

use std::path::Path;

use super::error::SweepError;
use super::provenance::Provenance;
use super::record::{Judgement, RunRecord};
use super::seed::run_seed;
use super::Shard;

/// The runs seen so far, one bit each, the bits growing with the highest run seen (never with
/// the sweep's stated size alone).
pub struct RecordCheck {
    seed: u64,
    runs: u64,
    judgement: Judgement,
    seen: Vec<u64>,
}

impl RecordCheck {
    /// Checks the records of the sweep `provenance` describes (its shard ignored).
    pub fn new(provenance: &Provenance) -> RecordCheck {
        RecordCheck {
            seed: provenance.seed,
            runs: provenance.runs,
            judgement: Judgement {
                tolerance_mm: provenance.tolerance_mm,
                tolerance_deg: provenance.tolerance_deg,
                clearance_mm: provenance.clearance_mm,
            },
            seen: Vec::new(),
        }
    }

    /// Checks `rec`, line `line` of `path`, a file of shard `shard`, and marks its run seen.
    pub fn check(
        &mut self,
        shard: Shard,
        path: &Path,
        line: usize,
        rec: &RunRecord,
    ) -> Result<(), SweepError> {
        let (path, run) = (path.to_path_buf(), rec.run);
        if run >= self.runs {
            return Err(SweepError::OutOfSweep {
                path,
                line,
                run,
                runs: self.runs,
            });
        }
        if !shard.contains(run) {
            return Err(SweepError::NotInShard {
                path,
                line,
                run,
                shard: format!("{}/{}", shard.index, shard.count),
                count: shard.count,
                index: shard.index,
            });
        }
        let expected = run_seed(self.seed, run);
        if rec.seed != expected {
            return Err(SweepError::WrongSeed {
                path,
                line,
                run,
                seed: rec.seed,
                sweep_seed: self.seed,
                expected,
            });
        }
        let judged = rec.judge(&self.judgement);
        if rec.success != judged {
            return Err(SweepError::WrongJudgement {
                path,
                line,
                run,
                stated: rec.success,
                judged,
            });
        }
        if self.seen(run) {
            return Err(SweepError::Duplicate { path, line, run });
        }
        let (word, bit) = ((run / 64) as usize, run % 64);
        if word >= self.seen.len() {
            self.seen.resize(word + 1, 0);
        }
        self.seen[word] |= 1 << bit;
        Ok(())
    }

    /// Whether run `run` was seen.
    pub fn seen(&self, run: u64) -> bool {
        usize::try_from(run / 64)
            .ok()
            .and_then(|word| self.seen.get(word))
            .is_some_and(|w| w >> (run % 64) & 1 == 1)
    }

    /// Runs in the sweep.
    pub fn runs(&self) -> u64 {
        self.runs
    }

    /// Runs seen.
    pub fn count(&self) -> u64 {
        self.seen.iter().map(|w| u64::from(w.count_ones())).sum()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_sweep_stated_as_huge_costs_no_memory_until_its_runs_are_seen() {
        let mut p = crate::sweep::provenance::tests::sample();
        p.runs = u64::MAX;
        let check = RecordCheck::new(&p);
        assert_eq!(check.seen.capacity(), 0);
        assert!(!check.seen(u64::MAX - 1) && check.count() == 0);
    }
}

//! `merge --verify K`: K records of the shards, chosen at random with a generator seeded by the
//! sweep's seed (the same merge verifies the same records), are replayed — each run walked
//! again from the sweep's scenario with its perturbation — and the merge is refused if a
//! replayed record differs from the stored one by a single byte of its line (floats are
//! written shortest-round-trip, so bytes equal means bits equal). The simulation is
//! deterministic, so a record that differs was edited or corrupted. The replay needs the
//! program version that ran the sweep and every file it read, unchanged.

use std::collections::HashMap;
use std::path::PathBuf;

use rand::SeedableRng;
use rayon::prelude::*;

use super::error::SweepError;
use super::provenance::Provenance;
use super::record_check::RecordCheck;
use super::replay::check_content;
use super::run::{run_one, SweepConfig};
use super::runs_file::scan_shards;
use super::Shard;
use crate::config::Scenario;

/// A chosen record: where it is and its bytes.
struct Stored {
    path: PathBuf,
    line: usize,
    bytes: Vec<u8>,
}

/// Replays `k` records (all, if there are fewer) of the shards `shards` of the sweep
/// `provenance`, whose records `check` saw; returns how many it replayed.
pub fn verify(
    provenance: &Provenance,
    shards: &[(PathBuf, Shard)],
    check: &RecordCheck,
    k: u64,
    threads: usize,
) -> Result<u64, SweepError> {
    let cfg = replay_config(provenance, threads)?;
    let runs = chosen(provenance.seed, check, k);
    let mut stored: HashMap<u64, Stored> = HashMap::new();
    let (dirs, kinds): (Vec<PathBuf>, Vec<Shard>) = shards.iter().cloned().unzip();
    scan_shards(&dirs, &kinds, provenance, |path, line, rec, bytes| {
        if runs.contains(&rec.run) {
            let s = Stored {
                path: path.to_path_buf(),
                line,
                bytes: bytes.to_vec(),
            };
            stored.insert(rec.run, s);
        }
        Ok(())
    })?;
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads.max(1))
        .build()
        .map_err(|e| SweepError::Replay {
            what: "--verify".into(),
            reason: e.to_string(),
        })?;
    let mut found: Vec<(u64, &Stored)> = stored.iter().map(|(r, s)| (*r, s)).collect();
    found.sort_unstable_by_key(|(r, _)| *r);
    let results: Vec<Result<(), SweepError>> = pool.install(|| {
        found
            .par_iter()
            .map(|&(run, s)| compare(run, s, &run_one(&cfg, run)))
            .collect()
    });
    results.into_iter().collect::<Result<Vec<()>, _>>()?;
    Ok(found.len() as u64)
}

/// The sweep as it ran, from its provenance: its scenario loaded and every file it read
/// checked against the recorded content, the program the one that ran it.
fn replay_config(provenance: &Provenance, threads: usize) -> Result<SweepConfig, SweepError> {
    let program = format!("stationarm {}", env!("CARGO_PKG_VERSION"));
    if provenance.program != program {
        return Err(SweepError::Replay {
            what: "--verify".into(),
            reason: format!(
                "the sweep ran with {}, this is {program}: replay it with that program",
                provenance.program
            ),
        });
    }
    let path = PathBuf::from(&provenance.scenario);
    let scenario = Scenario::load(&path).map_err(|e| SweepError::Replay {
        what: "--verify".into(),
        reason: e.to_string(),
    })?;
    check_content(provenance, &path, &scenario.walk)?;
    Ok(SweepConfig {
        walk: scenario.walk,
        scenario: path,
        scenario_sha256: scenario.sha256,
        runs: provenance.runs,
        seed: provenance.seed,
        bounds: provenance.bounds,
        shard: Shard::ALL,
        threads,
        tolerance_mm: provenance.tolerance_mm,
        tolerance_deg: provenance.tolerance_deg,
        out: PathBuf::new(),
        force: false,
        resume: false,
        command_line: Vec::new(),
    })
}

/// `k` distinct runs among those `check` saw, drawn with a generator seeded by `seed`.
fn chosen(seed: u64, check: &RecordCheck, k: u64) -> Vec<u64> {
    let n = check.count();
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    let mut ranks = rand::seq::index::sample(&mut rng, n as usize, k.min(n) as usize).into_vec();
    ranks.sort_unstable();
    let mut runs = Vec::with_capacity(ranks.len());
    let (mut next, mut rank) = (0usize, 0usize);
    for run in 0..check.runs() {
        if next == ranks.len() {
            break;
        }
        if !check.seen(run) {
            continue;
        }
        if ranks[next] == rank {
            runs.push(run);
            next += 1;
        }
        rank += 1;
    }
    runs
}

/// The stored record against its replay, byte for byte; the first field that differs named.
fn compare(run: u64, stored: &Stored, replayed: &super::RunRecord) -> Result<(), SweepError> {
    let line = serde_json::to_string(replayed).unwrap_or_default();
    if line.as_bytes() == stored.bytes.as_slice() {
        return Ok(());
    }
    let ours: serde_json::Value = serde_json::from_slice(&stored.bytes).unwrap_or_default();
    let theirs: serde_json::Value = serde_json::from_str(&line).unwrap_or_default();
    let field =
        |v: &serde_json::Value, k: &str| v.get(k).map_or("absent".into(), |x| x.to_string());
    let keys = theirs
        .as_object()
        .map(|o| o.keys().cloned().collect::<Vec<_>>());
    let (name, a, b) = keys
        .unwrap_or_default()
        .into_iter()
        .map(|k| (field(&ours, &k), field(&theirs, &k), k))
        .find(|(a, b, _)| a != b)
        .map_or_else(
            || ("line".into(), "as stored".into(), line.clone()),
            |(a, b, k)| (k, a, b),
        );
    Err(SweepError::Verify {
        path: stored.path.clone(),
        line: stored.line,
        run,
        field: name,
        stored: a,
        replayed: b,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_runs_chosen_are_distinct_seen_and_the_same_for_the_same_seed() {
        let p: Provenance = serde_json::from_value(serde_json::json!({
            "program": "p", "scenario": "s", "scenario_sha256": "", "model": "m",
            "seed": 5, "runs": 200,
            "bounds": {"socket_mm": 1.0, "socket_deg": 1.0, "joint_deg": 0.0, "gain": 0.0},
            "tolerance_mm": 0.5, "tolerance_deg": 0.2, "clearance_mm": 5.0,
            "shard": {"index": 0, "count": 1}
        }))
        .unwrap();
        let mut check = RecordCheck::new(&p);
        let shard = Shard { index: 1, count: 2 };
        for run in (1..200).step_by(2) {
            let rec = crate::test_support::failed_run(run);
            check
                .check(shard, std::path::Path::new("r"), 1, &rec)
                .unwrap();
        }
        let a = chosen(5, &check, 10);
        assert_eq!(a.len(), 10);
        assert!(a.iter().all(|&r| r % 2 == 1) && a.windows(2).all(|w| w[0] < w[1]));
        assert_eq!(a, chosen(5, &check, 10));
        assert_ne!(a, chosen(6, &check, 10));
        assert_eq!(chosen(5, &check, 1000).len(), 100);
    }
}

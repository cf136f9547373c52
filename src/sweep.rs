//! Monte Carlo sweeps: many walks of one scenario on perturbed stations (socket poses, encoder
//! biases, actuator gains drawn per run from a seed), in parallel — one simulation per thread —
//! without rendering. Runs can be split into shards for a batch scheduler and merged after.

use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;

use serde::{Deserialize, Serialize};

use crate::sim::Perturbation;
use crate::walk::{run_walk, WalkConfig, WalkError};

/// One slice of a sweep: the runs whose index `i` has `i % count == index`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shard {
    /// This shard, from 0.
    pub index: usize,
    /// Number of shards.
    pub count: usize,
}

impl Shard {
    /// The whole sweep.
    pub const ALL: Shard = Shard { index: 0, count: 1 };

    /// Parses `I/N` (0 ≤ I < N).
    pub fn parse(text: &str) -> Result<Shard, String> {
        let (i, n) = text
            .split_once('/')
            .ok_or_else(|| format!("shard `{text}` is not I/N"))?;
        let index: usize = i
            .trim()
            .parse()
            .map_err(|_| format!("shard index `{i}` is not a number"))?;
        let count: usize = n
            .trim()
            .parse()
            .map_err(|_| format!("shard count `{n}` is not a number"))?;
        if count == 0 || index >= count {
            return Err(format!(
                "shard {index}/{count}: the index must be below the count"
            ));
        }
        Ok(Shard { index, count })
    }

    /// The shard a batch scheduler assigned through the environment: Slurm job arrays
    /// (`SLURM_ARRAY_TASK_ID`, `SLURM_ARRAY_TASK_COUNT`), or a Kubernetes indexed job
    /// (`JOB_COMPLETION_INDEX`, with the count from `shards`).
    pub fn from_env(shards: Option<usize>) -> Result<Option<Shard>, String> {
        let var = |name: &str| std::env::var(name).ok().filter(|v| !v.is_empty());
        if let (Some(i), Some(n)) = (var("SLURM_ARRAY_TASK_ID"), var("SLURM_ARRAY_TASK_COUNT")) {
            return Shard::parse(&format!("{i}/{n}")).map(Some);
        }
        if let Some(i) = var("JOB_COMPLETION_INDEX") {
            let n = shards
                .ok_or("JOB_COMPLETION_INDEX is set: give the number of shards with --shards")?;
            return Shard::parse(&format!("{i}/{n}")).map(Some);
        }
        Ok(None)
    }

    fn contains(&self, run: usize) -> bool {
        run % self.count == self.index
    }
}

/// A sweep.
#[derive(Debug, Clone)]
pub struct SweepConfig {
    /// The walk every run makes (its outputs and rendering are ignored).
    pub walk: WalkConfig,
    /// Runs in the whole sweep (all shards together).
    pub runs: usize,
    /// Seed of the sweep; run `i` draws its perturbation from [`run_seed`]`(seed, i)`.
    pub seed: u64,
    /// Largest perturbations (their `seed` is ignored).
    pub limits: Perturbation,
    /// This shard.
    pub shard: Shard,
    /// Worker threads.
    pub threads: usize,
    /// A run succeeds when every step latches within these, mm.
    pub tolerance_mm: f64,
    /// And deg.
    pub tolerance_deg: f64,
}

/// What one run gave.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RunRecord {
    /// Run index in the sweep.
    pub run: usize,
    /// Seed of its perturbation.
    pub seed: u64,
    /// Every step latched.
    pub completed: bool,
    /// Completed, and every landing within the tolerances.
    pub success: bool,
    /// Steps reported.
    pub steps: usize,
    /// Largest landing position error over the steps, mm.
    pub max_landing_position_mm: Option<f64>,
    /// Largest landing orientation error over the steps, deg.
    pub max_landing_orientation_deg: Option<f64>,
    /// Largest latch force over the run, N.
    pub peak_latch_force_n: Option<f64>,
    /// Largest latch torque over the run, N·m.
    pub peak_latch_torque_nm: Option<f64>,
    /// Why it stopped early, if it did.
    pub error: Option<String>,
}

/// Median, 95th percentile and maximum of a quantity over runs.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Distribution {
    /// Median.
    pub median: f64,
    /// 95th percentile (nearest rank).
    pub p95: f64,
    /// Maximum.
    pub max: f64,
}

/// The sweep in numbers.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Summary {
    /// Runs recorded.
    pub runs: usize,
    /// Successful runs.
    pub successes: usize,
    /// `successes / runs`, 0 to 1.
    pub success_rate: f64,
    /// Runs in which every step latched.
    pub completed: usize,
    /// Tolerances of success, mm and deg.
    pub tolerance_mm: f64,
    /// Orientation tolerance, deg.
    pub tolerance_deg: f64,
    /// Worst landing position error per run, mm.
    pub landing_position_mm: Option<Distribution>,
    /// Worst landing orientation error per run, deg.
    pub landing_orientation_deg: Option<Distribution>,
    /// Peak latch force per run, N.
    pub latch_force_n: Option<Distribution>,
    /// Peak latch torque per run, N·m.
    pub latch_torque_nm: Option<Distribution>,
}

/// The perturbation seed of run `run` of a sweep seeded `seed` (SplitMix64 of both), the same
/// whatever the sharding.
pub fn run_seed(seed: u64, run: usize) -> u64 {
    let mut z = seed ^ (run as u64).wrapping_mul(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// An error and its sources, joined by ": " on one line.
fn error_chain(e: &WalkError) -> String {
    let mut text = e.to_string();
    let mut source = std::error::Error::source(e);
    while let Some(s) = source {
        text.push_str(": ");
        text.push_str(&s.to_string());
        source = s.source();
    }
    text
}

fn one_run(cfg: &SweepConfig, run: usize) -> RunRecord {
    let seed = run_seed(cfg.seed, run);
    let mut walk = cfg.walk.clone();
    walk.out_dir = None;
    walk.render = None;
    walk.video = false;
    walk.plots = false;
    walk.perturb = Some(Perturbation { seed, ..cfg.limits });
    let record = |report: Option<&crate::walk::WalkReport>, error: Option<&WalkError>| {
        let steps = report.map_or(&[][..], |r| &r.steps[..]);
        let max = |f: fn(&crate::walk::StepReport) -> f64| steps.iter().map(f).reduce(f64::max);
        let completed = error.is_none() && steps.iter().all(|s| s.latched);
        let pos = max(|s| s.landing_position_error_mm);
        let ang = max(|s| s.landing_orientation_error_deg);
        let within = pos.is_some_and(|p| p <= cfg.tolerance_mm)
            && ang.is_some_and(|a| a <= cfg.tolerance_deg);
        RunRecord {
            run,
            seed,
            completed,
            success: completed && within,
            steps: steps.len(),
            max_landing_position_mm: pos,
            max_landing_orientation_deg: ang,
            peak_latch_force_n: max(|s| s.peak_latch_force_n),
            peak_latch_torque_nm: max(|s| s.peak_latch_torque_nm),
            error: error.map(error_chain),
        }
    };
    match run_walk(&walk) {
        Ok(report) => record(Some(&report), None),
        Err(e) => record(None, Some(&e)),
    }
}

/// Runs this shard's runs on `threads` threads; records sorted by run index.
pub fn run_sweep(cfg: &SweepConfig) -> Vec<RunRecord> {
    let todo: Vec<usize> = (0..cfg.runs).filter(|&r| cfg.shard.contains(r)).collect();
    let next = AtomicUsize::new(0);
    let out = Mutex::new(Vec::with_capacity(todo.len()));
    std::thread::scope(|scope| {
        for _ in 0..cfg.threads.max(1) {
            scope.spawn(|| loop {
                let k = next.fetch_add(1, Ordering::Relaxed);
                let Some(&run) = todo.get(k) else { return };
                let rec = one_run(cfg, run);
                if let Ok(mut v) = out.lock() {
                    v.push(rec);
                }
            });
        }
    });
    let mut records = out.into_inner().unwrap_or_default();
    records.sort_by_key(|r| r.run);
    records
}

fn distribution(mut v: Vec<f64>) -> Option<Distribution> {
    if v.is_empty() {
        return None;
    }
    v.sort_by(f64::total_cmp);
    let rank = |p: f64| v[((p * v.len() as f64).ceil() as usize).clamp(1, v.len()) - 1];
    Some(Distribution {
        median: rank(0.5),
        p95: rank(0.95),
        max: v[v.len() - 1],
    })
}

/// Summarises records.
pub fn summarize(records: &[RunRecord], tolerance_mm: f64, tolerance_deg: f64) -> Summary {
    let successes = records.iter().filter(|r| r.success).count();
    let collect =
        |f: fn(&RunRecord) -> Option<f64>| records.iter().filter_map(f).collect::<Vec<_>>();
    Summary {
        runs: records.len(),
        successes,
        success_rate: if records.is_empty() {
            0.0
        } else {
            successes as f64 / records.len() as f64
        },
        completed: records.iter().filter(|r| r.completed).count(),
        tolerance_mm,
        tolerance_deg,
        landing_position_mm: distribution(collect(|r| r.max_landing_position_mm)),
        landing_orientation_deg: distribution(collect(|r| r.max_landing_orientation_deg)),
        latch_force_n: distribution(collect(|r| r.peak_latch_force_n)),
        latch_torque_nm: distribution(collect(|r| r.peak_latch_torque_nm)),
    }
}

/// Errors of sweep outputs.
#[derive(Debug, thiserror::Error)]
#[error("{path}: {message}")]
pub struct SweepError {
    /// File or folder.
    pub path: PathBuf,
    /// Reason.
    pub message: String,
}

fn fail(path: &Path, e: impl std::fmt::Display) -> SweepError {
    SweepError {
        path: path.to_path_buf(),
        message: e.to_string(),
    }
}

/// Writes `runs.jsonl` (one line per run) and `summary.json` into `dir`, each through a
/// temporary file and a rename.
pub fn write_outputs(
    dir: &Path,
    records: &[RunRecord],
    summary: &Summary,
) -> Result<(), SweepError> {
    std::fs::create_dir_all(dir).map_err(|e| fail(dir, e))?;
    let runs = dir.join("runs.jsonl");
    let tmp = dir.join("runs.jsonl.tmp");
    {
        let mut w =
            std::io::BufWriter::new(std::fs::File::create(&tmp).map_err(|e| fail(&tmp, e))?);
        for r in records {
            let line = serde_json::to_string(r).map_err(|e| fail(&tmp, e))?;
            writeln!(w, "{line}").map_err(|e| fail(&tmp, e))?;
        }
        w.flush().map_err(|e| fail(&tmp, e))?;
    }
    std::fs::rename(&tmp, &runs).map_err(|e| fail(&runs, e))?;
    let path = dir.join("summary.json");
    let tmp = dir.join("summary.json.tmp");
    let text = serde_json::to_string_pretty(summary).map_err(|e| fail(&path, e))? + "\n";
    std::fs::write(&tmp, text).map_err(|e| fail(&tmp, e))?;
    std::fs::rename(&tmp, &path).map_err(|e| fail(&path, e))
}

/// Reads the `runs.jsonl` of several shard folders into one list, sorted by run; a run that
/// two shards both hold must agree.
pub fn merge(dirs: &[PathBuf]) -> Result<Vec<RunRecord>, SweepError> {
    let mut all: Vec<RunRecord> = Vec::new();
    for dir in dirs {
        let path = dir.join("runs.jsonl");
        let text = std::fs::read_to_string(&path).map_err(|e| fail(&path, e))?;
        for (i, line) in text
            .lines()
            .enumerate()
            .filter(|(_, l)| !l.trim().is_empty())
        {
            let rec: RunRecord = serde_json::from_str(line)
                .map_err(|e| fail(&path, format!("line {}: {e}", i + 1)))?;
            match all.iter().find(|r| r.run == rec.run) {
                Some(r) if *r != rec => {
                    return Err(fail(
                        &path,
                        format!("run {} differs from another shard's", rec.run),
                    ))
                }
                Some(_) => {}
                None => all.push(rec),
            }
        }
    }
    all.sort_by_key(|r| r.run);
    Ok(all)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shards_partition_the_runs() {
        let shards: Vec<Shard> = (0..3)
            .map(|i| Shard::parse(&format!("{i}/3")).unwrap())
            .collect();
        for run in 0..20 {
            assert_eq!(shards.iter().filter(|s| s.contains(run)).count(), 1);
        }
        assert!(
            Shard::parse("3/3").is_err()
                && Shard::parse("x").is_err()
                && Shard::parse("1/0").is_err()
        );
    }

    #[test]
    fn distributions_use_nearest_rank() {
        let d = distribution((1..=100).map(f64::from).collect()).unwrap();
        assert_eq!((d.median, d.p95, d.max), (50.0, 95.0, 100.0));
        assert_eq!(run_seed(1, 2), run_seed(1, 2));
        assert_ne!(run_seed(1, 2), run_seed(1, 3));
    }
}

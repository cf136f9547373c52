//! A sweep in numbers, computed from its `runs.jsonl` in passes over the file (bounded memory,
//! independent of the lines' order): success rate, failures by kind, and the median, 95th
//! percentile and worst of each run's landing errors, latch loads and clearance.

use std::collections::BTreeMap;
use std::path::Path;

use serde::{Deserialize, Serialize};

use super::error::SweepError;
use super::provenance::Provenance;
use super::quantile::{nearest_rank, select};
use super::record::{Judgement, RunRecord};

/// Median, 95th percentile and maximum of a quantity over runs (nearest rank).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Distribution {
    /// Median.
    pub median: f64,
    /// 95th percentile.
    pub p95: f64,
    /// Maximum.
    pub max: f64,
}

/// Median, 5th percentile and minimum of a quantity where small is bad (clearance).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct LowDistribution {
    /// Median.
    pub median: f64,
    /// 5th percentile.
    pub p05: f64,
    /// Minimum.
    pub min: f64,
}

/// The sweep in numbers.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Summary {
    /// What the sweep is.
    pub provenance: Provenance,
    /// Runs recorded.
    pub runs: u64,
    /// Successful runs.
    pub successes: u64,
    /// `successes / runs`, 0 to 1.
    pub success_rate: f64,
    /// Runs in which every step latched.
    pub completed: u64,
    /// Failed runs by kind of failure.
    pub failures: BTreeMap<String, u64>,
    /// Success judged within this landing error, mm.
    pub tolerance_mm: f64,
    /// And this, deg.
    pub tolerance_deg: f64,
    /// And this clearance, mm.
    pub clearance_mm: f64,
    /// Worst landing position error per run, mm.
    pub landing_position_mm: Option<Distribution>,
    /// Worst landing orientation error per run, deg.
    pub landing_orientation_deg: Option<Distribution>,
    /// Peak latch force per run, N.
    pub latch_force_n: Option<Distribution>,
    /// Peak latch torque per run, N·m.
    pub latch_torque_nm: Option<Distribution>,
    /// Smallest clearance per run, mm.
    pub min_clearance_mm: Option<LowDistribution>,
    /// With camera sensing: the worst error per run of the camera's estimate of the socket's
    /// position at the last look before landing, mm.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub last_look_error_mm: Option<Distribution>,
    /// The same, of its orientation, deg.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub last_look_error_deg: Option<Distribution>,
}

/// Calls `f` for every record in `path` (blank lines skipped), read a line at a time within
/// the record line limit, never through a symbolic link.
pub fn for_each_record(path: &Path, mut f: impl FnMut(RunRecord)) -> Result<(), SweepError> {
    super::runs_file::for_each_line(path, |_, rec, _| {
        f(rec);
        Ok(())
    })
}

type Metric = fn(&RunRecord) -> Option<f64>;

/// The metrics summarised; the clearance (index [`CLEARANCE`]) is the one where small is bad.
const METRICS: [Metric; 7] = [
    |r| r.max_landing_position_mm,
    |r| r.max_landing_orientation_deg,
    |r| r.peak_latch_force_n,
    |r| r.peak_latch_torque_nm,
    |r| r.min_clearance_mm,
    |r| r.max_last_look_error_mm,
    |r| r.max_last_look_error_deg,
];

/// Index of the clearance in [`METRICS`].
const CLEARANCE: usize = 4;

/// The first pass's counts: runs, their outcomes, and the values of each metric.
#[derive(Default)]
struct Counts {
    runs: u64,
    successes: u64,
    completed: u64,
    failures: BTreeMap<String, u64>,
    /// Runs with a value of each metric.
    values: [u64; METRICS.len()],
}

/// Counts the records of `path`, judged by `judge`.
fn count(path: &Path, judge: &Judgement) -> Result<Counts, SweepError> {
    let mut c = Counts::default();
    for_each_record(path, |r| {
        c.runs += 1;
        c.successes += u64::from(r.judge(judge));
        c.completed += u64::from(r.completed);
        if !r.judge(judge) {
            let kind = r
                .failure
                .clone()
                .unwrap_or_else(|| "out_of_tolerance".into());
            *c.failures.entry(kind).or_insert(0) += 1;
        }
        for (n, m) in c.values.iter_mut().zip(METRICS) {
            *n += u64::from(m(&r).is_some());
        }
    })?;
    Ok(c)
}

/// Metric `i`'s median, 95th percentile and maximum (for the clearance, the last metric: the
/// median, 5th percentile and minimum) over its `n` values in `path`; `None` without values.
fn distribution(path: &Path, i: usize, n: u64) -> Result<Option<[f64; 3]>, SweepError> {
    if n == 0 {
        return Ok(None);
    }
    let low = i == CLEARANCE;
    let ranks = if low {
        [nearest_rank(0.5, n), nearest_rank(0.05, n), 0]
    } else {
        [nearest_rank(0.5, n), nearest_rank(0.95, n), n - 1]
    };
    let mut err = None;
    let got = select(&ranks, |f| {
        if let Err(e) = for_each_record(path, |r| {
            if let Some(v) = METRICS[i](&r) {
                f(v)
            }
        }) {
            err = Some(e);
        }
    });
    if let Some(e) = err {
        return Err(e);
    }
    Ok(Some([got[0], got[1], got[2]]))
}

/// Summarises the records of `path`, judged by `judge`.
pub fn summarize(
    path: &Path,
    provenance: Provenance,
    judge: &Judgement,
) -> Result<Summary, SweepError> {
    let Counts {
        runs,
        successes,
        completed,
        failures,
        values,
    } = count(path, judge)?;
    let mut dists: Vec<Option<[f64; 3]>> = Vec::new();
    for (i, &n) in values.iter().enumerate() {
        dists.push(distribution(path, i, n)?);
    }
    let high = |d: Option<[f64; 3]>| d.map(|[median, p95, max]| Distribution { median, p95, max });
    Ok(Summary {
        provenance,
        runs,
        successes,
        success_rate: if runs == 0 {
            0.0
        } else {
            successes as f64 / runs as f64
        },
        completed,
        failures,
        tolerance_mm: judge.tolerance_mm,
        tolerance_deg: judge.tolerance_deg,
        clearance_mm: judge.clearance_mm,
        landing_position_mm: high(dists[0]),
        landing_orientation_deg: high(dists[1]),
        latch_force_n: high(dists[2]),
        latch_torque_nm: high(dists[3]),
        min_clearance_mm: dists[CLEARANCE].map(|[median, p05, min]| LowDistribution {
            median,
            p05,
            min,
        }),
        last_look_error_mm: high(dists[5]),
        last_look_error_deg: high(dists[6]),
    })
}

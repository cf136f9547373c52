//! The two passes of a sweep's page over `runs.jsonl` (streamed, so memory does not grow with
//! the number of runs): first each metric's range, the failed runs with the smallest indices
//! and examples of each cause; then each metric's histogram bins over those ranges.

use std::collections::BTreeMap;
use std::path::Path;

use super::{for_each_record, Judgement, RunRecord, SweepError};

/// Failed runs listed on the page (those with the smallest indices).
pub const LISTED_FAILURES: usize = 20;
/// Bins of each histogram.
const BINS: usize = 20;

/// A quantity of a run shown as a histogram.
pub(super) struct Metric {
    /// What it is, for the histogram's title.
    pub(super) title: &'static str,
    /// Its unit.
    pub(super) unit: &'static str,
    /// Its value in a run, if the run has one.
    pub(super) get: fn(&RunRecord) -> Option<f64>,
    /// The threshold and whether a run fails above it (`true`) or below it.
    pub(super) limit: fn(&Judgement) -> Option<(f64, bool)>,
}

/// The metrics shown, in the page's order.
pub(super) const METRICS: [Metric; 5] = [
    Metric {
        title: "worst landing position error",
        unit: "mm",
        get: |r| r.max_landing_position_mm,
        limit: |j| Some((j.tolerance_mm, true)),
    },
    Metric {
        title: "worst landing orientation error",
        unit: "deg",
        get: |r| r.max_landing_orientation_deg,
        limit: |j| Some((j.tolerance_deg, true)),
    },
    Metric {
        title: "peak latch force",
        unit: "N",
        get: |r| r.peak_latch_force_n,
        limit: |_| None,
    },
    Metric {
        title: "peak latch torque",
        unit: "N·m",
        get: |r| r.peak_latch_torque_nm,
        limit: |_| None,
    },
    Metric {
        title: "smallest clearance",
        unit: "mm",
        get: |r| r.min_clearance_mm,
        limit: |j| Some((j.clearance_mm, false)),
    },
];

/// The first pass: each metric's range, the failed runs with the smallest indices, and an
/// example run of each cause.
pub(super) struct Scan {
    /// Each metric's smallest and largest finite value (`lo > hi`: none).
    pub(super) ranges: [(f64, f64); 5],
    /// The failed runs with the smallest indices, at most [`LISTED_FAILURES`], in order.
    pub(super) failed: Vec<RunRecord>,
    /// Up to three run indices (the smallest) of each cause.
    pub(super) examples: BTreeMap<String, Vec<u64>>,
}

/// The second pass: each metric's bins (successful, failed runs) and the runs beyond its limit.
pub(super) struct Bins {
    /// Successful runs per bin of each metric.
    pub(super) ok: [[u64; BINS]; 5],
    /// Failed runs per bin of each metric.
    pub(super) failed: [[u64; BINS]; 5],
    /// Runs beyond each metric's limit.
    pub(super) beyond: [u64; 5],
}

/// The first pass.
pub(super) fn scan(path: &Path, judge: &Judgement) -> Result<Scan, SweepError> {
    let mut scan = Scan {
        ranges: [(f64::INFINITY, f64::NEG_INFINITY); 5],
        failed: Vec::new(),
        examples: BTreeMap::new(),
    };
    for_each_record(path, |r| {
        for (range, m) in scan.ranges.iter_mut().zip(&METRICS) {
            if let Some(v) = (m.get)(&r).filter(|v| v.is_finite()) {
                *range = (range.0.min(v), range.1.max(v));
            }
        }
        if r.judge(judge) {
            return;
        }
        let examples = scan.examples.entry(cause(&r)).or_default();
        examples.push(r.run);
        examples.sort_unstable();
        examples.truncate(3);
        let at = scan.failed.partition_point(|f| f.run < r.run);
        if at < LISTED_FAILURES {
            scan.failed.insert(at, r);
            scan.failed.truncate(LISTED_FAILURES);
        }
    })?;
    Ok(scan)
}

/// Why a run failed, as the summary counts it.
pub(super) fn cause(r: &RunRecord) -> String {
    r.failure
        .clone()
        .unwrap_or_else(|| "out_of_tolerance".into())
}

/// The bins' range for a metric whose values lie in `(lo, hi)`: that range, widened when all
/// values are equal.
pub(super) fn bin_range((lo, hi): (f64, f64)) -> (f64, f64) {
    if lo > hi {
        (0.0, 1.0)
    } else if hi - lo <= 1e-12 * hi.abs().max(1e-12) {
        let pad = (hi.abs() * 0.05).max(1e-9);
        (lo - pad, hi + pad)
    } else {
        (lo, hi)
    }
}

/// The second pass, over the first pass's `ranges`.
pub(super) fn bin(
    path: &Path,
    judge: &Judgement,
    ranges: &[(f64, f64); 5],
) -> Result<Bins, SweepError> {
    let mut bins = Bins {
        ok: [[0; BINS]; 5],
        failed: [[0; BINS]; 5],
        beyond: [0; 5],
    };
    for_each_record(path, |r| {
        let success = r.judge(judge);
        for (i, m) in METRICS.iter().enumerate() {
            let Some(v) = (m.get)(&r).filter(|v| v.is_finite()) else {
                continue;
            };
            let (lo, hi) = bin_range(ranges[i]);
            let k = (((v - lo) / (hi - lo) * BINS as f64) as usize).min(BINS - 1);
            if success {
                bins.ok[i][k] += 1;
            } else {
                bins.failed[i][k] += 1;
            }
            if let Some((limit, above)) = (m.limit)(judge) {
                bins.beyond[i] += u64::from(if above { v > limit } else { v < limit });
            }
        }
    })?;
    Ok(bins)
}

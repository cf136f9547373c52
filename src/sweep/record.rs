//! One run of a sweep, as `runs.jsonl` records it: its seed, whether it completed and
//! succeeded, the metrics of the steps that finished (also when a later step failed), the
//! failing step and why, its smallest clearance and its unexpected contacts. A run that came
//! closer to the station than the clearance margin, or touched it, is not a success.

use serde::{Deserialize, Serialize};

use crate::exec::{error_chain, WalkFailure};
use crate::output::WalkReport;

/// What one run gave.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RunRecord {
    /// Run index in the sweep.
    pub run: u64,
    /// Seed of its perturbation (below 2^53: `walk --replay` or `[perturb] seed` replays it).
    pub seed: u64,
    /// Every planned step latched.
    pub completed: bool,
    /// Completed, every landing within the tolerances, the clearance never below the margin,
    /// no unexpected contact.
    pub success: bool,
    /// Steps that ran (including the one that failed).
    pub steps: usize,
    /// The step that failed (from 1; 0: before any step moved).
    pub failed_step: Option<usize>,
    /// The kind of failure (`not_captured`, `simulation`, `planning`, ...).
    pub failure: Option<String>,
    /// Why it stopped early, if it did.
    pub error: Option<String>,
    /// Largest landing position error over the steps that landed, mm.
    pub max_landing_position_mm: Option<f64>,
    /// Largest landing orientation error over the steps that landed, deg.
    pub max_landing_orientation_deg: Option<f64>,
    /// Largest latch force over the run, N.
    pub peak_latch_force_n: Option<f64>,
    /// Largest latch torque over the run, N·m.
    pub peak_latch_torque_nm: Option<f64>,
    /// Smallest arm–station clearance measured during the run, mm.
    pub min_clearance_mm: Option<f64>,
    /// Smallest distance between the arm's links, mm.
    pub min_self_clearance_mm: Option<f64>,
    /// Unexpected contacts over the run (distinct geom pairs per step, summed).
    pub unexpected_contacts: usize,
    /// With camera sensing: the largest error, over the steps, of the camera's estimate of the
    /// socket's position at the last look before landing (the one the landing follows), mm.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max_last_look_error_mm: Option<f64>,
    /// The same, of its orientation, deg.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max_last_look_error_deg: Option<f64>,
}

/// The found look a step's last landing followed: its last approach's last look before the
/// capture check.
fn last_look(step: &crate::output::StepReport) -> Option<&crate::output::SightingReport> {
    step.sightings
        .iter()
        .rev()
        .filter(|s| s.attempt == step.capture_attempts && s.purpose != "capture")
        .find(|s| s.found)
}

/// How a run is judged.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Judgement {
    /// Landing position tolerance, mm.
    pub tolerance_mm: f64,
    /// Landing orientation tolerance, deg.
    pub tolerance_deg: f64,
    /// Clearance margin, mm.
    pub clearance_mm: f64,
}

impl RunRecord {
    /// The record of run `run` (seed `seed`) from what the walk returned.
    pub fn from_walk(
        run: u64,
        seed: u64,
        result: &Result<WalkReport, WalkFailure>,
        judge: &Judgement,
    ) -> Self {
        let (report, error) = match result {
            Ok(r) => (Some(r), None),
            Err(f) => (f.report.as_deref(), Some(f)),
        };
        let steps = report.map_or(&[][..], |r| &r.steps[..]);
        let landed: Vec<_> = steps.iter().filter(|s| s.latched).collect();
        let max = |v: Vec<f64>| v.into_iter().reduce(f64::max);
        let min = |v: Vec<f64>| v.into_iter().reduce(f64::min);
        let mut rec = RunRecord {
            run,
            seed,
            completed: error.is_none() && !steps.is_empty() && steps.iter().all(|s| s.latched),
            success: false,
            steps: steps.len(),
            failed_step: report
                .and_then(|r| r.failure.as_ref())
                .map(|f| f.step)
                .or(error.map(|_| 0)),
            failure: error.map(|e| e.error.kind().to_string()),
            error: error.map(|e| error_chain(e)),
            max_landing_position_mm: max(landed
                .iter()
                .map(|s| s.landing_position_error_mm)
                .collect()),
            max_landing_orientation_deg: max(landed
                .iter()
                .map(|s| s.landing_orientation_error_deg)
                .collect()),
            peak_latch_force_n: max(steps.iter().map(|s| s.peak_latch_force_n).collect()),
            peak_latch_torque_nm: max(steps.iter().map(|s| s.peak_latch_torque_nm).collect()),
            min_clearance_mm: min(steps.iter().map(|s| s.min_clearance_mm).collect()),
            min_self_clearance_mm: min(steps.iter().map(|s| s.min_self_clearance_mm).collect()),
            unexpected_contacts: steps.iter().map(|s| s.unexpected_contacts).sum(),
            max_last_look_error_mm: max(steps
                .iter()
                .filter_map(|s| last_look(s)?.error_mm)
                .collect()),
            max_last_look_error_deg: max(steps
                .iter()
                .filter_map(|s| last_look(s)?.error_deg)
                .collect()),
        };
        rec.success = rec.judge(judge);
        rec
    }

    /// Whether this run succeeds under `judge`.
    pub fn judge(&self, judge: &Judgement) -> bool {
        self.completed
            && self
                .max_landing_position_mm
                .is_some_and(|p| p <= judge.tolerance_mm)
            && self
                .max_landing_orientation_deg
                .is_some_and(|a| a <= judge.tolerance_deg)
            && self
                .min_clearance_mm
                .is_some_and(|c| c >= judge.clearance_mm)
            && self.unexpected_contacts == 0
    }
}

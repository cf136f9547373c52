//! The failed runs on a sweep's page: the first [`super::LISTED_FAILURES`] by index, each with why it
//! failed and the command that replays it as a single walk.

use maud::{html, Markup};

use super::run_scan::{cause, Scan};
use super::{Judgement, RunRecord, Summary};
use crate::output::file_names::RUNS;
use crate::output::page::html::{column, num, plain, table, Cell, Column};

/// `text` quoted for a POSIX shell where it needs it.
fn shell_quote(text: &str) -> String {
    if !text.is_empty()
        && text
            .bytes()
            .all(|b| b.is_ascii_alphanumeric() || b"-_./:=+@,".contains(&b))
    {
        text.to_string()
    } else {
        format!("'{}'", text.replace('\'', "'\\''"))
    }
}

/// Why a run failed: its error, or the limits it broke.
fn why(r: &RunRecord, judge: &Judgement) -> String {
    if let Some(e) = &r.error {
        return e.clone();
    }
    let mut broke = Vec::new();
    if !r.completed {
        broke.push("not every step latched".to_string());
    }
    match r.max_landing_position_mm {
        Some(v) if v > judge.tolerance_mm => broke.push(format!(
            "landed {} mm off (tolerance {})",
            num(v),
            plain(judge.tolerance_mm)
        )),
        None => broke.push("no landing".into()),
        _ => {}
    }
    if let Some(v) = r
        .max_landing_orientation_deg
        .filter(|v| *v > judge.tolerance_deg)
    {
        broke.push(format!(
            "landed {} deg off (tolerance {})",
            num(v),
            plain(judge.tolerance_deg)
        ));
    }
    if let Some(v) = r.min_clearance_mm.filter(|v| *v < judge.clearance_mm) {
        broke.push(format!(
            "came within {} mm of the station (margin {})",
            num(v),
            plain(judge.clearance_mm)
        ));
    }
    if r.unexpected_contacts > 0 {
        broke.push(format!("{} unexpected contacts", r.unexpected_contacts));
    }
    broke.join("; ")
}

/// The failed runs table's columns.
const FAILED_HEAD: [Column; 8] = [
    column("Run", "", ""),
    column("Seed", "", ""),
    column("Cause", "", ""),
    column("Step", "", "the step that failed"),
    column("Landing", "mm", "worst"),
    column("Clearance", "mm", "smallest"),
    column("Why", "", ""),
    column("Replay", "", "run it as a single walk"),
];

/// The row of failed run `r`, judged by `judge`, replayed from `runs` (the path of its
/// `runs.jsonl` as the user named the folder).
fn row(r: &RunRecord, judge: &Judgement, runs: &str) -> Vec<Cell> {
    let error: String = why(r, judge).chars().take(240).collect();
    let opt = |v: Option<f64>| v.map_or_else(|| "–".into(), num);
    let replay = shell_quote(&format!("{runs}:{}", r.run));
    vec![
        Cell::num(r.run),
        Cell::num(r.seed),
        Cell::text(html! { code { (cause(r)) } }),
        Cell::num(r.failed_step.map_or_else(|| "–".into(), |s| s.to_string())),
        Cell::num(opt(r.max_landing_position_mm)),
        Cell::num(opt(r.min_clearance_mm)),
        Cell::text(error),
        Cell::text(html! { code.replay { "walk --replay " (replay) } }),
    ]
}

/// The section of the failed runs of `summary`'s sweep (none when none failed), judged by
/// `judge`, replayed from the folder `replay_dir`.
pub(super) fn failed_runs(
    summary: &Summary,
    replay_dir: &str,
    scan: &Scan,
    judge: &Judgement,
) -> Option<Markup> {
    if scan.failed.is_empty() {
        return None;
    }
    let dir = replay_dir.trim_end_matches('/');
    let runs = if dir.is_empty() {
        RUNS.to_string()
    } else {
        format!("{dir}/{RUNS}")
    };
    let rows = scan.failed.iter().map(|r| row(r, judge, &runs));
    let failed = summary.runs - summary.successes;
    let shown = if failed as usize > scan.failed.len() {
        format!(
            "The {} failed runs with the smallest indices, of {failed}.",
            scan.failed.len()
        )
    } else {
        format!("All {failed} failed runs.")
    };
    Some(html! {
        p { (shown) " Replay one as a single walk (with frames and plots) with its command." }
        (table("failed", &FAILED_HEAD, rows))
    })
}

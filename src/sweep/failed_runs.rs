//! The failed runs on a sweep's page: the first [`super::LISTED_FAILURES`] by index, each with why it
//! failed and the command that replays it as a single walk.

use maud::{html, Markup};

use super::run_scan::{cause, Scan};
use super::{Judgement, RunRecord, Summary};
use crate::output::file_names::{PAGE, RUNS};
use crate::output::page::html::{column, num, plain, table, url, Cell, Column};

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

/// The row of failed run `r`, judged by `judge`, replayed from `dir` (the sweep's folder as the
/// user named it) into its `replay_<run>/`, whose page the row links.
fn row(r: &RunRecord, judge: &Judgement, dir: &str) -> Vec<Cell> {
    let error: String = why(r, judge).chars().take(240).collect();
    let opt = |v: Option<f64>| v.map_or_else(|| "–".into(), num);
    let replay = shell_quote(&format!("{}:{}", in_dir(dir, RUNS), r.run));
    let folder = replay_folder(r.run);
    let into = shell_quote(&in_dir(dir, &folder));
    vec![
        Cell::num(r.run),
        Cell::num(r.seed),
        Cell::text(html! { code { (cause(r)) } }),
        Cell::num(r.failed_step.map_or_else(|| "–".into(), |s| s.to_string())),
        Cell::num(opt(r.max_landing_position_mm)),
        Cell::num(opt(r.min_clearance_mm)),
        Cell::text(error),
        Cell::text(html! {
            code.replay { "walk --replay " (replay) " -o " (into) }
            " " a href=(url(&format!("{folder}/{PAGE}"))) { "its 3D replay, once run" }
        }),
    ]
}

/// The folder a failed run's replay command writes, inside the sweep's folder (a resume, a
/// rerun or a merge into that folder leaves it be).
pub fn replay_folder(run: u64) -> String {
    crate::output::file_names::replay_dir(run)
}

/// `name` inside the folder `dir` as the user named it (`name` alone for none).
fn in_dir(dir: &str, name: &str) -> String {
    if dir.is_empty() {
        name.to_string()
    } else {
        format!("{dir}/{name}")
    }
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
    let rows = scan.failed.iter().map(|r| row(r, judge, dir));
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
        p { (shown) " Replay one as a single walk (with frames, plots and its report page with the 3D replay) with its command." }
        (table("failed", &FAILED_HEAD, rows))
    })
}

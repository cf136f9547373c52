//! The tables a run prints: every step's landing, drift and clearance; a sweep's summary.

use stationarm::output::WalkReport;
use stationarm::sweep::{Distribution, Summary};

use crate::console::say;

/// Prints the route and the per-step table.
pub fn steps(report: &WalkReport) -> std::io::Result<()> {
    let planned = report.planned_route.len().saturating_sub(1);
    let mut text = if report.steps.len() == planned {
        format!(
            "route {} ({} steps, planned in {:.2} s)\n",
            report.route.join(" -> "),
            report.steps.len(),
            report.planning_time_s
        )
    } else {
        // A walk that stopped: what it planned, and how far it got.
        format!(
            "route {} ({planned} steps planned in {:.2} s; {} walked: {})\n",
            report.planned_route.join(" -> "),
            report.planning_time_s,
            report.steps.len(),
            report.route.join(" -> "),
        )
    };
    // The socket columns as wide as the longest name (a user's model names its own sockets).
    let width = |name: fn(&stationarm::output::StepReport) -> &str| {
        report
            .steps
            .iter()
            .map(|s| name(s).len())
            .fold(4, usize::max)
    };
    let (wf, wt) = (width(|s| &s.from), width(|s| &s.to));
    text.push_str(&format!(
        "step  {:>wf$} -> {:<wt$} base swing  time_s  landing_mm  landing_deg   drift_mm  clearance_mm  contacts  latched\n",
        "from", "to"
    ));
    for s in &report.steps {
        text.push_str(&format!(
            "{:>4}  {:>wf$} -> {:<wt$} {:>4} {:>5}  {:>6.2}  {:>10.6}  {:>11.6}  {:>9.6}  {:>12.1}  {:>8}  {}\n",
            s.index,
            s.from,
            s.to,
            s.base_foot.to_string(),
            s.swing_foot.to_string(),
            s.duration_s,
            s.landing_position_error_mm,
            s.landing_orientation_error_deg,
            s.base_drift_mm,
            s.min_clearance_mm,
            s.unexpected_contacts,
            if s.latched { "yes" } else { "no" },
        ));
    }
    say(&text)
}

/// Prints a sweep's summary.
pub fn summary(s: &Summary) -> std::io::Result<()> {
    let mut text = format!(
        "{} runs: success rate {:.3} ({} succeeded, {} completed; success = every step latched within {} mm and {} deg, clearance >= {} mm, no contact)\n",
        s.runs, s.success_rate, s.successes, s.completed, s.tolerance_mm, s.tolerance_deg, s.clearance_mm
    );
    let mut show = |name: &str, d: &Option<Distribution>| {
        if let Some(d) = d {
            text.push_str(&format!(
                "  {name:<28} median {:.4}  p95 {:.4}  max {:.4}\n",
                d.median, d.p95, d.max
            ));
        }
    };
    show("worst landing error (mm)", &s.landing_position_mm);
    show("worst landing error (deg)", &s.landing_orientation_deg);
    show("peak latch force (N)", &s.latch_force_n);
    show("peak latch torque (N m)", &s.latch_torque_nm);
    show("last-look estimate error (mm)", &s.last_look_error_mm);
    show("last-look estimate error (deg)", &s.last_look_error_deg);
    if let Some(c) = &s.min_clearance_mm {
        text.push_str(&format!(
            "  {:<28} median {:.2}  p05 {:.2}  min {:.2}\n",
            "smallest clearance (mm)", c.median, c.p05, c.min
        ));
    }
    for (kind, n) in &s.failures {
        text.push_str(&format!("  failed: {n} {kind}\n"));
    }
    say(&text)
}

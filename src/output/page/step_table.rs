//! The steps table of a walk's page: one row per step with its landing errors, drift,
//! clearances, contacts, latch loads, captures, slow-down and how it was planned.

use std::fmt::Write;

use super::html::{escape, fixed, num, table, Cell};
use crate::output::{StepReport, WalkReport};

/// The columns: title (with its unit) and what it means.
const STEP_HEAD: [(&str, &str); 15] = [
    ("Step", ""),
    (
        "From → to",
        "base socket → target socket, and the moving foot",
    ),
    (
        "Landing<span class=\"u\">mm</span>",
        "latch origins apart before latching",
    ),
    (
        "Landing<span class=\"u\">deg</span>",
        "latch sites apart before latching",
    ),
    (
        "Base drift<span class=\"u\">mm</span>",
        "largest motion of the base foot",
    ),
    (
        "Clearance<span class=\"u\">mm</span>",
        "smallest arm–station distance",
    ),
    (
        "Self<span class=\"u\">mm</span>",
        "smallest link–link distance",
    ),
    ("Contacts", "unexpected contact pairs (must be 0)"),
    ("Force<span class=\"u\">N</span>", "peak latch force"),
    ("Torque<span class=\"u\">N·m</span>", "peak latch torque"),
    ("Captures", "approaches made"),
    ("Slow-down", "1: not slowed for the magnet's capacity"),
    ("Latched", ""),
    ("Re&shy;planned", "planned from the measured state"),
    (
        "Via<span class=\"u\">mm</span>",
        "height of the transfer's via point",
    ),
];

/// The steps section: the table, or a line saying no step moved.
pub(super) fn steps(r: &WalkReport) -> String {
    if r.steps.is_empty() {
        return "<p>No step moved.</p>\n".into();
    }
    let mut out = table("steps", &STEP_HEAD, r.steps.iter().map(step_row));
    let time: f64 = r.steps.iter().map(|s| s.duration_s).sum();
    let _ = writeln!(
        out,
        "<p class=\"legend\">{} steps, {} s of motion. Hover a column's title for its meaning.</p>",
        r.steps.len(),
        fixed(time, 2)
    );
    out
}

fn step_row(s: &StepReport) -> Vec<Cell> {
    let yes = |b: bool| if b { "yes" } else { "no" }.to_string();
    vec![
        Cell::num(s.index.to_string()),
        Cell::text(format!(
            "{} → {}<span class=\"u\">foot {}</span>",
            escape(&s.from),
            escape(&s.to),
            s.swing_foot.letter().to_uppercase()
        )),
        Cell::num(num(s.landing_position_error_mm)),
        Cell::num(num(s.landing_orientation_error_deg)),
        Cell::num(num(s.base_drift_mm)),
        Cell::num(num(s.min_clearance_mm)),
        Cell::num(num(s.min_self_clearance_mm)),
        Cell::flag(s.unexpected_contacts.to_string(), s.unexpected_contacts > 0),
        Cell::num(num(s.peak_latch_force_n)),
        Cell::num(num(s.peak_latch_torque_nm)),
        Cell::flag(s.capture_attempts.to_string(), s.capture_attempts > 1),
        Cell::num(fixed(s.slowdown, 2)),
        Cell::flag(yes(s.latched), !s.latched),
        Cell::num(yes(s.replanned)),
        Cell::num(fixed(s.via_height_m * 1000.0, 0)),
    ]
}

//! The steps table of a walk's page: one row per step with its landing errors, drift,
//! clearances, contacts, latch loads, captures, slow-down and how it was planned.

use maud::{html, Markup};

use super::html::{column, fixed, num, table, Cell, Column};
use crate::output::{StepReport, WalkReport};

/// The columns: title, unit and what it means.
const STEP_HEAD: [Column; 15] = [
    column("Step", "", ""),
    column(
        "From → to",
        "",
        "base socket → target socket, and the moving foot",
    ),
    column("Landing", "mm", "latch origins apart before latching"),
    column("Landing", "deg", "latch sites apart before latching"),
    column("Base drift", "mm", "largest motion of the base foot"),
    column("Clearance", "mm", "smallest arm–station distance"),
    column("Self", "mm", "smallest link–link distance"),
    column("Contacts", "", "unexpected contact pairs (must be 0)"),
    column("Force", "N", "peak latch force"),
    column("Torque", "N·m", "peak latch torque"),
    column("Captures", "", "approaches made"),
    column("Slow-down", "", "1: not slowed for the magnet's capacity"),
    column("Latched", "", ""),
    // A soft hyphen: the narrow column breaks the word there.
    column("Re\u{ad}planned", "", "planned from the measured state"),
    column("Via", "mm", "height of the transfer's via point"),
];

/// The steps section: the table, or a line saying no step moved.
pub(super) fn steps(r: &WalkReport) -> Markup {
    if r.steps.is_empty() {
        return html! { p { "No step moved." } };
    }
    let time: f64 = r.steps.iter().map(|s| s.duration_s).sum();
    html! {
        (table("steps", &STEP_HEAD, r.steps.iter().map(step_row)))
        p.legend {
            (r.steps.len()) " steps, " (fixed(time, 2))
            " s of motion. Hover a column's title for its meaning."
        }
    }
}

fn step_row(s: &StepReport) -> Vec<Cell> {
    let yes = |b: bool| if b { "yes" } else { "no" };
    let route = html! {
        (s.from) " → " (s.to)
        span.u { "foot " (s.swing_foot.letter().to_uppercase()) }
    };
    vec![
        Cell::num(s.index),
        Cell::text(route),
        Cell::num(num(s.landing_position_error_mm)),
        Cell::num(num(s.landing_orientation_error_deg)),
        Cell::num(num(s.base_drift_mm)),
        Cell::num(num(s.min_clearance_mm)),
        Cell::num(num(s.min_self_clearance_mm)),
        Cell::flag(s.unexpected_contacts, s.unexpected_contacts > 0),
        Cell::num(num(s.peak_latch_force_n)),
        Cell::num(num(s.peak_latch_torque_nm)),
        Cell::flag(s.capture_attempts, s.capture_attempts > 1),
        Cell::num(fixed(s.slowdown, 2)),
        Cell::flag(yes(s.latched), !s.latched),
        Cell::num(yes(s.replanned)),
        Cell::num(fixed(s.via_height_m * 1000.0, 0)),
    ]
}

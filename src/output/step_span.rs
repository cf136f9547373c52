//! A walking step as the plots see it: its time span, label, landing errors and tolerance.

/// A step's time span and label.
#[derive(Debug, Clone, PartialEq)]
pub struct StepSpan {
    /// Step number, from 1.
    pub index: usize,
    /// Label, e.g. `s0 -> s1 (foot b)`.
    pub label: String,
    /// Start and end, simulated seconds.
    pub t0: f64,
    /// End, s.
    pub t1: f64,
    /// Landing position error, mm.
    pub landing_mm: f64,
    /// Landing orientation error, deg.
    pub landing_deg: f64,
    /// The capture tolerance the landing was judged by: position, mm.
    pub tolerance_mm: f64,
    /// Orientation, deg.
    pub tolerance_deg: f64,
}

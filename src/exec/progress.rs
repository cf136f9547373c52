//! Progress reports of a run, for progress displays.

use crate::planner::PlanningProgress;

/// Where a running walk is.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Progress {
    /// Simulated time so far, s.
    pub sim_time: f64,
    /// Simulated time the planned walk takes, s.
    pub total_time: f64,
    /// Frames submitted so far.
    pub frames: usize,
    /// Step under way, from 1.
    pub step: usize,
    /// Steps planned.
    pub steps: usize,
}

/// What a run reports as it goes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ProgressEvent {
    /// Planning before motion (reported after each planned step).
    Planning(PlanningProgress),
    /// Walking (reported every 50 ms of simulated time).
    Walking(Progress),
    /// A phase began: the step (0 before the first), the phase (the telemetry's `phase`), the
    /// simulated time, s.
    Phase {
        /// The walking step.
        step: usize,
        /// `lift-off`, `transfer`, `look`, `approach`, `settle`, `back-off`, `hold`, ...
        phase: &'static str,
        /// When, s.
        t: f64,
    },
}

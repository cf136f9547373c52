//! What running a planned walk reads and does not change, handed through its parts.

use crate::config::WalkConfig;
use crate::planner::{PlannedRoute, Stance, StepContext, StepPlanner};

/// What running a planned walk reads and does not change: the settings, the planner and what
/// its steps need, the start, the route planned on nominal poses and its simulated duration.
#[derive(Clone, Copy)]
pub(super) struct WalkContext<'a> {
    pub(super) cfg: &'a WalkConfig,
    pub(super) planner: &'a dyn StepPlanner,
    pub(super) ctx: &'a StepContext<'a>,
    pub(super) start: &'a Stance,
    pub(super) route: &'a PlannedRoute,
    /// Simulated time the planned walk takes (without capture retries), s.
    pub(super) total_time: f64,
}

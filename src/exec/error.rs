//! Why a walk failed: a typed variant per failure, causes kept as sources.

use super::output_estimate::TooMuchOutput;
use crate::config::ConfigError;
use crate::media::{RenderError, VideoError};
use crate::model::{Foot, ModelError};
use crate::output::{OutputError, PlotError, WalkReport};
use crate::planner::PlanError;
use crate::sensing::{LostTag, SensingError};
use crate::sim::SimError;

/// Why a walk failed.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum WalkError {
    /// A setting is outside its range.
    #[error(transparent)]
    Config(#[from] ConfigError),
    /// The model cannot be used.
    #[error(transparent)]
    Model(#[from] ModelError),
    /// The simulation refused (before any step moved).
    #[error(transparent)]
    Sim(#[from] SimError),
    /// Rendering failed.
    #[error(transparent)]
    Render(#[from] RenderError),
    /// Camera sensing cannot work on this model or route (no foot cameras, a socket without a
    /// tag, a task that lets the foot turn about its axis), or its renderer failed.
    #[error(transparent)]
    Sensing(#[from] SensingError),
    /// The swing foot's camera lost the socket's tag on its last approach (after the capture's
    /// retries); the arm is still held by the base foot.
    #[error("step {index}: foot {foot} could not dock on socket {socket}: its camera lost the socket's tag on the last approach; the arm is still held by the base foot")]
    TagLost {
        /// Step number, from 1.
        index: usize,
        /// Swing foot.
        foot: Foot,
        /// Target socket.
        socket: String,
        /// The last loss.
        source: Box<LostTag>,
    },
    /// The output folder cannot be used or written.
    #[error(transparent)]
    Output(#[from] OutputError),
    /// The video could not be written.
    #[error(transparent)]
    Video(#[from] VideoError),
    /// A plot could not be written.
    #[error(transparent)]
    Plot(#[from] PlotError),
    /// The run would write more than its limits allow.
    #[error(transparent)]
    TooMuchOutput(#[from] TooMuchOutput),
    /// The arm touches the station at home on its start socket, before anything moves: the
    /// station as perturbed starts in collision.
    #[error("the arm touches the station before anything moves ({between}): the walk starts in collision (a socket perturbed into the hull under the base foot, or a contact the model does not exclude)")]
    StartsInCollision {
        /// The two geoms.
        between: String,
    },
    /// Servo set-points updated faster than the physics steps.
    #[error("servo.control_hz = {hz} is above the physics rate ({physics_hz:.0} Hz, 1 / the model's timestep)")]
    ControlRate {
        /// Asked for.
        hz: f64,
        /// 1 / timestep.
        physics_hz: f64,
    },
    /// Telemetry faster than the physics.
    #[error("output.telemetry_hz = {hz} is above the physics rate ({physics_hz:.0} Hz, 1 / the model's timestep)")]
    TelemetryRate {
        /// Asked for.
        hz: f64,
        /// 1 / timestep.
        physics_hz: f64,
    },
    /// A route step goes nowhere.
    #[error("step {index} goes from {socket} to itself")]
    StepToItself {
        /// Step number, from 1.
        index: usize,
        /// The socket.
        socket: String,
    },
    /// The goal is where the arm stands.
    #[error("the arm already stands on {socket}")]
    AlreadyThere {
        /// The socket.
        socket: String,
    },
    /// The goal is not in the scenario's socket network.
    #[error("goal {goal} is not among the scenario's sockets")]
    GoalNotAllowed {
        /// The goal.
        goal: String,
    },
    /// A step could not be planned; nothing of that step has moved.
    #[error("step {index} ({from} -> {to}) cannot be planned")]
    Plan {
        /// Step number, from 1.
        index: usize,
        /// Base socket.
        from: String,
        /// Target socket.
        to: String,
        /// Why (boxed, so that every `Result` of the executor stays small).
        source: Box<PlanError>,
    },
    /// No route reaches the goal socket.
    #[error("no route from {start} to {goal} within {max_steps} steps; reachable from {start}: {reachable}")]
    NoRoute {
        /// Start socket.
        start: String,
        /// Goal socket.
        goal: String,
        /// Depth bound used.
        max_steps: usize,
        /// Comma-separated sockets the arm can reach from the start.
        reachable: String,
    },
    /// No step can dock on the goal socket, whatever the joints.
    #[error("no route from {start} to {goal}: no step can dock on {goal}")]
    GoalUndockable {
        /// Start socket.
        start: String,
        /// Goal socket.
        goal: String,
        /// Why (the approach line blocked for either foot).
        source: Box<PlanError>,
    },
    /// The planning budget ran out before a route was found.
    #[error("no route from {start} to {goal} found before the budget ran out; reachable so far: {reachable}")]
    RouteOutOfTime {
        /// Start socket.
        start: String,
        /// Goal socket.
        goal: String,
        /// Sockets reached so far.
        reachable: String,
        /// The budget error.
        source: Box<PlanError>,
    },
    /// The base foot was not latched where the step starts (the latch invariant).
    #[error("step {index}: foot {foot} is not latched on {socket}; the step is not started")]
    BaseNotLatched {
        /// Step number.
        index: usize,
        /// The base foot.
        foot: Foot,
        /// Its socket.
        socket: String,
    },
    /// The foot landed outside the capture tolerance; it stays unlatched, the base holds.
    #[error(
        "step {index}: foot {foot} landed {position_mm:.3} mm / {orientation_deg:.3} deg off \
         socket {socket}, outside the capture tolerance; the arm is still held by the base foot"
    )]
    NotCaptured {
        /// Step number, from 1.
        index: usize,
        /// Swing foot.
        foot: Foot,
        /// Target socket.
        socket: String,
        /// Position error, mm.
        position_mm: f64,
        /// Orientation error, deg.
        orientation_deg: f64,
    },
    /// The arm touched something other than a socket with a foot: the step stops where it
    /// is, the arm held by the base foot.
    #[error("step {index}: the arm touched the station at t = {time:.3} s ({between}); the step stopped with the arm held by the base foot")]
    Contact {
        /// Step number.
        index: usize,
        /// Simulated time, s.
        time: f64,
        /// The two geoms.
        between: String,
    },
    /// The simulation stopped during a step (a MuJoCo warning, a divergence, a refused latch
    /// operation).
    #[error("step {index} stopped")]
    Stopped {
        /// Step number, from 1.
        index: usize,
        /// Why.
        source: SimError,
    },
}

impl WalkError {
    /// A short kind for reports: `not_captured`, `simulation`, `planning`, ...
    pub fn kind(&self) -> &'static str {
        match self {
            WalkError::NotCaptured { .. } => "not_captured",
            WalkError::TagLost { .. } => "tag_lost",
            WalkError::StartsInCollision { .. } => "starts_in_collision",
            WalkError::Sensing(SensingError::Render(_)) => "render",
            WalkError::Contact { .. } => "contact",
            WalkError::Stopped { .. } | WalkError::Sim(_) => "simulation",
            WalkError::Plan { .. }
            | WalkError::NoRoute { .. }
            | WalkError::RouteOutOfTime { .. }
            | WalkError::GoalUndockable { .. } => "planning",
            WalkError::BaseNotLatched { .. } => "latch_invariant",
            WalkError::Render(_) | WalkError::Video(_) => "render",
            WalkError::Output(_) | WalkError::Plot(_) | WalkError::TooMuchOutput(_) => "output",
            _ => "input",
        }
    }
}

/// A failed walk: the error, and the report of what was done before it (also written to the
/// output folder when there is one).
#[derive(Debug)]
pub struct WalkFailure {
    /// What failed.
    pub error: WalkError,
    /// The steps that ran, when any did.
    pub report: Option<Box<WalkReport>>,
}

impl std::fmt::Display for WalkFailure {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        self.error.fmt(f)
    }
}

impl std::error::Error for WalkFailure {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        self.error.source()
    }
}

impl From<WalkError> for WalkFailure {
    fn from(error: WalkError) -> Self {
        Self {
            error,
            report: None,
        }
    }
}

/// An error and its sources, joined by ": " on one line.
pub fn error_chain(e: &dyn std::error::Error) -> String {
    let mut messages = vec![e.to_string()];
    let mut source = e.source();
    while let Some(s) = source {
        messages.push(s.to_string());
        source = s.source();
    }
    join_causes(messages)
}

/// An error's messages, outermost first, joined with `: `, each cause said once: one whose
/// text the message so far already holds (an OS error a wrapper printed) is left out.
pub fn join_causes(messages: impl IntoIterator<Item = String>) -> String {
    let mut text = String::new();
    for m in messages {
        if m.is_empty() || text.contains(&m) {
            continue;
        }
        if !text.is_empty() {
            text.push_str(": ");
        }
        text.push_str(&m);
    }
    text
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_os_error_a_wrapper_already_printed_is_said_once() {
        let os = std::io::Error::from_raw_os_error(libc::ENOSPC);
        let e = crate::output::OutputError::Io {
            path: "out/telemetry.csv".into(),
            source: os,
        };
        let text = error_chain(&e);
        assert_eq!(text.matches("No space left on device").count(), 1, "{text}");
        assert!(
            text.starts_with("cannot write output out/telemetry.csv"),
            "{text}"
        );
        assert_eq!(
            join_causes(["a".to_string(), "b".into(), "".into(), "b".into()]),
            "a: b"
        );
    }
}

//! Execution: the walk as a whole ([`run_walk`]), each step (re-planned, checked, played,
//! docked, latched), the capture check and retries, the monitors, the outputs of a run.
//!
//! Owns: the order of events in a walk and every safety check at run time, whichever planner
//! planned. Must not touch: `MjData` directly (only through `Sim`).

mod dock;
mod error;
mod eyes;
mod live;
mod monitor;
mod output_estimate;
mod progress;
mod recording;
mod report_skeleton;
mod route;
mod runner;
mod step_exec;
mod walk;
mod walk_context;

pub use dock::{landing_error, Docking};
pub use error::{error_chain, join_causes, WalkError, WalkFailure};
pub use monitor::StepWatch;
pub use output_estimate::{check_estimate, estimate, OutputEstimate, TooMuchOutput};
pub use progress::{Progress, ProgressEvent};
pub use walk::{plan_walk, run_walk, run_walk_with, WalkPlan};

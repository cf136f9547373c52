//! What a run leaves behind: the output folder it owns (manifest, lock), `report.json`,
//! `telemetry.csv`, the plots, the report page; and the estimate of all that before it starts.
//!
//! Owns: every file a run writes, and the rule that no file this tool did not write is ever
//! deleted or overwritten. Must not touch: MuJoCo, planning.

mod admission;
mod confine;
mod created_paths;
mod error;
pub mod file_names;
mod folder;
mod landing_plot;
mod lock;
mod manifest;
pub mod page;
mod plot_style;
mod plots;
mod replacement;
mod replay3d;
mod report;
mod rgb_png;
mod sequence;
mod step_span;
mod telemetry;

pub use error::OutputError;
pub use folder::{write_atomically, OutputFolder};
pub use lock::Holder;
pub use manifest::{Manifest, RunKind, RunState};
pub use page::{walk_folder_page, walk_page, WalkPageInput};
pub use plots::{plot_files, write_plots, PlotError, Sample};
pub use replay3d::{Motion, Replay3d, ReplayEvent, MAX_REPLAY_SAMPLES, REPLAY_HZ};
pub use report::{ArmReport, FailureReport, SightingReport, SocketReport, StepReport, WalkReport};
pub use rgb_png::encode_rgb_png;
pub use sequence::Sequence;
pub use step_span::StepSpan;
pub use telemetry::{TelemetryRow, TelemetryWriter};

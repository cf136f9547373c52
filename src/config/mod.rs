//! Configuration: one [`WalkConfig`] in SI units with one set of defaults, the documented range
//! of every setting, and scenario files (TOML) that fill it.
//!
//! Owns: defaults, ranges, the scenario format. Must not touch: MuJoCo, outputs.

pub mod bounds;
mod input_files;
mod located;
mod scenario;
mod scenario_file;
mod validate;
mod walk_config;

pub use input_files::{input_files, ContentError};
pub use scenario::{Scenario, ScenarioError};
pub use scenario_file::ScenarioFile;
pub use validate::{validate, ConfigError};
pub use walk_config::{
    CaptureSettings, FrameSettings, Goal, MagnetSettings, OutputSettings, SafetySettings, Sensing,
    ServoSettings, StepSettings, Transfer, WalkConfig,
};

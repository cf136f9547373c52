//! What the integration tests share: the repository's paths and shipped models, the `walk`
//! binary and the shape of its failures, child processes run under a deadline, output folders
//! written by hand, a sweep's configuration, a machine kept busy, and what a test does when a program it needs is
//! missing.

mod busy;
pub mod children;
pub mod folders;
mod prerequisites;
mod repo;
mod sweeps;
mod walk_binary;

pub use busy::with_cores_busy;
pub use prerequisites::{on_path, prerequisite_missing, prerequisite_not_provisioned};
pub use repo::{model_path, model_scenarios, model_xml, models, root, scenario_with, shipped_xml};
pub use sweeps::{perturbed, sweep_config};
pub use walk_binary::{error_line_with_code, fails, fails_in, fails_with, fails_with_in, walk};

//! stationarm: a headless MuJoCo harness for walking space-station robotic arms.
//!
//! A user's MJCF model (station, sockets, a walking arm with a foot at each end, one weld per
//! foot and socket) is read into an [`model::Arm`] and its sockets; a walk is planned step by
//! step before the arm moves ([`planner`], with a [`planner::StepPlanner`] the user may
//! replace), executed in MuJoCo with every safety check at run time ([`exec`]), and written
//! to an output folder the run owns ([`output`]), with frames and video ([`media`]). Sweeps run
//! many walks on perturbed stations ([`sweep`]). An arm from a URDF or a plain MJCF file and a
//! station are composed into such a model by [`compose`]. The pure core — chains, D-H tables, IK,
//! trajectories — is the `stationarm-kinematics` crate, re-exported as [`kinematics`] and
//! [`trajectory`].
//!
//! ```no_run
//! use stationarm::config::Scenario;
//! let scenario = Scenario::load("scenarios/default.toml".as_ref()).unwrap();
//! let mut cfg = scenario.walk;
//! cfg.output.dir = None; // simulate and report only
//! let report = stationarm::exec::run_walk(&cfg).unwrap();
//! for s in &report.steps {
//!     println!("{} -> {}: {:.4} mm", s.from, s.to, s.landing_position_error_mm);
//! }
//! ```
//!
//! See `ARCHITECTURE.md` for the module map and invariants.

pub use stationarm_kinematics as kinematics;
pub use stationarm_kinematics::trajectory;

pub mod compose;
pub mod config;
pub mod exec;
pub mod input_file;
pub mod media;
pub mod model;
pub mod output;
pub mod planner;
pub mod sensing;
pub mod sim;
pub mod sweep;
#[cfg(test)]
mod test_support;

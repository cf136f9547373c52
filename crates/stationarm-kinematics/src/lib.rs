//! stationarm-kinematics: the pure core of stationarm — serial chains of revolute joints, D-H
//! tables, forward and inverse kinematics, and joint-space trajectories.
//!
//! The IK ([`IkSolver`]) solves a full pose of a chain in the Tianhe layout in closed form
//! ([`closed_form`]: a grid over the redundant roll across the closed-form branches, the best
//! minima refined), and any other task or chain numerically (Levenberg–Marquardt from seeded
//! starts); [`IkSolver::method`] says which a chain gets.
//!
//! Architecture invariant: nothing in this crate touches MuJoCo, files or the clock; it has no
//! mujoco-rs dependency (a check in `cargo xtask test` keeps it so), so its tests build and run on
//! a machine without MuJoCo (`cargo test -p stationarm-kinematics`).
//!
//! ```
//! use stationarm_kinematics::{DhRow, DhTable, IkSolver};
//!
//! // A planar two-link arm, 0.3 m and 0.2 m links, written as a standard D-H table.
//! let chain = DhTable::standard(vec![
//!     DhRow::mm_deg("shoulder", 300.0, 0.0, 0.0, 0.0).with_limits_deg(-170.0, 170.0),
//!     DhRow::mm_deg("elbow", 200.0, 0.0, 0.0, 0.0).with_limits_deg(-170.0, 170.0),
//! ])
//! .to_chain()
//! .unwrap();
//! let tip = chain.fk(&[0.0, 0.0]).unwrap();
//! assert!((tip.translation.x - 0.5).abs() < 1e-12);
//! # let _ = IkSolver::default();
//! ```

mod chain;
pub mod closed_form;
mod dh;
pub mod fixtures;
mod ik;
#[doc = include_str!("../docs/ik_guide.md")]
pub mod ik_guide {}
pub mod trajectory;

pub use chain::{Chain, ChainError, Joint};
pub use dh::{DhConvention, DhError, DhRow, DhTable};
pub use ik::{
    pose_error, IkError, IkMethod, IkOptions, IkSolution, IkSolver, Task, POSE_TOLERANCE,
};

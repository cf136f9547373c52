//! Inverse kinematics of a chain's tip for any [`Task`], the redundancy resolved toward the
//! current configuration: [`IkSolver`] (`solver`; `method`: which solver a chain gets), its
//! `options`, `task` (errors and Jacobian rows), `numeric` (descent, null-space refinement),
//! `starts` and `multistart` (the seeded multi-start loop), `solution` (the shared measures).

mod method;
mod multistart;
pub(crate) mod numeric;
mod options;
pub(crate) mod solution;
mod solver;
mod starts;
mod task;

pub use method::IkMethod;
pub use options::{IkError, IkOptions};
pub use solution::{pose_error, IkSolution, POSE_TOLERANCE};
pub use solver::IkSolver;
pub use task::Task;

//! Inverse kinematics of a chain's tip for any [`Task`], with the redundancy resolved toward the
//! current configuration: the public face [`IkSolver`] (`solver`, documented there with the
//! method; `method` says which solver a chain gets), its `options`, `task` (error vectors and
//! Jacobian rows), `numeric` (the descent and null-space refinement), `starts` (seeded start
//! configurations), `multistart` (the multi-start loop) and `solution` (the measures both this
//! and the closed form judge a solution by).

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

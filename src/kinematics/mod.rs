//! Pure kinematics: serial chains, D-H tables, forward and inverse kinematics.
//!
//! Nothing here touches MuJoCo, files or the clock.

mod arm;
mod chain;
mod dh;
mod ik;

pub use arm::{mirrored, stationarm_chain, stationarm_dh, JOINT_NAMES};
pub use chain::{Chain, Joint};
pub use dh::{DhConvention, DhRow, DhTable};
pub use ik::{pose_error, IkError, IkOptions, IkSolution, IkSolver};

//! Closed-form inverse kinematics of the stationarm's 7-joint Tianhe layout (a UR-type chain
//! behind one extra roll), for the full 6-D pose ([the IK guide](crate::ik_guide), §3–4):
//! `ur.rs` solves a UR-type six (structure detected by `layout.rs`); [`RedundantUr`] searches
//! the held roll for the configuration closest to the current one (`roll_grid.rs`), or the
//! closest point of every branch. The numeric solver is the fallback for every other chain, and
//! measures residuals, tolerances and limits the same way (`ik/solution.rs`).

mod closest;
mod family;
mod geom;
mod layout;
mod redundant;
mod rigid;
mod roll_grid;
mod ur;

pub use redundant::{RedundantUr, Q7};

//! Closed-form full-pose IK of the 7-joint Tianhe layout, a UR-type chain behind one extra roll
//! ([the IK guide](crate::ik_guide), §3–4): `ur.rs` solves a UR-type six (detected by
//! `layout.rs`); [`RedundantUr`] searches the held roll (`roll_grid.rs`) for the configuration
//! closest to the current one, or the closest point of every branch (`closest.rs`).

mod closest;
mod family;
mod geom;
mod layout;
mod redundant;
mod roll_grid;
mod ur;

pub use redundant::{RedundantUr, Q7};

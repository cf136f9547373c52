//! Closed-form inverse kinematics of the stationarm's 7-joint Tianhe layout (a UR-type chain
//! behind one extra roll), for the full 6-D pose.
//!
//! * A UR-type six-joint chain: axes, read from the chain alone, that follow
//!   `axis1 ⟂ axis2 ∥ axis3 ∥ axis4 ⟂ axis5 ⟂ axis6` with axes 5 and 6 meeting (or the same
//!   pattern seen from the tip), has up to 8 branches in closed form, in the chain's own joint
//!   values. The derivation (after Hawkins' UR-5/UR-10 solution, written with Paden–Kahan
//!   subproblems on the chain's own axis lines) is in `ur.rs`.
//! * [`RedundantUr`]: a seven-joint chain whose first and/or last joint, held fixed, leaves a
//!   UR-type chain — the stationarm from either foot, both ways (shoulder roll or wrist roll
//!   held). The held joint is the redundancy parameter: [`RedundantUr::solve`] searches it on a
//!   grid across all branches and refines the best minima (`roll_grid.rs`) for the
//!   configuration on the self-motion manifold closest to the current one, and
//!   [`RedundantUr::branches`] gives the closest point found on every branch. Each
//!   parametrisation is ill-conditioned near its own wrist singularity (its wrist roll parallel
//!   to its pitch axes), where the other one is not: the solve asks both unless the answer is
//!   near the current configuration and clear of both singularities.
//!
//! Detection costs a few microseconds and allocates; do it once per chain and keep the result
//! ([`crate::IkSolver`] keeps the layouts it detected, keyed by the chain). The numeric solver
//! remains the fallback for every chain that is not detected. Residuals, tolerances and joint
//! limits are measured as the numeric solver measures them (`ik/solution.rs`).

mod closest;
mod family;
mod geom;
mod layout;
mod minimize;
mod polish;
mod redundant;
mod rigid;
mod roll_grid;
mod ur;

pub use layout::DETECT_TOLERANCE;
pub use redundant::{RedundantUr, Q7};

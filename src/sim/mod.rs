//! The MuJoCo side: owns `MjData` (and a probe copy on the nominal model), steps it, switches
//! the latches (welds), measures poses, contacts, clearances and latch loads, perturbs the
//! station. Nothing else in the crate touches `MjData` (the renderer borrows it for drawing).
//!
//! Owns: `Sim` and its probe. Must not touch: files (but the model), the clock (but to time
//! `mj_step` calls and replays), planning.

mod clearance;
mod encoder_model;
mod encoders;
mod error;
mod home_clearance;
mod latch;
#[cfg(feature = "viewer")]
mod live;
mod motion;
mod perturb;
mod physics_log;
mod placement;
mod probe;
mod shapes;
mod simulation;

pub use clearance::Clearance;
pub use encoder_model::EncoderModel;
pub use error::SimError;
pub use latch::{LatchLoads, HOLD_ANGLE, HOLD_POSITION};
#[cfg(feature = "viewer")]
pub use live::LiveMirror;
pub use motion::{ArmPose, MotionBound};
pub(crate) use perturb::is_zero;
pub use perturb::Perturbation;
pub use physics_log::{record_physics, PhysicsLog, Replayed};
pub use probe::Probe;
pub use simulation::Sim;

//! stationarm: a headless MuJoCo harness for a walking space-station robotic arm.
//!
//! See `ARCHITECTURE.md` for the module map and invariants. The pure core
//! ([`kinematics`], [`trajectory`], [`plan`]) never touches MuJoCo; [`sim`] owns `MjData`;
//! [`render`] owns the GL context; [`walk`] runs a whole walk and writes its outputs.

pub mod frames;
pub mod kinematics;
pub mod plan;
pub mod plots;
pub mod render;
pub mod route;
pub mod scenario;
pub mod sim;
pub mod sweep;
pub mod tour;
pub mod trajectory;
pub mod video;
pub mod walk;

//! The MJCF conventions: from a user's model to the arm (chain, joints, servos, feet, home
//! posture), the sockets and their welds. Everything the harness knows about a robot comes
//! from here, read from MuJoCo's compiled model; nothing is written into code for one arm.
//!
//! Owns: the naming conventions (the public interface for users' models), the derivation of
//! the kinematic chain, the D-H cross-check, the checks of a model at load (servo reach, `home`
//! within the ranges, latch sites, one latch at start; `home` clear of the station is `sim`'s,
//! which measures distances). Must not touch: `MjData` (that is `sim`'s),
//! files other than the model, the files it reads and a D-H table, the clock.

mod actuators;
mod arm;
mod conventions;
mod dh_check;
mod error;
mod foot;
mod foot_camera;
mod geometry;
mod home_range;
mod joint_order;
mod kinematic_path;
mod latch_site;
mod local_pose;
mod mirror;
mod model_files;
mod mujoco_log;
mod servo_reach;
mod socket_tag;
mod sockets;
mod start_latch;
mod station;
mod utf8_names;

pub use actuators::Servo;
pub use arm::{Arm, ArmJoint, ArmSpec, ArmTask, FootIds};
pub use conventions::{socket_site, FeetNames, HOME_KEY, SOCKET_PREFIX};
pub use error::ModelError;
pub use foot::Foot;
pub use foot_camera::{foot_camera_name, FootCamera, MAX_CAMERA_TILT_DEG};
pub use geometry::{geometry, Geometry, MeshShape, Shape};
pub use joint_order::{ChainJoints, ModelJoints};
pub(crate) use kinematic_path::element_name;
pub use kinematic_path::{derive_path, KinematicPath};
pub use local_pose::body_local_pose;
pub use mirror::symmetry_signs;
pub use model_files::{model_files, Referenced};
pub use mujoco_log::install_log_handler;
pub(crate) use mujoco_log::take_warning;
pub use socket_tag::{
    socket_tag_name, tag_id_of_texture, SocketTag, TAG_BLACK_CELLS, TAG_CELLS, TAG_FAMILY,
};
pub use sockets::Socket;
pub use station::{check_model_input, load_mjcf, load_mjcf_str, StationModel};

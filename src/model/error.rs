//! Errors of reading a model: its file, its conventions, the arm derived from it.

use std::path::PathBuf;

use stationarm_kinematics::{ChainError, DhError};

/// A pointer for names the conventions derive.
fn hint(name: &str) -> &'static str {
    if name.starts_with("foot_") || name.starts_with("weld_") {
        "; the feet's names come from the scenario's [arm] foot_a / foot_b (default `a`, `b`)"
    } else {
        ""
    }
}

/// Why a model cannot be used.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum ModelError {
    /// The model file does not exist.
    #[error("model file {path} does not exist")]
    Missing {
        /// Path given.
        path: PathBuf,
    },
    /// MuJoCo rejected the model.
    #[error("could not load model {path}: {message}")]
    Load {
        /// Path given (or `<string>`).
        path: PathBuf,
        /// MuJoCo's message, on one line.
        message: String,
    },
    /// The model lacks an element the conventions require.
    #[error(
        "model has no {kind} named `{name}`{} (see README, \"Bring your own arm\")",
        hint(name)
    )]
    MissingElement {
        /// Element kind: site, body, weld, keyframe.
        kind: &'static str,
        /// Name looked for.
        name: String,
    },
    /// The model defines no sockets.
    #[error(
        "model has no sockets (bodies named `socket_<name>` with a site `socket_<name>_latch`)"
    )]
    NoSockets,
    /// A socket name the model does not define.
    #[error("unknown socket `{name}`; the model has: {known}")]
    UnknownSocket {
        /// Name asked for.
        name: String,
        /// Comma-separated known names.
        known: String,
    },
    /// The two feet are in different kinematic trees.
    #[error(
        "bodies `{a}` and `{b}` are not connected through the arm (no chain of bodies joins them)"
    )]
    FeetNotConnected {
        /// Foot A's body.
        a: String,
        /// Foot B's body.
        b: String,
    },
    /// A joint on the path between the feet is not a hinge.
    #[error("joint `{joint}` on the path between the feet is a {kind} joint; the arm's joints must be hinges")]
    NotAHinge {
        /// Joint name.
        joint: String,
        /// `slide`, `ball` or `free`.
        kind: &'static str,
    },
    /// The arm's root body does not float.
    #[error("the arm's root body `{body}` has no free joint: the arm must float, held only by its latches")]
    NotFloating {
        /// Root body of the arm's tree.
        body: String,
    },
    /// A joint of the arm is not on the path between the feet.
    #[error("joint `{joint}` is part of the arm but not on the path between the feet (a second path or a branch)")]
    Branch {
        /// Joint name.
        joint: String,
    },
    /// An equality constraint joins two parts of the arm, closing a loop.
    #[error(
        "equality constraint `{name}` joins two parts of the arm: a second path between the feet"
    )]
    ClosedLoop {
        /// Equality name.
        name: String,
    },
    /// A joint of the arm has no actuator.
    #[error("joint `{joint}` has no actuator (add a <position joint=\"{joint}\"/>)")]
    MissingActuator {
        /// Joint name.
        joint: String,
    },
    /// A joint of the arm has several actuators.
    #[error("joint `{joint}` has several actuators ({actuators}); give it exactly one position actuator")]
    AmbiguousActuator {
        /// Joint name.
        joint: String,
        /// Comma-separated actuator names.
        actuators: String,
    },
    /// An arm actuator is not a position servo.
    #[error("actuator `{actuator}` on joint `{joint}` is not a position servo (use <position>: fixed gain kp, affine bias -kp)")]
    NotAPositionServo {
        /// Actuator name.
        actuator: String,
        /// Joint name.
        joint: String,
    },
    /// The arm has too few joints for the task.
    #[error("the arm has {joints} joints; full-pose walking needs at least 6 (or set [arm] task = \"position_axis\" or \"position\")")]
    TooFewJoints {
        /// Joints found on the path.
        joints: usize,
    },
    /// The joints read from the model do not make a chain.
    #[error("the arm's chain: {0}")]
    Chain(#[from] ChainError),
    /// The home posture could not be mirrored for the other foot.
    #[error("cannot derive the home posture for foot B as base: {reason}")]
    Mirror {
        /// Why.
        reason: String,
    },
    /// A D-H table file could not be read.
    #[error("D-H table {path}: {source}")]
    DhFile {
        /// The file.
        path: PathBuf,
        /// Why.
        source: DhError,
    },
    /// A D-H table disagrees with the arm in the model.
    #[error("D-H table {path} disagrees with the model's arm: {what}")]
    DhMismatch {
        /// The file.
        path: PathBuf,
        /// The disagreement (worst pose difference and where, or the joint names).
        what: String,
    },
}

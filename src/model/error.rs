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

/// An interval in degrees, `[-270.0, 270.0] deg`; an unbounded one says so.
fn span((lo, hi): (f64, f64)) -> String {
    if lo.is_infinite() && hi.is_infinite() {
        "any angle (a continuous joint)".into()
    } else {
        format!("[{lo:.1}, {hi:.1}] deg")
    }
}

/// A distance between two geoms in words.
fn gap(mm: f64) -> String {
    if mm < 0.0 {
        format!("{:.1} mm into each other", -mm)
    } else {
        format!("touching ({mm:.3} mm apart)")
    }
}

/// The latch welds active at start, in words.
fn start_welds(active: &[String]) -> String {
    match active {
        [] => "no latch weld is active at start".into(),
        many => format!("latch welds {} are all active at start", many.join(", ")),
    }
}

/// Why a model cannot be used.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum ModelError {
    /// A name in the model is not UTF-8 (MuJoCo keeps names as bytes; the harness reads them
    /// as text).
    #[error(
        "the model has a name that is not UTF-8: `{name}` (each invalid byte sequence shown as �)"
    )]
    NameNotUtf8 {
        /// The name as far as it reads, each invalid byte sequence replaced.
        name: String,
    },
    /// The model file does not exist.
    #[error("model file {path} does not exist")]
    Missing {
        /// Path given.
        path: PathBuf,
    },
    /// The model path is not a regular file (a directory, a FIFO, a device) or cannot be
    /// opened.
    #[error("model file {0}")]
    File(crate::input_file::InputFileError),
    /// A file the model reads (an include, a mesh, a texture...) that is not a regular file or
    /// cannot be opened.
    #[error("{source} (referenced by {by})")]
    Referenced {
        /// The model file that names it.
        by: PathBuf,
        /// Why it cannot be read.
        source: crate::input_file::InputFileError,
    },
    /// A model file that cannot be parsed as XML to find the files it reads.
    #[error("model file {path}: {message}")]
    Xml {
        /// The file.
        path: PathBuf,
        /// Why.
        message: String,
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
    /// A foot camera or a socket tag that breaks its convention.
    #[error("`{element}` {reason} (see models/README.md, \"Cameras and tags\")")]
    BadSensor {
        /// The camera's or tag geom's name.
        element: String,
        /// What is wrong with it.
        reason: String,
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
    /// A joint's servo cannot hold it across its whole range.
    #[error(
        "actuator `{actuator}` can hold joint `{joint}` only within {} but the joint's range is {}: \
         widen its ctrlrange (inheritrange does not account for the gear) or change its gear",
        span(*held), span(*range)
    )]
    ServoReach {
        /// Actuator name.
        actuator: String,
        /// Joint name.
        joint: String,
        /// The angles the servo can hold, deg (infinite: unbounded).
        held: (f64, f64),
        /// The joint's range, deg (infinite: a continuous joint).
        range: (f64, f64),
    },
    /// The `home` keyframe puts a joint outside its range.
    #[error("the home keyframe puts joint `{joint}` at {value_deg:.3} deg, outside its range {}", span(*range))]
    HomeOutsideRange {
        /// Joint name.
        joint: String,
        /// The keyframe's value, deg.
        value_deg: f64,
        /// The joint's range, deg.
        range: (f64, f64),
    },
    /// The home posture, docked, touches or enters the station or the arm itself.
    #[error("the home posture with foot {foot} on socket `{socket}` is not collision-free: geoms `{a}` and `{b}` are {} (see README, \"Bring your own arm\")", gap(*distance_mm))]
    HomeInCollision {
        /// The base foot.
        foot: super::Foot,
        /// The socket it stands on.
        socket: String,
        /// The arm's geom.
        a: String,
        /// The other geom (the station's or the arm's).
        b: String,
        /// Their distance, mm (negative: penetration).
        distance_mm: f64,
    },
    /// A foot's latch site does not point into the arm.
    #[error("latch site `{site}` is flipped or tilted: its z axis must point into the arm, but {what} is {distance_mm:.1} mm away at {angle_deg:.1} deg from it (see README, \"Bring your own arm\")")]
    LatchSiteFlipped {
        /// The site.
        site: String,
        /// The first part of the arm off the site (`joint `j1``, `foot_b_latch`).
        what: String,
        /// How far it is, mm.
        distance_mm: f64,
        /// The angle from the site's z axis to it, deg.
        angle_deg: f64,
    },
    /// Not exactly one latch weld is active when the model starts.
    #[error("{}: exactly one must be, the weld of the foot on its start socket (active=\"true\") (see README, \"Bring your own arm\")", start_welds(active))]
    StartLatches {
        /// The latch welds active at start.
        active: Vec<String>,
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

//! What stops a composition, each naming the file, the element or the setting to change.

use std::path::PathBuf;

use crate::model::ModelError;
use crate::sim::SimError;

/// A composition refused.
#[derive(Debug, thiserror::Error)]
pub enum ComposeError {
    /// MuJoCo could not read a file.
    #[error("cannot read {}: {message}", path.display())]
    Read {
        /// The file.
        path: PathBuf,
        /// MuJoCo's message.
        message: String,
    },
    /// An input file is not one MuJoCo may be given: not a regular file, larger than a model is
    /// read, or reading a file that is a directory, a FIFO or a device.
    #[error("{0}")]
    Input(#[source] ModelError),
    /// A cube or skybox texture given a file per face, whose paths compose cannot carry over.
    #[error("{}: texture `{texture}` gives a file per face (fileright ... fileback), which compose cannot carry over to the model it writes: give it one `file` (a cube or skybox texture reads its faces from one image with `gridsize` and `gridlayout`)", path.display())]
    CubeFaces {
        /// The file with the texture.
        path: PathBuf,
        /// The texture's name (`(unnamed)` without one).
        texture: String,
    },
    /// The station has no socket.
    #[error("{} has no socket: a station needs bodies `socket_<name>`, each with a site `socket_<name>_latch` whose z axis is the socket's outward axis", path.display())]
    NoSockets {
        /// The station.
        path: PathBuf,
    },
    /// The station already holds an arm.
    #[error("{} already holds an arm ({what}): give the station alone", path.display())]
    StationHasArm {
        /// The station.
        path: PathBuf,
        /// What gave it away.
        what: String,
    },
    /// `--start` names no socket.
    #[error("no socket `{name}` in the station (its sockets: {known})")]
    UnknownSocket {
        /// The name given.
        name: String,
        /// The station's sockets.
        known: String,
    },
    /// A foot names no link of the arm.
    #[error("the arm has no link `{name}` (its links: {known})")]
    UnknownLink {
        /// The name given.
        name: String,
        /// The arm's links.
        known: String,
    },
    /// The feet are not the arm's root and one of its descendants.
    #[error("the feet must be the arm's root link and a link below it: {message}")]
    Feet {
        /// What is wrong.
        message: String,
    },
    /// A hinge without limits.
    #[error("joint `{joint}` has no range: composing gives each hinge a position servo over its range (URDF: a revolute joint with <limit lower upper>, not a continuous one)")]
    Unlimited {
        /// The joint.
        joint: String,
    },
    /// The given `home` does not fit the arm.
    #[error("--home gives {given} angles; the arm has {hinges} hinges ({names})")]
    HomeLength {
        /// Angles given.
        given: usize,
        /// Hinges of the arm.
        hinges: usize,
        /// Their names.
        names: String,
    },
    /// No `home` posture clear of the station was found (or the given one is not clear).
    #[error("no home posture with foot A on `{socket}` keeps {margin_mm:.1} mm from the station and between the links ({tried} tried; the best kept {best_mm:.1} mm): give one with --home")]
    NoClearHome {
        /// The start socket.
        socket: String,
        /// The margin asked for, mm.
        margin_mm: f64,
        /// Candidates tried.
        tried: usize,
        /// The best candidate's clearance, mm.
        best_mm: f64,
    },
    /// The composed model fails the checks every model passes at load.
    #[error("the composed model fails the load checks: {0}")]
    Check(#[source] SimError),
    /// Something is already where the model goes.
    #[error("{} exists: compose writes a new file and never replaces one", path.display())]
    Exists {
        /// The model's path.
        path: PathBuf,
    },
    /// The model could not be written.
    #[error("cannot write {}: {source}", path.display())]
    Write {
        /// The model's path.
        path: PathBuf,
        /// The OS error.
        source: std::io::Error,
    },
    /// The file written, loaded back, fails the checks every model passes at load.
    #[error("the model written for {} fails the load checks (nothing was written): {source}", path.display())]
    Written {
        /// The model's path.
        path: PathBuf,
        /// Why it fails.
        source: SimError,
    },
    /// MuJoCo's model-editing API refused an operation.
    #[error("cannot {what}: {message}")]
    Spec {
        /// The operation.
        what: String,
        /// MuJoCo's message.
        message: String,
    },
}

//! What the feet sense of the sockets: each foot's camera rendered at a look, the socket's
//! AprilTag found in the image and its pose estimated, hence the socket's pose relative to the
//! foot (`FootView`); and the tag images a model's textures are made of.
//!
//! Owns: the foot cameras' GL context (one per view, used only by the thread that made it),
//! the tag detector. Must not touch: the simulation's `MjData` (a view renders a state on data
//! of its own), planning, files.

mod foot_view;
mod intrinsics;
mod tag_detector;
mod tag_image;

pub use foot_view::{FootView, Sighting};
pub use intrinsics::Intrinsics;
pub use tag_detector::{reprojection_px, TagDetector, TagSighting};
pub use tag_image::{family_size, tag_image};

use crate::media::RenderError;

/// A socket's tag not found in a foot camera's image.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error(
    "tag {tag} of socket `{socket}` is not in view of `{camera}` (out of view, hidden or unreadable)"
)]
pub struct LostTag {
    /// The socket.
    pub socket: String,
    /// Its tag id.
    pub tag: u32,
    /// The camera that looked.
    pub camera: String,
}

/// Errors of sensing a socket.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum SensingError {
    /// Camera sensing on a model whose feet have no cameras.
    #[error(
        "the model's feet have no cameras (`foot_<f>_camera`); camera sensing needs one on each \
         foot (models/README.md, \"Cameras and tags\"), or `capture.sensing = \"truth\"`"
    )]
    NoCameras,
    /// Camera sensing with an arm task that lets the foot turn about its axis.
    #[error(
        "camera sensing needs `[arm] task = \"pose\"`: with another task the foot may land turned \
         about its axis, and its camera would look away from the socket's tag"
    )]
    NeedsPoseTask,
    /// A socket to be sensed by camera has no tag.
    #[error(
        "socket `{socket}` has no tag (a geom `socket_{socket}_tag`); camera sensing needs one on \
         every socket of the route"
    )]
    NoTag {
        /// The socket.
        socket: String,
    },
    /// A tag id outside the family.
    #[error("there is no tag36h11 tag {id}: the family's ids are 0 to {}", count - 1)]
    NoSuchTag {
        /// Id asked for.
        id: u32,
        /// Tags in the family.
        count: u32,
    },
    /// The socket's tag was not found in the foot camera's image.
    #[error(transparent)]
    TagLost(#[from] LostTag),
    /// The detector could not run.
    #[error("tag detector: {0}")]
    Detector(String),
    /// Rendering the camera's image failed.
    #[error("foot camera: {0}")]
    Render(RenderError),
}

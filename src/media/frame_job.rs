//! What the frames pipeline's parts hand each other: the settings every renderer follows, a
//! finished frame on its way to the collector, and the slot that keeps the first error of any
//! thread or worker.

use std::path::PathBuf;
use std::sync::{Arc, Mutex};

use super::camera::CameraChoice;
use super::{PngCompression, RenderError};

/// What the pipeline renders and writes.
#[derive(Debug, Clone)]
pub struct PipelineSettings {
    /// Folder the frames go into (it must exist).
    pub dir: PathBuf,
    /// Frame size, px.
    pub width: u32,
    /// Frame size, px.
    pub height: u32,
    /// The camera.
    pub camera: CameraChoice,
    /// PNG compression.
    pub compression: PngCompression,
    /// Renderers, each with its GL context (1: render on the calling thread).
    pub contexts: usize,
    /// Skip rendering a frame whose state equals the previous one's.
    pub reuse_unchanged: bool,
    /// How long a render worker process may go without progress (ready after its setup, a
    /// frame answered, its exit after its input ended) before it is killed and the pipeline
    /// fails naming it.
    pub child_timeout: std::time::Duration,
}

/// A frame on its way to the collector.
pub(super) enum Done {
    /// Rendered: RGB pixels and, when a render thread encoded it, the PNG bytes.
    Image { rgb: Vec<u8>, png: Option<Vec<u8>> },
    /// The same picture as the previous frame.
    Repeat,
}

/// The first error of any thread or worker.
pub(super) type ErrorSlot = Arc<Mutex<Option<RenderError>>>;

/// Keeps `e` unless an error is there already.
pub(super) fn store(slot: &ErrorSlot, e: RenderError) {
    if let Ok(mut s) = slot.lock() {
        s.get_or_insert(e);
    }
}

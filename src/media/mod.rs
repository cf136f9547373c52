//! What a user looks at: frames rendered off-screen (one GL context or several), PNG files,
//! the video (MP4 through ffmpeg, or an animated PNG), the cameras, and with the `viewer`
//! feature the live viewer (`walk --view`).
//!
//! Owns: the GL contexts (each used only by the thread that created it) and the render worker
//! processes. Must not touch: the simulation's `MjData` (renderers draw recorded states on
//! data of their own), planning.

mod camera;
mod child_watch;
mod frame_job;
#[cfg(feature = "viewer")]
mod live_view;
#[cfg(feature = "viewer")]
mod pace_clock;
mod pipeline;
mod png_file;
mod quality;
mod render;
mod video;
mod worker;
mod worker_pool;
mod worker_protocol;
mod worker_watch;

use std::path::PathBuf;

pub use camera::{
    camera_names, check_camera_name, resolve_camera, CameraChoice, Framing, AUTO_CAMERA,
    FOLLOW_CAMERA, PREFERRED_CAMERA, ROUTE_CAMERA,
};
pub use frame_job::PipelineSettings;
#[cfg(feature = "viewer")]
pub use live_view::LiveView;
pub use pipeline::{
    default_contexts, rounded_state, FramePipeline, PipelineStats, STATE_RESOLUTION,
};
pub use png_file::{encode_png, read_png, write_png};
pub use quality::{PngCompression, Quality};
pub use render::{check_size, FrameState, Renderer};
pub use video::{find_ffmpeg, find_ffprobe, write_apng, FfmpegPipe, VideoError};
pub use worker::run_worker_if_asked;
pub use worker_pool::{enable_worker_processes, worker_processes_enabled};
pub use worker_protocol::WORKER_ARG;
pub use worker_watch::WORKER_STARTUP_ALLOWANCE;

/// Errors of rendering and writing frames.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum RenderError {
    /// The camera is not in the model.
    #[error("unknown camera `{name}`; the model has: {known}")]
    UnknownCamera {
        /// Name asked for.
        name: String,
        /// Comma-separated camera names.
        known: String,
    },
    /// The requested size is zero or larger than the model's off-screen buffer.
    #[error(
        "frame size {width}x{height} is outside 1x1..{max_width}x{max_height} \
         (the model's <visual><global offwidth/offheight>)"
    )]
    BadSize {
        /// Width asked for, px.
        width: u32,
        /// Height asked for, px.
        height: u32,
        /// Off-screen buffer width, px.
        max_width: u32,
        /// Off-screen buffer height, px.
        max_height: u32,
    },
    /// No GL context could be opened.
    #[error("cannot open a GL context: {0} (headless rendering needs Mesa's EGL: run `cargo xtask provision`)")]
    Context(String),
    /// MuJoCo's renderer failed to draw a frame.
    #[error("rendering a frame failed: {0}")]
    Render(String),
    /// The live viewer could not open or draw (no display, no GL on it).
    #[error("the viewer failed: {0} (`walk --view` needs a desktop: a display in $DISPLAY or $WAYLAND_DISPLAY with OpenGL)")]
    Viewer(String),
    /// `--view` asked of a build without the viewer.
    #[error("this walk was built without the viewer: build it with `cargo build --release --features viewer` for --view")]
    NoViewer,
    /// A PNG could not be encoded.
    #[error("PNG encoding failed: {0}")]
    Encode(String),
    /// A frame could not be written (the OS error is the source: a chain prints it once).
    #[error("cannot write {path}")]
    Write {
        /// File.
        path: PathBuf,
        /// Why.
        source: std::io::Error,
    },
    /// A PNG could not be read.
    #[error("cannot read {path}: {message}")]
    Read {
        /// File.
        path: PathBuf,
        /// Why.
        message: String,
    },
    /// The video stopped taking frames.
    #[error(transparent)]
    Video(VideoError),
    /// The pipeline's threads stopped (after an error reported elsewhere, or at the end).
    #[error("the frame pipeline has stopped")]
    WriterStopped,
    /// A pipeline thread panicked.
    #[error("a frame pipeline thread panicked")]
    WorkerPanicked,
    /// A render worker process could not start, failed, or stopped before answering.
    #[error("{who}: {message}")]
    Worker {
        /// The worker, e.g. `render worker 2 (process 4242)`.
        who: String,
        /// What happened.
        message: String,
    },
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_frame_write_error_names_the_file_and_the_os_error_once() {
        let e = RenderError::Write {
            path: "out/frames/frame_000039.png".into(),
            source: std::io::Error::from_raw_os_error(28),
        };
        let chain = crate::exec::error_chain(&e);
        assert!(
            chain.starts_with("cannot write out/frames/frame_000039.png: "),
            "{chain}"
        );
        let os = std::io::Error::from_raw_os_error(28).to_string();
        assert_eq!(chain.matches(&os).count(), 1, "{chain}");
    }
}

//! The render workers' wire protocol, spoken by both ends of the pipe: the pipeline's
//! [`super::worker_pool`] and the worker itself ([`super::worker`]).
//!
//! The model a worker renders is exactly the parent's (visual quality set, perturbations
//! applied): it travels in MuJoCo's binary format (`mj_saveModel` to memory) over the worker's
//! standard input; no file is written. Protocol, little-endian, every variable part
//! length-prefixed and bounded:
//!
//! - parent → worker: `stationarm-render-1\n`, the setup as JSON (u32 length), the model (u64 length); then
//!   per frame its index (u64), `nq` (u32) and the rounded `qpos` (`nq` f64). End of input ends
//!   the worker, after it has answered every frame.
//! - worker → parent: `R` (ready) or `E` + a message (u32 length), after which it exits; per
//!   frame `F`, the index (u64), the PNG (u64 length) and the RGB pixels (u64 length; empty
//!   unless a video takes them).

use std::io::{Read, Write};

use serde::{Deserialize, Serialize};

use super::camera::CameraChoice;
use super::{PngCompression, RenderError};

/// The hidden first argument that makes a binary a render worker.
pub const WORKER_ARG: &str = "__stationarm-render-worker";

/// First bytes the parent sends: the protocol and its version.
pub(super) const MAGIC: &[u8; 20] = b"stationarm-render-1\n";

/// What a worker is told before the first frame.
#[derive(Debug, Serialize, Deserialize)]
pub(super) struct Setup {
    /// The library's version: a worker of another build refuses.
    pub(super) version: String,
    pub(super) width: u32,
    pub(super) height: u32,
    pub(super) camera: CameraChoice,
    pub(super) compression: PngCompression,
    /// Send the RGB pixels back too (a video takes them).
    pub(super) rgb: bool,
}

/// A breach of the protocol (or a failure behind it), as this module's errors name it.
pub(super) fn protocol(message: impl std::fmt::Display) -> RenderError {
    RenderError::Worker {
        who: "render worker".into(),
        message: message.to_string(),
    }
}

/// An error's text without the `render worker:` of this module's own errors (the pipeline's
/// error names the worker).
pub(super) fn message(e: RenderError) -> String {
    match e {
        RenderError::Worker { message, .. } => message,
        other => other.to_string(),
    }
}

/// A failed read or write of the pipe.
pub(super) fn io_error(e: std::io::Error) -> RenderError {
    protocol(format!("input/output: {e}"))
}

/// One byte into `b`; `false` at the end of the input.
pub(super) fn read_first(input: &mut impl Read, b: &mut u8) -> Result<bool, RenderError> {
    loop {
        match input.read(std::slice::from_mut(b)) {
            Ok(n) => return Ok(n == 1),
            Err(e) if e.kind() == std::io::ErrorKind::Interrupted => {}
            Err(e) => return Err(io_error(e)),
        }
    }
}

/// A little-endian u32.
pub(super) fn read_u32(input: &mut impl Read) -> Result<u32, RenderError> {
    let mut b = [0u8; 4];
    input.read_exact(&mut b).map_err(io_error)?;
    Ok(u32::from_le_bytes(b))
}

/// A little-endian u64.
pub(super) fn read_u64(input: &mut impl Read) -> Result<u64, RenderError> {
    let mut b = [0u8; 8];
    input.read_exact(&mut b).map_err(io_error)?;
    Ok(u64::from_le_bytes(b))
}

/// `len` bytes, refusing more than `max`.
pub(super) fn read_bytes(
    input: &mut impl Read,
    len: usize,
    max: usize,
) -> Result<Vec<u8>, RenderError> {
    if len > max {
        return Err(protocol(format!(
            "{len} bytes announced, at most {max} expected"
        )));
    }
    let mut buf = vec![0u8; len];
    input.read_exact(&mut buf).map_err(io_error)?;
    Ok(buf)
}

/// `tag` and `message` (u32 length, cut at 64 KiB).
pub(super) fn write_message(out: &mut impl Write, tag: u8, message: &str) -> std::io::Result<()> {
    let bytes = &message.as_bytes()[..message.len().min(1 << 16)];
    out.write_all(&[tag])?;
    out.write_all(&(bytes.len() as u32).to_le_bytes())?;
    out.write_all(bytes)
}

//! The render worker: this program run again as a renderer of the frames pipeline, in a
//! process of its own ([`super::worker_pool`] says why and how the pipeline starts it).
//!
//! A binary that lets its pipeline start workers calls [`run_worker_if_asked`] first thing in
//! `main`: with the hidden first argument [`WORKER_ARG`] the process becomes a worker and
//! never returns to the normal main. The worker reads its setup and the model on standard
//! input ([`super::worker_protocol`]), opens a renderer of its own, says it is ready, then
//! answers every frame with its PNG (and its RGB pixels when a video takes them) until its
//! input ends. An error ends it, after it told the parent why.

use std::ffi::OsStr;
use std::io::{BufWriter, Read, Write};
use std::os::fd::AsFd;
use std::process::ExitCode;

use mujoco_rs::prelude::*;

use super::png_file::encode_png;
use super::render::{FrameState, Renderer};
use super::worker_protocol::{
    io_error, message, protocol, read_bytes, read_first, read_u32, read_u64, write_message, Setup,
    MAGIC, WORKER_ARG,
};
use super::RenderError;

/// Runs this process as a render worker when its first argument is [`WORKER_ARG`]: reads the
/// setup and frames on standard input, answers on standard output, and returns the exit code
/// `main` must return. `None` for any other command line. Call it first thing in `main`.
pub fn run_worker_if_asked() -> Option<ExitCode> {
    if std::env::args_os().nth(1).as_deref() != Some(OsStr::new(WORKER_ARG)) {
        return None;
    }
    crate::model::install_log_handler();
    // Standard output as a plain file: Rust's `Stdout` flushes at every newline byte.
    let out = std::io::stdout().as_fd().try_clone_to_owned();
    let Ok(out) = out.map(std::fs::File::from) else {
        return Some(ExitCode::FAILURE);
    };
    let mut out = BufWriter::with_capacity(1 << 20, out);
    let mut input = std::io::stdin().lock();
    Some(match serve(&mut input, &mut out) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            // The parent names this worker in its error; a closed pipe means it is gone.
            let _ = write_message(&mut out, b'E', &message(e)).and_then(|()| out.flush());
            ExitCode::FAILURE
        }
    })
}

/// The worker's side: setup, ready, then one answer per frame until the input ends.
fn serve(input: &mut impl Read, out: &mut impl Write) -> Result<(), RenderError> {
    let mut magic = [0u8; MAGIC.len()];
    input.read_exact(&mut magic).map_err(io_error)?;
    if &magic != MAGIC {
        return Err(protocol("not a stationarm render setup"));
    }
    let len = read_u32(input)? as usize;
    let header = read_bytes(input, len, 1 << 20)?;
    let setup: Setup = serde_json::from_slice(&header).map_err(protocol)?;
    if setup.version != env!("CARGO_PKG_VERSION") {
        return Err(protocol(format!(
            "stationarm {} cannot render for stationarm {}",
            env!("CARGO_PKG_VERSION"),
            setup.version
        )));
    }
    let len = read_u64(input)?;
    let bytes = read_bytes(input, usize::try_from(len).map_err(protocol)?, 1 << 34)?;
    let model = MjModel::from_buffer(&bytes)
        .map_err(|e| protocol(format!("cannot load the model sent: {e}")))?;
    drop(bytes);
    let mut renderer = Renderer::new(&model, setup.width, setup.height, &setup.camera)?;
    out.write_all(b"R").map_err(io_error)?;
    out.flush().map_err(io_error)?;
    let nq = model.ffi().nq as usize;
    while let Some(state) = read_job(input, nq)? {
        let rgb = renderer.render(&state)?;
        let png = encode_png(rgb, setup.width, setup.height, setup.compression.level())?;
        out.write_all(b"F").map_err(io_error)?;
        out.write_all(&(state.index as u64).to_le_bytes())
            .map_err(io_error)?;
        out.write_all(&(png.len() as u64).to_le_bytes())
            .map_err(io_error)?;
        out.write_all(&png).map_err(io_error)?;
        let rgb: &[u8] = if setup.rgb { rgb } else { &[] };
        out.write_all(&(rgb.len() as u64).to_le_bytes())
            .map_err(io_error)?;
        out.write_all(rgb).map_err(io_error)?;
        out.flush().map_err(io_error)?;
    }
    Ok(())
}

/// The next frame, or `None` at the end of the input.
fn read_job(input: &mut impl Read, nq: usize) -> Result<Option<FrameState>, RenderError> {
    let mut index = [0u8; 8];
    if !read_first(input, &mut index[0])? {
        return Ok(None);
    }
    input.read_exact(&mut index[1..]).map_err(io_error)?;
    let index = usize::try_from(u64::from_le_bytes(index)).map_err(protocol)?;
    let n = read_u32(input)? as usize;
    if n != nq {
        return Err(protocol(format!(
            "frame {index} has {n} joint positions, the model {nq}"
        )));
    }
    let raw = read_bytes(input, 8 * n, 8 * nq)?;
    let qpos = raw
        .chunks_exact(8)
        .map(|c| f64::from_le_bytes(c.try_into().unwrap_or([0; 8])))
        .collect();
    Ok(Some(FrameState { index, qpos }))
}

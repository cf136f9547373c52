//! How much a run will write, estimated before it starts, against the limits
//! (`output.max_frames` / `--max-frames`, `output.max_output_mib` / `--max-output-mib`).

use crate::config::OutputSettings;

/// What a run is expected to write.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OutputEstimate {
    /// PNG frames.
    pub frames: u64,
    /// Telemetry rows.
    pub telemetry_rows: u64,
    /// Bytes in all (frames, telemetry, video), an upper estimate.
    pub bytes: u64,
}

/// Too much output.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum TooMuchOutput {
    /// More frames than allowed.
    #[error("this walk would write about {frames} frames ({sim_time_s:.1} s simulated at {fps} frames/s); the limit is {limit} (raise it with output.max_frames or --max-frames)")]
    Frames {
        /// Estimated frames.
        frames: u64,
        /// The walk's planned duration, s.
        sim_time_s: f64,
        /// Frame rate.
        fps: f64,
        /// The limit.
        limit: u64,
    },
    /// More bytes than allowed.
    #[error("this walk would write about {} MiB; the limit is {} MiB (raise it with output.max_output_mib or --max-output-mib)", bytes / 1048576, limit / 1048576)]
    Bytes {
        /// Estimated bytes.
        bytes: u64,
        /// The limit.
        limit: u64,
    },
}

/// The estimate for a walk of `sim_time_s` simulated seconds with `joints` joints, its
/// telemetry with the camera's columns when `camera`.
pub fn estimate(
    out: &OutputSettings,
    sim_time_s: f64,
    joints: usize,
    camera: bool,
) -> OutputEstimate {
    let rows = (sim_time_s * out.telemetry_hz).ceil() as u64 + 1;
    // time, step, phase; four numbers per joint (angle, set-point, rate, torque: a torque of
    // 1000 N·m or more takes 13 characters); latched; the feet's positions; the camera's three
    // columns.
    let camera_bytes = if camera { 3 * 12 } else { 0 };
    let row_bytes = 12 + 6 + 12 + 4 * joints as u64 * 14 + 5 + 6 * 11 + camera_bytes;
    let (frames, frame_bytes) = match &out.frames {
        Some(f) => {
            let n = (sim_time_s * f.fps).floor() as u64 + 1;
            let raw = f64::from(f.width) * f64::from(f.height) * 3.0;
            let per_frame =
                raw * f.compression.size_factor() + if out.video { raw * 0.05 } else { 0.0 };
            (n, (n as f64 * per_frame) as u64)
        }
        None => (0, 0),
    };
    OutputEstimate {
        frames,
        telemetry_rows: rows,
        bytes: frame_bytes + rows * row_bytes,
    }
}

/// Refuses an estimate beyond the limits.
pub fn check_estimate(
    out: &OutputSettings,
    e: &OutputEstimate,
    sim_time_s: f64,
) -> Result<(), TooMuchOutput> {
    if e.frames > out.max_frames {
        return Err(TooMuchOutput::Frames {
            frames: e.frames,
            sim_time_s,
            fps: out.frames.as_ref().map_or(0.0, |f| f.fps),
            limit: out.max_frames,
        });
    }
    if e.bytes > out.max_output_bytes {
        return Err(TooMuchOutput::Bytes {
            bytes: e.bytes,
            limit: out.max_output_bytes,
        });
    }
    Ok(())
}

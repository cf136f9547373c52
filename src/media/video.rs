//! The walk as one file to watch: an MP4 through ffmpeg (raw RGB frames piped to its standard
//! input) when an ffmpeg is found, otherwise an animated PNG built from the PNG frames.

use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};
use std::process::{Child, ChildStdin, Command, Stdio};

use super::pipeline::frame_name;
use super::png_file::read_png;

/// Errors of the video outputs.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum VideoError {
    /// ffmpeg could not be started, or failed.
    #[error("ffmpeg ({path}): {message}")]
    Ffmpeg {
        /// The ffmpeg used.
        path: PathBuf,
        /// What went wrong.
        message: String,
    },
    /// The animated PNG could not be written.
    #[error("could not write {path}: {message}")]
    Animation {
        /// File.
        path: PathBuf,
        /// Reason.
        message: String,
    },
}

/// The ffmpeg to use: `$FFMPEG` when set (and a file), else the first `ffmpeg` on `PATH`.
pub fn find_ffmpeg() -> Option<PathBuf> {
    if let Some(path) = std::env::var_os("FFMPEG").filter(|p| !p.is_empty()) {
        let path = PathBuf::from(path);
        return path.is_file().then_some(path);
    }
    let paths = std::env::var_os("PATH")?;
    std::env::split_paths(&paths)
        .map(|dir| dir.join("ffmpeg"))
        .find(|p| p.is_file())
}

/// An ffmpeg process encoding H.264 MP4 from raw RGB frames on its standard input.
pub struct FfmpegPipe {
    child: Child,
    stdin: Option<BufWriter<ChildStdin>>,
    ffmpeg: PathBuf,
    out: PathBuf,
}

impl FfmpegPipe {
    /// Starts `ffmpeg` writing `out` from `width` × `height` frames at `fps`. Odd sizes are
    /// padded to even ones (H.264 with yuv420p needs them).
    pub fn start(
        ffmpeg: &Path,
        out: &Path,
        width: u32,
        height: u32,
        fps: f64,
    ) -> Result<Self, VideoError> {
        let fail = |message: String| VideoError::Ffmpeg {
            path: ffmpeg.to_path_buf(),
            message,
        };
        let mut child = Command::new(ffmpeg)
            .args([
                "-hide_banner",
                "-loglevel",
                "error",
                "-y",
                "-f",
                "rawvideo",
                "-pix_fmt",
                "rgb24",
            ])
            .args([
                "-s",
                &format!("{width}x{height}"),
                "-r",
                &format!("{fps}"),
                "-i",
                "-",
            ])
            .args([
                "-vf",
                "pad=ceil(iw/2)*2:ceil(ih/2)*2",
                "-c:v",
                "libx264",
                "-pix_fmt",
                "yuv420p",
            ])
            .args(["-movflags", "+faststart"])
            .arg(out)
            .stdin(Stdio::piped())
            .stdout(Stdio::null())
            .stderr(Stdio::piped())
            .spawn()
            .map_err(|e| fail(format!("cannot start it: {e}")))?;
        let stdin = child.stdin.take().map(BufWriter::new);
        Ok(Self {
            child,
            stdin,
            ffmpeg: ffmpeg.to_path_buf(),
            out: out.to_path_buf(),
        })
    }

    /// Sends one frame.
    pub fn push(&mut self, rgb: &[u8]) -> Result<(), VideoError> {
        let Some(stdin) = self.stdin.as_mut() else {
            return Ok(());
        };
        stdin.write_all(rgb).map_err(|e| VideoError::Ffmpeg {
            path: self.ffmpeg.clone(),
            message: format!("stopped taking frames: {e}"),
        })
    }

    /// Closes the input and waits for ffmpeg; returns the video's path.
    pub fn finish(mut self) -> Result<PathBuf, VideoError> {
        if let Some(mut stdin) = self.stdin.take() {
            let _ = stdin.flush();
        }
        let out = self
            .child
            .wait_with_output()
            .map_err(|e| VideoError::Ffmpeg {
                path: self.ffmpeg.clone(),
                message: e.to_string(),
            })?;
        if !out.status.success() {
            let err = String::from_utf8_lossy(&out.stderr);
            let first = err.lines().next().unwrap_or("no message");
            return Err(VideoError::Ffmpeg {
                path: self.ffmpeg.clone(),
                message: format!("failed ({}): {first}", out.status),
            });
        }
        Ok(self.out.clone())
    }
}

/// Writes an animated PNG from `count` frames in `frames_dir` (the walk's PNG frames, at `fps`):
/// halved in size and thinned to at most `max_fps`, so a long walk stays a small file. Frames
/// are read one at a time. Returns the number of animation frames.
pub fn write_apng(
    frames_dir: &Path,
    count: usize,
    fps: f64,
    max_fps: f64,
    out: &Path,
) -> Result<usize, VideoError> {
    let fail = |message: String| VideoError::Animation {
        path: out.to_path_buf(),
        message,
    };
    if count == 0 {
        return Err(fail("no frames to animate".into()));
    }
    let every = ((fps / max_fps).ceil() as usize).max(1);
    let picks: Vec<usize> = (0..count).step_by(every).collect();
    let read =
        |k: usize| read_png(&frames_dir.join(frame_name(k))).map_err(|e| fail(e.to_string()));
    let (w0, h0, _) = read(0)?;
    let (w, h) = ((w0 / 2).max(1), (h0 / 2).max(1));
    let file = std::fs::File::create(out).map_err(|e| fail(e.to_string()))?;
    let mut encoder = png::Encoder::new(BufWriter::new(file), w, h);
    encoder.set_color(png::ColorType::Rgb);
    encoder.set_depth(png::BitDepth::Eight);
    encoder.set_compression(png::Compression::Fast);
    encoder
        .set_animated(picks.len() as u32, 0)
        .map_err(|e| fail(e.to_string()))?;
    // Frame delay in 1/1000 s.
    let delay = ((every as f64 / fps) * 1000.0).round().clamp(1.0, 65535.0) as u16;
    encoder
        .set_frame_delay(delay, 1000)
        .map_err(|e| fail(e.to_string()))?;
    let mut writer = encoder.write_header().map_err(|e| fail(e.to_string()))?;
    for &k in &picks {
        let (fw, fh, px) = read(k)?;
        if (fw, fh) != (w0, h0) {
            return Err(fail(format!(
                "frame {k} is {fw}x{fh}, the first is {w0}x{h0}"
            )));
        }
        writer
            .write_image_data(&halve(&px, fw, w, h))
            .map_err(|e| fail(e.to_string()))?;
    }
    writer.finish().map_err(|e| fail(e.to_string()))?;
    Ok(picks.len())
}

/// 2×2 box filter of an RGB image `src_w` pixels wide into `w` × `h`.
fn halve(src: &[u8], src_w: u32, w: u32, h: u32) -> Vec<u8> {
    let sw = src_w as usize;
    let mut out = Vec::with_capacity((w * h * 3) as usize);
    for y in 0..h as usize {
        for x in 0..w as usize {
            for c in 0..3 {
                let at = |yy: usize, xx: usize| src[(yy * sw + xx) * 3 + c] as u32;
                let sum = at(2 * y, 2 * x)
                    + at(2 * y, 2 * x + 1)
                    + at(2 * y + 1, 2 * x)
                    + at(2 * y + 1, 2 * x + 1);
                out.push(((sum + 2) / 4) as u8);
            }
        }
    }
    out
}

//! The walk as one file to watch: an MP4 through ffmpeg (raw RGB frames piped to its standard
//! input) when an ffmpeg is found, otherwise an animated PNG built from the PNG frames.
//!
//! ffmpeg is a child that must not hang the walk: its standard error is drained by a thread
//! (the tail kept for errors), frames are written without blocking and a frame it takes no byte
//! of within the progress timeout (`output.child_timeout_s`) kills it, and so does not exiting
//! within the timeout after its input ended. Its video counts only when the file is there and
//! `ffprobe` reads a video stream in it.

use std::io::{BufWriter, ErrorKind, Write};
use std::os::fd::{AsFd, AsRawFd, BorrowedFd};
use std::path::{Path, PathBuf};
use std::process::{Child, ChildStdin, Command, Stdio};
use std::sync::Mutex;
use std::time::{Duration, Instant};

use super::child_watch::{kill, wait_until, PipeTail};

use super::png_file::read_png;
use crate::output::file_names::frame_name;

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

/// An ffmpeg process encoding H.264 MP4 from raw RGB frames on its standard input, watched:
/// its standard error drained concurrently (the last few KiB kept for the error), each frame
/// written without blocking and given up after `timeout` without a byte taken, its exit awaited
/// at most `timeout` after its input ended; a stalled ffmpeg is killed. The video counts as
/// written only when the file is there, not empty, and (where an `ffprobe` is found) readable
/// as a video.
pub struct FfmpegPipe {
    child: Mutex<Child>,
    stdin: Option<ChildStdin>,
    stderr: PipeTail,
    ffmpeg: PathBuf,
    out: PathBuf,
    timeout: Duration,
    frames: usize,
    finished: bool,
}

/// The ffmpeg command line of [`FfmpegPipe::start`]: raw RGB `width` × `height` frames at
/// `fps` on standard input, H.264 MP4 in `out`, standard error piped.
fn ffmpeg_command(ffmpeg: &Path, out: &Path, width: u32, height: u32, fps: f64) -> Command {
    let mut cmd = Command::new(ffmpeg);
    cmd.args([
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
    .stderr(Stdio::piped());
    cmd
}

impl FfmpegPipe {
    /// Starts `ffmpeg` writing `out` from `width` × `height` frames at `fps`, watched with
    /// the progress `timeout`. Odd sizes are padded to even ones (H.264 with yuv420p needs
    /// them).
    pub fn start(
        ffmpeg: &Path,
        out: &Path,
        width: u32,
        height: u32,
        fps: f64,
        timeout: Duration,
    ) -> Result<Self, VideoError> {
        let fail = |message: String| VideoError::Ffmpeg {
            path: ffmpeg.to_path_buf(),
            message,
        };
        let mut child = ffmpeg_command(ffmpeg, out, width, height, fps)
            .spawn()
            .map_err(|e| fail(format!("cannot start it: {e}")))?;
        let stderr = PipeTail::drain(child.stderr.take());
        let stdin = child.stdin.take();
        let pipe = Self {
            child: Mutex::new(child),
            stdin,
            stderr,
            ffmpeg: ffmpeg.to_path_buf(),
            out: out.to_path_buf(),
            timeout,
            frames: 0,
            finished: false,
        };
        if let Some(s) = &pipe.stdin {
            if let Err(e) = set_nonblocking(s.as_fd()) {
                return Err(pipe.fail(format!("cannot watch its input: {e}")));
            }
        }
        Ok(pipe)
    }

    fn fail(&self, message: String) -> VideoError {
        VideoError::Ffmpeg {
            path: self.ffmpeg.clone(),
            message,
        }
    }

    /// Kills ffmpeg, waits for what it said, and gives the error `what` with its stderr tail.
    fn killed(&mut self, what: String) -> VideoError {
        self.stdin = None;
        kill(&self.child);
        self.finished = true;
        self.stderr.settle(Duration::from_secs(2));
        let tail = self.stderr.shown();
        self.fail(format!("{what}: killed it{tail}"))
    }

    /// Sends one frame; fails (ffmpeg killed) when it takes no byte of it for the timeout.
    pub fn push(&mut self, rgb: &[u8]) -> Result<(), VideoError> {
        let mut rest = rgb;
        let mut last = Instant::now();
        while !rest.is_empty() {
            let Some(stdin) = self.stdin.as_mut() else {
                return Ok(());
            };
            match stdin.write(rest) {
                Ok(0) => return Err(self.stopped("took no more bytes".into())),
                Ok(n) => {
                    rest = &rest[n..];
                    last = Instant::now();
                }
                Err(e) if e.kind() == ErrorKind::WouldBlock => {
                    let waited = last.elapsed();
                    if waited >= self.timeout {
                        let what = format!(
                            "took no byte of frame {} for {} s (output.child_timeout_s)",
                            self.frames,
                            self.timeout.as_secs_f64()
                        );
                        return Err(self.killed(what));
                    }
                    let left = (self.timeout - waited).min(Duration::from_millis(500));
                    wait_writable(stdin.as_fd(), left);
                }
                Err(e) if e.kind() == ErrorKind::Interrupted => {}
                Err(e) => return Err(self.stopped(e.to_string())),
            }
        }
        self.frames += 1;
        Ok(())
    }

    /// ffmpeg closed its input (`why`): how it ended, and what it said.
    fn stopped(&mut self, why: String) -> VideoError {
        self.stdin = None;
        let deadline = Instant::now() + Duration::from_secs(2);
        let how = match wait_until(&self.child, deadline) {
            Ok(Some(status)) => format!("it exited ({status})"),
            Ok(None) => {
                kill(&self.child);
                "it did not exit: killed it".into()
            }
            Err(e) => format!("waiting for it failed: {e}"),
        };
        self.finished = true;
        self.stderr.settle(Duration::from_secs(2));
        let tail = self.stderr.shown();
        self.fail(format!(
            "stopped taking frames after {} ({why}): {how}{tail}",
            self.frames
        ))
    }

    /// Closes the input, waits for ffmpeg (at most the timeout) and checks its video; returns
    /// the video's path.
    pub fn finish(mut self) -> Result<PathBuf, VideoError> {
        self.stdin = None;
        let deadline = Instant::now() + self.timeout;
        let status = match wait_until(&self.child, deadline) {
            Ok(Some(status)) => status,
            Ok(None) => {
                let what = format!(
                    "did not exit within {} s (output.child_timeout_s) after its last frame",
                    self.timeout.as_secs_f64()
                );
                return Err(self.killed(what));
            }
            Err(e) => return Err(self.fail(format!("cannot wait for it: {e}"))),
        };
        self.finished = true;
        self.stderr.settle(Duration::from_secs(2));
        let tail = self.stderr.shown();
        if !status.success() {
            return Err(self.fail(format!("failed ({status}){tail}")));
        }
        let name = self.out.file_name().map_or_else(
            || self.out.display().to_string(),
            |n| n.to_string_lossy().into_owned(),
        );
        match std::fs::symlink_metadata(&self.out) {
            Ok(m) if m.is_file() && m.len() > 0 => {}
            Ok(m) if m.is_file() => {
                return Err(self.fail(format!("exited ({status}) but wrote an empty {name}{tail}")))
            }
            _ => return Err(self.fail(format!("exited ({status}) but wrote no {name}{tail}"))),
        }
        if let Some(ffprobe) = find_ffprobe(&self.ffmpeg) {
            if let Err(why) = probe(&ffprobe, &self.out, self.timeout) {
                return Err(self.fail(format!(
                    "exited ({status}) but {name} is not a video ffprobe ({}) can read: {why}{tail}",
                    ffprobe.display()
                )));
            }
        }
        Ok(self.out.clone())
    }
}

impl Drop for FfmpegPipe {
    /// An unfinished ffmpeg (the frames stopped on an error) is killed and reaped.
    fn drop(&mut self) {
        if !self.finished {
            self.stdin = None;
            kill(&self.child);
        }
    }
}

/// The ffprobe that checks a video of `ffmpeg`: `$FFPROBE` when set (and a file), else the
/// `ffprobe` beside `ffmpeg`, else the first on `PATH`; `None` when there is none.
pub fn find_ffprobe(ffmpeg: &Path) -> Option<PathBuf> {
    if let Some(path) = std::env::var_os("FFPROBE").filter(|p| !p.is_empty()) {
        let path = PathBuf::from(path);
        return path.is_file().then_some(path);
    }
    let beside = ffmpeg.with_file_name("ffprobe");
    if beside.is_file() {
        return Some(beside);
    }
    let paths = std::env::var_os("PATH")?;
    std::env::split_paths(&paths)
        .map(|dir| dir.join("ffprobe"))
        .find(|p| p.is_file())
}

/// Whether `ffprobe` reads a video stream in `video`, within `timeout`; why not otherwise.
fn probe(ffprobe: &Path, video: &Path, timeout: Duration) -> Result<(), String> {
    let mut child = Command::new(ffprobe)
        .args(["-v", "error", "-select_streams", "v:0"])
        .args(["-show_entries", "stream=codec_type", "-of", "csv=p=0"])
        .arg(video)
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .map_err(|e| format!("cannot start ffprobe: {e}"))?;
    let stdout = PipeTail::drain(child.stdout.take());
    let stderr = PipeTail::drain(child.stderr.take());
    let child = Mutex::new(child);
    let status = match wait_until(&child, Instant::now() + timeout) {
        Ok(Some(status)) => status,
        Ok(None) => {
            kill(&child);
            return Err(format!(
                "ffprobe did not answer within {} s: killed it",
                timeout.as_secs_f64()
            ));
        }
        Err(e) => return Err(format!("cannot wait for ffprobe: {e}")),
    };
    stdout.settle(Duration::from_secs(2));
    stderr.settle(Duration::from_secs(2));
    let said = stderr
        .shown()
        .replacen("; its standard error ends: ", "", 1);
    if !status.success() {
        return Err(format!("ffprobe failed ({status}): {said}"));
    }
    if stdout.text().trim() != "video" {
        return Err(format!("ffprobe found no video stream {said}")
            .trim_end()
            .into());
    }
    Ok(())
}

/// Makes writes to `fd` return `WouldBlock` instead of waiting.
fn set_nonblocking(fd: BorrowedFd<'_>) -> std::io::Result<()> {
    let raw = fd.as_raw_fd();
    // SAFETY: `raw` is an open descriptor borrowed for the call; F_GETFL/F_SETFL only read and
    // set its status flags.
    let flags = unsafe { libc::fcntl(raw, libc::F_GETFL) };
    if flags < 0 {
        return Err(std::io::Error::last_os_error());
    }
    // SAFETY: as above.
    if unsafe { libc::fcntl(raw, libc::F_SETFL, flags | libc::O_NONBLOCK) } < 0 {
        return Err(std::io::Error::last_os_error());
    }
    Ok(())
}

/// Waits until `fd` takes bytes (or its reader is gone), at most `within`.
fn wait_writable(fd: BorrowedFd<'_>, within: Duration) {
    let mut p = libc::pollfd {
        fd: fd.as_raw_fd(),
        events: libc::POLLOUT,
        revents: 0,
    };
    let ms = within.as_millis().clamp(1, i32::MAX as u128) as libc::c_int;
    // SAFETY: one valid `pollfd` for the duration of the call. Its result is not needed: the
    // caller writes again, and a write says what poll would have.
    unsafe { libc::poll(&mut p, 1, ms) };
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

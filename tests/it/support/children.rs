//! Child processes of a test, run under a deadline: `walk` started with an environment of its
//! own (never this process's, which the other tests' threads share), stand-in programs written
//! as shell scripts, and the render worker processes of a walk found in `/proc`.

use std::os::unix::fs::PermissionsExt;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Output, Stdio};
use std::time::{Duration, Instant};

use super::model_path;

/// How long any `walk` run under [`bounded`] may take before the test calls it hung.
pub const HUNG: Duration = Duration::from_secs(60);

/// A scenario in `dir` on the shipped model: one step, small draft frames at 8 fps, no plots
/// or page, with `child_timeout_s`.
pub fn scenario(dir: &Path, child_timeout_s: f64) -> PathBuf {
    scenario_at(dir, child_timeout_s, 8.0)
}

/// [`scenario`] with `fps` frames per simulated second.
pub fn scenario_at(dir: &Path, child_timeout_s: f64, fps: f64) -> PathBuf {
    let path = dir.join("scenario.toml");
    let text = format!(
        "model = {:?}\n[goal]\nroute = [\"s1\"]\n[output]\nfps = {fps:?}\nwidth = 64\nheight = 48\n\
         quality = \"draft\"\nplots = false\npage = false\nchild_timeout_s = {child_timeout_s:?}\n",
        model_path().display().to_string()
    );
    std::fs::write(&path, text).unwrap();
    path
}

/// An executable shell script `name` in `dir`.
pub fn script(dir: &Path, name: &str, body: &str) -> PathBuf {
    let path = dir.join(name);
    std::fs::write(&path, format!("#!/bin/sh\n{body}\n")).unwrap();
    std::fs::set_permissions(&path, std::fs::Permissions::from_mode(0o755)).unwrap();
    path
}

/// The body of a stand-in ffmpeg that stores the raw frames it is fed in its output file (its
/// last argument): not a video any real ffprobe reads.
pub const RAW_FFMPEG: &str = "for a; do last=\"$a\"; done\ncat > \"$last\"";

/// A stand-in ffmpeg in `dir` ([`RAW_FFMPEG`]) with a stand-in ffprobe beside it that takes
/// any file for a video; the ffmpeg's path.
pub fn fake_ffmpeg(dir: &Path) -> PathBuf {
    script(dir, "ffprobe", "echo video");
    script(dir, "ffmpeg", RAW_FFMPEG)
}

/// `walk` with `args` and, besides no `FFMPEG` or `FFPROBE`, the environment `env`, started
/// (its output piped).
pub fn start_walk(args: &[&str], env: &[(&str, &Path)]) -> Child {
    let mut cmd = Command::new(assert_cmd::cargo::cargo_bin("walk"));
    cmd.args(args)
        .env("RUST_BACKTRACE", "1")
        .env_remove("FFMPEG")
        .env_remove("FFPROBE")
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped());
    for (k, v) in env {
        cmd.env(k, v);
    }
    cmd.spawn().unwrap()
}

/// Waits for `child` at most [`HUNG`]; kills it and fails the test past that.
pub fn bounded(child: Child) -> (Output, Duration) {
    bounded_for(child, HUNG)
}

/// [`bounded`] with a deadline of `limit` (for a walk paced to the wall clock).
pub fn bounded_for(mut child: Child, limit: Duration) -> (Output, Duration) {
    let t = Instant::now();
    while child.try_wait().unwrap().is_none() {
        if t.elapsed() > limit {
            let _ = child.kill();
            let out = child.wait_with_output().unwrap();
            panic!(
                "walk hung for {limit:?}: {}",
                String::from_utf8_lossy(&out.stderr)
            );
        }
        std::thread::sleep(Duration::from_millis(20));
    }
    let took = t.elapsed();
    (child.wait_with_output().unwrap(), took)
}

/// `walk --scenario SCENARIO -o OUT --video` with `ffmpeg`, one render context, run to its
/// end (bounded).
pub fn walk_with_ffmpeg(
    scenario: &Path,
    out: &Path,
    ffmpeg: &Path,
    env: &[(&str, &Path)],
) -> (Output, Duration) {
    let mut all = vec![("FFMPEG", ffmpeg)];
    all.extend_from_slice(env);
    let args = [
        "--scenario",
        scenario.to_str().unwrap(),
        "--video",
        "--render-contexts",
        "1",
        "-o",
        out.to_str().unwrap(),
    ];
    bounded(start_walk(&args, &all))
}

/// The render worker processes of `parent`: its children run with the worker argument.
pub fn workers_of(parent: u32) -> Vec<u32> {
    let mut out = Vec::new();
    for entry in std::fs::read_dir("/proc").unwrap().flatten() {
        let Some(pid) = entry
            .file_name()
            .to_str()
            .and_then(|n| n.parse::<u32>().ok())
        else {
            continue;
        };
        let stat = std::fs::read_to_string(entry.path().join("stat")).unwrap_or_default();
        // pid (comm) state ppid ...: comm may hold spaces, so read after the last ')'.
        let ppid = stat
            .rsplit_once(')')
            .and_then(|(_, rest)| rest.split_whitespace().nth(1))
            .and_then(|p| p.parse::<u32>().ok());
        let cmdline = std::fs::read(entry.path().join("cmdline")).unwrap_or_default();
        let is_worker = cmdline
            .split(|b| *b == 0)
            .any(|a| a == stationarm::media::WORKER_ARG.as_bytes());
        if ppid == Some(parent) && is_worker {
            out.push(pid);
        }
    }
    out
}

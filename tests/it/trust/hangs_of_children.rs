//! No child can hang a run: a render worker that stops answering (SIGSTOP), an ffmpeg that
//! floods its standard error before it reads, one that never reads, one that never exits, one
//! that fails — each ends the walk within the progress timeout (`output.child_timeout_s`, set
//! short here; a render worker's start-up has its own allowance, at least 10 s) with an error
//! naming the child, or lets it finish; a stalled child is killed and reaped. Every `walk`
//! here runs under a deadline of its own, so a hang fails the test instead of holding the
//! suite.

use std::path::Path;
use std::time::{Duration, Instant};

use crate::support::children::{
    bounded, scenario, scenario_at, script, start_walk, walk_with_ffmpeg, workers_of, HUNG,
};
use crate::support::{self, error_line_with_code};

/// Whether process `pid` is gone (exited and reaped).
fn gone(pid: u32) -> bool {
    !Path::new(&format!("/proc/{pid}")).exists()
}

/// Sends `signal` to `pid`.
fn signal(pid: u32, signal: libc::c_int) {
    // SAFETY: kill(2) on a process id; no memory is involved.
    unsafe { libc::kill(pid as libc::pid_t, signal) };
}

/// What rendered the frames of the walk that wrote `out`, as its `report.json` says.
fn rendered_by(out: &Path) -> String {
    let text = std::fs::read_to_string(out.join("report.json")).unwrap();
    let report: serde_json::Value = serde_json::from_str(&text).unwrap();
    report["frames_rendered_by"]
        .as_str()
        .unwrap_or_else(|| panic!("no frames_rendered_by in {text}"))
        .to_string()
}

/// A worker stopped by [`stop_a_worker`], and the walk's end.
struct Stopped {
    /// The walk's error line.
    line: String,
    /// The worker's process.
    pid: u32,
    /// From the stop to the walk's end.
    took: Duration,
}

/// Runs a walk with two render workers and SIGSTOPs the first once `frames` frames are on disk;
/// checks the walk failed within 30 s and the worker was killed and reaped. `None` only where
/// the walk's report says its frames were rendered on threads (a GPU: no worker process to
/// stop), after checking that walk succeeded; a walk whose worker processes rendered it all
/// before one could be stopped fails the test (its walk is too short to test anything).
fn stop_a_worker(frames: usize) -> Option<Stopped> {
    let dir = tempfile::tempdir().unwrap();
    // 16 fps: some 130 frames over the walk's 1 to 2 s, a worker seen and stopped mid-walk.
    let scenario = scenario_at(dir.path(), 1.0, 16.0);
    let out = dir.path().join("out");
    let args = [
        "--scenario",
        scenario.to_str().unwrap(),
        "--render-contexts",
        "2",
        "-o",
        out.to_str().unwrap(),
    ];
    let mut child = start_walk(&args, &[]);
    let t = Instant::now();
    let stopped = loop {
        let written = std::fs::read_dir(out.join("frames")).map_or(0, |d| d.count());
        let workers = workers_of(child.id());
        if written >= frames && !workers.is_empty() {
            signal(workers[0], libc::SIGSTOP);
            break Some((workers[0], Instant::now()));
        }
        if t.elapsed() > HUNG || child.try_wait().unwrap().is_some() {
            break None;
        }
        std::thread::sleep(Duration::from_millis(2));
    };
    let (output, _) = bounded(child);
    let Some((pid, at)) = stopped else {
        let stderr = String::from_utf8_lossy(&output.stderr);
        assert!(output.status.success(), "{stderr}");
        let by = rendered_by(&out);
        assert!(
            by.contains(" threads, "),
            "a worker rendered but the test never stopped it: lengthen the walk ({by})"
        );
        eprintln!("no render worker process to stop: frames rendered by {by}");
        return None;
    };
    let took = at.elapsed();
    let line = error_line_with_code(&output, 5);
    assert!(took < Duration::from_secs(30), "the walk took {took:?}");
    let finished = Instant::now();
    while !gone(pid) && finished.elapsed() < Duration::from_secs(5) {
        std::thread::sleep(Duration::from_millis(20));
    }
    if !gone(pid) {
        signal(pid, libc::SIGKILL);
        panic!("the stopped worker {pid} was left behind");
    }
    if frames > 0 {
        let kept = out.join("frames").read_dir().unwrap().count();
        assert!(kept >= frames, "frames kept: {kept}");
    }
    Some(Stopped { line, pid, took })
}

#[test]
fn a_stopped_render_worker_hangs_the_walk_for_ever() {
    let Some(Stopped { line, pid, took }) = stop_a_worker(1) else {
        return;
    };
    assert!(
        line.contains(&format!(
            "render worker 1 (process {pid}): stopped answering"
        )) && line.contains("no progress for 1 s (output.child_timeout_s) while rendering frame")
            && line.contains("killed it"),
        "{line}"
    );
    assert!(took < Duration::from_secs(10), "killed after {took:?}");
}

#[test]
fn a_render_worker_stopped_before_it_is_ready_hangs_the_walk_for_ever() {
    let Some(Stopped { line, pid, took }) = stop_a_worker(0) else {
        return;
    };
    // Stopped as soon as it was seen: while it starts (loads the model, opens its GL context),
    // or, on a fast machine, on its first frames.
    let who = format!("render worker 1 (process {pid}): stopped answering: ");
    assert!(
        line.contains(&who) && line.contains("; killed it"),
        "{line}"
    );
    let allowance = stationarm::media::WORKER_STARTUP_ALLOWANCE;
    if line.contains("no answer to its setup") {
        // Its start-up has its allowance, not the 1-s timeout.
        assert!(
            line.contains(
                "no answer to its setup within 10 s of its start (the start-up allowance: \
                 output.child_timeout_s, at least 10 s)"
            ),
            "{line}"
        );
        // The clock started at its spawn, a moment before it was seen and stopped.
        assert!(
            took + Duration::from_secs(1) >= allowance,
            "killed while starting {took:?} after it was stopped: before its allowance \
             ({allowance:?})"
        );
    } else {
        eprintln!("the worker was stopped after its start-up: {line}");
        assert!(
            line.contains("no progress for 1 s (output.child_timeout_s) while rendering frame"),
            "{line}"
        );
    }
}

#[test]
fn an_ffmpeg_flooding_its_stderr_before_reading_deadlocks_the_walk() {
    let Some(real) = support::on_path("ffmpeg") else {
        return support::prerequisite_missing(
            "no ffmpeg on PATH to stand behind the flooding one (`cargo xtask provision` installs Debian's)",
        );
    };
    let dir = tempfile::tempdir().unwrap();
    // 256 KiB on stderr before it reads a byte: a pipe holds 64 KiB.
    let ffmpeg = script(
        dir.path(),
        "ffmpeg",
        &format!(
            "head -c 262144 /dev/zero | tr '\\0' 'x' >&2\necho >&2\nexec {:?} \"$@\"",
            real.display().to_string()
        ),
    );
    let out = dir.path().join("out");
    let (output, _) = walk_with_ffmpeg(&scenario(dir.path(), 20.0), &out, &ffmpeg, &[]);
    assert!(
        output.status.success(),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
    let report: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("report.json")).unwrap()).unwrap();
    assert_eq!(report["video"], "walk.mp4");
}

#[test]
fn an_ffmpeg_that_never_reads_blocks_the_first_frame_for_ever() {
    let dir = tempfile::tempdir().unwrap();
    let pid_file = dir.path().join("ffmpeg.pid");
    let ffmpeg = script(
        dir.path(),
        "ffmpeg",
        &format!(
            "echo $$ > {:?}\nexec sleep 120",
            pid_file.display().to_string()
        ),
    );
    let out = dir.path().join("out");
    let (output, took) = walk_with_ffmpeg(&scenario(dir.path(), 1.0), &out, &ffmpeg, &[]);
    let line = error_line_with_code(&output, 5);
    assert!(
        line.contains(&format!("ffmpeg ({})", ffmpeg.display()))
            && line.contains("took no byte of frame")
            && line.contains("output.child_timeout_s")
            && line.contains("killed it"),
        "{line}"
    );
    assert!(took < Duration::from_secs(30), "took {took:?}");
    let pid: u32 = std::fs::read_to_string(&pid_file)
        .unwrap()
        .trim()
        .parse()
        .unwrap();
    if !gone(pid) {
        signal(pid, libc::SIGKILL);
        panic!("the stalled ffmpeg {pid} was left running");
    }
}

#[test]
fn an_ffmpeg_that_never_exits_after_its_input_hangs_the_walk_at_the_end() {
    let dir = tempfile::tempdir().unwrap();
    let ffmpeg = script(dir.path(), "ffmpeg", "cat > /dev/null\nexec sleep 120");
    let out = dir.path().join("out");
    let (output, took) = walk_with_ffmpeg(&scenario(dir.path(), 1.0), &out, &ffmpeg, &[]);
    let line = error_line_with_code(&output, 5);
    assert!(
        line.contains("ffmpeg (")
            && line.contains("did not exit within 1 s")
            && line.contains("after its last frame: killed it"),
        "{line}"
    );
    assert!(took < Duration::from_secs(30), "took {took:?}");
}

#[test]
fn a_failing_ffmpeg_hides_what_it_said_and_repeats_the_os_error() {
    let dir = tempfile::tempdir().unwrap();
    // One that fails at once (a closed pipe for the first frame), one that fails at the end.
    let early = script(
        dir.path(),
        "early",
        "echo 'Unknown encoder libx264' >&2\nexit 3",
    );
    let late = script(
        dir.path(),
        "late",
        "cat > /dev/null\necho 'first line' >&2\necho 'x264 [error]: broken' >&2\nexit 1",
    );
    let (output, _) = walk_with_ffmpeg(
        &scenario(dir.path(), 20.0),
        &dir.path().join("a"),
        &early,
        &[],
    );
    let line = error_line_with_code(&output, 5);
    assert!(
        line.contains("stopped taking frames")
            && line.contains("exit status: 3")
            && line.ends_with("its standard error ends: Unknown encoder libx264"),
        "{line}"
    );
    assert_eq!(line.matches("Broken pipe").count(), 1, "{line}");
    let (output, _) = walk_with_ffmpeg(
        &scenario(dir.path(), 20.0),
        &dir.path().join("b"),
        &late,
        &[],
    );
    let line = error_line_with_code(&output, 5);
    assert!(
        line.contains("failed (exit status: 1)")
            && line.ends_with("its standard error ends: first line | x264 [error]: broken"),
        "{line}"
    );
}

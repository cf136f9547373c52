//! The frames pipeline's renderers in processes of their own: the parent's side of the render
//! workers ([`super::worker`] is the worker's).
//!
//! Mesa's llvmpipe rasterises every GL context of a process with the one rasteriser of its
//! screen (scenes are queued to it under the screen's `rast_mutex`), so contexts on threads of
//! one process take turns; contexts in separate processes rasterise in parallel. On a
//! software rasteriser the pipeline therefore renders in N worker processes, each with
//! `LP_NUM_THREADS` = cores / N (unless the user set it), fed recorded states; their PNG bytes
//! come back to the pipeline's collector, which keeps the order and writes the files.
//!
//! A binary opts in: it calls [`super::run_worker_if_asked`] first thing in `main` (a worker
//! never returns to the normal main), then [`enable_worker_processes`]. The pipeline then
//! starts its workers as that same executable (`/proc/self/exe`: the very file running, even
//! if rebuilt meanwhile) with the hidden first argument [`WORKER_ARG`]. A program that did not
//! opt in — the tests, the examples, a library user's — renders on threads: the library never
//! starts an executable it was not told it may. What goes through the pipes is
//! [`super::worker_protocol`]'s.
//!
//! A worker that dies is an error naming it and how it ended, never a hang: its standard output
//! closes, and the pipeline stops waiting for it. A worker that stops answering (stopped,
//! deadlocked, lost in a frame) is killed by the watchdog ([`super::worker_watch`]) after the
//! progress timeout, and the error names it and what it was doing. Workers are waited for at
//! the end and killed if the pipeline is dropped early; the standard error of each is drained
//! by a thread, and its tail ends the worker's error.

use std::io::{BufReader, BufWriter, Read, Write};
use std::process::{Child, ChildStdin, ChildStdout, Command, Stdio};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc::SyncSender;
use std::sync::{Arc, Mutex};
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

use mujoco_rs::prelude::*;

use super::child_watch::{kill, wait_until, PipeTail};
use super::frame_job::{store, Done, ErrorSlot, PipelineSettings};
use super::render::FrameState;
use super::worker_protocol::{
    message, protocol, read_bytes, read_first, read_u32, read_u64, Setup, MAGIC, WORKER_ARG,
};
use super::worker_watch::{Watch, Watchdog, Watched};
use super::RenderError;

static ENABLED: AtomicBool = AtomicBool::new(false);

/// Lets the frames pipeline of this process render in worker processes that run this
/// executable; call it in `main` after [`run_worker_if_asked`](super::run_worker_if_asked).
/// Without it, several renderers run on threads.
pub fn enable_worker_processes() {
    ENABLED.store(true, Ordering::SeqCst);
}

/// Whether [`enable_worker_processes`] was called.
pub fn worker_processes_enabled() -> bool {
    ENABLED.load(Ordering::SeqCst)
}

/// One worker process, seen from the pipeline.
struct Worker {
    who: String,
    child: Arc<Mutex<Child>>,
    stdin: Option<BufWriter<ChildStdin>>,
    /// What it is doing, for the watchdog.
    watch: Arc<Watch>,
    /// Its standard error, drained.
    stderr: PipeTail,
    reader: Option<JoinHandle<()>>,
}

/// How a worker ended, for an error message: its exit status once it has exited, waiting at
/// most two seconds for that (its output closed or broke, so it is on its way out).
fn ended(child: &Mutex<Child>) -> String {
    let deadline = Instant::now() + Duration::from_secs(2);
    match wait_until(child, deadline) {
        Ok(Some(status)) => format!("it exited ({status})"),
        Ok(None) => "it is still running".into(),
        Err(e) => format!("waiting for it failed: {e}"),
    }
}

/// The pipeline's worker processes, watched.
pub(crate) struct WorkerPool {
    workers: Vec<Worker>,
    watchdog: Option<Watchdog>,
    error: ErrorSlot,
    timeout: Duration,
}

/// Starts render worker `k` (this program again, with [`WORKER_ARG`]) and returns it with its
/// output pipe.
fn spawn(
    exe: &std::path::Path,
    k: usize,
    lp_threads: &str,
) -> Result<(Worker, Option<ChildStdout>), RenderError> {
    let mut cmd = Command::new(exe);
    cmd.arg(WORKER_ARG)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped());
    if std::env::var_os("LP_NUM_THREADS").is_none() {
        cmd.env("LP_NUM_THREADS", lp_threads);
    }
    let mut child = cmd.spawn().map_err(|e| RenderError::Worker {
        who: format!("render worker {k}"),
        message: format!(
            "cannot start {}: {e} (--render-contexts 1 renders without one)",
            exe.display()
        ),
    })?;
    let who = format!("render worker {k} (process {})", child.id());
    let (stdin, stdout) = (child.stdin.take(), child.stdout.take());
    let stderr = PipeTail::drain(child.stderr.take());
    let worker = Worker {
        who,
        child: Arc::new(Mutex::new(child)),
        stdin: stdin.map(|s| BufWriter::with_capacity(1 << 16, s)),
        watch: Arc::new(Watch::new()),
        stderr,
        reader: None,
    };
    Ok((worker, stdout))
}

/// Waits for worker `w`'s answer to its setup: ready, or the error that stopped it.
fn await_ready(
    w: &Worker,
    out: ChildStdout,
    settings: &PipelineSettings,
) -> Result<BufReader<ChildStdout>, RenderError> {
    let mut out = BufReader::with_capacity(1 << 20, out);
    match read_reply(&mut out, settings) {
        Ok(Some(Reply::Ready)) => {
            w.watch.ready();
            Ok(out)
        }
        Ok(Some(Reply::Error(message))) => Err(w.failed(message)),
        Ok(Some(Reply::Frame { .. })) => Err(w.failed("answered out of turn".into())),
        Ok(None) => {
            let how = ended(&w.child);
            Err(w.failed(format!("stopped before it was ready: {how}")))
        }
        Err(e) => {
            let how = ended(&w.child);
            let e = message(e);
            Err(w.failed(format!("{e}, before it was ready: {how}")))
        }
    }
}

impl WorkerPool {
    /// Starts `n` workers rendering `model` as `settings` say, each sending its frames (with
    /// the RGB pixels when `rgb`) to `results`; waits until every one is ready. Each is
    /// watched from its start with `settings.child_timeout`.
    pub(crate) fn start(
        model: &MjModel,
        settings: &PipelineSettings,
        n: usize,
        rgb: bool,
        results: &SyncSender<(usize, Done)>,
        error: &ErrorSlot,
    ) -> Result<Self, RenderError> {
        let exe = worker_exe()?;
        let cores = std::thread::available_parallelism().map_or(1, |c| c.get());
        let lp_threads = (cores / n).max(1).to_string();
        let mut pool = WorkerPool {
            workers: Vec::with_capacity(n),
            watchdog: None,
            error: Arc::clone(error),
            timeout: settings.child_timeout,
        };
        let mut outputs = Vec::with_capacity(n);
        for k in 1..=n {
            let (worker, stdout) = spawn(&exe, k, &lp_threads)?;
            pool.workers.push(worker);
            outputs.push(stdout);
        }
        pool.watch();
        pool.setup(model, settings, rgb)
            .map_err(|e| pool.first_error(e))?;
        for (k, out) in outputs.into_iter().enumerate() {
            let w = &mut pool.workers[k];
            let Some(out) = out else {
                let e = w.failed("has no output".into());
                return Err(pool.first_error(e));
            };
            let out = match await_ready(w, out, settings) {
                Ok(out) => out,
                Err(e) => return Err(pool.first_error(e)),
            };
            let (who, child, watch, stderr) = (
                w.who.clone(),
                Arc::clone(&w.child),
                Arc::clone(&w.watch),
                w.stderr.clone(),
            );
            let (s, results, error) = (settings.clone(), results.clone(), Arc::clone(error));
            w.reader = Some(std::thread::spawn(move || {
                let worker = ReaderSide {
                    who: &who,
                    child: &child,
                    watch: &watch,
                    stderr: &stderr,
                };
                read_results(&worker, out, &s, &results, &error)
            }));
        }
        Ok(pool)
    }

    /// Starts the watchdog over every worker.
    fn watch(&mut self) {
        let watched = self
            .workers
            .iter()
            .map(|w| Watched {
                who: w.who.clone(),
                child: Arc::clone(&w.child),
                watch: Arc::clone(&w.watch),
                stderr: w.stderr.clone(),
            })
            .collect();
        self.watchdog = Some(Watchdog::start(
            watched,
            self.timeout,
            Arc::clone(&self.error),
        ));
    }

    /// Sends every worker its setup (a worker that does not take it is killed by the
    /// watchdog, which ends the write).
    fn setup(
        &mut self,
        model: &MjModel,
        s: &PipelineSettings,
        rgb: bool,
    ) -> Result<(), RenderError> {
        let setup = setup_bytes(model, s, rgb)?;
        for w in &mut self.workers {
            let sent = match &mut w.stdin {
                Some(s) => s.write_all(&setup).and_then(|()| s.flush()),
                None => Err(std::io::ErrorKind::BrokenPipe.into()),
            };
            if let Err(e) = sent {
                return Err(w.failed(format!("took no setup ({e})")));
            }
        }
        Ok(())
    }

    /// The watchdog's error when it killed a worker (the cause of `e`, a closed pipe), else
    /// `e`.
    fn first_error(&self, e: RenderError) -> RenderError {
        self.error
            .lock()
            .ok()
            .and_then(|mut s| s.take())
            .unwrap_or(e)
    }

    /// Sends a frame to the worker with the fewest frames outstanding.
    pub(crate) fn send(&mut self, state: &FrameState) -> Result<(), RenderError> {
        let w = self
            .workers
            .iter_mut()
            .min_by_key(|w| w.watch.outstanding())
            .ok_or(RenderError::WriterStopped)?;
        w.watch.sent(state.index);
        let mut job = Vec::with_capacity(12 + 8 * state.qpos.len());
        job.extend_from_slice(&(state.index as u64).to_le_bytes());
        job.extend_from_slice(&(state.qpos.len() as u32).to_le_bytes());
        for v in &state.qpos {
            job.extend_from_slice(&v.to_le_bytes());
        }
        let sent = match &mut w.stdin {
            Some(s) => s.write_all(&job).and_then(|()| s.flush()),
            None => Err(std::io::ErrorKind::BrokenPipe.into()),
        };
        let e = match sent {
            Ok(()) => return Ok(()),
            Err(e) => {
                let how = ended(&w.child);
                w.failed(format!("stopped taking frames ({e}): {how}"))
            }
        };
        Err(self.first_error(e))
    }

    /// Ends the input of every worker, waits until each has answered its frames and exited
    /// (the watchdog kills one that does not within the timeout).
    pub(crate) fn finish(&mut self) -> Result<(), RenderError> {
        for w in &mut self.workers {
            w.stdin = None;
            w.watch.closing();
        }
        let mut result = Ok(());
        for w in &mut self.workers {
            if let Some(r) = w.reader.take() {
                if r.join().is_err() && result.is_ok() {
                    result = Err(RenderError::WorkerPanicked);
                }
            }
            // The watchdog kills it past the timeout; this deadline is only a backstop.
            let deadline = Instant::now() + self.timeout + Duration::from_secs(5);
            let failed = match wait_until(&w.child, deadline) {
                Ok(Some(s)) if s.success() => None,
                Ok(Some(s)) => Some(format!("exited ({s})")),
                Ok(None) => {
                    kill(&w.child);
                    Some("did not exit after its last frame: killed it".into())
                }
                Err(e) => Some(format!("could not be waited for: {e}")),
            };
            w.watch.done();
            if let (Some(m), true) = (failed, result.is_ok()) {
                result = Err(w.failed(m));
            }
        }
        self.watchdog = None;
        result
    }
}

impl Worker {
    /// Its error: `message`, then what it last wrote to its standard error.
    fn failed(&self, message: String) -> RenderError {
        self.stderr.settle(Duration::from_millis(500));
        RenderError::Worker {
            who: self.who.clone(),
            message: format!("{message}{}", self.stderr.shown()),
        }
    }
}

impl Drop for WorkerPool {
    fn drop(&mut self) {
        self.watchdog = None;
        for w in &mut self.workers {
            w.stdin = None;
            // Finished workers were waited for: kill and wait then do nothing.
            kill(&w.child);
            w.watch.done();
            if let Some(r) = w.reader.take() {
                let _ = r.join();
            }
        }
    }
}

/// This very executable: `/proc/self/exe` where there is one, else `current_exe`.
fn worker_exe() -> Result<std::path::PathBuf, RenderError> {
    let proc_self = std::path::Path::new("/proc/self/exe");
    if proc_self.exists() {
        return Ok(proc_self.to_path_buf());
    }
    std::env::current_exe().map_err(|e| RenderError::Worker {
        who: "render worker".into(),
        message: format!(
            "cannot find this program's executable to start: {e} (--render-contexts 1 renders without one)"
        ),
    })
}

/// Magic, setup and model, as the worker reads them.
fn setup_bytes(model: &MjModel, s: &PipelineSettings, rgb: bool) -> Result<Vec<u8>, RenderError> {
    let header = serde_json::to_vec(&Setup {
        version: env!("CARGO_PKG_VERSION").into(),
        width: s.width,
        height: s.height,
        camera: s.camera.clone(),
        compression: s.compression,
        rgb,
    })
    .map_err(protocol)?;
    let mut mjb = vec![0u8; model.size()];
    model
        .save_to_buffer(&mut mjb)
        .map_err(|e| protocol(format!("cannot save the model for the workers: {e}")))?;
    let mut out = Vec::with_capacity(MAGIC.len() + 12 + header.len() + mjb.len());
    out.extend_from_slice(MAGIC);
    out.extend_from_slice(&(header.len() as u32).to_le_bytes());
    out.extend_from_slice(&header);
    out.extend_from_slice(&(mjb.len() as u64).to_le_bytes());
    out.extend_from_slice(&mjb);
    Ok(out)
}

/// A worker's answer.
enum Reply {
    Ready,
    Error(String),
    Frame {
        index: usize,
        png: Vec<u8>,
        rgb: Vec<u8>,
    },
}

/// The next answer, or `None` when the worker's output ended.
fn read_reply(input: &mut impl Read, s: &PipelineSettings) -> Result<Option<Reply>, RenderError> {
    let mut tag = [0u8; 1];
    if !read_first(input, &mut tag[0])? {
        return Ok(None);
    }
    let pixels = 3 * s.width as usize * s.height as usize;
    match tag[0] {
        b'R' => Ok(Some(Reply::Ready)),
        b'E' => {
            let len = read_u32(input)? as usize;
            let text = read_bytes(input, len, 1 << 16)?;
            Ok(Some(Reply::Error(
                String::from_utf8_lossy(&text).into_owned(),
            )))
        }
        b'F' => {
            let index = usize::try_from(read_u64(input)?).map_err(protocol)?;
            let len = usize::try_from(read_u64(input)?).map_err(protocol)?;
            // A PNG of 8-bit RGB is at most the raw pixels and some headers.
            let png = read_bytes(input, len, 2 * pixels + (1 << 16))?;
            let len = usize::try_from(read_u64(input)?).map_err(protocol)?;
            let rgb = read_bytes(input, len, pixels)?;
            Ok(Some(Reply::Frame { index, png, rgb }))
        }
        other => Err(protocol(format!("unknown answer {other:#04x}"))),
    }
}

/// The worker a reader thread reads, for its errors and the watchdog.
struct ReaderSide<'a> {
    who: &'a str,
    child: &'a Mutex<Child>,
    watch: &'a Watch,
    stderr: &'a PipeTail,
}

/// A worker's frames into the collector, until its output ends; an early end is an error
/// naming the worker, how it ended and what it last wrote to its standard error.
fn read_results(
    w: &ReaderSide<'_>,
    mut input: BufReader<ChildStdout>,
    s: &PipelineSettings,
    results: &SyncSender<(usize, Done)>,
    error: &ErrorSlot,
) {
    let fail = |message: String| {
        w.stderr.settle(Duration::from_millis(500));
        store(
            error,
            RenderError::Worker {
                who: w.who.to_string(),
                message: format!("{message}{}", w.stderr.shown()),
            },
        )
    };
    loop {
        match read_reply(&mut input, s) {
            Ok(Some(Reply::Frame { index, png, rgb })) => {
                w.watch.answered();
                let done = Done::Image {
                    rgb,
                    png: Some(png),
                };
                if results.send((index, done)).is_err() {
                    return; // The collector stopped; dropping the output stops the worker.
                }
                w.watch.delivered();
            }
            Ok(Some(Reply::Error(message))) => return fail(message),
            Ok(Some(Reply::Ready)) => return fail("answered out of turn".into()),
            Ok(None) => {
                let left = w.watch.outstanding();
                if left > 0 {
                    fail(format!(
                        "stopped with {left} frame(s) unanswered: {}",
                        ended(w.child)
                    ));
                }
                return;
            }
            Err(e) => return fail(format!("{}: {}", message(e), ended(w.child))),
        }
    }
}

//! The frames pipeline: recorded states in, numbered PNG files (and video frames) out.
//!
//! ```text
//! simulation thread ──FrameState──> renderer(s) ──(index, RGB/PNG)──> collector ──> frames/, ffmpeg
//! ```
//!
//! - One context renders on the calling thread and the collector encodes. N contexts render
//!   where they run in parallel, each encoding what it rendered: on a software rasteriser
//!   (llvmpipe, which serialises the contexts of one process) in N worker processes
//!   ([`super::worker_pool`]) when the program enabled them, otherwise on N threads of this process,
//!   each owning its GL context (a GPU's contexts do run in parallel).
//! - Frames show the state rounded to [`STATE_RESOLUTION`] (10 µm, 10 µrad: a hundredth of a
//!   pixel at 640×480 on the shipped scenes). A frame whose rounded state equals the previous
//!   frame's — the arm at rest during the look, settle and hold — is not rendered again: the
//!   collector writes the previous frame's bytes under the new name. Since every frame is a
//!   function of its rounded state, those are exactly the pixels a render would give.
//! - The collector puts frames back in order: frame `k` is always `frames/frame_<k>.png`, and
//!   the video gets them in order.
//! - Memory stays flat: at most `4 · contexts` frames are in flight; the simulation blocks
//!   when they are.
//! - Nothing is lost: [`FramePipeline::finish`] (also run on drop) drains and joins every
//!   thread and worker, so every submitted frame is on disk when it returns; the first error
//!   of any of them is returned there, and later submissions fail fast.

use std::collections::BTreeMap;
use std::sync::mpsc::{sync_channel, Receiver, SyncSender};
use std::sync::{Arc, Mutex};
use std::thread::JoinHandle;

use mujoco_rs::prelude::*;

use super::frame_job::{store, Done, ErrorSlot, PipelineSettings};
use super::png_file::{encode_png, write_file};
use super::render::{FrameState, Renderer};
use super::video::FfmpegPipe;
use super::worker_pool::{worker_processes_enabled, WorkerPool};
use super::RenderError;
use crate::output::file_names::frame_name;

/// Resolution of the state a frame shows, in `qpos` units (m, rad).
pub const STATE_RESOLUTION: f64 = 1e-5;

/// `qpos` rounded to [`STATE_RESOLUTION`].
pub fn rounded_state(qpos: &[f64]) -> Vec<f64> {
    qpos.iter()
        .map(|v| (v / STATE_RESOLUTION).round() * STATE_RESOLUTION)
        .collect()
}

/// Renderers drawing in parallel by default: two where there are two cores or more (worker
/// processes on a software rasteriser, threads on a GPU: [`FramePipeline::new`]).
pub fn default_contexts() -> usize {
    std::thread::available_parallelism().map_or(1, |n| n.get().min(2))
}

/// Counts of what the pipeline did.
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub struct PipelineStats {
    /// Frames written.
    pub frames: usize,
    /// Of those, frames rendered (the rest repeat the previous picture).
    pub rendered: usize,
    /// How they were rendered: the renderers, where they ran and the GL implementation, e.g.
    /// `2 worker processes, llvmpipe (LLVM 15.0.6, 256 bits)`.
    pub rendered_by: String,
}

/// Renders and writes numbered frames.
pub struct FramePipeline {
    inline: Option<Renderer>,
    jobs: Option<SyncSender<FrameState>>,
    results: Option<SyncSender<(usize, Done)>>,
    permits: Option<SyncSender<()>>,
    threads: Vec<JoinHandle<()>>,
    workers: Option<WorkerPool>,
    collector: Option<JoinHandle<PipelineStats>>,
    rendered_by: String,
    error: ErrorSlot,
    last_qpos: Option<Vec<f64>>,
    submitted: usize,
    settings: PipelineSettings,
}

impl FramePipeline {
    /// Opens the renderer(s) for `model` (its visual quality already set) and starts the
    /// collector; `video` (if any) gets every frame in order. Fails when a GL context cannot
    /// be opened (or a worker process cannot start), before any frame.
    ///
    /// Several contexts render in worker processes when [`super::enable_worker_processes`]
    /// was called and the GL implementation is not known to be a GPU's (read from a first
    /// context opened here: llvmpipe, or a `GL_RENDERER` that could not be read), otherwise on
    /// threads.
    pub fn new(
        model: &MjModel,
        settings: PipelineSettings,
        video: Option<FfmpegPipe>,
    ) -> Result<Self, RenderError> {
        let n = settings.contexts.max(1);
        let rgb = video.is_some();
        let error: ErrorSlot = Arc::new(Mutex::new(None));
        let (results_tx, results_rx) = sync_channel::<(usize, Done)>(4 * n);
        let (permit_tx, permit_rx) = sync_channel::<()>(4 * n);
        let collector =
            spawn_collector(&settings, results_rx, permit_rx, video, Arc::clone(&error));
        let mut pipeline = FramePipeline {
            inline: None,
            jobs: None,
            results: Some(results_tx),
            permits: Some(permit_tx),
            threads: Vec::new(),
            workers: None,
            collector: Some(collector),
            rendered_by: String::new(),
            error,
            last_qpos: None,
            submitted: 0,
            settings,
        };
        let (w, h) = (pipeline.settings.width, pipeline.settings.height);
        // One context opened here either way: its errors are typed, and it tells the GL
        // implementation apart.
        let first = Renderer::new(model, w, h, &pipeline.settings.camera)?;
        let gl = first
            .gl_renderer()
            .unwrap_or("GL renderer unknown")
            .to_string();
        if n == 1 {
            pipeline.rendered_by = format!("1 context, {gl}");
            pipeline.inline = Some(first);
        } else if worker_processes_enabled() && !first.is_hardware() {
            drop(first);
            pipeline.rendered_by = format!("{n} worker processes, {gl}");
            let results = pipeline.results.clone().ok_or(RenderError::WriterStopped)?;
            let pool =
                WorkerPool::start(model, &pipeline.settings, n, rgb, &results, &pipeline.error)?;
            pipeline.workers = Some(pool);
        } else {
            drop(first);
            pipeline.rendered_by = format!("{n} threads, {gl}");
            pipeline.start_render_threads(model, n)?;
        }
        Ok(pipeline)
    }

    /// How the frames are rendered: the renderers, where they run and the GL implementation.
    pub fn rendered_by(&self) -> &str {
        &self.rendered_by
    }

    fn start_render_threads(&mut self, model: &MjModel, n: usize) -> Result<(), RenderError> {
        let (jobs_tx, jobs_rx) = sync_channel::<FrameState>(2 * n);
        let jobs_rx = Arc::new(Mutex::new(jobs_rx));
        let (ready_tx, ready_rx) = sync_channel::<Result<(), RenderError>>(n);
        let results = self.results.clone().ok_or(RenderError::WriterStopped)?;
        for _ in 0..n {
            let (model, jobs, results, ready, error) = (
                model.clone(),
                Arc::clone(&jobs_rx),
                results.clone(),
                ready_tx.clone(),
                Arc::clone(&self.error),
            );
            let s = self.settings.clone();
            self.threads.push(std::thread::spawn(move || {
                render_thread(&model, &s, &jobs, &results, &ready, &error)
            }));
        }
        self.jobs = Some(jobs_tx);
        for _ in 0..n {
            ready_rx.recv().map_err(|_| RenderError::WorkerPanicked)??;
        }
        Ok(())
    }

    fn take_error(&self) -> Option<RenderError> {
        self.error.lock().ok().and_then(|mut s| s.take())
    }

    /// Frames submitted so far; the next one gets this index.
    pub fn submitted(&self) -> usize {
        self.submitted
    }

    /// Waits for room in the pipeline, failing when a thread has failed meanwhile.
    fn acquire_permit(&self) -> Result<(), RenderError> {
        use std::sync::mpsc::TrySendError;
        let permits = self.permits.as_ref().ok_or(RenderError::WriterStopped)?;
        loop {
            match permits.try_send(()) {
                Ok(()) => return Ok(()),
                Err(TrySendError::Disconnected(_)) => return Err(RenderError::WriterStopped),
                Err(TrySendError::Full(_)) => {
                    if let Some(e) = self.take_error() {
                        return Err(e);
                    }
                    std::thread::sleep(std::time::Duration::from_micros(200));
                }
            }
        }
    }

    /// Submits the next frame: the simulation's whole `qpos` now.
    pub fn submit(&mut self, qpos: &[f64]) -> Result<(), RenderError> {
        self.submit_one(qpos).map_err(|e| match e {
            // A thread stopped on an error of its own: that error says why.
            RenderError::WriterStopped => self.take_error().unwrap_or(e),
            e => e,
        })
    }

    fn submit_one(&mut self, qpos: &[f64]) -> Result<(), RenderError> {
        if let Some(e) = self.take_error() {
            return Err(e);
        }
        let index = self.submitted;
        self.acquire_permit()?;
        let qpos = rounded_state(qpos);
        let unchanged =
            self.settings.reuse_unchanged && self.last_qpos.as_deref() == Some(qpos.as_slice());
        let results = self.results.as_ref().ok_or(RenderError::WriterStopped)?;
        if unchanged && index > 0 {
            results
                .send((index, Done::Repeat))
                .map_err(|_| RenderError::WriterStopped)?;
        } else {
            self.last_qpos = Some(qpos.clone());
            let state = FrameState { index, qpos };
            match (&mut self.inline, &self.jobs, &mut self.workers) {
                (Some(r), _, _) => {
                    let rgb = r.render(&state)?.to_vec();
                    results
                        .send((index, Done::Image { rgb, png: None }))
                        .map_err(|_| RenderError::WriterStopped)?;
                }
                (None, Some(jobs), _) => {
                    jobs.send(state).map_err(|_| RenderError::WriterStopped)?
                }
                (None, None, Some(workers)) => workers.send(&state)?,
                (None, None, None) => return Err(RenderError::WriterStopped),
            }
        }
        self.submitted += 1;
        Ok(())
    }

    /// Waits until every submitted frame is on disk; returns what was done, or the first error
    /// any thread met.
    pub fn finish(&mut self) -> Result<PipelineStats, RenderError> {
        self.jobs = None;
        let mut panicked = false;
        for t in self.threads.drain(..) {
            panicked |= t.join().is_err();
        }
        if let Some(mut workers) = self.workers.take() {
            if let Err(e) = workers.finish() {
                store(&self.error, e);
            }
        }
        self.results = None;
        self.permits = None;
        let stats = match self.collector.take() {
            Some(c) => c.join().map_err(|_| RenderError::WorkerPanicked)?,
            None => PipelineStats::default(),
        };
        let stats = PipelineStats {
            rendered_by: std::mem::take(&mut self.rendered_by),
            ..stats
        };
        if let Some(e) = self.take_error() {
            return Err(e);
        }
        if panicked {
            return Err(RenderError::WorkerPanicked);
        }
        Ok(stats)
    }
}

impl Drop for FramePipeline {
    fn drop(&mut self) {
        let _ = self.finish();
    }
}

fn render_thread(
    model: &MjModel,
    s: &PipelineSettings,
    jobs: &Mutex<Receiver<FrameState>>,
    results: &SyncSender<(usize, Done)>,
    ready: &SyncSender<Result<(), RenderError>>,
    error: &ErrorSlot,
) {
    let mut renderer = match Renderer::new(model, s.width, s.height, &s.camera) {
        Ok(r) => {
            let _ = ready.send(Ok(()));
            r
        }
        Err(e) => {
            let _ = ready.send(Err(e));
            return;
        }
    };
    loop {
        let job = match jobs.lock() {
            Ok(rx) => rx.recv(),
            Err(_) => return,
        };
        let Ok(state) = job else { return };
        let done = renderer.render(&state).and_then(|rgb| {
            let png = encode_png(rgb, s.width, s.height, s.compression.level())?;
            Ok(Done::Image {
                rgb: rgb.to_vec(),
                png: Some(png),
            })
        });
        match done {
            Ok(d) => {
                if results.send((state.index, d)).is_err() {
                    return;
                }
            }
            Err(e) => return store(error, e),
        }
    }
}

fn spawn_collector(
    s: &PipelineSettings,
    results: Receiver<(usize, Done)>,
    permits: Receiver<()>,
    mut video: Option<FfmpegPipe>,
    error: ErrorSlot,
) -> JoinHandle<PipelineStats> {
    let s = s.clone();
    std::thread::spawn(move || {
        let mut pending = BTreeMap::new();
        let mut next = 0usize;
        let mut last: Option<(Vec<u8>, Vec<u8>)> = None;
        let mut stats = PipelineStats::default();
        for (index, done) in results {
            pending.insert(index, done);
            while let Some(done) = pending.remove(&next) {
                let written = write_one(&s, next, done, &mut last, video.as_mut());
                match written {
                    Ok(rendered) => {
                        stats.frames += 1;
                        stats.rendered += usize::from(rendered);
                    }
                    Err(e) => {
                        store(&error, e);
                        return stats;
                    }
                }
                let _ = permits.recv();
                next += 1;
            }
        }
        if let Some(v) = video.take() {
            if let Err(e) = v.finish() {
                store(&error, RenderError::Video(e));
            }
        }
        stats
    })
}

/// Writes frame `index`; returns whether it was rendered (not a repeat).
fn write_one(
    s: &PipelineSettings,
    index: usize,
    done: Done,
    last: &mut Option<(Vec<u8>, Vec<u8>)>,
    video: Option<&mut FfmpegPipe>,
) -> Result<bool, RenderError> {
    let rendered = matches!(done, Done::Image { .. });
    if let Done::Image { rgb, png } = done {
        let png = match png {
            Some(p) => p,
            None => encode_png(&rgb, s.width, s.height, s.compression.level())?,
        };
        *last = Some((rgb, png));
    }
    let (rgb, png) = last.as_ref().ok_or(RenderError::WriterStopped)?;
    write_file(&s.dir.join(frame_name(index)), png)?;
    if let Some(v) = video {
        v.push(rgb).map_err(RenderError::Video)?;
    }
    Ok(rendered)
}

//! `walk --view`: MuJoCo's viewer in a desktop window (mujoco-rs' native viewer, behind the
//! `viewer` cargo feature), showing the walk as it is simulated at a chosen speed, paused and
//! resumed from the terminal (Enter). Orbit, zoom and the viewer's own keys work as in MuJoCo's
//! `simulate`. Only what is shown waits on the clock: the walk, its outputs and its result are
//! those of the same walk without a window.
//!
//! The window owns its GL context, used only by the thread that opened it (the walk's).

use std::io::BufRead;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::time::{Duration, Instant};

use mujoco_rs::prelude::*;
use mujoco_rs::viewer::MjViewer;

use super::RenderError;

/// How often a paused or waiting window is redrawn, so it stays responsive.
const IDLE_REDRAW: Duration = Duration::from_millis(20);

/// How far the clock may run ahead of the walk, wall time. A window that draws slowly is late
/// by about one drawing, and skipping the frames it is late for keeps the walk to the clock; a
/// walk that simulates slower than the chosen speed would fall further behind at every frame,
/// so beyond this the clock waits for it and the walk is shown at its own pace.
const MAX_LAG: Duration = Duration::from_millis(250);

/// The window and its clock.
pub struct LiveView {
    viewer: MjViewer,
    /// Simulated seconds per wall second.
    speed: f64,
    /// When the clock started (the first frame), and the wall time left out of it since: paused,
    /// or waiting for a walk that simulates slower than the chosen speed.
    started: Instant,
    paused_for: Duration,
    /// The simulated time the clock counts from (the first frame shown).
    sim_start: Option<f64>,
    /// Toggled by Enter on standard input.
    paused: Arc<AtomicBool>,
    /// Whether the window is still open (a closed window ends the showing, not the walk).
    open: bool,
}

impl LiveView {
    /// Opens the viewer on `model`, showing simulated time at `speed` times the wall clock.
    pub fn open(model: &MjModel, speed: f64) -> Result<LiveView, RenderError> {
        let viewer = MjViewer::builder()
            .window_name("stationarm walk")
            .build_passive(model)
            .map_err(|e| RenderError::Viewer(e.to_string()))?;
        let paused = Arc::new(AtomicBool::new(false));
        let toggle = Arc::clone(&paused);
        // Each line on standard input (Enter) pauses or resumes; end of input changes nothing.
        std::thread::spawn(move || {
            for line in std::io::stdin().lock().lines() {
                if line.is_err() {
                    break;
                }
                toggle.fetch_xor(true, Ordering::Relaxed);
            }
        });
        Ok(LiveView {
            viewer,
            speed,
            started: Instant::now(),
            paused_for: Duration::ZERO,
            sim_start: None,
            paused,
            open: true,
        })
    }

    /// The viewer, to sync a state into, while its window is open.
    pub fn viewer(&mut self) -> Option<&mut MjViewer> {
        self.open.then_some(&mut self.viewer)
    }

    /// Whether the window is still open.
    pub fn is_open(&self) -> bool {
        self.open
    }

    /// Draws the state last synced, at simulated time `t`, then waits until the wall clock has
    /// caught up with `t` at the chosen speed, and for as long as the walk is paused.
    pub fn show(&mut self, t: f64) -> Result<(), RenderError> {
        if !self.open {
            return Ok(());
        }
        if self.sim_start.is_none() {
            // The clock starts with the first frame, not when the window opened.
            (self.sim_start, self.started) = (Some(t), Instant::now());
        }
        let start = self.sim_start.unwrap_or(t);
        let due = Duration::from_secs_f64(((t - start) / self.speed).max(0.0));
        // When the current pause began: its whole wall time, drawing included, is left out
        // of the clock when it ends.
        let mut paused_at: Option<Instant> = None;
        loop {
            self.draw()?;
            if !self.open {
                return Ok(());
            }
            if self.paused.load(Ordering::Relaxed) {
                paused_at.get_or_insert_with(Instant::now);
                std::thread::sleep(IDLE_REDRAW);
                continue;
            }
            if let Some(at) = paused_at.take() {
                self.paused_for += at.elapsed();
            }
            let shown = self.started.elapsed().saturating_sub(self.paused_for);
            if shown >= due {
                if let Some(excess) = (shown - due).checked_sub(MAX_LAG) {
                    self.paused_for += excess;
                }
                return Ok(());
            }
            std::thread::sleep((due - shown).min(IDLE_REDRAW));
        }
    }

    /// The simulated time the wall clock has reached at the chosen speed, pauses left out, s
    /// (minus infinity before the first frame); never more than [`MAX_LAG`] ahead of the last
    /// frame shown. A frame due before it is late: skipping it keeps a window that draws slower
    /// than its frame rate from slowing the walk.
    pub fn clock(&self) -> f64 {
        let shown = self.started.elapsed().saturating_sub(self.paused_for);
        self.sim_start.map_or(f64::NEG_INFINITY, |start| {
            start + shown.as_secs_f64() * self.speed
        })
    }

    fn draw(&mut self) -> Result<(), RenderError> {
        self.viewer
            .render()
            .map_err(|e| RenderError::Viewer(e.to_string()))?;
        self.open = self.viewer.running();
        Ok(())
    }
}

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

use super::pace_clock::PaceClock;
use super::RenderError;

/// How often a paused or waiting window is redrawn, so it stays responsive.
const IDLE_REDRAW: Duration = Duration::from_millis(20);

/// The window and its clock.
pub struct LiveView {
    viewer: MjViewer,
    clock: PaceClock,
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
            clock: PaceClock::new(speed),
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
        let due = self.clock.due(t, Instant::now());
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
                self.clock.leave_out(at.elapsed());
            }
            let now = Instant::now();
            let shown = self.clock.shown(now);
            if shown >= due {
                self.clock.shown_late(due, now);
                return Ok(());
            }
            std::thread::sleep((due - shown).min(IDLE_REDRAW));
        }
    }

    /// The simulated time the clock has reached ([`PaceClock::sim_time`]): a frame due before
    /// it is late, and skipped.
    pub fn clock(&self) -> f64 {
        self.clock.sim_time(Instant::now())
    }

    fn draw(&mut self) -> Result<(), RenderError> {
        self.viewer
            .render()
            .map_err(|e| RenderError::Viewer(e.to_string()))?;
        self.open = self.viewer.running();
        Ok(())
    }
}

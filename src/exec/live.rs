//! The walk shown live (`walk --view`): the viewer opened on the simulated model before the
//! first step, the state synced into it about 60 times a second of wall clock (at the chosen
//! speed; fewer where the window draws slower, so the walk keeps to the clock), the walk paced
//! to the clock only while the window is open. A build without the `viewer` feature refuses
//! `--view` before anything moves.

use super::WalkError;
use crate::config::WalkConfig;
use crate::sim::Sim;

/// Frames shown per wall-clock second.
#[cfg(feature = "viewer")]
const SHOWN_HZ: f64 = 60.0;

/// The live viewer of a walk.
#[cfg(feature = "viewer")]
pub struct Live {
    view: crate::media::LiveView,
    /// The copy of the state the viewer is given (its window may write into it).
    mirror: crate::sim::LiveMirror,
    /// Simulated time between two frames shown, s.
    period: f64,
    /// When the next frame is due, simulated s.
    next: f64,
}

/// The live viewer of a walk (this build has none).
#[cfg(not(feature = "viewer"))]
pub struct Live(std::convert::Infallible);

impl Live {
    /// The viewer `cfg` asks for (`output.view`, the speed), opened on `sim`'s model; none when
    /// it asks for none.
    #[cfg(feature = "viewer")]
    pub fn open(cfg: &WalkConfig, sim: &Sim) -> Result<Option<Live>, WalkError> {
        let Some(speed) = cfg.output.view else {
            return Ok(None);
        };
        let view = crate::media::LiveView::open(sim.model(), speed)?;
        Ok(Some(Live {
            view,
            mirror: crate::sim::LiveMirror::of(sim),
            period: speed / SHOWN_HZ,
            next: sim.time(),
        }))
    }

    /// Refuses a view: this build has no viewer.
    #[cfg(not(feature = "viewer"))]
    pub fn open(cfg: &WalkConfig, _sim: &Sim) -> Result<Option<Live>, WalkError> {
        Live::check(cfg).map(|()| None)
    }

    /// Whether this build can show what `cfg` asks for (checked before anything is written).
    pub fn check(cfg: &WalkConfig) -> Result<(), WalkError> {
        if cfg.output.view.is_some() && !cfg!(feature = "viewer") {
            return Err(crate::media::RenderError::NoViewer.into());
        }
        Ok(())
    }

    /// After a physics step: shows the state when a frame is due.
    #[cfg(feature = "viewer")]
    pub fn after_step(&mut self, sim: &Sim) -> Result<(), WalkError> {
        let t = sim.time();
        if t + 1e-9 < self.next || !self.view.is_open() {
            return Ok(());
        }
        if let Some(viewer) = self.view.viewer() {
            sim.show_in(&mut self.mirror, viewer);
        }
        self.view.show(t)?;
        // A window slower than SHOWN_HZ skips the frames it is late for: the walk keeps to the
        // clock however slowly the window draws.
        self.next = (t + self.period).max(self.view.clock());
        Ok(())
    }

    /// Never called: no viewer exists in this build.
    #[cfg(not(feature = "viewer"))]
    pub fn after_step(&mut self, _sim: &Sim) -> Result<(), WalkError> {
        match self.0 {}
    }
}

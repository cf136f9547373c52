//! Errors of the simulation layer.

use crate::model::{Foot, ModelError};

/// Why the simulation refused or stopped.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum SimError {
    /// The model cannot be used.
    #[error(transparent)]
    Model(#[from] ModelError),
    /// Releasing this foot would leave the arm unheld.
    #[error("refusing to release foot {foot}: foot {} is not latched", foot.other())]
    UnsafeRelease {
        /// Foot asked to release.
        foot: Foot,
    },
    /// The other foot's latch is not holding as it should.
    #[error("refusing to release: the latch of foot {foot} is not confirmed (it must hold within 1 mm and 1 deg of where it latched)")]
    UnconfirmedLatch {
        /// The foot whose latch was checked.
        foot: Foot,
    },
    /// No foot is latched: the arm would float away.
    #[error("refusing to step at t = {time:.3} s: no foot is latched")]
    Unheld {
        /// Simulated time, s.
        time: f64,
    },
    /// The state stopped being finite.
    #[error("simulation diverged at t = {time:.3} s: non-finite joint positions or velocities")]
    NonFinite {
        /// Simulated time of the step that diverged, s.
        time: f64,
    },
    /// MuJoCo raised a warning (an unstable simulation, too many contacts, a bad control).
    #[error("simulation stopped at t = {time:.3} s: MuJoCo warning: {kind}{}", message.as_ref().map(|m| format!(" ({m})")).unwrap_or_default())]
    Warning {
        /// Simulated time of the step that raised it, s.
        time: f64,
        /// The warning's kind (MuJoCo's `mjtWarning`).
        kind: &'static str,
        /// MuJoCo's own message, when it printed one.
        message: Option<String>,
    },
    /// A recorded run cannot be replayed.
    #[error("cannot replay the recorded steps: {0}")]
    Replay(String),
    /// A load prediction on the probe diverged.
    #[error("latch load prediction diverged at t = {time:.3} s of the predicted motion")]
    PredictionDiverged {
        /// Time into the predicted motion, s.
        time: f64,
    },
}

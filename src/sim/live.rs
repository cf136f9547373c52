//! The simulation's state handed to the live viewer (`walk --view`, the `viewer` feature)
//! through a mirror: the viewer's sync writes back what its window changed (a reset key, a
//! dragged body, its own controls) and applies mouse perturbations to the data it is given, so
//! it is given a copy of the state, overwritten at every frame, never the simulation's own.

use mujoco_rs::prelude::*;
use mujoco_rs::viewer::MjViewer;

use super::Sim;

/// A copy of a simulation's state for its viewer to read and write: what the window does to it
/// never reaches the walk.
pub struct LiveMirror {
    data: MjData<Box<MjModel>>,
}

impl LiveMirror {
    /// A mirror of `sim`'s state, on a copy of its model.
    pub fn of(sim: &Sim) -> LiveMirror {
        LiveMirror {
            data: MjData::new(Box::new(sim.model().clone())),
        }
    }
}

impl Sim {
    /// Copies the current state into `mirror`, then the mirror into `viewer`'s own data, to be
    /// drawn. The simulation's data is only read.
    pub fn show_in(&self, mirror: &mut LiveMirror, viewer: &mut MjViewer) {
        // What a frame needs (`mjv_copyData`: the state and the computed poses, not the mass
        // and constraint matrices). The mirror's model is a copy of this one, so the two are
        // always compatible.
        if self.data.copy_visual_to(&mut mirror.data).is_ok() {
            viewer.sync_data(&mut mirror.data);
        }
    }
}

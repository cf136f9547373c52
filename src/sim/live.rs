//! The simulation's state handed to the live viewer (`walk --view`, the `viewer` feature): the
//! viewer copies it into data of its own, so nothing outside `sim` holds the simulation's.

use mujoco_rs::viewer::MjViewer;

use super::Sim;

impl Sim {
    /// Copies the current state into `viewer`'s own data, to be drawn.
    pub fn show_in(&mut self, viewer: &mut MjViewer) {
        viewer.sync_data(&mut self.data);
    }
}

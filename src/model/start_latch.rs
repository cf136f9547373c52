//! Exactly one latch weld active when the model starts (README's convention): the foot it
//! holds and its socket are the model's own start, on which the `home` posture is checked.

use mujoco_rs::prelude::*;

use super::kinematic_path::element_name;
use super::{Foot, ModelError, Socket};

/// The one latch active at start, `(foot, socket index)`, or the error naming the active
/// welds (or saying none is).
pub fn check(model: &MjModel, sockets: &[Socket]) -> Result<(Foot, usize), ModelError> {
    let active0 = model.eq_active0();
    let active: Vec<(Foot, usize)> = sockets
        .iter()
        .enumerate()
        .flat_map(|(s, socket)| Foot::BOTH.map(|f| (f, s, socket.welds[f.index()])))
        .filter(|&(_, _, w)| active0[w])
        .map(|(f, s, _)| (f, s))
        .collect();
    match active.as_slice() {
        [one] => Ok(*one),
        many => Err(ModelError::StartLatches {
            active: many
                .iter()
                .map(|&(f, s)| {
                    let w = sockets[s].welds[f.index()];
                    element_name(model, MjtObjBase::mjOBJ_EQUALITY, w, "equality")
                })
                .collect(),
        }),
    }
}

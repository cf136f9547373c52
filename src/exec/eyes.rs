//! Camera sensing set up for a walk: refused before anything moves when it cannot work (no
//! foot cameras, a socket of the route without a tag, a task that lets the foot land turned
//! about its axis, away from where its camera looks for the tag), and the feet's view opened on
//! the simulated (perturbed) model: the cameras where the errors put them, the pixel noise the
//! perturbation asks for.

use super::WalkError;
use crate::config::{Sensing, WalkConfig};
use crate::model::ArmTask;
use crate::planner::PlannedRoute;
use crate::sensing::{FootView, SensingError};
use crate::sim::Sim;

/// Refuses camera sensing on a model or arm task it cannot work with.
pub fn check_model(cfg: &WalkConfig, sim: &Sim) -> Result<(), WalkError> {
    if cfg.capture.sensing != Sensing::Camera {
        return Ok(());
    }
    if sim.station().cameras.iter().any(Option::is_none) {
        return Err(SensingError::NoCameras.into());
    }
    if cfg.arm.task != ArmTask::Pose {
        return Err(SensingError::NeedsPoseTask.into());
    }
    Ok(())
}

/// Refuses camera sensing on a route with a socket that has no tag.
pub fn check_route(cfg: &WalkConfig, sim: &Sim, route: &PlannedRoute) -> Result<(), WalkError> {
    if cfg.capture.sensing != Sensing::Camera {
        return Ok(());
    }
    for step in route {
        let socket = &sim.sockets()[step.target];
        if socket.tag.is_none() {
            return Err(SensingError::NoTag {
                socket: socket.name.clone(),
            }
            .into());
        }
    }
    Ok(())
}

/// The feet's view of `sim`'s station, with `capture.sensing = "camera"`.
pub fn open(cfg: &WalkConfig, sim: &Sim) -> Result<Option<FootView>, WalkError> {
    if cfg.capture.sensing != Sensing::Camera {
        return Ok(None);
    }
    let (w, h) = cfg.capture.camera_size;
    let mut view = FootView::new(sim.model(), sim.station(), w, h)?;
    if let Some(p) = &cfg.perturb {
        view.set_pixel_noise(p.pixel_noise, p.seed);
    }
    Ok(Some(view))
}

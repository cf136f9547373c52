//! The station's side: its spec, and its sockets read from it compiled (the conventions'
//! `socket_<name>` bodies with their `socket_<name>_latch` sites).

use std::path::Path;

use mujoco_rs::prelude::*;
use nalgebra::Isometry3;

use super::kinematics::{body_pose, site_in_body};
use super::ComposeError;
use crate::model::{socket_site, SOCKET_PREFIX};

/// A socket of the station.
#[derive(Debug, Clone)]
pub struct SocketPart {
    /// Its name (`s0` of `socket_s0`).
    pub name: String,
    /// Its body's name.
    pub body: String,
    /// Its latch site in its body's frame.
    pub site_in_body: Isometry3<f64>,
    /// Its latch site in the world.
    pub latch: Isometry3<f64>,
}

/// The station read.
pub struct StationPart {
    /// Its spec.
    pub spec: MjSpec,
    /// Its sockets, in model order.
    pub sockets: Vec<SocketPart>,
}

impl StationPart {
    /// The socket named `name`, or the first one.
    pub fn start(&self, name: Option<&str>) -> Result<SocketPart, ComposeError> {
        let found = match name {
            Some(n) => self.sockets.iter().find(|s| s.name == n),
            None => self.sockets.first(),
        };
        found.cloned().ok_or_else(|| ComposeError::UnknownSocket {
            name: name.unwrap_or_default().to_string(),
            known: self
                .sockets
                .iter()
                .map(|s| s.name.as_str())
                .collect::<Vec<_>>()
                .join(", "),
        })
    }
}

/// Reads the station at `path`.
pub fn read(path: &Path) -> Result<StationPart, ComposeError> {
    let (spec, model) = super::read_part(path, |_| {})?;
    let name = |kind, id| crate::model::element_name(&model, kind, id, "");
    if let Some(j) = (0..model.njnt() as usize).next() {
        return Err(ComposeError::StationHasArm {
            path: path.to_path_buf(),
            what: format!("joint `{}`", name(MjtObjBase::mjOBJ_JOINT, j)),
        });
    }
    let mut sockets = Vec::new();
    for b in 1..model.nbody() as usize {
        let body = name(MjtObjBase::mjOBJ_BODY, b);
        let Some(socket) = body.strip_prefix(SOCKET_PREFIX) else {
            continue;
        };
        let Some(site) = model.name_to_id(MjtObjBase::mjOBJ_SITE, &socket_site(socket)) else {
            continue;
        };
        if model.site_bodyid()[site] as usize != b {
            continue;
        }
        let local = site_in_body(&model, site);
        sockets.push(SocketPart {
            name: socket.to_string(),
            body: body.clone(),
            site_in_body: local,
            latch: body_pose(&model, b) * local,
        });
    }
    if sockets.is_empty() {
        return Err(ComposeError::NoSockets {
            path: path.to_path_buf(),
        });
    }
    Ok(StationPart { spec, sockets })
}

//! A loaded MJCF file with its conventions resolved: the arm, the sockets and their welds, the
//! latch the model starts with, the feet's cameras and the sockets' tags. The model and every file it reads are opened as regular files
//! before MuJoCo compiles it.

use std::path::{Path, PathBuf};

use mujoco_rs::prelude::*;

use super::conventions::HOME_KEY;
use super::foot_camera::{foot_cameras, FootCamera};
use super::model_files::model_files;
use super::sockets::{id, sockets, Socket};
use super::{start_latch, Arm, ArmSpec, Foot, ModelError};
use crate::input_file::{open_regular, Links};

/// The station and its arm, as the model defines them.
#[derive(Debug, Clone)]
pub struct StationModel {
    /// The arm.
    pub arm: Arm,
    /// The sockets, in model order.
    pub sockets: Vec<Socket>,
    /// Each foot's camera (A, B): both or neither.
    pub cameras: [Option<FootCamera>; 2],
    /// The `home` keyframe's id.
    pub home_key: usize,
    /// The one latch active when the model starts: the foot and its socket's index.
    pub start: (Foot, usize),
}

/// MuJoCo's multi-line messages folded into one line.
fn one_line(text: &str) -> String {
    text.split_whitespace().collect::<Vec<_>>().join(" ")
}

/// Compiles an MJCF file. The path and every file the model reads are checked first
/// (`check_referenced`): a directory, a FIFO or a device is refused by kind before MuJoCo
/// opens it (opening a FIFO to look never blocks).
pub fn load_mjcf(path: &Path) -> Result<MjModel, ModelError> {
    super::install_log_handler();
    check_model_input(path)?;
    MjModel::from_xml(path).map_err(|e| ModelError::Load {
        path: path.to_path_buf(),
        message: one_line(&e.to_string()),
    })
}

/// Checks a model file (MJCF, or a URDF MuJoCo reads) before MuJoCo opens it, as
/// [`load_mjcf`] does: a regular file, of at most [`crate::input_file::MODEL_LIMIT`] bytes, and
/// no file it reads a directory, a FIFO or a device.
pub fn check_model_input(path: &Path) -> Result<(), ModelError> {
    match open_regular(path, Links::Follow) {
        Ok(_) => {}
        Err(e) if e.is_missing() => {
            return Err(ModelError::Missing {
                path: path.to_path_buf(),
            })
        }
        Err(e) => return Err(ModelError::File(e)),
    }
    check_referenced(path)
}

/// Opens every file the model at `path` reads (includes, meshes, textures, height fields,
/// skins) as MuJoCo would, without blocking: one that is a FIFO, a device or a directory is an
/// error naming it and the file that references it, so MuJoCo never blocks on it or reads it
/// without bound. A missing file, or XML the file finder cannot parse, is left to MuJoCo's own
/// error, which names it.
fn check_referenced(path: &Path) -> Result<(), ModelError> {
    let files = match model_files(path) {
        Ok(files) => files,
        Err(ModelError::Xml { .. }) => return Ok(()),
        Err(ModelError::Referenced { source, .. }) if source.is_missing() => return Ok(()),
        Err(e) => return Err(e),
    };
    for r in files {
        match open_regular(&r.resolved, Links::Follow) {
            Err(e) if !e.is_missing() => {
                return Err(ModelError::Referenced {
                    by: r.by,
                    source: e,
                })
            }
            _ => {}
        }
    }
    Ok(())
}

/// Compiles MJCF text (tests and fixtures).
pub fn load_mjcf_str(xml: &str) -> Result<MjModel, ModelError> {
    super::install_log_handler();
    MjModel::from_xml_string(xml).map_err(|e| ModelError::Load {
        path: PathBuf::from("<string>"),
        message: one_line(&e.to_string()),
    })
}

impl StationModel {
    /// Resolves the conventions on a compiled model.
    pub fn new(model: &MjModel, spec: &ArmSpec) -> Result<StationModel, ModelError> {
        super::utf8_names::check_utf8_names(model)?;
        let home_key = id(model, "keyframe", MjtObjBase::mjOBJ_KEY, HOME_KEY)?;
        let arm = Arm::from_model(model, spec, home_key)?;
        let feet = [arm.foot(super::Foot::A).body, arm.foot(super::Foot::B).body];
        let sockets = sockets(model, &spec.feet, feet)?;
        let start = start_latch::check(model, &sockets)?;
        let ids = |f| (arm.foot(f).body, arm.foot(f).site);
        let cameras = foot_cameras(model, &spec.feet, [ids(Foot::A), ids(Foot::B)])?;
        Ok(StationModel {
            arm,
            cameras,
            sockets,
            home_key,
            start,
        })
    }

    /// Index of the socket called `name`.
    pub fn socket_index(&self, name: &str) -> Result<usize, ModelError> {
        self.sockets
            .iter()
            .position(|s| s.name == name)
            .ok_or_else(|| ModelError::UnknownSocket {
                name: name.to_string(),
                known: self.socket_names().join(", "),
            })
    }

    /// Socket names, model order.
    pub fn socket_names(&self) -> Vec<String> {
        self.sockets.iter().map(|s| s.name.clone()).collect()
    }
}

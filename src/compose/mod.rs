//! Composing a model that follows the conventions from an arm (URDF or plain MJCF) and a station
//! (MJCF with its sockets), through MuJoCo's model-editing API (`mjSpec`): the arm attached to
//! the station, its two feet named and given latch sites, a free joint at foot A, one weld per
//! (foot, socket), the feet excluded from contact with the sockets, one position servo per hinge
//! with its range, and a `home` keyframe (given or found clear of the station). The model is
//! then checked as `walk` loads any model (`Sim`), so what comes out walks or is refused here.
//!
//! The inputs are checked as `walk` checks a model before MuJoCo reads them (regular files
//! within the size limit), and the model is written only as a new file that loads back
//! ([`write_new`]).
//!
//! Owns: `walk model compose`'s work, the model's file included. Must not touch: the
//! simulation's data (checks go through `Sim`), planning, the output folders.

mod arm_part;
mod assets;
mod error;
mod home;
mod kinematics;
mod station_part;
mod wiring;
mod write;

use std::path::{Path, PathBuf};

use mujoco_rs::prelude::*;

pub use error::ComposeError;
pub use write::write_new;

/// What to compose.
#[derive(Debug, Clone, PartialEq)]
pub struct ComposeRequest {
    /// The arm: a URDF file or an MJCF file without sockets, welds, servos or keyframe.
    pub arm: PathBuf,
    /// The station: an MJCF file with sockets (`socket_<name>` bodies with a
    /// `socket_<name>_latch` site) and no arm.
    pub station: PathBuf,
    /// The arm's two end links (bodies), foot A first: foot A must be the arm's root link.
    pub feet: [String; 2],
    /// The socket foot A is latched to at start (default: the station's first socket).
    pub start: Option<String>,
    /// Each foot's latch site in its link's frame, m (default: the link's origin).
    pub latch_offset_m: [[f64; 3]; 2],
    /// The `home` posture, rad, the arm's hinges in model order; `None`: found.
    pub home: Option<Vec<f64>>,
    /// The servos' position gain (N·m/rad) and velocity gain (N·m·s/rad).
    pub servo: (f64, f64),
    /// The armature (the servo's reflected rotor inertia, kg·m²) given to each hinge that has
    /// none: without it a light wrist link and a stiff servo make the 1 ms step unstable.
    pub armature: f64,
    /// The smallest distance from the `home` posture to the station, m.
    pub margin_m: f64,
    /// The folder the model will be written to (its file paths are made relative to it).
    pub out_dir: PathBuf,
}

/// A composed model.
#[derive(Debug, Clone, PartialEq)]
pub struct Composed {
    /// The MJCF text.
    pub xml: String,
    /// The sockets, by name; foot A latched to `start` at start.
    pub sockets: Vec<String>,
    /// The start socket.
    pub start: String,
    /// The arm's hinges (model order) and the `home` posture, rad.
    pub joints: Vec<(String, f64)>,
    /// How `home` was chosen: given, or the candidate found clear.
    pub home_found: Option<usize>,
    /// The smallest distance from `home` to the station and between the arm's links, m: as
    /// measured, or, when [`Composed::home_clearance_at_least`], the distance measured out to.
    pub home_clearance_m: f64,
    /// Whether nothing came within `home_clearance_m` of the arm (measured out to the margin,
    /// and at least 100 mm): the clearance is at least that.
    pub home_clearance_at_least: bool,
}

/// Composes the model `req` asks for.
pub fn compose(req: &ComposeRequest) -> Result<Composed, ComposeError> {
    crate::model::install_log_handler();
    if req.feet[0] == req.feet[1] {
        return Err(ComposeError::Feet {
            message: format!("`{}` is given for both feet", req.feet[0]),
        });
    }
    let station = station_part::read(&req.station)?;
    let start = station.start(req.start.as_deref())?;
    let arm = arm_part::read(&req.arm, &req.feet, &req.latch_offset_m)?;
    let mut spec = station.spec;
    let mut arm_spec = arm.spec;
    arm_part::prepare(&mut arm_spec, &arm.info, req.armature)?;
    assets::make_absolute(&mut spec, &req.station);
    assets::make_absolute(&mut arm_spec, &req.arm);
    rename_main_default(&mut arm_spec)?;
    spec.world_body_mut()
        .attach_by_deep_copy(&mut arm_spec, "", "")
        .map_err(|e| ComposeError::Spec {
            what: "attach the arm to the station".into(),
            message: e.to_string(),
        })?;
    wiring::add(&mut spec, &station.sockets, &arm.info, &start, req.servo)?;
    let chosen = home::choose(&mut spec, &station.sockets, &arm.info, &start, req)?;
    assets::make_relative(&mut spec, &req.out_dir);
    let xml = save(&spec)?;
    Ok(Composed {
        xml,
        sockets: station.sockets.iter().map(|s| s.name.clone()).collect(),
        start: start.name.clone(),
        joints: arm
            .info
            .hinges
            .iter()
            .map(|h| h.name.clone())
            .zip(chosen.q.iter().copied())
            .collect(),
        home_found: chosen.candidate,
        home_clearance_m: chosen.clearance_m,
        home_clearance_at_least: chosen.at_least,
    })
}

/// The name given to the arm's own top default class once attached.
const ARM_DEFAULTS: &str = "arm_defaults";

/// Renames the arm's top default class (`main`) before it is attached: attached, it becomes a
/// class nested in the station's, which MuJoCo writes without a name (as it writes `main`) and
/// then cannot read back. `mujoco-rs` has no setter for a class's name, so this calls
/// `mjs_setName` itself.
fn rename_main_default(spec: &mut MjSpec) -> Result<(), ComposeError> {
    let Some(class) = spec.default_mut("main") else {
        return Ok(());
    };
    let element = class.element_pointer().cast_mut();
    let name = std::ffi::CString::new(ARM_DEFAULTS).unwrap_or_default();
    // SAFETY: `element` is the element of a default class owned by `spec`, alive for the whole
    // call (the borrow of `spec` holds); `name` is a NUL-terminated string MuJoCo copies.
    let rc = unsafe { mujoco_rs::mujoco_c::mjs_setName(element, name.as_ptr()) };
    if rc != 0 {
        return Err(ComposeError::Spec {
            what: "name the arm's default class".into(),
            message: format!("mjs_setName returned {rc}"),
        });
    }
    Ok(())
}

/// The spec as MJCF text.
fn save(spec: &MjSpec) -> Result<String, ComposeError> {
    let mut size = 1 << 20;
    loop {
        match spec.save_xml_string(size) {
            Ok(xml) => return Ok(xml),
            Err(MjEditError::XmlBufferTooSmall { required_size }) if required_size > size => {
                size = required_size + 1;
            }
            Err(e) => {
                return Err(ComposeError::Spec {
                    what: "write the model".into(),
                    message: e.to_string(),
                })
            }
        }
    }
}

/// The part at `path` read as `walk` reads a model file (a regular file within the size limit,
/// its files checked), refused when a cube texture gives a file per face, then compiled after
/// `prepare` has set what the compile needs: the spec and its model.
fn read_part(
    path: &Path,
    prepare: impl FnOnce(&mut MjSpec),
) -> Result<(MjSpec, MjModel), ComposeError> {
    let read_error = |e: MjEditError| ComposeError::Read {
        path: path.to_path_buf(),
        message: e.to_string(),
    };
    crate::model::check_model_input(path).map_err(ComposeError::Input)?;
    let mut spec = MjSpec::from_xml(path).map_err(read_error)?;
    assets::refuse_cube_faces(&mut spec, path)?;
    prepare(&mut spec);
    let model = spec.compile().map_err(read_error)?;
    Ok((spec, model))
}

/// `path`'s folder (`.` for a bare file name).
fn folder_of(path: &Path) -> PathBuf {
    match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => PathBuf::from("."),
    }
}

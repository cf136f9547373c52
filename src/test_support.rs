//! What the library's unit tests share: the shipped model, loaded or as text.

use std::path::Path;

use crate::config::WalkConfig;
use crate::sim::{Perturbation, Sim};
use crate::sweep::RunRecord;

/// Path of the shipped model.
pub const SHIPPED_MODEL: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/models/stationarm.xml");

/// The shipped model, loaded.
pub fn shipped() -> Sim {
    Sim::load(Path::new(SHIPPED_MODEL)).unwrap()
}

/// The shipped model's MJCF text (for tests that edit it), its textures found where they are
/// wherever the text is loaded from.
pub fn shipped_xml() -> String {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/models/");
    std::fs::read_to_string(SHIPPED_MODEL).unwrap().replacen(
        "<compiler ",
        &format!("<compiler texturedir=\"{dir}\" "),
        1,
    )
}

/// The straight arm with its shoulder yaw at `yaw` (chain order), the sweep [`thin_plate`]
/// stands in.
pub fn yawed(yaw: f64) -> Vec<f64> {
    vec![0.0, yaw, 0.0, 0.0, 0.0, 0.0, 0.0]
}

/// The shipped model with a plate 1 mm thick standing in the plane the straight arm passes
/// through as its shoulder yaw turns from +0.3 to −0.3 rad on s0, at the upper boom's height.
pub fn thin_plate() -> Sim {
    let anchor = r#"<body name="view_target""#;
    let plate = r#"<body name="plate" pos="0 0 0.45"><geom name="thin_plate" type="box" size="0.05 0.0005 0.01"/></body>"#;
    let xml = shipped_xml().replacen(anchor, &format!("{plate}\n{anchor}"), 1);
    Sim::from_xml_str(&xml, &Default::default()).unwrap()
}

/// A perturbation with every kind of error (sockets, encoders, servo gains), seeded.
pub fn perturbation() -> Perturbation {
    Perturbation {
        seed: 9,
        socket_position: 0.003,
        socket_angle: 0.03,
        joint_offset: 0.01,
        gain_error: 0.1,
        ..Default::default()
    }
}

/// The default walk's configuration on the shipped model.
pub fn shipped_config() -> WalkConfig {
    WalkConfig::new(SHIPPED_MODEL.into())
}

/// The record of run `run` of a sweep seeded 5 that failed in planning, as `runs.jsonl` holds it.
pub fn failed_run(run: u64) -> RunRecord {
    RunRecord {
        run,
        seed: crate::sweep::run_seed(5, run),
        completed: false,
        success: false,
        steps: 0,
        failed_step: Some(0),
        failure: Some("planning".into()),
        error: None,
        max_landing_position_mm: None,
        max_landing_orientation_deg: None,
        peak_latch_force_n: None,
        peak_latch_torque_nm: None,
        min_clearance_mm: None,
        min_self_clearance_mm: None,
        unexpected_contacts: 0,
        max_last_look_error_mm: None,
        max_last_look_error_deg: None,
    }
}

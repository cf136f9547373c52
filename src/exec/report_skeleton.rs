//! The walk's report before any step ran: the program, the model and the files read, the arm
//! (its joints, feet, planner and the IK used from each foot), the sockets and the route
//! planned, with the notes a reader needs (files that could not be hashed, feet without
//! cameras).

use std::path::Path;

use nalgebra::Vector3;

use super::walk_context::WalkContext;
use crate::config::input_files;
use crate::model::Foot;
use crate::output::{ArmReport, SocketReport, WalkReport};
use crate::sim::Sim;

/// The report before any step ran.
pub(super) fn skeleton(walk: &WalkContext<'_>, sim: &Sim, planning_time_s: f64) -> WalkReport {
    let WalkContext {
        cfg, start, route, ..
    } = *walk;
    let name = |s: usize| sim.sockets()[s].name.clone();
    let mut report = WalkReport {
        program: format!("stationarm {}", env!("CARGO_PKG_VERSION")),
        model: cfg.model.display().to_string(),
        files: Vec::new(),
        sensing: cfg.capture.sensing.as_str().into(),
        arm: arm_report(walk, sim),
        sockets: socket_reports(sim),
        planned_route: std::iter::once(start.base_socket)
            .chain(route.iter().map(|s| s.target))
            .map(name)
            .collect(),
        route: vec![name(start.base_socket)],
        planning_time_s,
        steps: Vec::new(),
        failure: None,
        frames: 0,
        frames_rendered: 0,
        frames_rendered_by: None,
        fps: 0.0,
        camera: None,
        video: None,
        animation: None,
        plots: Vec::new(),
        page: (cfg.output.page && cfg.output.dir.is_some())
            .then(|| crate::output::file_names::PAGE.to_string()),
        notes: Vec::new(),
        sim_time_s: 0.0,
        wall_time_s: 0.0,
        physics_time_s: 0.0,
    };
    add_files_and_notes(&mut report, walk, sim);
    report
}

/// The files the walk read, with their hashes, and the notes a reader needs.
fn add_files_and_notes(report: &mut WalkReport, walk: &WalkContext<'_>, sim: &Sim) {
    let cfg = walk.cfg;
    match input_files(cfg.output.scenario.as_deref().map(Path::new), cfg) {
        Ok(files) => report.files = files,
        Err(e) => report
            .notes
            .push(format!("the files read could not be hashed: {e}")),
    }
    if sim.station().cameras.iter().any(Option::is_none) {
        report.notes.push(
            "the model has no foot cameras (`foot_<f>_camera`): the feet sense the sockets from \
             the simulation's truth"
                .into(),
        );
    }
}

/// The arm: its joints and feet, its reach, the planner and the IK used from each foot.
fn arm_report(walk: &WalkContext<'_>, sim: &Sim) -> ArmReport {
    let arm = sim.arm();
    ArmReport {
        joints: arm.joint_names(),
        feet: [arm.feet_names().a.clone(), arm.feet_names().b.clone()],
        reach_m: arm.chain(Foot::A).reach_bound(),
        planner: walk.planner.name().to_string(),
        ik: Foot::BOTH.map(|f| {
            let task = arm.task().ik_task();
            walk.ctx.solver.method_task(arm.chain(f), task).to_string()
        }),
    }
}

/// Each socket's nominal position and axis.
fn socket_reports(sim: &Sim) -> Vec<SocketReport> {
    (0..sim.sockets().len())
        .map(|s| {
            let p = sim.nominal_socket_pose(s);
            SocketReport {
                name: sim.sockets()[s].name.clone(),
                position: p.translation.vector.into(),
                axis: (p.rotation * Vector3::z()).into(),
            }
        })
        .collect()
}

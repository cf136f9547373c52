//! A whole walk: checks the settings, loads the model, plans every step on nominal poses
//! before any motion, opens its recording (the output folder), runs each step (re-planned from
//! the measured state, checked, monitored), and writes the report — also when a step fails,
//! saying what failed, at which step, and which foot held the arm.
//!
//! Architecture invariant: a foot is released only while the other foot is latched (checked
//! before each step, and again by `Sim::release`); an unlatched landing stops the walk with the
//! arm still held.

use std::time::Instant;

use nalgebra::Isometry3;

use super::eyes;
use super::output_estimate::{check_estimate, estimate};
use super::progress::{Progress, ProgressEvent};
use super::recording::{self, Recording};
use super::report_skeleton::skeleton;
use super::route::plan_route;
use super::runner::Runner;
use super::step_exec::{execute_step, StepJob};
use super::walk_context::WalkContext;
use super::{error_chain, WalkError, WalkFailure};
use crate::config::{validate, Sensing, WalkConfig};
use crate::output::{
    FailureReport, Replay3d, StepReport, StepSpan, WalkReport, MAX_REPLAY_SAMPLES,
};
use crate::planner::{PlannedRoute, SearchPlanner, Stance, StepContext, StepPlanner};
use crate::sim::{EncoderModel, Sim};
use stationarm_kinematics::IkSolver;

/// Runs a walk with the shipped planner and writes its outputs (when `cfg.output.dir` is
/// set).
///
/// ```no_run
/// use stationarm::config::WalkConfig;
/// let report = stationarm::exec::run_walk(&WalkConfig::new("models/stationarm.xml".into())).unwrap();
/// assert!(report.steps.iter().all(|s| s.latched));
/// ```
pub fn run_walk(cfg: &WalkConfig) -> Result<WalkReport, WalkError> {
    run_walk_with(cfg, &SearchPlanner, &mut |_| {}).map_err(|f| f.error)
}

/// [`run_walk`] with a planner of the caller's and a progress callback. A failure after the
/// first step started carries the report of what was done (also written to the folder).
pub fn run_walk_with(
    cfg: &WalkConfig,
    planner: &dyn StepPlanner,
    progress: &mut dyn FnMut(&ProgressEvent),
) -> Result<WalkReport, WalkFailure> {
    let wall = Instant::now();
    super::live::Live::check(cfg)?;
    let (mut sim, start) = prepare(cfg)?;
    let solver = cfg.solver();
    let ctx = step_context(cfg, &solver);
    let t_plan = Instant::now();
    let route = plan_route(&mut sim, cfg, planner, &ctx, &start, progress)?;
    eyes::check_route(cfg, &sim, &route)?;
    let planning_time_s = t_plan.elapsed().as_secs_f64();
    let total_time = planned_time(cfg, &route);
    check_estimate(
        &cfg.output,
        &estimate(
            &cfg.output,
            total_time,
            sim.arm().dof(),
            cfg.capture.sensing == Sensing::Camera,
        ),
        total_time,
    )
    .map_err(WalkError::from)?;
    let walk = WalkContext {
        cfg,
        planner,
        ctx: &ctx,
        start: &start,
        route: &route,
        total_time,
    };
    let mut report = skeleton(&walk, &sim, planning_time_s);
    let mut recording = recording::open(cfg, route.len())?;
    if let Some(o) = recording.as_mut().filter(|_| cfg.output.page) {
        o.planned_tracks = recording::planned_tracks(&sim, &start, &route);
    }
    let result = walk_and_write(&walk, sim, recording.as_mut(), progress, &mut report);
    report.wall_time_s = wall.elapsed().as_secs_f64();
    conclude(report, recording.as_mut(), result)
}

/// The end of a walk that ran: its failure, if any, in the report, and the report written.
/// Failing to write the report is the walk's error only when the walk itself did not fail.
fn conclude(
    mut report: WalkReport,
    recording: Option<&mut Recording>,
    result: Option<Failure>,
) -> Result<WalkReport, WalkFailure> {
    if let Some(e) = &result {
        report.failure = Some(FailureReport {
            step: e.0,
            kind: e.1.kind().into(),
            message: error_chain(&e.1),
            holding_foot: e.2.map(|(f, _)| f),
            holding_socket: e.2.map(|(_, s)| report.sockets[s].name.clone()),
        });
    }
    if let Some(o) = recording {
        if let Err(e) = recording::write_report(o, &report) {
            if result.is_none() {
                return Err(WalkFailure {
                    error: e,
                    report: Some(Box::new(report)),
                });
            }
            // The walk's own failure comes first: it is what went wrong.
            report.notes.push(format!(
                "the report was not written either: {}",
                error_chain(&e)
            ));
        }
    }
    match result {
        None => Ok(report),
        Some((_, error, _)) => Err(WalkFailure {
            error,
            report: Some(Box::new(report)),
        }),
    }
}

/// A walk planned but not run.
#[derive(Debug, Clone, PartialEq)]
pub struct WalkPlan {
    /// Sockets visited, the start first.
    pub route: Vec<String>,
    /// Each step's motion, s.
    pub step_durations_s: Vec<f64>,
    /// Wall-clock time planning took, s.
    pub planning_time_s: f64,
}

/// What planning a step of `cfg` needs, with `solver` (`cfg.solver()`).
fn step_context<'a>(cfg: &'a WalkConfig, solver: &'a IkSolver) -> StepContext<'a> {
    StepContext {
        step: &cfg.step,
        safety: &cfg.safety,
        magnet: &cfg.magnet,
        solver,
        task: cfg.arm.task,
    }
}

/// Plans the walk of `cfg` on nominal poses, as [`run_walk`] does before it moves, and stops
/// there: nothing is simulated or written.
pub fn plan_walk(cfg: &WalkConfig, planner: &dyn StepPlanner) -> Result<WalkPlan, WalkError> {
    let (mut sim, start) = prepare(cfg)?;
    let solver = cfg.solver();
    let ctx = step_context(cfg, &solver);
    let t = Instant::now();
    let route = plan_route(&mut sim, cfg, planner, &ctx, &start, &mut |_| {})?;
    let name = |s: usize| sim.sockets()[s].name.clone();
    Ok(WalkPlan {
        route: std::iter::once(start.base_socket)
            .chain(route.iter().map(|s| s.target))
            .map(name)
            .collect(),
        step_durations_s: route.iter().map(|s| s.planned.duration()).collect(),
        planning_time_s: t.elapsed().as_secs_f64(),
    })
}

/// Checks, loads, perturbs, places the arm at home on the start socket.
fn prepare(cfg: &WalkConfig) -> Result<(Sim, Stance), WalkError> {
    validate(cfg)?;
    let mut sim = Sim::load_with(&cfg.model, &cfg.arm)?;
    if let Some(f) = &cfg.output.frames {
        crate::media::check_camera_name(&f.camera, sim.model())?;
        crate::media::check_size(sim.model(), f.width, f.height)?;
    }
    let physics_hz = 1.0 / sim.timestep();
    if cfg.output.telemetry_hz > physics_hz * (1.0 + 1e-9) {
        return Err(WalkError::TelemetryRate {
            hz: cfg.output.telemetry_hz,
            physics_hz,
        });
    }
    if let Some(list) = &cfg.sockets {
        for n in list {
            sim.socket_index(n)?;
        }
    }
    eyes::check_model(cfg, &sim)?;
    if let Some(p) = &cfg.perturb {
        sim.perturb(p);
    }
    apply_servo_settings(cfg, &mut sim)?;
    let start_socket = sim.socket_index(&cfg.start)?;
    sim.reset_home(cfg.start_foot, start_socket)?;
    check_start_clear(&sim)?;
    let start = Stance {
        base: cfg.start_foot,
        base_socket: start_socket,
        swing_socket: None,
        q: sim.joint_positions(),
    };
    Ok((sim, start))
}

/// Refuses a start in contact with the station: on a perturbed station the arm at home on its
/// start socket can already touch it (a socket moved into the hull under the base foot) before
/// anything moves — not a failure of the walk.
fn check_start_clear(sim: &Sim) -> Result<(), WalkError> {
    let mut touching = None;
    sim.for_each_unexpected_contact(|a, b| {
        touching.get_or_insert((a, b));
    });
    match touching {
        None => Ok(()),
        Some((a, b)) => Err(WalkError::StartsInCollision {
            between: format!("{} and {}", sim.geom_name(a), sim.geom_name(b)),
        }),
    }
}

/// The servos and encoders as `[servo]` asks: the encoders' noise (drawn from the
/// perturbation's seed) and resolution, the torque limit; a control rate above the physics
/// rate refused.
fn apply_servo_settings(cfg: &WalkConfig, sim: &mut Sim) -> Result<(), WalkError> {
    let s = &cfg.servo;
    let physics_hz = 1.0 / sim.timestep();
    if let Some(hz) = s.control_hz {
        if hz > physics_hz * (1.0 + 1e-9) {
            return Err(WalkError::ControlRate { hz, physics_hz });
        }
    }
    sim.set_encoder_model(EncoderModel {
        noise_rad: s.encoder_noise_rad.unwrap_or(0.0),
        resolution_rad: s.encoder_resolution_rad.unwrap_or(0.0),
        seed: cfg.perturb.map_or(0, |p| p.seed),
    });
    if let Some(nm) = s.torque_limit_nm {
        sim.limit_servo_torques(nm);
    }
    Ok(())
}

/// Simulated time the planned walk takes (without capture retries), s.
fn planned_time(cfg: &WalkConfig, route: &PlannedRoute) -> f64 {
    // Each look after the first also closes a line of a few millimetres (measured about 0.25 s
    // at the default speeds).
    let closing = (cfg.capture.looks.saturating_sub(1)) as f64 * CLOSING_LINE_S;
    // With the camera the capture check takes one look more.
    let looks = cfg.capture.looks + usize::from(cfg.capture.sensing == Sensing::Camera);
    let per_step =
        looks as f64 * cfg.capture.look_s + closing + cfg.step.settle_s + cfg.step.hold_s;
    route.iter().map(|s| s.planned.duration() + per_step).sum()
}

/// What the estimate counts for each closing line of an approach, s.
const CLOSING_LINE_S: f64 = 0.3;

/// A failure: the step under way, the error, and the foot and socket that held the arm.
type Failure = (usize, WalkError, Option<(crate::model::Foot, usize)>);

/// The foot that holds the arm, and its socket (foot A first when both do).
fn holding(sim: &Sim) -> Option<(crate::model::Foot, usize)> {
    crate::model::Foot::BOTH
        .into_iter()
        .find_map(|f| sim.latched(f).map(|s| (f, s)))
}

/// Runs the steps and writes the media; fills `report`. Returns the failure, if any.
fn walk_and_write(
    walk: &WalkContext<'_>,
    sim: Sim,
    recording: Option<&mut Recording>,
    progress: &mut dyn FnMut(&ProgressEvent),
    report: &mut WalkReport,
) -> Option<Failure> {
    // The folder's notes hold whatever becomes of the walk (its pipeline failing included).
    if let Some(o) = recording.as_deref() {
        report.notes.extend(o.notes.iter().cloned());
    }
    let (mut runner, camera) = match start_runner(walk, sim, recording.as_deref(), progress) {
        Ok(started) => started,
        Err(failure) => return Some(failure),
    };
    let (spans, failure) = run_steps(&mut runner, walk, report);
    report.sim_time_s = runner.sim.time();
    report.physics_time_s = runner.sim.physics_time();
    let held = holding(&runner.sim);
    let written = finish(&mut runner, walk.cfg, recording, camera, &spans, report)
        .map(|e| (runner.status.step, e, held));
    failure
        .or(written)
        .map(|(step, e, h)| (step, e, h.or(held)))
}

/// The runner of a walk over `sim`, writing telemetry and frames to `recording` (when there is
/// one), and the name of the camera its frames use.
fn start_runner<'a>(
    walk: &WalkContext<'a>,
    mut sim: Sim,
    recording: Option<&Recording>,
    progress: &'a mut dyn FnMut(&ProgressEvent),
) -> Result<(Runner<'a>, Option<String>), Failure> {
    let outputs = match recording {
        Some(o) => recording::telemetry(o, &sim, walk.cfg).and_then(|telemetry| {
            let pipeline = recording::pipeline(o, &mut sim, walk.cfg, walk.start, walk.route)?;
            Ok((Some(telemetry), pipeline))
        }),
        None => Ok((None, None)),
    };
    let (telemetry, pipeline) = outputs.map_err(|e| (0, e, holding(&sim)))?;
    let eyes = eyes::open(walk.cfg, &sim).map_err(|e| (0, e, holding(&sim)))?;
    let live = super::live::Live::open(walk.cfg, &sim).map_err(|e| (0, e, holding(&sim)))?;
    let camera = pipeline.as_ref().map(|(_, name)| name.clone());
    let status = Progress {
        sim_time: 0.0,
        total_time: walk.total_time,
        frames: 0,
        step: 0,
        steps: walk.route.len(),
    };
    let mut runner = Runner::new(
        sim,
        walk.cfg,
        pipeline.map(|(p, _)| p),
        telemetry,
        progress,
        status,
    );
    runner.eyes = eyes;
    runner.live = live;
    Ok((runner, camera))
}

/// Ends `runner`'s outputs (telemetry flushed, every frame waited for) and writes the media
/// into `recording`; fills `report`'s frame counts. Returns the error, if any.
fn finish(
    runner: &mut Runner<'_>,
    cfg: &WalkConfig,
    mut recording: Option<&mut Recording>,
    camera: Option<String>,
    spans: &[StepSpan],
    report: &mut WalkReport,
) -> Option<WalkError> {
    let names = runner.sim.arm().joint_names();
    if let (Some(o), Some((motion, events))) = (recording.as_deref_mut(), runner.take_replay()) {
        o.replay = Some(Replay3d {
            geometry: runner.sim.geometry(),
            sockets: report.sockets.clone(),
            route: report.planned_route.clone(),
            motion: motion.thinned(MAX_REPLAY_SAMPLES),
            planned: std::mem::take(&mut o.planned_tracks),
            events,
        });
    }
    match runner.finish() {
        Ok((stats, samples)) => {
            report.frames = stats.frames;
            report.frames_rendered = stats.rendered;
            if !stats.rendered_by.is_empty() {
                report.frames_rendered_by = Some(stats.rendered_by);
            }
            if let (Some(c), Some(f)) = (camera, &cfg.output.frames) {
                report.camera = Some(c);
                report.fps = f.fps;
            }
            let o = recording?;
            recording::write_media(o, cfg, report, &names, &samples, spans).err()
        }
        Err(e) => {
            // What the stopped pipeline wrote is on disk: the report counts it.
            report.frames = recording.as_deref().map_or(0, recording::frames_on_disk);
            Some(e)
        }
    }
}

/// Runs every step in order; stops at the first failure.
fn run_steps(
    runner: &mut Runner<'_>,
    walk: &WalkContext<'_>,
    report: &mut WalkReport,
) -> (Vec<StepSpan>, Option<Failure>) {
    let WalkContext {
        planner,
        ctx,
        start,
        route,
        ..
    } = *walk;
    let mut spans = Vec::new();
    if let Err(e) = runner.start() {
        return (spans, Some((0, e, holding(&runner.sim))));
    }
    let mut stance = start.clone();
    let mut nominal_stance = start.clone();
    // Where the arm believes its base foot is: the start socket as drawn, then, after each step,
    // the landed foot as its joints place it (the latch holds it where it landed).
    let mut believed_base: Isometry3<f64> = runner.sim.nominal_socket_pose(start.base_socket);
    for (k, nominal) in route.iter().enumerate() {
        let index = k + 1;
        runner.status.step = index;
        stance.q = runner.sim.joint_positions();
        let job = StepJob {
            index,
            stance: &stance,
            nominal,
            nominal_stance: &nominal_stance,
            base_pose: &believed_base,
        };
        let outcome = match execute_step(runner, planner, ctx, &job) {
            Ok(o) => o,
            Err(e) => return (spans, Some((index, e, holding(&runner.sim)))),
        };
        let base = stance.base;
        push_step(report, outcome.report);
        spans.push(outcome.span);
        if let Some(e) = outcome.failure {
            return (spans, Some((index, e, holding(&runner.sim))));
        }
        report
            .route
            .push(runner.sim.sockets()[nominal.target].name.clone());
        let q_latched = runner.sim.joint_positions().into_chain(base);
        if let Ok(t) = runner.sim.arm().chain(base).fk(&q_latched) {
            believed_base *= t;
        }
        stance = outcome.next;
        nominal_stance = nominal.next.clone();
    }
    (spans, None)
}

fn push_step(report: &mut WalkReport, step: StepReport) {
    report.steps.push(step);
}

//! A whole walk: validates the route, plans every step nominally before any motion, then runs
//! each step in MuJoCo (re-planned from the measured base pose), measures the landing, latches,
//! swaps roles, and writes frames, `telemetry.csv` and `report.json`.
//!
//! Architecture invariant: a foot is released only while the other foot is latched (checked
//! again by [`Sim::release`]); an unlatched landing stops the walk with the arm still held.

use std::collections::BTreeSet;
use std::fs;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};
use std::time::Instant;

use nalgebra::Isometry3;
use serde::Serialize;

use crate::frames::{FrameWriter, WriteMode};
use crate::kinematics::{IkOptions, IkSolver};
use crate::plan::{PlanError, StepSettings};
use crate::plots::{write_plots, PlotError, Sample, StepSpan};
use crate::render::{RenderError, RenderSettings, Renderer};
use crate::sim::{Foot, Perturbation, Sim, SimError};
use crate::tour::{chain_order, CheckedStep, Planner, SafetySettings, Stance};
use crate::trajectory::{CartesianLine, JointTrajectory, PointToPoint, Profile};
use crate::video::{find_ffmpeg, write_apng, FfmpegPipe, VideoError};

/// Where a walk goes.
#[derive(Debug, Clone, PartialEq)]
pub enum Goal {
    /// The shortest route to this socket, planned over the socket network.
    Socket(String),
    /// These sockets in this order, one step each.
    Route(Vec<String>),
}

/// Everything a walk needs.
#[derive(Debug, Clone)]
pub struct WalkConfig {
    /// MJCF model file.
    pub model: PathBuf,
    /// Socket where `start_foot` is latched at the start.
    pub start: String,
    /// The foot latched on the start socket.
    pub start_foot: Foot,
    /// Where to go.
    pub goal: Goal,
    /// Sockets the route planner may use (`None`: all of the model's).
    pub sockets: Option<Vec<String>>,
    /// Longest route the planner considers, steps.
    pub max_steps: usize,
    /// Step geometry and timing.
    pub step: StepSettings,
    /// Clearance requirements of planned steps.
    pub safety: SafetySettings,
    /// IK settings.
    pub ik: IkOptions,
    /// Rest after the approach before the landing is measured, s.
    pub settle: f64,
    /// Rest after latching before the next step, s.
    pub hold: f64,
    /// Largest landing position error at which the magnet may latch, mm.
    pub capture_position_mm: f64,
    /// Largest landing orientation error at which the magnet may latch, deg.
    pub capture_orientation_deg: f64,
    /// Approaches retried after a missed capture before the step aborts.
    pub capture_retries: usize,
    /// Pause at the pre-approach pose to measure the socket, s.
    pub look: f64,
    /// Largest socket error (from where the plan expects it) the final approach corrects, mm.
    pub correction_range_mm: f64,
    /// The same, as an angle, deg.
    pub correction_range_deg: f64,
    /// Errors of the simulated station, encoders and actuators (`None`: as drawn).
    pub perturb: Option<Perturbation>,
    /// Holding force of each latch, N (`None`: unlimited).
    pub magnet_force_n: Option<f64>,
    /// Holding torque of each latch, N·m (`None`: unlimited).
    pub magnet_torque_nm: Option<f64>,
    /// Output folder; `None` writes nothing.
    pub out_dir: Option<PathBuf>,
    /// Replace an output folder even when it holds files this tool did not write.
    pub force: bool,
    /// Frames: renderer settings and frame rate (frames per simulated second).
    pub render: Option<(RenderSettings, f64)>,
    /// Telemetry rows per simulated second.
    pub telemetry_hz: f64,
    /// Clearance measurements per simulated second during execution.
    pub clearance_hz: f64,
    /// How PNG frames are encoded and written.
    pub write_mode: WriteMode,
    /// Also write the walk as one video (MP4 with ffmpeg, else an animated PNG).
    pub video: bool,
    /// Write the joint-angle and landing plots (SVG and PNG) into `plots/`.
    pub plots: bool,
}

impl WalkConfig {
    /// The magnet's holding force (N) and torque (N·m), when either is limited.
    pub fn magnet(&self) -> Option<(f64, f64)> {
        match (self.magnet_force_n, self.magnet_torque_nm) {
            (None, None) => None,
            (f, t) => Some((f.unwrap_or(f64::INFINITY), t.unwrap_or(f64::INFINITY))),
        }
    }

    /// The default walk on `model`: s0 → s1 → s2 with foot A starting on s0, no outputs.
    pub fn new(model: PathBuf) -> Self {
        Self {
            model,
            start: "s0".into(),
            start_foot: Foot::A,
            goal: Goal::Route(vec!["s1".into(), "s2".into()]),
            sockets: None,
            max_steps: 12,
            step: StepSettings::default(),
            safety: SafetySettings::default(),
            ik: IkOptions::default(),
            settle: 0.5,
            hold: 0.3,
            capture_position_mm: 2.0,
            capture_orientation_deg: 2.0,
            capture_retries: 2,
            look: 0.2,
            correction_range_mm: 25.0,
            correction_range_deg: 5.0,
            perturb: None,
            magnet_force_n: None,
            magnet_torque_nm: None,
            out_dir: None,
            force: false,
            render: None,
            telemetry_hz: 100.0,
            clearance_hz: 50.0,
            write_mode: WriteMode::default(),
            video: false,
            plots: true,
        }
    }
}

/// Errors of a walk.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum WalkError {
    /// Model, latch or stepping trouble.
    #[error(transparent)]
    Sim(#[from] SimError),
    /// Rendering trouble.
    #[error(transparent)]
    Render(#[from] RenderError),
    /// The route itself is wrong.
    #[error("bad route: {0}")]
    Route(String),
    /// A step could not be planned; nothing of that step has moved.
    #[error("step {index} ({from} -> {to}) cannot be planned")]
    Plan {
        /// Step number, from 1.
        index: usize,
        /// Base socket.
        from: String,
        /// Target socket.
        to: String,
        /// Why.
        source: PlanError,
    },
    /// The simulation stopped being sound during a step.
    #[error("simulation stopped at t = {time:.3} s during step {step}: {what}")]
    Diverged {
        /// Step under way (0: before the first).
        step: usize,
        /// Simulated time, s.
        time: f64,
        /// What was found.
        what: String,
    },
    /// No route reaches the goal socket.
    #[error(
        "no route from {start} to {goal} within {max_steps} steps; reachable from {start}: {reachable}"
    )]
    NoRoute {
        /// Start socket.
        start: String,
        /// Goal socket.
        goal: String,
        /// Depth bound used.
        max_steps: usize,
        /// Comma-separated sockets the arm can reach from the start.
        reachable: String,
    },
    /// The output folder holds files this tool did not write.
    #[error(
        "output folder {path} holds `{example}`, which no earlier run wrote; choose another \
         folder or pass --force to replace it"
    )]
    OutputInUse {
        /// Folder.
        path: PathBuf,
        /// One foreign entry.
        example: String,
    },
    /// The foot landed outside the capture tolerance; it stays unlatched, the base holds.
    #[error(
        "step {index}: foot {foot} landed {position_mm:.3} mm / {orientation_deg:.3} deg off \
         socket {socket}, outside the capture tolerance; the arm is still held by the base foot"
    )]
    NotCaptured {
        /// Step number, from 1.
        index: usize,
        /// Swing foot.
        foot: Foot,
        /// Target socket.
        socket: String,
        /// Position error, mm.
        position_mm: f64,
        /// Orientation error, deg.
        orientation_deg: f64,
    },
    /// The video could not be written.
    #[error(transparent)]
    Video(#[from] VideoError),
    /// A plot could not be written.
    #[error(transparent)]
    Plot(#[from] PlotError),
    /// Output files could not be written.
    #[error("cannot write output {path}: {message}")]
    Output {
        /// Path.
        path: PathBuf,
        /// Reason.
        message: String,
    },
}

/// A socket as reported.
#[derive(Debug, Clone, Serialize)]
pub struct SocketReport {
    /// Name.
    pub name: String,
    /// Latch frame origin, world, m.
    pub position: [f64; 3],
    /// Socket axis (latch z), world, unit vector.
    pub axis: [f64; 3],
}

/// One step as measured.
#[derive(Debug, Clone, Serialize)]
pub struct StepReport {
    /// Step number, from 1.
    pub index: usize,
    /// Socket the arm steps from (where the base foot is latched).
    pub from: String,
    /// Socket the swing foot goes to.
    pub to: String,
    /// Socket the swing foot left (`null` when it started free).
    pub swing_from: Option<String>,
    /// Latched foot during the step.
    pub base_foot: Foot,
    /// Moving foot.
    pub swing_foot: Foot,
    /// Simulated time from release to the end of the hold after latching, s.
    pub duration_s: f64,
    /// Distance between the swing foot's and the socket's latch origins before latching, mm.
    pub landing_position_error_mm: f64,
    /// Angle between the two latch frames before latching, deg.
    pub landing_orientation_error_deg: f64,
    /// Largest distance of the base foot's latch origin from its socket's during the step, mm.
    pub base_drift_mm: f64,
    /// How far the swing foot moved while the weld switched on and during the hold, mm.
    pub latch_jump_mm: f64,
    /// Smallest distance between the arm and the station during the step, measured in MuJoCo
    /// (latched foot excluded, feet to sockets not counted), mm.
    pub min_clearance_mm: f64,
    /// Smallest distance between non-neighbouring links of the arm during the step, mm.
    pub min_self_clearance_mm: f64,
    /// Distinct pairs of geoms that touched other than a foot on a socket (must be 0).
    pub unexpected_contacts: usize,
    /// Height of the transfer's via point chosen by the planner, m.
    pub via_height_m: f64,
    /// Whether the step ran on a plan made from the measured state (`false`: on the nominal
    /// plan made before any motion, when re-planning found no clear path and the measured
    /// state was within 1e-4 rad and 0.1 mm of the nominal one).
    pub replanned: bool,
    /// How far the socket was, as the foot saw it before the final approach, from where the
    /// plan expected it, mm (0 when the approach ran uncorrected).
    pub correction_mm: f64,
    /// The same, as an angle, deg.
    pub correction_deg: f64,
    /// Approaches made (1 + retries after a missed capture).
    pub capture_attempts: usize,
    /// Largest constraint force on any active latch during the step, N.
    pub peak_latch_force_n: f64,
    /// Largest constraint torque on any active latch during the step, N·m.
    pub peak_latch_torque_nm: f64,
    /// How much the step was slowed to stay within the magnet's capacity (1: not at all).
    pub slowdown: f64,
    /// Whether the foot was latched at the end of the step.
    pub latched: bool,
}

/// The whole walk as measured.
#[derive(Debug, Clone, Serialize)]
pub struct WalkReport {
    /// Model file.
    pub model: String,
    /// All sockets of the model.
    pub sockets: Vec<SocketReport>,
    /// Sockets visited, the start first.
    pub route: Vec<String>,
    /// Wall-clock time spent planning the route before any motion, s.
    pub planning_time_s: f64,
    /// Steps in order.
    pub steps: Vec<StepReport>,
    /// PNG files written.
    pub frames: usize,
    /// Frame rate, frames per simulated second (0 without rendering).
    pub fps: f64,
    /// Camera used (`null` without rendering).
    pub camera: Option<String>,
    /// The MP4 written (`--video` with an ffmpeg), relative to the output folder.
    pub video: Option<String>,
    /// The animated PNG written instead (`--video` without an ffmpeg).
    pub animation: Option<String>,
    /// Plot files, relative to the output folder.
    pub plots: Vec<String>,
    /// Things the user should know about this run (e.g. a fallback taken).
    pub notes: Vec<String>,
    /// Simulated time, s.
    pub sim_time_s: f64,
    /// Wall-clock time of the run, s.
    pub wall_time_s: f64,
}

fn output_error(path: &Path, e: impl std::fmt::Display) -> WalkError {
    WalkError::Output {
        path: path.to_path_buf(),
        message: e.to_string(),
    }
}

/// Position error (mm) and orientation error (deg) between two latch frames.
pub fn landing_error(foot: &Isometry3<f64>, socket: &Isometry3<f64>) -> (f64, f64) {
    let d = (foot.translation.vector - socket.translation.vector).norm() * 1000.0;
    let a = (socket.rotation.inverse() * foot.rotation)
        .angle()
        .to_degrees();
    (d, a)
}

/// Whether the measured stance and base pose are close enough to the nominal ones for the
/// nominal plan to stand: joints within 1e-4 rad, base foot within 0.1 mm and 0.01 deg.
fn close_to(
    measured: &Stance,
    nominal: &Stance,
    base: &Isometry3<f64>,
    socket: &Isometry3<f64>,
) -> bool {
    let dq = measured
        .q
        .iter()
        .zip(&nominal.q)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    let (mm, deg) = landing_error(base, socket);
    dq < 1e-4 && mm < 0.1 && deg < 0.01
}

/// How a docking went.
struct Docking {
    position_mm: f64,
    orientation_deg: f64,
    correction_mm: f64,
    correction_deg: f64,
    attempts: usize,
    captured: bool,
}

/// The final approach: the swing foot pauses at the pre-approach pose, measures the socket
/// relative to itself (what a camera on the end effector sees), corrects the approach line to
/// it when the error is within `correction_range`, approaches along the socket's axis, rests,
/// and latches when the landing is within the capture tolerance. A miss backs off along the
/// axis and tries again, up to `capture_retries` times; then the step aborts with the arm
/// still held by the base foot.
fn dock(
    runner: &mut Runner<'_>,
    planner: &Planner,
    base: Foot,
    to: usize,
    nominal: &dyn JointTrajectory,
) -> Result<Docking, WalkError> {
    let cfg = runner.cfg;
    let swing = base.other();
    let chain = planner.chain(base);
    let approach = planner.step.approach;
    let mut docking = Docking {
        position_mm: f64::NAN,
        orientation_deg: f64::NAN,
        correction_mm: 0.0,
        correction_deg: 0.0,
        attempts: 0,
        captured: false,
    };
    let limits = vec![planner.step.joint_limits; chain.dof()];
    // A straight line of the swing foot from configuration `from` (chain order) to `goal`.
    let line = |from: &[f64], goal: &Isometry3<f64>| {
        let s = &planner.step;
        CartesianLine::new(
            chain,
            &planner.solver,
            from,
            goal,
            &limits,
            s.profile,
            s.line_speed,
            s.grid,
        )
    };
    while docking.attempts <= cfg.capture_retries {
        docking.attempts += 1;
        runner.hold(cfg.look)?;
        // The socket as the foot sees it, against where it should be from here.
        let seen = runner.sim.foot_pose(swing).inverse() * runner.sim.socket_pose(to);
        let expected = Isometry3::translation(0.0, 0.0, -approach);
        let (off_mm, off_deg) = landing_error(&seen, &expected);
        let q_now = chain_order(base, &runner.sim.joint_positions());
        let in_range = off_mm <= cfg.correction_range_mm && off_deg <= cfg.correction_range_deg;
        let mut corrected = None;
        if in_range {
            let goal = chain.fk(&q_now) * seen;
            corrected = line(&q_now, &goal).ok();
            if corrected.is_none() {
                // The straight line from here cannot be followed: move in joint space to the
                // corrected pre-approach pose first, then go straight in from there.
                let pre = goal * Isometry3::translation(0.0, 0.0, approach);
                if let Ok(sol) = planner.solver.solve(chain, &pre, &q_now) {
                    if let Ok(last) = line(&sol.q, &goal) {
                        let mv = PointToPoint::new(&q_now, &sol.q, &limits, Profile::Trapezoid);
                        if let Ok(mv) = mv {
                            runner.play_trajectory(base, &mv)?;
                            corrected = Some(last);
                        }
                    }
                }
            }
        }
        if docking.attempts == 1 {
            (docking.correction_mm, docking.correction_deg) = if corrected.is_some() {
                (off_mm, off_deg)
            } else {
                (0.0, 0.0)
            };
        }
        match &corrected {
            Some(line) => runner.play_trajectory(base, line)?,
            None if docking.attempts == 1 => runner.play_trajectory(base, nominal)?,
            None => {
                // Nothing better to aim at than where the plan said.
                let goal = chain.fk(&q_now) * expected;
                if let Ok(straight) = line(&q_now, &goal) {
                    runner.play_trajectory(base, &straight)?;
                }
            }
        }
        runner.hold(cfg.settle)?;
        let (pos_mm, ang_deg) =
            landing_error(&runner.sim.foot_pose(swing), &runner.sim.socket_pose(to));
        (docking.position_mm, docking.orientation_deg) = (pos_mm, ang_deg);
        if pos_mm <= cfg.capture_position_mm && ang_deg <= cfg.capture_orientation_deg {
            docking.captured = true;
            return Ok(docking);
        }
        if docking.attempts > cfg.capture_retries {
            break;
        }
        // Missed: back off along the foot's own axis to the approach distance, and retry.
        let q_now = chain_order(base, &runner.sim.joint_positions());
        let back = chain.fk(&q_now) * Isometry3::translation(0.0, 0.0, approach);
        let back_off = line(&q_now, &back).map_err(|source| WalkError::Plan {
            index: runner.status.step,
            from: "the missed socket".into(),
            to: "the back-off pose".into(),
            source: PlanError::Trajectory {
                phase: "back-off",
                source,
            },
        })?;
        runner.play_trajectory(base, &back_off)?;
    }
    Ok(docking)
}

/// Distances beyond this are not resolved when measuring clearance, m.
const CLEARANCE_REACH: f64 = 0.05;

/// What is watched during one step.
#[derive(Debug, Default)]
struct StepWatch {
    /// Base foot and socket.
    base: Option<(Foot, usize)>,
    drift_mm: f64,
    station_m: f64,
    self_m: f64,
    contacts: BTreeSet<(usize, usize)>,
    force_n: f64,
    torque_nm: f64,
}

/// Where a running walk is, for progress displays.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Progress {
    /// Simulated time so far, s.
    pub sim_time: f64,
    /// Simulated time the planned walk takes, s.
    pub total_time: f64,
    /// Frames rendered so far.
    pub frames: usize,
    /// Step under way, from 1.
    pub step: usize,
    /// Steps planned.
    pub steps: usize,
}

/// Steps the simulation, renders frames, records telemetry.
struct Runner<'a> {
    sim: Sim,
    cfg: &'a WalkConfig,
    renderer: Option<Renderer>,
    writer: Option<FrameWriter>,
    video: Option<FfmpegPipe>,
    frame_period: f64,
    next_frame: f64,
    frames: usize,
    samples: Vec<Sample>,
    progress: &'a mut dyn FnMut(&Progress),
    status: Progress,
    next_report: f64,
    telemetry: Option<BufWriter<fs::File>>,
    telemetry_path: PathBuf,
    next_row: f64,
    next_clearance: f64,
    watch: StepWatch,
}

impl Runner<'_> {
    fn frame(&mut self) -> Result<(), WalkError> {
        let (Some(r), Some(writer)) = (self.renderer.as_mut(), self.writer.as_mut()) else {
            return Ok(());
        };
        let rgb = r.render_rgb(&mut self.sim)?;
        writer.submit(rgb)?;
        if let Some(video) = self.video.as_mut() {
            video.push(rgb)?;
        }
        self.frames += 1;
        Ok(())
    }

    fn row(&mut self) -> Result<(), WalkError> {
        let Some(w) = self.telemetry.as_mut() else {
            return Ok(());
        };
        let q = self.sim.joint_positions();
        let c = self.sim.command();
        if self.cfg.plots {
            self.samples.push(Sample {
                t: self.sim.time(),
                q,
                cmd: c,
            });
        }
        let latched = match (self.sim.latched(Foot::A), self.sim.latched(Foot::B)) {
            (Some(_), Some(_)) => "a+b",
            (Some(_), None) => "a",
            (None, Some(_)) => "b",
            (None, None) => "none",
        };
        let pa = self.sim.foot_pose(Foot::A).translation.vector;
        let pb = self.sim.foot_pose(Foot::B).translation.vector;
        let mut line = format!("{:.4}", self.sim.time());
        for v in q.iter().chain(&c) {
            line.push_str(&format!(",{v:.6}"));
        }
        line.push_str(&format!(",{latched}"));
        for v in pa.iter().chain(pb.iter()) {
            line.push_str(&format!(",{v:.6}"));
        }
        writeln!(w, "{line}").map_err(|e| output_error(&self.telemetry_path, e))
    }

    fn measure(&mut self) {
        let Some((foot, socket)) = self.watch.base else {
            return;
        };
        let (d, _) = landing_error(&self.sim.foot_pose(foot), &self.sim.socket_pose(socket));
        self.watch.drift_mm = self.watch.drift_mm.max(d);
        for pair in self.sim.unexpected_contact_pairs() {
            self.watch.contacts.insert(pair);
        }
        for (_, force, torque) in self.sim.latch_loads() {
            self.watch.force_n = self.watch.force_n.max(force);
            self.watch.torque_nm = self.watch.torque_nm.max(torque);
        }
        if self.sim.time() + 1e-9 >= self.next_clearance {
            self.next_clearance += 1.0 / self.cfg.clearance_hz;
            let c = self.sim.clearance_now(foot, CLEARANCE_REACH);
            self.watch.station_m = self.watch.station_m.min(c.station);
            self.watch.self_m = self.watch.self_m.min(c.self_links);
            if c.self_links < 0.0 {
                self.watch.contacts.insert(c.self_pair);
            }
        }
    }

    /// One physics step with set-point `q_model` (model order).
    fn advance(&mut self, q_model: &[f64]) -> Result<(), WalkError> {
        self.sim.set_command(q_model);
        let step = self.status.step;
        self.sim.step().map_err(|e| match e {
            SimError::Diverged { time, what } => WalkError::Diverged { step, time, what },
            other => WalkError::Sim(other),
        })?;
        self.measure();
        let t = self.sim.time() + 1e-9;
        if self.renderer.is_some() {
            while t >= self.next_frame {
                self.frame()?;
                self.next_frame += self.frame_period;
            }
        }
        while t >= self.next_row {
            self.row()?;
            self.next_row += 1.0 / self.cfg.telemetry_hz;
        }
        if t >= self.next_report {
            self.next_report += 0.05;
            self.status.sim_time = self.sim.time();
            self.status.frames = self.frames;
            (self.progress)(&self.status);
        }
        Ok(())
    }

    /// Holds the current command for `seconds`.
    fn hold(&mut self, seconds: f64) -> Result<(), WalkError> {
        let q = self.sim.command();
        let n = (seconds / self.sim.timestep()).round() as usize;
        for _ in 0..n {
            self.advance(&q)?;
        }
        Ok(())
    }

    /// Plays a joint trajectory (chain order for `base`).
    fn play_trajectory(&mut self, base: Foot, traj: &dyn JointTrajectory) -> Result<(), WalkError> {
        let dt = self.sim.timestep();
        let n = (traj.duration() / dt).ceil() as usize;
        for k in 1..=n {
            let q = traj.position(k as f64 * dt);
            self.advance(&chain_order(base, &q))?;
        }
        Ok(())
    }
}

/// Entries an earlier run of this tool leaves in its output folder.
fn is_our_output(path: &Path) -> bool {
    let name = path
        .file_name()
        .and_then(|n| n.to_str())
        .unwrap_or_default();
    match name {
        "report.json" | "report.json.tmp" | "telemetry.csv" | "walk.mp4" | "walk.apng"
        | "runs.jsonl" | "runs.jsonl.tmp" | "summary.json" | "summary.json.tmp" => path.is_file(),
        "plots" => {
            path.is_dir()
                && fs::read_dir(path).is_ok_and(|entries| {
                    entries.flatten().all(|e| {
                        let n = e.file_name().to_string_lossy().into_owned();
                        (n.ends_with(".svg") || n.ends_with(".png")) && e.path().is_file()
                    })
                })
        }
        "frames" => {
            path.is_dir()
                && fs::read_dir(path).is_ok_and(|entries| {
                    entries.flatten().all(|e| {
                        let n = e.file_name().to_string_lossy().into_owned();
                        n.starts_with("frame_") && n.ends_with(".png") && e.path().is_file()
                    })
                })
        }
        _ => false,
    }
}

/// Makes `dir` ready for a run: creates it, or clears an earlier run's outputs from it. A folder
/// holding anything else is refused unless `force`, which replaces it whole.
fn prepare_output(dir: &Path, render: bool, force: bool) -> Result<Option<PathBuf>, WalkError> {
    if dir.exists() {
        if !dir.is_dir() {
            return Err(output_error(dir, "exists and is not a folder"));
        }
        let entries: Vec<PathBuf> = fs::read_dir(dir)
            .map_err(|e| output_error(dir, e))?
            .map(|e| e.map(|e| e.path()))
            .collect::<Result<_, _>>()
            .map_err(|e| output_error(dir, e))?;
        let foreign = entries.iter().find(|p| !is_our_output(p));
        match (foreign, force) {
            (Some(p), false) => {
                let example = p
                    .file_name()
                    .unwrap_or_default()
                    .to_string_lossy()
                    .into_owned();
                return Err(WalkError::OutputInUse {
                    path: dir.to_path_buf(),
                    example,
                });
            }
            (Some(_), true) => fs::remove_dir_all(dir).map_err(|e| output_error(dir, e))?,
            (None, _) => {
                for p in &entries {
                    let removed = if p.is_dir() {
                        fs::remove_dir_all(p)
                    } else {
                        fs::remove_file(p)
                    };
                    removed.map_err(|e| output_error(p, e))?;
                }
            }
        }
    }
    fs::create_dir_all(dir).map_err(|e| output_error(dir, e))?;
    if !render {
        return Ok(None);
    }
    let frames = dir.join("frames");
    fs::create_dir_all(&frames).map_err(|e| output_error(&frames, e))?;
    Ok(Some(frames))
}

/// Makes an output folder ready (see [`WalkConfig::force`]): creates it, or clears an earlier
/// run's outputs from it; refuses one that holds anything else unless `force`.
pub fn prepare_output_dir(dir: &Path, force: bool) -> Result<(), WalkError> {
    prepare_output(dir, false, force).map(|_| ())
}

/// Writes `text` to `path` through a temporary file and a rename, so a crash never leaves a
/// truncated file.
fn write_atomically(path: &Path, text: &str) -> Result<(), WalkError> {
    let tmp = path.with_extension("json.tmp");
    fs::write(&tmp, text).map_err(|e| output_error(&tmp, e))?;
    fs::rename(&tmp, path).map_err(|e| output_error(path, e))
}

fn check_settings(cfg: &WalkConfig) -> Result<(), WalkError> {
    let positive = |v: f64| v.is_finite() && v > 0.0;
    if !positive(cfg.telemetry_hz) || !positive(cfg.clearance_hz) {
        return Err(WalkError::Route(
            "telemetry and clearance rates must be positive".into(),
        ));
    }
    if let Some((_, fps)) = &cfg.render {
        if !positive(*fps) {
            return Err(WalkError::Route(format!(
                "frame rate must be positive, got {fps}"
            )));
        }
    }
    Ok(())
}

/// The planned route: targets with their checked steps.
type PlannedRoute = Vec<(usize, std::rc::Rc<crate::tour::CheckedStep>)>;

/// Plans the whole walk on nominal socket poses before anything moves.
fn plan_walk(
    sim: &mut Sim,
    cfg: &WalkConfig,
    planner: &Planner,
    start: &Stance,
) -> Result<PlannedRoute, WalkError> {
    let name = |sim: &Sim, s: usize| sim.sockets()[s].name.clone();
    match &cfg.goal {
        Goal::Route(names) => {
            if names.is_empty() {
                return Err(WalkError::Route(
                    "the route names no socket to step to".into(),
                ));
            }
            let targets: Vec<usize> = names
                .iter()
                .map(|n| sim.socket_index(n))
                .collect::<Result<_, _>>()?;
            let mut stance = start.clone();
            let mut out = Vec::new();
            for (k, &t) in targets.iter().enumerate() {
                if t == stance.base_socket {
                    return Err(WalkError::Route(format!(
                        "step {} goes from {} to itself",
                        k + 1,
                        name(sim, t)
                    )));
                }
                let base_pose = sim.nominal_socket_pose(stance.base_socket);
                let step = planner
                    .plan_step(sim, &stance, &base_pose, t)
                    .map_err(|source| WalkError::Plan {
                        index: k + 1,
                        from: name(sim, stance.base_socket),
                        to: name(sim, t),
                        source,
                    })?;
                stance = step.next.clone();
                out.push((t, std::rc::Rc::new(step)));
            }
            Ok(out)
        }
        Goal::Socket(goal_name) => {
            let goal = sim.socket_index(goal_name)?;
            if goal == start.base_socket {
                return Err(WalkError::Route(format!(
                    "the arm already stands on {goal_name}"
                )));
            }
            let allowed: Vec<usize> = match &cfg.sockets {
                Some(names) => names
                    .iter()
                    .map(|n| sim.socket_index(n))
                    .collect::<Result<_, _>>()?,
                None => (0..sim.sockets().len()).collect(),
            };
            if !allowed.contains(&goal) {
                return Err(WalkError::Route(format!(
                    "goal {goal_name} is not among the scenario's sockets"
                )));
            }
            planner
                .plan_route(sim, start, goal, &allowed, cfg.max_steps)
                .map_err(|e| WalkError::NoRoute {
                    start: name(sim, start.base_socket),
                    goal: goal_name.clone(),
                    max_steps: cfg.max_steps,
                    reachable: e
                        .reachable
                        .iter()
                        .map(|&s| name(sim, s))
                        .collect::<Vec<_>>()
                        .join(", "),
                })
        }
    }
}

/// Runs a walk and writes its outputs (when `cfg.out_dir` is set).
pub fn run_walk(cfg: &WalkConfig) -> Result<WalkReport, WalkError> {
    run_walk_with(cfg, &mut |_| {})
}

/// [`run_walk`], calling `progress` every 50 ms of simulated time.
pub fn run_walk_with(
    cfg: &WalkConfig,
    progress: &mut dyn FnMut(&Progress),
) -> Result<WalkReport, WalkError> {
    let wall = Instant::now();
    check_settings(cfg)?;
    let mut sim = Sim::load(&cfg.model)?;
    if let Some(p) = &cfg.perturb {
        sim.perturb(p);
    }
    let start_socket = sim.socket_index(&cfg.start)?;
    sim.reset_home(cfg.start_foot, start_socket)?;
    let planner = Planner::new(
        cfg.step.clone(),
        cfg.safety.clone(),
        IkSolver::new(cfg.ik.clone()),
    );
    let start = Stance {
        base: cfg.start_foot,
        base_socket: start_socket,
        swing_socket: None,
        q: sim.joint_positions(),
    };

    // Every step is planned, on nominal poses, before anything moves.
    let t_plan = Instant::now();
    let mut planned = plan_walk(&mut sim, cfg, &planner, &start)?;
    // With a magnet capacity, every step is checked against it (and slowed) before motion.
    let mut slowdowns = vec![1.0; planned.len()];
    if let Some(magnet) = cfg.magnet() {
        let mut stance = start.clone();
        for (k, (to, step)) in planned.iter_mut().enumerate() {
            let base_pose = sim.nominal_socket_pose(stance.base_socket);
            let (fitted, slowdown) = planner
                .plan_step_within(&mut sim, &stance, &base_pose, *to, Some(step), Some(magnet))
                .map_err(|source| WalkError::Plan {
                    index: k + 1,
                    from: sim.sockets()[stance.base_socket].name.clone(),
                    to: sim.sockets()[*to].name.clone(),
                    source,
                })?;
            stance = fitted.next.clone();
            *step = std::rc::Rc::new(fitted);
            slowdowns[k] = slowdown;
        }
    }
    let planning_time_s = t_plan.elapsed().as_secs_f64();

    // Renderer (this checks the camera and size), then outputs: only once the route is known
    // to be feasible, so bad input leaves no files behind.
    let (renderer, frame_period) = match (&cfg.render, &cfg.out_dir) {
        (Some((settings, fps)), Some(_)) => (Some(Renderer::new(&mut sim, settings)?), 1.0 / fps),
        _ => (None, 1.0),
    };
    let (frames_dir, telemetry, telemetry_path) = match &cfg.out_dir {
        Some(dir) => {
            let frames = prepare_output(dir, renderer.is_some(), cfg.force)?;
            let path = dir.join("telemetry.csv");
            let file = fs::File::create(&path).map_err(|e| output_error(&path, e))?;
            let mut w = BufWriter::new(file);
            let mut header = String::from("time_s");
            for kind in ["q", "q_cmd"] {
                for j in crate::kinematics::JOINT_NAMES {
                    header.push_str(&format!(",{kind}_{j}"));
                }
            }
            header.push_str(",latched,foot_a_x,foot_a_y,foot_a_z,foot_b_x,foot_b_y,foot_b_z");
            writeln!(w, "{header}").map_err(|e| output_error(&path, e))?;
            (frames, Some(w), path)
        }
        None => (None, None, PathBuf::new()),
    };

    let total_time: f64 = planned
        .iter()
        .map(|(_, s)| s.plan.duration() + cfg.settle + cfg.hold)
        .sum();
    let writer = match (&renderer, &frames_dir) {
        (Some(r), Some(dir)) => {
            let (w, h) = r.size();
            let compression = cfg
                .render
                .as_ref()
                .map_or(png::Compression::Fast, |(s, _)| s.compression);
            Some(FrameWriter::new(dir, w, h, compression, cfg.write_mode))
        }
        _ => None,
    };
    let mut notes = Vec::new();
    let (video, video_name) = match (&renderer, &cfg.out_dir, cfg.video) {
        (Some(r), Some(dir), true) => match find_ffmpeg() {
            Some(ffmpeg) => {
                let (w, h) = r.size();
                let name = "walk.mp4";
                (
                    Some(FfmpegPipe::start(
                        &ffmpeg,
                        &dir.join(name),
                        w,
                        h,
                        1.0 / frame_period,
                    )?),
                    Some(name),
                )
            }
            None => {
                notes.push(
                    "no ffmpeg found (on PATH or in $FFMPEG): wrote walk.apng, an animated PNG, \
                     instead of walk.mp4"
                        .to_string(),
                );
                (None, None)
            }
        },
        (None, _, true) => {
            notes.push("--video needs rendering: no video written".to_string());
            (None, None)
        }
        _ => (None, None),
    };

    let mut runner = Runner {
        sim,
        cfg,
        renderer,
        writer,
        video,
        frame_period,
        next_frame: 0.0,
        frames: 0,
        samples: Vec::new(),
        progress,
        status: Progress {
            sim_time: 0.0,
            total_time,
            frames: 0,
            step: 0,
            steps: planned.len(),
        },
        next_report: 0.0,
        telemetry,
        telemetry_path,
        next_row: 0.0,
        next_clearance: 0.0,
        watch: StepWatch::default(),
    };
    runner.frame()?;
    runner.next_frame = frame_period;
    runner.row()?;
    runner.next_row = 1.0 / cfg.telemetry_hz;

    let names: Vec<String> = runner
        .sim
        .sockets()
        .iter()
        .map(|s| s.name.clone())
        .collect();
    let mut route = vec![names[start_socket].clone()];
    let mut steps = Vec::new();
    let mut nominal_stance = start.clone();
    // Where the arm believes its base foot is: the start socket as drawn, then, after each
    // step, the landed foot as its joints place it (the latch holds it where it landed).
    let mut believed_base = runner.sim.nominal_socket_pose(start_socket);
    let mut stance = start;
    let mut failure = None;
    let mut spans = Vec::new();
    for (k, (to, nominal)) in planned.iter().enumerate() {
        let (index, to) = (k + 1, *to);
        runner.status.step = index;
        let (base, swing, from) = (stance.base, stance.base.other(), stance.base_socket);
        // The swing foot is free to go only while the base foot holds.
        if runner.sim.latched(base) != Some(from) {
            return Err(WalkError::Route(format!(
                "step {index}: foot {base} is not latched on {}",
                names[from]
            )));
        }
        // Re-plan from the measured joint angles; the base foot is where its socket is drawn
        // (all the arm knows of it). The nominal plan was checked before any motion; the state
        // differs from it by micrometres, so when re-planning finds nothing better it is used.
        stance.q = runner.sim.joint_positions();
        let base_pose = believed_base;
        let nominal_base = runner.sim.nominal_socket_pose(from);
        let replanned = match planner.plan_step_within(
            &mut runner.sim,
            &stance,
            &base_pose,
            to,
            Some(nominal),
            cfg.magnet(),
        ) {
            Ok((step, slowdown)) => {
                slowdowns[k] = slowdown;
                Some(step)
            }
            Err(_) if close_to(&stance, &nominal_stance, &base_pose, &nominal_base) => None,
            Err(source) => {
                let (from, to) = (names[from].clone(), names[to].clone());
                return Err(WalkError::Plan {
                    index,
                    from,
                    to,
                    source,
                });
            }
        };
        let step: &CheckedStep = replanned.as_ref().unwrap_or(nominal);

        let t0 = runner.sim.time();
        runner.watch = StepWatch {
            base: Some((base, from)),
            station_m: CLEARANCE_REACH,
            self_m: CLEARANCE_REACH,
            ..StepWatch::default()
        };
        runner.next_clearance = t0;
        runner.sim.release(swing)?;
        let (approach, before_approach) = step
            .plan
            .phases
            .split_last()
            .expect("a step ends with its approach");
        for phase in before_approach {
            runner.play_trajectory(base, phase.trajectory.as_ref())?;
        }
        let docking = dock(
            &mut runner,
            &planner,
            base,
            to,
            approach.trajectory.as_ref(),
        )?;
        let (pos_mm, ang_deg, captured) = (
            docking.position_mm,
            docking.orientation_deg,
            docking.captured,
        );
        let mut jump_mm = 0.0;
        if captured {
            let before = runner.sim.foot_pose(swing).translation.vector;
            runner.sim.latch(swing, to);
            runner.hold(cfg.hold)?;
            jump_mm = (runner.sim.foot_pose(swing).translation.vector - before).norm() * 1000.0;
        }
        let watch = std::mem::take(&mut runner.watch);
        spans.push(StepSpan {
            index,
            label: format!("{} -> {} (foot {swing})", names[from], names[to]),
            t0,
            t1: runner.sim.time(),
            landing_mm: pos_mm,
            landing_deg: ang_deg,
        });
        steps.push(StepReport {
            index,
            from: names[from].clone(),
            to: names[to].clone(),
            swing_from: stance.swing_socket.map(|s| names[s].clone()),
            base_foot: base,
            swing_foot: swing,
            duration_s: runner.sim.time() - t0,
            landing_position_error_mm: pos_mm,
            landing_orientation_error_deg: ang_deg,
            base_drift_mm: watch.drift_mm,
            latch_jump_mm: jump_mm,
            min_clearance_mm: 1000.0 * watch.station_m,
            min_self_clearance_mm: 1000.0 * watch.self_m,
            unexpected_contacts: watch.contacts.len(),
            via_height_m: step.via_height,
            replanned: replanned.is_some(),
            correction_mm: docking.correction_mm,
            correction_deg: docking.correction_deg,
            capture_attempts: docking.attempts,
            peak_latch_force_n: watch.force_n,
            peak_latch_torque_nm: watch.torque_nm,
            slowdown: slowdowns[k],
            latched: captured,
        });
        if !captured {
            failure = Some(WalkError::NotCaptured {
                index,
                foot: swing,
                socket: names[to].clone(),
                position_mm: pos_mm,
                orientation_deg: ang_deg,
            });
            break;
        }
        route.push(names[to].clone());
        let q_latched = chain_order(base, &runner.sim.joint_positions());
        believed_base *= planner.chain(base).fk(&q_latched);
        stance = step.next.clone();
        nominal_stance = nominal.next.clone();
    }

    if let Some(w) = runner.telemetry.as_mut() {
        w.flush()
            .map_err(|e| output_error(&runner.telemetry_path, e))?;
    }
    // Every frame on disk before anything reads them.
    if let Some(mut writer) = runner.writer.take() {
        writer.finish()?;
    }
    let mut video_path = None;
    let mut animation = None;
    if let Some(pipe) = runner.video.take() {
        pipe.finish()?;
        video_path = video_name.map(str::to_string);
    }
    let mut plots = Vec::new();
    if let Some(dir) = &cfg.out_dir {
        if cfg.video && video_path.is_none() && runner.frames > 0 {
            if let Some(frames_dir) = &frames_dir {
                let fps = 1.0 / frame_period;
                write_apng(frames_dir, runner.frames, fps, 10.0, &dir.join("walk.apng"))?;
                animation = Some("walk.apng".to_string());
            }
        }
        if cfg.plots && !spans.is_empty() {
            for path in write_plots(&dir.join("plots"), &runner.samples, &spans)? {
                let rel = path.strip_prefix(dir).unwrap_or(&path);
                plots.push(rel.display().to_string());
            }
        }
    }
    let sockets = (0..names.len())
        .map(|s| SocketReport {
            name: names[s].clone(),
            position: runner.sim.nominal_socket_pose(s).translation.vector.into(),
            axis: (runner.sim.nominal_socket_pose(s).rotation * nalgebra::Vector3::z()).into(),
        })
        .collect();
    let report = WalkReport {
        model: cfg.model.display().to_string(),
        sockets,
        route,
        planning_time_s,
        steps,
        frames: runner.frames,
        fps: if runner.renderer.is_some() {
            1.0 / frame_period
        } else {
            0.0
        },
        camera: cfg
            .render
            .as_ref()
            .filter(|_| runner.renderer.is_some())
            .map(|(s, _)| s.camera.clone()),
        video: video_path,
        animation,
        plots,
        notes,
        sim_time_s: runner.sim.time(),
        wall_time_s: wall.elapsed().as_secs_f64(),
    };
    if let Some(dir) = &cfg.out_dir {
        let path = dir.join("report.json");
        let text = serde_json::to_string_pretty(&report).map_err(|e| output_error(&path, e))?;
        write_atomically(&path, &(text + "\n"))?;
    }
    match failure {
        Some(e) => Err(e),
        None => Ok(report),
    }
}

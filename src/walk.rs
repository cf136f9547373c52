//! A whole walk: validates the route, plans every step nominally before any motion, then runs
//! each step in MuJoCo (re-planned from the measured base pose), measures the landing, latches,
//! swaps roles, and writes frames, `telemetry.csv` and `report.json`.
//!
//! Architecture invariant: a foot is released only while the other foot is latched (checked
//! again by [`Sim::release`]); an unlatched landing stops the walk with the arm still held.

use std::fs;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};
use std::time::Instant;

use nalgebra::Isometry3;
use serde::Serialize;

use crate::kinematics::{stationarm_chain, Chain, IkOptions, IkSolver};
use crate::plan::{plan_step, PlanError, StepPlan, StepRequest, StepSettings};
use crate::render::{RenderError, RenderSettings, Renderer};
use crate::sim::{Foot, Sim, SimError};

/// Everything a walk needs.
#[derive(Debug, Clone)]
pub struct WalkConfig {
    /// MJCF model file.
    pub model: PathBuf,
    /// Sockets in order: the first is where `start_foot` is latched, then one step per socket.
    pub route: Vec<String>,
    /// The foot latched on the first socket at the start.
    pub start_foot: Foot,
    /// Step geometry and timing.
    pub step: StepSettings,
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
    /// Output folder; `None` writes nothing.
    pub out_dir: Option<PathBuf>,
    /// Frames: renderer settings and frame rate (frames per simulated second).
    pub render: Option<(RenderSettings, f64)>,
    /// Telemetry rows per simulated second.
    pub telemetry_hz: f64,
}

impl WalkConfig {
    /// The default walk on `model`: s0 → s1 → s2 with foot A starting on s0, no outputs.
    pub fn new(model: PathBuf) -> Self {
        Self {
            model,
            route: vec!["s0".into(), "s1".into(), "s2".into()],
            start_foot: Foot::A,
            step: StepSettings::default(),
            ik: IkOptions::default(),
            settle: 0.5,
            hold: 0.3,
            capture_position_mm: 2.0,
            capture_orientation_deg: 2.0,
            out_dir: None,
            render: None,
            telemetry_hz: 100.0,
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
    /// Physics steps with any arm–station contact (foot–socket pairs excluded).
    pub contact_steps: usize,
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
    /// Steps in order.
    pub steps: Vec<StepReport>,
    /// PNG files written.
    pub frames: usize,
    /// Frame rate, frames per simulated second (0 without rendering).
    pub fps: f64,
    /// Camera used (`null` without rendering).
    pub camera: Option<String>,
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

/// Joint vector in chain order for `base` from model order (foot A to B), and back.
fn chain_order(base: Foot, q: &[f64]) -> Vec<f64> {
    let mut v = q.to_vec();
    if base == Foot::B {
        v.reverse();
    }
    v
}

/// Position error (mm) and orientation error (deg) between two latch frames.
pub fn landing_error(foot: &Isometry3<f64>, socket: &Isometry3<f64>) -> (f64, f64) {
    let d = (foot.translation.vector - socket.translation.vector).norm() * 1000.0;
    let a = (socket.rotation.inverse() * foot.rotation)
        .angle()
        .to_degrees();
    (d, a)
}

/// Steps the simulation, renders frames, records telemetry.
struct Runner<'a> {
    sim: Sim,
    cfg: &'a WalkConfig,
    renderer: Option<Renderer>,
    frames_dir: Option<PathBuf>,
    frame_period: f64,
    next_frame: f64,
    frames: usize,
    telemetry: Option<BufWriter<fs::File>>,
    telemetry_path: PathBuf,
    next_row: f64,
    /// Base foot and socket of the step in progress, for drift.
    base: Option<(Foot, usize)>,
    drift_mm: f64,
    contact_steps: usize,
}

impl Runner<'_> {
    fn frame(&mut self) -> Result<(), WalkError> {
        let (Some(r), Some(dir)) = (self.renderer.as_mut(), self.frames_dir.as_ref()) else {
            return Ok(());
        };
        let path = dir.join(format!("frame_{:06}.png", self.frames));
        r.render_png(&mut self.sim, &path)?;
        self.frames += 1;
        Ok(())
    }

    fn row(&mut self) -> Result<(), WalkError> {
        let Some(w) = self.telemetry.as_mut() else {
            return Ok(());
        };
        let q = self.sim.joint_positions();
        let c = self.sim.command();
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

    /// One physics step with set-point `q_model` (model order).
    fn advance(&mut self, q_model: &[f64]) -> Result<(), WalkError> {
        self.sim.set_command(q_model);
        self.sim.step()?;
        if let Some((foot, socket)) = self.base {
            let (d, _) = landing_error(&self.sim.foot_pose(foot), &self.sim.socket_pose(socket));
            self.drift_mm = self.drift_mm.max(d);
        }
        if self.sim.arm_station_contacts() > 0 {
            self.contact_steps += 1;
        }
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

    /// Plays a step plan (chain order for `base`).
    fn play(&mut self, base: Foot, plan: &StepPlan) -> Result<(), WalkError> {
        let dt = self.sim.timestep();
        for phase in &plan.phases {
            let traj = &phase.trajectory;
            let n = (traj.duration() / dt).ceil() as usize;
            for k in 1..=n {
                let q = traj.position(k as f64 * dt);
                self.advance(&chain_order(base, &q))?;
            }
        }
        Ok(())
    }
}

fn prepare_output(dir: &Path, render: bool) -> Result<Option<PathBuf>, WalkError> {
    fs::create_dir_all(dir).map_err(|e| output_error(dir, e))?;
    if !render {
        return Ok(None);
    }
    let frames = dir.join("frames");
    fs::create_dir_all(&frames).map_err(|e| output_error(&frames, e))?;
    // Frames of an earlier, longer run would otherwise linger after ours.
    for entry in fs::read_dir(&frames).map_err(|e| output_error(&frames, e))? {
        let path = entry.map_err(|e| output_error(&frames, e))?.path();
        let name = path
            .file_name()
            .and_then(|n| n.to_str())
            .unwrap_or_default();
        if name.starts_with("frame_") && name.ends_with(".png") {
            fs::remove_file(&path).map_err(|e| output_error(&path, e))?;
        }
    }
    Ok(Some(frames))
}

fn validate_route(sim: &Sim, cfg: &WalkConfig) -> Result<Vec<usize>, WalkError> {
    if cfg.route.len() < 2 {
        return Err(WalkError::Route(
            "a route needs a start socket and at least one more".into(),
        ));
    }
    let route: Vec<usize> = cfg
        .route
        .iter()
        .map(|name| sim.socket_index(name))
        .collect::<Result<_, _>>()?;
    for k in 1..route.len() {
        if route[k] == route[k - 1] {
            return Err(WalkError::Route(format!(
                "step {k} goes from {0} to {0}",
                cfg.route[k]
            )));
        }
    }
    let positive = |v: f64| v.is_finite() && v > 0.0;
    if !positive(cfg.telemetry_hz) {
        return Err(WalkError::Route("telemetry rate must be positive".into()));
    }
    if let Some((_, fps)) = &cfg.render {
        if !positive(*fps) {
            return Err(WalkError::Route(format!(
                "frame rate must be positive, got {fps}"
            )));
        }
    }
    Ok(route)
}

/// Runs a walk and writes its outputs (when `cfg.out_dir` is set).
pub fn run_walk(cfg: &WalkConfig) -> Result<WalkReport, WalkError> {
    let wall = Instant::now();
    let mut sim = Sim::load(&cfg.model)?;
    let route = validate_route(&sim, cfg)?;
    sim.reset_home(cfg.start_foot, route[0])?;

    let chain_a = stationarm_chain();
    let chain_b = chain_a.reversed();
    let chain_for = |base: Foot| -> &Chain {
        match base {
            Foot::A => &chain_a,
            Foot::B => &chain_b,
        }
    };
    let solver = IkSolver::new(cfg.ik.clone());

    // Dry run on nominal poses: every step must plan before anything moves.
    {
        let mut base = cfg.start_foot;
        let mut q_model = sim.joint_positions().to_vec();
        let mut swing_docked = false;
        for k in 1..route.len() {
            let req = StepRequest {
                chain: chain_for(base),
                base: sim.socket_pose(route[k - 1]),
                q_start: chain_order(base, &q_model),
                swing_docked,
                target: sim.socket_pose(route[k]),
            };
            let plan = plan_step(&req, &cfg.step, &solver).map_err(|source| WalkError::Plan {
                index: k,
                from: cfg.route[k - 1].clone(),
                to: cfg.route[k].clone(),
                source,
            })?;
            q_model = chain_order(base, &plan.q_goal);
            base = base.other();
            swing_docked = true;
        }
    }

    // Renderer (this checks the camera and size), then outputs: only once the route is known
    // to be feasible, so bad input leaves no files behind.
    let (renderer, frame_period) = match (&cfg.render, &cfg.out_dir) {
        (Some((settings, fps)), Some(_)) => (Some(Renderer::new(&sim, settings)?), 1.0 / fps),
        _ => (None, 1.0),
    };
    let (frames_dir, telemetry, telemetry_path) = match &cfg.out_dir {
        Some(dir) => {
            let frames = prepare_output(dir, cfg.render.is_some())?;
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

    let mut runner = Runner {
        sim,
        cfg,
        renderer,
        frames_dir,
        frame_period,
        next_frame: 0.0,
        frames: 0,
        telemetry,
        telemetry_path,
        next_row: 0.0,
        base: None,
        drift_mm: 0.0,
        contact_steps: 0,
    };
    runner.frame()?;
    runner.next_frame = frame_period;
    runner.row()?;
    runner.next_row = 1.0 / cfg.telemetry_hz;

    let mut steps = Vec::new();
    let mut base = cfg.start_foot;
    let mut failure = None;
    for k in 1..route.len() {
        let swing = base.other();
        let (from, to) = (route[k - 1], route[k]);
        let swing_from = runner.sim.latched(swing);
        // The swing foot is free to go only while the base foot holds.
        if runner.sim.latched(base) != Some(from) {
            return Err(WalkError::Route(format!(
                "step {k}: foot {base} is not latched on {}",
                cfg.route[k - 1]
            )));
        }
        let req = StepRequest {
            chain: chain_for(base),
            base: runner.sim.foot_pose(base),
            q_start: chain_order(base, &runner.sim.joint_positions()),
            swing_docked: swing_from.is_some(),
            target: runner.sim.socket_pose(to),
        };
        let plan = plan_step(&req, &cfg.step, &solver).map_err(|source| WalkError::Plan {
            index: k,
            from: cfg.route[k - 1].clone(),
            to: cfg.route[k].clone(),
            source,
        })?;

        let t0 = runner.sim.time();
        runner.base = Some((base, from));
        runner.drift_mm = 0.0;
        runner.contact_steps = 0;
        runner.sim.release(swing)?;
        runner.play(base, &plan)?;
        runner.hold(cfg.settle)?;
        let (pos_mm, ang_deg) =
            landing_error(&runner.sim.foot_pose(swing), &runner.sim.socket_pose(to));
        let captured = pos_mm <= cfg.capture_position_mm && ang_deg <= cfg.capture_orientation_deg;
        let mut jump_mm = 0.0;
        if captured {
            let before = runner.sim.foot_pose(swing).translation.vector;
            runner.sim.latch(swing, to);
            runner.hold(cfg.hold)?;
            jump_mm = (runner.sim.foot_pose(swing).translation.vector - before).norm() * 1000.0;
        }
        steps.push(StepReport {
            index: k,
            from: cfg.route[k - 1].clone(),
            to: cfg.route[k].clone(),
            swing_from: swing_from.map(|s| runner.sim.sockets()[s].name.clone()),
            base_foot: base,
            swing_foot: swing,
            duration_s: runner.sim.time() - t0,
            landing_position_error_mm: pos_mm,
            landing_orientation_error_deg: ang_deg,
            base_drift_mm: runner.drift_mm,
            latch_jump_mm: jump_mm,
            contact_steps: runner.contact_steps,
            latched: captured,
        });
        runner.base = None;
        if !captured {
            failure = Some(WalkError::NotCaptured {
                index: k,
                foot: swing,
                socket: cfg.route[k].clone(),
                position_mm: pos_mm,
                orientation_deg: ang_deg,
            });
            break;
        }
        base = swing;
    }

    if let Some(w) = runner.telemetry.as_mut() {
        w.flush()
            .map_err(|e| output_error(&runner.telemetry_path, e))?;
    }
    let sockets = (0..runner.sim.sockets().len())
        .map(|s| {
            let pose = runner.sim.socket_pose(s);
            let axis = runner.sim.socket_axis(s);
            SocketReport {
                name: runner.sim.sockets()[s].name.clone(),
                position: pose.translation.vector.into(),
                axis: axis.into(),
            }
        })
        .collect();
    let report = WalkReport {
        model: cfg.model.display().to_string(),
        sockets,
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
        sim_time_s: runner.sim.time(),
        wall_time_s: wall.elapsed().as_secs_f64(),
    };
    if let Some(dir) = &cfg.out_dir {
        let path = dir.join("report.json");
        let text = serde_json::to_string_pretty(&report).map_err(|e| output_error(&path, e))?;
        fs::write(&path, text + "\n").map_err(|e| output_error(&path, e))?;
    }
    match failure {
        Some(e) => Err(e),
        None => Ok(report),
    }
}

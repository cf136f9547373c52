//! One walk described in full, in SI units (metres, radians, seconds), with the one set of
//! built-in defaults: [`WalkConfig::new`] is the default walk, and `scenarios/default.toml`
//! spells out the same values (a test compares every key). Millimetres and degrees appear only
//! at the edges — scenario files, the command line, the report — with the unit in the name.

use std::path::PathBuf;

use stationarm_kinematics::trajectory::Profile;
use stationarm_kinematics::IkOptions;

use crate::media::{PngCompression, Quality};
use crate::model::{ArmSpec, Foot};
use crate::sim::Perturbation;

/// Where a walk goes.
#[derive(Debug, Clone, PartialEq)]
pub enum Goal {
    /// The shortest route to this socket, planned over the socket network.
    Socket(String),
    /// These sockets in this order, one step each.
    Route(Vec<String>),
}

/// How the transfer between lift-off and approach passes its via points.
#[derive(
    Debug,
    Clone,
    Copy,
    PartialEq,
    Eq,
    Default,
    serde::Serialize,
    serde::Deserialize,
    clap::ValueEnum,
)]
#[serde(rename_all = "lowercase")]
pub enum Transfer {
    /// A clamped cubic spline through the via points (C², through every point).
    #[default]
    Spline,
    /// Linear segments with parabolic blends (the seed report's method; passes near the
    /// interior via points).
    Blend,
}

/// Geometry and timing of one step.
#[derive(Debug, Clone, PartialEq)]
pub struct StepSettings {
    /// Lift-off distance along the swing foot's axis, m.
    pub lift_m: f64,
    /// Approach distance along the target socket's axis, m.
    pub approach_m: f64,
    /// Via points on the transfer's guide arc.
    pub via_points: usize,
    /// Largest foot speed on the straight lines, m/s.
    pub line_speed_m_s: f64,
    /// Time law of the straight lines.
    pub profile: Profile,
    /// Per-joint speed limit, rad/s.
    pub joint_velocity_rad_s: f64,
    /// Per-joint acceleration limit, rad/s².
    pub joint_acceleration_rad_s2: f64,
    /// IK grid spacing on the straight lines, m.
    pub grid_m: f64,
    /// How the transfer passes its via points.
    pub transfer: Transfer,
    /// Blend acceleration of [`Transfer::Blend`], rad/s².
    pub blend_acceleration_rad_s2: f64,
    /// Rest after the approach before the landing is measured, s.
    pub settle_s: f64,
    /// Rest after latching before the next step, s.
    pub hold_s: f64,
}

impl Default for StepSettings {
    fn default() -> Self {
        Self {
            lift_m: 0.04,
            approach_m: 0.04,
            via_points: 3,
            line_speed_m_s: 0.03,
            profile: Profile::Trapezoid,
            joint_velocity_rad_s: 0.5,
            joint_acceleration_rad_s2: 0.8,
            grid_m: 0.002,
            transfer: Transfer::Spline,
            blend_acceleration_rad_s2: 0.8,
            settle_s: 0.5,
            hold_s: 0.3,
        }
    }
}

/// Clearance requirements of planned steps.
#[derive(Debug, Clone, PartialEq)]
pub struct SafetySettings {
    /// Smallest allowed distance between the arm and the station along a planned path, m
    /// (the latched foot excluded, feet on sockets not counted).
    pub clearance_m: f64,
    /// Smallest allowed distance between non-neighbouring links of the arm, m.
    pub self_clearance_m: f64,
    /// Via-point heights tried in order, m: the first that clears wins.
    pub via_heights_m: Vec<f64>,
    /// Sampling interval along a planned path, s.
    pub sample_dt_s: f64,
    /// How many of the pre-approach pose's IK solutions (closest first) to try.
    pub ik_candidates: usize,
}

impl Default for SafetySettings {
    fn default() -> Self {
        Self {
            clearance_m: 0.005,
            self_clearance_m: 0.003,
            via_heights_m: vec![0.06, 0.10, 0.14, 0.18, 0.03],
            sample_dt_s: 0.1,
            ik_candidates: 4,
        }
    }
}

/// How the swing foot measures the socket it docks on.
#[derive(
    Debug,
    Clone,
    Copy,
    PartialEq,
    Eq,
    Default,
    serde::Serialize,
    serde::Deserialize,
    clap::ValueEnum,
)]
#[serde(rename_all = "lowercase")]
pub enum Sensing {
    /// The socket's pose relative to the foot read from the simulation: perfect knowledge,
    /// fast, for regression tests of the planner.
    #[default]
    Truth,
    /// The foot's camera rendered and the socket's AprilTag found in the image
    /// (`foot_<f>_camera`, `socket_<name>_tag`; models/README.md, "Cameras and tags").
    Camera,
}

impl Sensing {
    /// Its name in scenarios and reports: `truth`, `camera`.
    pub fn as_str(self) -> &'static str {
        match self {
            Sensing::Truth => "truth",
            Sensing::Camera => "camera",
        }
    }
}

/// The final approach and the magnet's capture.
#[derive(Debug, Clone, PartialEq)]
pub struct CaptureSettings {
    /// Largest landing position error at which the magnet latches, m.
    pub position_m: f64,
    /// Largest landing orientation error at which the magnet latches, rad.
    pub orientation_rad: f64,
    /// Approaches retried after a missed capture before the step aborts.
    pub retries: usize,
    /// Largest socket error (from where the plan expects it) the final approach corrects, m.
    pub correction_range_m: f64,
    /// The same, as an angle, rad.
    pub correction_range_rad: f64,
    /// Pause at the pre-approach pose to measure the socket, s (and before each later look).
    pub look_s: f64,
    /// Looks at the socket per approach: at the pre-approach pose, then nearer as the foot
    /// closes (each at a tenth of the distance of the one before), each correcting the rest of
    /// the approach to what it sees.
    pub looks: usize,
    /// What a look measures the socket by.
    pub sensing: Sensing,
    /// The foot camera's image size, px (width, height), with `sensing = camera`.
    pub camera_size: (u32, u32),
    /// How old the image a look estimates from is, s: the camera's latency (0: the state at
    /// the end of the look's pause).
    pub camera_latency_s: f64,
    /// The camera's frame rate, Hz: a look estimates from the last frame taken (`None`: a
    /// frame at the end of each look's pause).
    pub camera_hz: Option<f64>,
}

impl Default for CaptureSettings {
    fn default() -> Self {
        Self {
            position_m: 0.002,
            orientation_rad: 2f64.to_radians(),
            retries: 2,
            correction_range_m: 0.025,
            correction_range_rad: 10f64.to_radians(),
            look_s: 0.2,
            looks: 3,
            sensing: Sensing::Truth,
            camera_size: (640, 480),
            camera_latency_s: 0.0,
            camera_hz: None,
        }
    }
}

/// The servos and encoders as on orbit: each off (`None`) by default.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ServoSettings {
    /// Rate at which the servos' set-points are updated, Hz (`None`: every physics step);
    /// between updates each servo holds its last set-point.
    pub control_hz: Option<f64>,
    /// How long a set-point takes to reach the servos, s (`None`: at once).
    pub delay_s: Option<f64>,
    /// Largest torque each servo puts on its joint, N·m (`None`: the model's `forcerange`).
    pub torque_limit_nm: Option<f64>,
    /// Standard deviation of each encoder reading's noise, rad.
    pub encoder_noise_rad: Option<f64>,
    /// Encoder resolution: readings are whole multiples of it, rad.
    pub encoder_resolution_rad: Option<f64>,
}

/// Holding capacity of each latch (`None`: unlimited).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct MagnetSettings {
    /// Holding force, N.
    pub force_n: Option<f64>,
    /// Holding torque, N·m.
    pub torque_nm: Option<f64>,
}

impl MagnetSettings {
    /// `(force N, torque N·m)` when either is limited (the other then unlimited).
    pub fn capacity(&self) -> Option<(f64, f64)> {
        match (self.force_n, self.torque_nm) {
            (None, None) => None,
            (f, t) => Some((f.unwrap_or(f64::INFINITY), t.unwrap_or(f64::INFINITY))),
        }
    }
}

/// Frames of the walk.
#[derive(Debug, Clone, PartialEq)]
pub struct FrameSettings {
    /// Frames per simulated second.
    pub fps: f64,
    /// Width, px.
    pub width: u32,
    /// Height, px.
    pub height: u32,
    /// A camera of the model, or a virtual one (`follow`, `route`), or `auto`.
    pub camera: String,
    /// Quality preset (`None`: the model's own `<visual><quality>`).
    pub quality: Option<Quality>,
    /// PNG compression.
    pub compression: PngCompression,
    /// Renderers drawing in parallel (1: on the simulation thread; several: worker processes
    /// or threads, see [`crate::media::FramePipeline::new`]).
    pub contexts: usize,
    /// How long a render worker or ffmpeg may go without progress (a frame answered, bytes of
    /// a frame taken, its exit after its input ended) before it is killed and the walk fails
    /// naming it, s. A render worker's start-up has an allowance of its own:
    /// [`crate::media::WORKER_STARTUP_ALLOWANCE`] (10 s), or this where it is larger.
    pub child_timeout_s: f64,
}

impl Default for FrameSettings {
    fn default() -> Self {
        Self {
            fps: 30.0,
            width: 640,
            height: 480,
            camera: crate::media::AUTO_CAMERA.into(),
            quality: Some(Quality::Default),
            compression: PngCompression::Fast,
            contexts: crate::media::default_contexts(),
            child_timeout_s: 60.0,
        }
    }
}

/// What a walk writes, and where.
#[derive(Debug, Clone, PartialEq)]
pub struct OutputSettings {
    /// Output folder; `None` writes nothing.
    pub dir: Option<PathBuf>,
    /// Write next to files this tool did not write (never replacing them).
    pub force: bool,
    /// Frames (`None`: no rendering).
    pub frames: Option<FrameSettings>,
    /// Telemetry rows per simulated second.
    pub telemetry_hz: f64,
    /// Clearance measurements per simulated second during execution.
    pub clearance_hz: f64,
    /// Also write the walk as one video (MP4 with ffmpeg, else an animated PNG).
    pub video: bool,
    /// Write the plots (SVG and PNG) into `plots/`.
    pub plots: bool,
    /// Write `report.html`.
    pub page: bool,
    /// Most frames a run may write.
    pub max_frames: u64,
    /// Most bytes a run may write (estimated before it starts).
    pub max_output_bytes: u64,
    /// The command line that started the run, for the folder's manifest.
    pub command_line: Vec<String>,
    /// The scenario file the run came from, as given, for the report page.
    pub scenario: Option<String>,
    /// Show the walk live in MuJoCo's viewer at this many simulated seconds per wall second
    /// (`walk --view`, a build with the `viewer` feature); `None`: no window.
    pub view: Option<f64>,
}

impl Default for OutputSettings {
    fn default() -> Self {
        Self {
            dir: None,
            force: false,
            frames: None,
            telemetry_hz: 100.0,
            clearance_hz: 50.0,
            video: false,
            plots: true,
            page: true,
            max_frames: 100_000,
            max_output_bytes: 1 << 30,
            command_line: Vec::new(),
            scenario: None,
            view: None,
        }
    }
}

/// Everything a walk needs.
#[derive(Debug, Clone, PartialEq)]
pub struct WalkConfig {
    /// MJCF model file.
    pub model: PathBuf,
    /// How the arm is read from the model.
    pub arm: ArmSpec,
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
    /// Steps planning may plan (each a full candidate search) before it gives up: the budget,
    /// in work, so the same inputs plan the same route on any machine.
    pub planning_max_plans: usize,
    /// Wall-clock safety stop of planning, s: planning cut by it says so.
    pub planning_budget_s: f64,
    /// Step geometry and timing.
    pub step: StepSettings,
    /// Clearance requirements of planned steps.
    pub safety: SafetySettings,
    /// The final approach and capture.
    pub capture: CaptureSettings,
    /// IK settings.
    pub ik: IkOptions,
    /// Errors of the simulated station, encoders and actuators (`None`: as drawn).
    pub perturb: Option<Perturbation>,
    /// Latch capacity.
    pub magnet: MagnetSettings,
    /// Servos and encoders.
    pub servo: ServoSettings,
    /// Outputs.
    pub output: OutputSettings,
}

impl WalkConfig {
    /// The IK solver of this walk: its options, solving for what `arm.task` asks.
    pub fn solver(&self) -> stationarm_kinematics::IkSolver {
        stationarm_kinematics::IkSolver::new(stationarm_kinematics::IkOptions {
            task: self.arm.task.ik_task(),
            ..self.ik.clone()
        })
    }

    /// The default walk on `model`: s0 → s1 → s2 with foot A starting on s0, no outputs.
    pub fn new(model: PathBuf) -> Self {
        Self {
            model,
            arm: ArmSpec::default(),
            start: "s0".into(),
            start_foot: Foot::A,
            goal: Goal::Route(vec!["s1".into(), "s2".into()]),
            sockets: None,
            max_steps: 12,
            planning_max_plans: 400,
            planning_budget_s: 600.0,
            step: StepSettings::default(),
            safety: SafetySettings::default(),
            capture: CaptureSettings::default(),
            ik: IkOptions::default(),
            perturb: None,
            magnet: MagnetSettings::default(),
            servo: ServoSettings::default(),
            output: OutputSettings::default(),
        }
    }
}

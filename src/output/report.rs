//! `report.json`: the walk as measured — route, every step's landing, drift, clearance,
//! contacts, loads — and, when it failed, what failed, at which step, and which foot held the
//! arm. Written whole (through a temporary file and a rename), also when the walk fails.

use serde::{Deserialize, Serialize};

use crate::input_file::ContentFile;
use crate::model::Foot;

/// A socket as reported.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SocketReport {
    /// Name.
    pub name: String,
    /// Latch frame origin as drawn, world, m.
    pub position: [f64; 3],
    /// Socket axis (latch z) as drawn, world, unit vector.
    pub axis: [f64; 3],
}

/// The arm as read from the model.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ArmReport {
    /// Joint names, foot A to foot B.
    pub joints: Vec<String>,
    /// The feet's names in the model (`foot_<name>`).
    pub feet: [String; 2],
    /// Straight-line reach bound from a foot, m.
    pub reach_m: f64,
    /// The planner that planned the steps.
    pub planner: String,
    /// The inverse kinematics of the arm's docking targets with foot A and with foot B as the
    /// base: `closed form` (the layout's closed form, the numeric solver as its fallback) or
    /// `numeric` (the numeric solver alone). Empty in a report written before it was recorded.
    #[serde(default)]
    pub ik: [String; 2],
}

fn truth() -> String {
    "truth".into()
}

/// One step as measured.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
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
    /// Angle between the two latch sites before latching, deg, judged on what the arm's task
    /// controls (`position_axis`: the angle between their z axes, free about them).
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
    /// Height of the transfer's via point chosen by the planner, m (0 for a transfer found in
    /// joint space).
    pub via_height_m: f64,
    /// Straight joint-space segments of a transfer found in joint space, where the guide arc
    /// was blocked (0: the transfer followed the guide arc).
    #[serde(default)]
    pub transfer_segments: usize,
    /// Whether the step ran on a plan made from the measured state (`false`: on the nominal
    /// plan made before any motion).
    pub replanned: bool,
    /// How far the socket was, as the foot saw it before the final approach, from where the
    /// plan expected it, mm (0 when the approach ran uncorrected).
    pub correction_mm: f64,
    /// The same, as an angle, deg.
    pub correction_deg: f64,
    /// Approaches made (1 + retries after a missed capture).
    pub capture_attempts: usize,
    /// Looks at the socket over the approaches (`capture.looks` per corrected approach; with
    /// camera sensing, also the look each capture check takes).
    #[serde(default)]
    pub looks: usize,
    /// With camera sensing, each look: what the foot's camera estimated against where the
    /// socket was (empty with ground-truth sensing).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub sightings: Vec<SightingReport>,
    /// Largest constraint force on any active latch during the step, N.
    pub peak_latch_force_n: f64,
    /// Largest constraint torque on any active latch during the step, N·m.
    pub peak_latch_torque_nm: f64,
    /// How much the step was slowed to stay within the magnet's capacity (1: not at all).
    pub slowdown: f64,
    /// Whether the foot was latched at the end of the step.
    pub latched: bool,
}

/// One look through a foot's camera: the estimate of the socket's pose against the truth.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SightingReport {
    /// The approach it belongs to, from 1.
    pub attempt: usize,
    /// `approach` (at the pre-approach pose), `closing` (nearer, as the foot closes) or
    /// `capture` (landed, the capture check).
    pub purpose: String,
    /// How far the foot was from the socket, mm (true distance between the latch sites).
    pub distance_mm: f64,
    /// Whether the socket's tag was found; the numbers below are `null` when it was not.
    pub found: bool,
    /// Distance between the estimated and the true socket position, mm.
    pub error_mm: Option<f64>,
    /// Angle between the estimated and the true socket orientation, deg.
    pub error_deg: Option<f64>,
    /// RMS reprojection error of the tag's corners under the estimate, px.
    pub reprojection_px: Option<f64>,
    /// How far the estimated socket is from where the foot expected it at this look — the
    /// correction the look makes (at the capture check: the landing as the camera sees it), mm.
    #[serde(default)]
    pub correction_mm: Option<f64>,
    /// The same, as an angle, deg.
    #[serde(default)]
    pub correction_deg: Option<f64>,
}

/// What stopped a walk.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FailureReport {
    /// The step under way (0: before the first step moved).
    pub step: usize,
    /// A short kind: `not_captured`, `simulation`, `planning`, `latch_invariant`, `output`,
    /// `render`.
    pub kind: String,
    /// The error, with its causes.
    pub message: String,
    /// The foot that held the arm when it stopped (`null`: none, which never happens in a
    /// walk: the simulation refuses to step unheld).
    pub holding_foot: Option<Foot>,
    /// Its socket.
    pub holding_socket: Option<String>,
}

/// The whole walk as measured.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct WalkReport {
    /// The program and its version: `stationarm 0.1.0`.
    #[serde(default)]
    pub program: String,
    /// Model file.
    pub model: String,
    /// Every file the walk read, with the SHA-256 of its content: the scenario (when the walk
    /// came from one), the model, the files the model reads, the D-H table.
    #[serde(default)]
    pub files: Vec<ContentFile>,
    /// What the docking feet sensed the sockets by: `truth` or `camera`.
    #[serde(default = "truth")]
    pub sensing: String,
    /// The arm.
    pub arm: ArmReport,
    /// All sockets of the model.
    pub sockets: Vec<SocketReport>,
    /// Sockets planned, the start first.
    pub planned_route: Vec<String>,
    /// Sockets visited, the start first.
    pub route: Vec<String>,
    /// Wall-clock time spent planning the route before any motion, s.
    pub planning_time_s: f64,
    /// Steps in order.
    pub steps: Vec<StepReport>,
    /// What stopped the walk, when it did not finish.
    pub failure: Option<FailureReport>,
    /// PNG files written.
    pub frames: usize,
    /// Of those, rendered (the rest repeat an unchanged previous frame).
    pub frames_rendered: usize,
    /// How the frames were rendered: the renderers, where they ran (worker processes or
    /// threads) and the GL implementation, e.g. `2 worker processes, llvmpipe (LLVM 15.0.6,
    /// 256 bits)` (`null` without rendering; absent in reports of earlier versions).
    #[serde(default)]
    pub frames_rendered_by: Option<String>,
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
    /// The report page, relative to the output folder.
    pub page: Option<String>,
    /// Things the user should know about this run (e.g. a fallback taken).
    pub notes: Vec<String>,
    /// Simulated time, s.
    pub sim_time_s: f64,
    /// Wall-clock time of the run, s.
    pub wall_time_s: f64,
    /// Of that, the time spent inside MuJoCo's `mj_step`, s (0 in reports of earlier
    /// versions).
    #[serde(default)]
    pub physics_time_s: f64,
}

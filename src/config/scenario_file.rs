//! The TOML layout of a scenario file: every key optional, unknown keys refused, units in the
//! key names (mm, deg at this edge; SI inside). [`ScenarioFile::from_config`] writes a config
//! back in this layout, so a test can check that `scenarios/default.toml` spells out every key
//! with its built-in default.

use std::path::PathBuf;

use serde::{Deserialize, Serialize};
use stationarm_kinematics::trajectory::Profile;

use super::walk_config::{Goal, Sensing, Transfer, WalkConfig};
use crate::media::{PngCompression, Quality};
use crate::model::{ArmTask, Foot};

macro_rules! section {
    ($(#[$meta:meta])* $name:ident { $($(#[$fmeta:meta])* $field:ident : $ty:ty),* $(,)? }) => {
        $(#[$meta])*
        #[derive(Debug, Default, Clone, PartialEq, Deserialize, Serialize)]
        #[serde(deny_unknown_fields)]
        pub struct $name {
            $($(#[$fmeta])* #[serde(skip_serializing_if = "Option::is_none")] pub $field: Option<$ty>,)*
        }
    };
}

section!(
    /// A whole scenario file.
    ScenarioFile {
        /// MJCF model, relative to the file.
        model: PathBuf,
        /// Sockets the route planner may use.
        sockets: Vec<String>,
        /// Longest route considered, steps.
        max_steps: usize,
        /// `[arm]`.
        arm: ArmSection,
        /// `[start]`.
        start: StartSection,
        /// `[goal]`.
        goal: GoalSection,
        /// `[step]`.
        step: StepSection,
        /// `[planning]`.
        planning: PlanningSection,
        /// `[safety]`.
        safety: SafetySection,
        /// `[capture]`.
        capture: CaptureSection,
        /// `[perturb]`.
        perturb: PerturbSection,
        /// `[magnet]`.
        magnet: MagnetSection,
        /// `[servo]`.
        servo: ServoSection,
        /// `[output]`.
        output: OutputSection,
    }
);

section!(
    /// `[arm]`: how the arm is read from the model.
    ArmSection {
        /// Foot A's name in model elements (`foot_<name>`).
        foot_a: String,
        /// Foot B's name.
        foot_b: String,
        /// A D-H table to check the model's arm against, relative to the file.
        dh: PathBuf,
        /// `pose` or `position`.
        task: ArmTask,
    }
);

section!(
    /// `[start]`.
    StartSection {
        /// Socket where the start foot is latched.
        socket: String,
        /// `a` or `b`.
        foot: Foot,
    }
);

section!(
    /// `[goal]`: a socket or a route, not both.
    GoalSection {
        /// The shortest route to this socket.
        socket: String,
        /// These sockets in order.
        route: Vec<String>,
    }
);

section!(
    /// `[step]`.
    StepSection {
        /// Lift-off distance, m.
        lift_m: f64,
        /// Approach distance, m.
        approach_m: f64,
        /// Foot speed on the straight lines, m/s.
        line_speed_m_s: f64,
        /// `trapezoid` or `quintic`.
        profile: Profile,
        /// Per-joint speed limit, rad/s.
        joint_velocity_rad_s: f64,
        /// Per-joint acceleration limit, rad/s².
        joint_acceleration_rad_s2: f64,
        /// `spline` or `blend`.
        transfer: Transfer,
        /// Blend acceleration of `transfer = "blend"`, rad/s².
        blend_acceleration_rad_s2: f64,
        /// Rest before the landing is measured, s.
        settle_s: f64,
        /// Rest after latching, s.
        hold_s: f64,
    }
);

section!(
    /// `[planning]`.
    PlanningSection {
        /// Steps planned at most (each a full candidate search): the planning budget, in work.
        max_plans: usize,
        /// Wall-clock safety stop of planning, s.
        budget_s: f64,
    }
);

section!(
    /// `[safety]`.
    SafetySection {
        /// Arm to station along every planned path, mm.
        clearance_mm: f64,
        /// Between non-neighbouring links, mm.
        self_clearance_mm: f64,
        /// Via heights tried in order, m.
        via_heights_m: Vec<f64>,
    }
);

section!(
    /// `[capture]`.
    CaptureSection {
        /// Latch only within this, mm.
        position_mm: f64,
        /// And this, deg.
        orientation_deg: f64,
        /// Approaches retried after a miss.
        retries: usize,
        /// Socket errors the final approach corrects, mm.
        correction_range_mm: f64,
        /// The same, deg.
        correction_range_deg: f64,
        /// Pause to look at the socket, s.
        look_s: f64,
        /// Looks per approach.
        looks: usize,
        /// `truth` or `camera`.
        sensing: Sensing,
        /// Foot camera image width, px.
        camera_width: u32,
        /// Foot camera image height, px.
        camera_height: u32,
        /// Foot camera latency, s.
        camera_latency_s: f64,
        /// Foot camera frame rate, Hz.
        camera_hz: f64,
    }
);

section!(
    /// `[perturb]`.
    PerturbSection {
        /// Seed (below 2^53).
        seed: u64,
        /// Largest socket displacement, mm.
        socket_position_mm: f64,
        /// Largest socket tilt, deg.
        socket_angle_deg: f64,
        /// Largest encoder bias, deg.
        joint_offset_deg: f64,
        /// Largest relative gain error.
        gain_error: f64,
        /// Largest foot camera mounting displacement, mm.
        camera_position_mm: f64,
        /// Largest foot camera mounting tilt, deg.
        camera_angle_deg: f64,
        /// Pixel noise of the foot cameras, gray levels (standard deviation).
        pixel_noise: f64,
    }
);

section!(
    /// `[servo]`: the servos and encoders as on orbit.
    ServoSection {
        /// Set-point updates per second, Hz.
        control_hz: f64,
        /// Set-point delay, s.
        delay_s: f64,
        /// Torque limit, N·m.
        torque_limit_nm: f64,
        /// Encoder noise (standard deviation), deg.
        encoder_noise_deg: f64,
        /// Encoder resolution, deg.
        encoder_resolution_deg: f64,
    }
);

section!(
    /// `[magnet]`.
    MagnetSection {
        /// Holding force, N.
        force_n: f64,
        /// Holding torque, N·m.
        torque_nm: f64,
    }
);

section!(
    /// `[output]`.
    OutputSection {
        /// Output folder, relative to where walk runs.
        dir: PathBuf,
        /// Render frames.
        render: bool,
        /// Frames per simulated second.
        fps: f64,
        /// Width, px.
        width: u32,
        /// Height, px.
        height: u32,
        /// Camera.
        camera: String,
        /// Quality preset.
        quality: Quality,
        /// PNG compression.
        png_compression: PngCompression,
        /// Renderers drawing in parallel (worker processes on llvmpipe, threads on a GPU).
        render_contexts: usize,
        /// Seconds a render worker or ffmpeg may go without progress before it is killed.
        child_timeout_s: f64,
        /// Telemetry rows per simulated second.
        telemetry_hz: f64,
        /// Write a video.
        video: bool,
        /// Write plots.
        plots: bool,
        /// Write report.html.
        page: bool,
        /// Most frames a run may write.
        max_frames: u64,
        /// Most output a run may write, MiB.
        max_output_mib: f64,
    }
);

fn some<T: PartialEq + Default>(v: T) -> Option<T> {
    (v != T::default()).then_some(v)
}

impl ScenarioFile {
    /// `cfg` in the file's layout, every key with a value (optional features left out), the
    /// model path written as `model` (already relative to the file, if the caller wants).
    pub fn from_config(cfg: &WalkConfig, model: PathBuf, render: bool) -> Self {
        let (goal_socket, route) = match &cfg.goal {
            Goal::Socket(g) => (Some(g.clone()), None),
            Goal::Route(r) => (None, Some(r.clone())),
        };
        ScenarioFile {
            model: Some(model),
            sockets: cfg.sockets.clone(),
            max_steps: Some(cfg.max_steps),
            arm: some(ArmSection {
                foot_a: Some(cfg.arm.feet.a.clone()),
                foot_b: Some(cfg.arm.feet.b.clone()),
                dh: cfg.arm.dh.clone(),
                task: Some(cfg.arm.task),
            }),
            start: Some(StartSection {
                socket: Some(cfg.start.clone()),
                foot: Some(cfg.start_foot),
            }),
            goal: Some(GoalSection {
                socket: goal_socket,
                route,
            }),
            step: Some(StepSection::from_config(cfg)),
            planning: Some(PlanningSection {
                max_plans: Some(cfg.planning_max_plans),
                budget_s: Some(cfg.planning_budget_s),
            }),
            safety: Some(SafetySection::from_config(cfg)),
            capture: Some(CaptureSection::from_config(cfg)),
            perturb: cfg.perturb.map(|p| PerturbSection {
                seed: Some(p.seed),
                socket_position_mm: Some(p.socket_position * 1000.0),
                socket_angle_deg: Some(p.socket_angle.to_degrees()),
                joint_offset_deg: Some(p.joint_offset.to_degrees()),
                gain_error: Some(p.gain_error),
                camera_position_mm: Some(p.camera_position * 1000.0),
                camera_angle_deg: Some(p.camera_angle.to_degrees()),
                pixel_noise: Some(p.pixel_noise),
            }),
            magnet: some(MagnetSection {
                force_n: cfg.magnet.force_n,
                torque_nm: cfg.magnet.torque_nm,
            }),
            servo: some(ServoSection {
                control_hz: cfg.servo.control_hz,
                delay_s: cfg.servo.delay_s,
                torque_limit_nm: cfg.servo.torque_limit_nm,
                encoder_noise_deg: cfg.servo.encoder_noise_rad.map(f64::to_degrees),
                encoder_resolution_deg: cfg.servo.encoder_resolution_rad.map(f64::to_degrees),
            }),
            output: Some(OutputSection::from_config(cfg, render)),
        }
    }
}

impl StepSection {
    /// `cfg`'s `[step]`, every key with a value.
    fn from_config(cfg: &WalkConfig) -> Self {
        let s = &cfg.step;
        StepSection {
            lift_m: Some(s.lift_m),
            approach_m: Some(s.approach_m),
            line_speed_m_s: Some(s.line_speed_m_s),
            profile: Some(s.profile),
            joint_velocity_rad_s: Some(s.joint_velocity_rad_s),
            joint_acceleration_rad_s2: Some(s.joint_acceleration_rad_s2),
            transfer: Some(s.transfer),
            blend_acceleration_rad_s2: Some(s.blend_acceleration_rad_s2),
            settle_s: Some(s.settle_s),
            hold_s: Some(s.hold_s),
        }
    }
}

impl SafetySection {
    /// `cfg`'s `[safety]`, every key with a value.
    fn from_config(cfg: &WalkConfig) -> Self {
        let f = &cfg.safety;
        SafetySection {
            clearance_mm: Some(f.clearance_m * 1000.0),
            self_clearance_mm: Some(f.self_clearance_m * 1000.0),
            via_heights_m: Some(f.via_heights_m.clone()),
        }
    }
}

impl CaptureSection {
    /// `cfg`'s `[capture]`, every key with a value.
    fn from_config(cfg: &WalkConfig) -> Self {
        let c = &cfg.capture;
        CaptureSection {
            position_mm: Some(c.position_m * 1000.0),
            orientation_deg: Some(c.orientation_rad.to_degrees()),
            retries: Some(c.retries),
            correction_range_mm: Some(c.correction_range_m * 1000.0),
            correction_range_deg: Some(c.correction_range_rad.to_degrees()),
            look_s: Some(c.look_s),
            looks: Some(c.looks),
            sensing: Some(c.sensing),
            camera_width: Some(c.camera_size.0),
            camera_height: Some(c.camera_size.1),
            camera_latency_s: Some(c.camera_latency_s),
            camera_hz: c.camera_hz,
        }
    }
}

impl OutputSection {
    fn from_config(cfg: &WalkConfig, render: bool) -> Self {
        let o = &cfg.output;
        let fr = o.frames.clone().unwrap_or_default();
        OutputSection {
            dir: o.dir.clone(),
            render: Some(render),
            fps: Some(fr.fps),
            width: Some(fr.width),
            height: Some(fr.height),
            camera: Some(fr.camera),
            quality: fr.quality,
            png_compression: Some(fr.compression),
            render_contexts: None,
            child_timeout_s: Some(fr.child_timeout_s),
            telemetry_hz: Some(o.telemetry_hz),
            video: Some(o.video),
            plots: Some(o.plots),
            page: Some(o.page),
            max_frames: Some(o.max_frames),
            max_output_mib: Some(o.max_output_bytes as f64 / 1048576.0),
        }
    }
}

//! Scenario files (TOML): one run described in full — model, arm, socket network, start, goal,
//! timing, speed limits, clearance, outputs — turned into a [`WalkConfig`].
//!
//! Every key is optional; a missing key keeps the built-in default ([`WalkConfig::new`], spelled
//! out in `scenarios/default.toml`). Unknown keys are errors. Every number is checked against
//! its documented range ([`super::bounds`]). Paths in the file (`model`, `arm.dh`) are relative
//! to the file's folder; the output folder is relative to where the run starts, like the
//! command line's. Errors name the file, the key and the line.

use crate::input_file::{read_bounded, Links, SCENARIO_LIMIT};
use std::path::{Path, PathBuf};

use sha2::{Digest, Sha256};

use super::bounds::{check, RangeKey, MAX_SEED};
use super::located::{key_at, line_at, line_of_key};
use super::scenario_file::*;
use super::walk_config::{FrameSettings, Goal, WalkConfig};
use crate::model::FeetNames;
use crate::sim::Perturbation;

/// A scenario that cannot be used, with where the problem is.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("scenario {}{}{}: {message}", path.display(),
    line.map(|l| format!(", line {l}")).unwrap_or_default(),
    key.as_ref().map(|k| format!(", key `{k}`")).unwrap_or_default())]
pub struct ScenarioError {
    /// The file.
    pub path: PathBuf,
    /// Dotted key path, where known.
    pub key: Option<String>,
    /// Line in the file, where known.
    pub line: Option<usize>,
    /// What is wrong.
    pub message: String,
}

/// A loaded scenario: the walk it describes, its frame settings (kept even when `render` is
/// off, so command-line options can change them), and its provenance.
#[derive(Debug, Clone)]
pub struct Scenario {
    /// The file it came from.
    pub path: PathBuf,
    /// The walk, with `output.frames` set when rendering is on.
    pub walk: WalkConfig,
    /// Frame settings from `[output]`.
    pub frames: FrameSettings,
    /// Whether the scenario renders frames.
    pub render: bool,
    /// SHA-256 of the file's bytes, hex.
    pub sha256: String,
}

/// The checked text of one scenario: errors located by key.
struct Reader<'a> {
    text: &'a str,
    path: &'a Path,
}

impl Reader<'_> {
    fn err(&self, key: &str, message: impl Into<String>) -> ScenarioError {
        ScenarioError {
            path: self.path.to_path_buf(),
            key: Some(key.to_string()),
            line: line_of_key(self.text, key),
            message: message.into(),
        }
    }

    /// `v` checked against `key`'s range.
    fn num(&self, key: RangeKey, v: Option<f64>) -> Result<Option<f64>, ScenarioError> {
        v.map(|x| check(key, x).map_err(|e| self.err(key.as_str(), e.to_string())))
            .transpose()
    }

    fn count(&self, key: RangeKey, v: Option<usize>) -> Result<Option<usize>, ScenarioError> {
        Ok(self.num(key, v.map(|n| n as f64))?.map(|x| x as usize))
    }

    fn list(
        &self,
        key: RangeKey,
        v: Option<Vec<String>>,
    ) -> Result<Option<Vec<String>>, ScenarioError> {
        if let Some(l) = &v {
            self.num(key, Some(l.len() as f64)).map_err(|_| {
                self.err(
                    key.as_str(),
                    format!("must list 1 to {} names, got {}", key.range().max, l.len()),
                )
            })?;
        }
        Ok(v)
    }
}

impl Scenario {
    /// Reads and checks a scenario file.
    pub fn load(path: &Path) -> Result<Scenario, ScenarioError> {
        let fail = |message: String| ScenarioError {
            path: path.to_path_buf(),
            key: None,
            line: None,
            message,
        };
        let bytes =
            read_bounded(path, SCENARIO_LIMIT, Links::Follow).map_err(|e| fail(e.reason()))?;
        let text = String::from_utf8(bytes).map_err(|_| fail("is not UTF-8 text".into()))?;
        Scenario::parse(&text, path)
    }

    /// Parses scenario text; `path` names it in errors and anchors relative paths.
    pub fn parse(text: &str, path: &Path) -> Result<Scenario, ScenarioError> {
        let file: ScenarioFile = toml::from_str(text).map_err(|e| syntax_error(text, path, &e))?;
        let r = Reader { text, path };
        let base_dir = path.parent().unwrap_or(Path::new("."));
        let model = base_dir.join(
            file.model
                .clone()
                .unwrap_or_else(|| "../models/stationarm.xml".into()),
        );
        let mut walk = WalkConfig::new(model);
        apply_top(&r, &file, base_dir, &mut walk)?;
        apply_step(&r, file.step.unwrap_or_default(), &mut walk)?;
        apply_safety(&r, file.safety.unwrap_or_default(), &mut walk)?;
        apply_capture(&r, file.capture.unwrap_or_default(), &mut walk)?;
        walk.perturb = file.perturb.map(|p| perturbation(&r, p)).transpose()?;
        let m = file.magnet.unwrap_or_default();
        walk.magnet.force_n = r.num(RangeKey::MagnetForceN, m.force_n)?;
        walk.magnet.torque_nm = r.num(RangeKey::MagnetTorqueNm, m.torque_nm)?;
        let s = file.servo.unwrap_or_default();
        walk.servo.control_hz = r.num(RangeKey::ServoControlHz, s.control_hz)?;
        walk.servo.delay_s = r.num(RangeKey::ServoDelayS, s.delay_s)?;
        walk.servo.torque_limit_nm = r.num(RangeKey::ServoTorqueLimitNm, s.torque_limit_nm)?;
        walk.servo.encoder_noise_rad = r
            .num(RangeKey::ServoEncoderNoiseDeg, s.encoder_noise_deg)?
            .map(f64::to_radians);
        walk.servo.encoder_resolution_rad = r
            .num(
                RangeKey::ServoEncoderResolutionDeg,
                s.encoder_resolution_deg,
            )?
            .map(f64::to_radians);
        let (frames, render) = apply_output(&r, file.output.unwrap_or_default(), &mut walk)?;
        walk.output.frames = render.then(|| frames.clone());
        Ok(Scenario {
            path: path.to_path_buf(),
            walk,
            frames,
            render,
            sha256: Sha256::digest(text.as_bytes())
                .iter()
                .map(|b| format!("{b:02x}"))
                .collect(),
        })
    }
}

fn syntax_error(text: &str, path: &Path, e: &toml::de::Error) -> ScenarioError {
    let offset = e.span().map(|s| s.start);
    let message = e
        .message()
        .lines()
        .map(str::trim)
        .filter(|l| !l.is_empty())
        .collect::<Vec<_>>()
        .join("; ");
    ScenarioError {
        path: path.to_path_buf(),
        key: offset.and_then(|o| key_at(text, o)),
        line: offset.map(|o| line_at(text, o)),
        message,
    }
}

fn apply_top(
    r: &Reader<'_>,
    file: &ScenarioFile,
    base_dir: &Path,
    walk: &mut WalkConfig,
) -> Result<(), ScenarioError> {
    let arm = file.arm.clone().unwrap_or_default();
    let d = FeetNames::default();
    walk.arm.feet = FeetNames {
        a: arm.foot_a.unwrap_or(d.a),
        b: arm.foot_b.unwrap_or(d.b),
    };
    for (key, name) in [
        ("arm.foot_a", &walk.arm.feet.a),
        ("arm.foot_b", &walk.arm.feet.b),
    ] {
        if name.is_empty() || name.contains(char::is_whitespace) {
            return Err(r.err(key, "must be a non-empty name without spaces"));
        }
    }
    if walk.arm.feet.a == walk.arm.feet.b {
        return Err(r.err("arm.foot_b", "the two feet need different names"));
    }
    walk.arm.dh = arm.dh.map(|p| base_dir.join(p));
    walk.arm.task = arm.task.unwrap_or_default();
    walk.sockets = r.list(RangeKey::Sockets, file.sockets.clone())?;
    if let Some(n) = r.count(RangeKey::MaxSteps, file.max_steps)? {
        walk.max_steps = n;
    }
    let start = file.start.clone().unwrap_or_default();
    walk.start = start.socket.unwrap_or(walk.start.clone());
    walk.start_foot = start.foot.unwrap_or(walk.start_foot);
    let goal = file.goal.clone().unwrap_or_default();
    walk.goal = match (goal.socket, r.list(RangeKey::GoalRoute, goal.route)?) {
        (Some(_), Some(_)) => {
            return Err(r.err(
                "goal.socket",
                "give either `goal.socket` or `goal.route`, not both",
            ))
        }
        (Some(s), None) => Goal::Socket(s),
        (None, Some(route)) => Goal::Route(route),
        (None, None) => walk.goal.clone(),
    };
    let planning = file.planning.clone().unwrap_or_default();
    if let Some(n) = r.count(RangeKey::PlanningMaxPlans, planning.max_plans)? {
        walk.planning_max_plans = n;
    }
    if let Some(b) = r.num(RangeKey::PlanningBudgetS, planning.budget_s)? {
        walk.planning_budget_s = b;
    }
    Ok(())
}

fn apply_step(r: &Reader<'_>, st: StepSection, walk: &mut WalkConfig) -> Result<(), ScenarioError> {
    let s = &mut walk.step;
    let set = |key: RangeKey, v: Option<f64>, field: &mut f64| -> Result<(), ScenarioError> {
        if let Some(x) = r.num(key, v)? {
            *field = x;
        }
        Ok(())
    };
    set(RangeKey::StepLiftM, st.lift_m, &mut s.lift_m)?;
    set(RangeKey::StepApproachM, st.approach_m, &mut s.approach_m)?;
    set(
        RangeKey::StepLineSpeedMS,
        st.line_speed_m_s,
        &mut s.line_speed_m_s,
    )?;
    set(
        RangeKey::StepJointVelocityRadS,
        st.joint_velocity_rad_s,
        &mut s.joint_velocity_rad_s,
    )?;
    set(
        RangeKey::StepJointAccelerationRadS2,
        st.joint_acceleration_rad_s2,
        &mut s.joint_acceleration_rad_s2,
    )?;
    set(
        RangeKey::StepBlendAccelerationRadS2,
        st.blend_acceleration_rad_s2,
        &mut s.blend_acceleration_rad_s2,
    )?;
    set(RangeKey::StepSettleS, st.settle_s, &mut s.settle_s)?;
    set(RangeKey::StepHoldS, st.hold_s, &mut s.hold_s)?;
    s.profile = st.profile.unwrap_or(s.profile);
    s.transfer = st.transfer.unwrap_or(s.transfer);
    Ok(())
}

fn apply_safety(
    r: &Reader<'_>,
    sf: SafetySection,
    walk: &mut WalkConfig,
) -> Result<(), ScenarioError> {
    let s = &mut walk.safety;
    if let Some(v) = r.num(RangeKey::SafetyClearanceMm, sf.clearance_mm)? {
        s.clearance_m = v / 1000.0;
    }
    if let Some(v) = r.num(RangeKey::SafetySelfClearanceMm, sf.self_clearance_mm)? {
        s.self_clearance_m = v / 1000.0;
    }
    if let Some(v) = sf.via_heights_m {
        if v.is_empty() || v.len() > 16 {
            return Err(r.err(
                RangeKey::SafetyViaHeightsM.as_str(),
                format!("must list 1 to 16 heights, got {}", v.len()),
            ));
        }
        for h in &v {
            r.num(RangeKey::SafetyViaHeightsM, Some(*h))?;
        }
        s.via_heights_m = v;
    }
    Ok(())
}

fn apply_capture(
    r: &Reader<'_>,
    c: CaptureSection,
    walk: &mut WalkConfig,
) -> Result<(), ScenarioError> {
    let s = &mut walk.capture;
    if let Some(v) = r.num(RangeKey::CapturePositionMm, c.position_mm)? {
        s.position_m = v / 1000.0;
    }
    if let Some(v) = r.num(RangeKey::CaptureOrientationDeg, c.orientation_deg)? {
        s.orientation_rad = v.to_radians();
    }
    if let Some(v) = r.count(RangeKey::CaptureRetries, c.retries)? {
        s.retries = v;
    }
    if let Some(v) = r.num(RangeKey::CaptureCorrectionRangeMm, c.correction_range_mm)? {
        s.correction_range_m = v / 1000.0;
    }
    if let Some(v) = r.num(RangeKey::CaptureCorrectionRangeDeg, c.correction_range_deg)? {
        s.correction_range_rad = v.to_radians();
    }
    if let Some(v) = r.num(RangeKey::CaptureLookS, c.look_s)? {
        s.look_s = v;
    }
    if let Some(v) = r.count(RangeKey::CaptureLooks, c.looks)? {
        s.looks = v;
    }
    if let Some(v) = c.sensing {
        s.sensing = v;
    }
    if let Some(v) = r.num(RangeKey::CaptureCameraWidth, c.camera_width.map(f64::from))? {
        s.camera_size.0 = v as u32;
    }
    if let Some(v) = r.num(
        RangeKey::CaptureCameraHeight,
        c.camera_height.map(f64::from),
    )? {
        s.camera_size.1 = v as u32;
    }
    if let Some(v) = r.num(RangeKey::CaptureCameraLatencyS, c.camera_latency_s)? {
        s.camera_latency_s = v;
    }
    s.camera_hz = r
        .num(RangeKey::CaptureCameraHz, c.camera_hz)?
        .or(s.camera_hz);
    Ok(())
}

fn perturbation(r: &Reader<'_>, p: PerturbSection) -> Result<Perturbation, ScenarioError> {
    let seed = p.seed.unwrap_or(0);
    if seed > MAX_SEED {
        return Err(r.err(
            RangeKey::PerturbSeed.as_str(),
            format!("must be below 2^53, got {seed}"),
        ));
    }
    let get =
        |key: RangeKey, v: Option<f64>| Ok::<f64, ScenarioError>(r.num(key, v)?.unwrap_or(0.0));
    Ok(Perturbation {
        seed,
        socket_position: get(RangeKey::PerturbSocketPositionMm, p.socket_position_mm)? / 1000.0,
        socket_angle: get(RangeKey::PerturbSocketAngleDeg, p.socket_angle_deg)?.to_radians(),
        joint_offset: get(RangeKey::PerturbJointOffsetDeg, p.joint_offset_deg)?.to_radians(),
        gain_error: get(RangeKey::PerturbGainError, p.gain_error)?,
        camera_position: get(RangeKey::PerturbCameraPositionMm, p.camera_position_mm)? / 1000.0,
        camera_angle: get(RangeKey::PerturbCameraAngleDeg, p.camera_angle_deg)?.to_radians(),
        pixel_noise: get(RangeKey::PerturbPixelNoise, p.pixel_noise)?,
    })
}

fn apply_output(
    r: &Reader<'_>,
    o: OutputSection,
    walk: &mut WalkConfig,
) -> Result<(FrameSettings, bool), ScenarioError> {
    let mut f = FrameSettings::default();
    f.fps = r.num(RangeKey::OutputFps, o.fps)?.unwrap_or(f.fps);
    f.width = r
        .num(RangeKey::OutputWidth, o.width.map(f64::from))?
        .map_or(f.width, |v| v as u32);
    f.height = r
        .num(RangeKey::OutputHeight, o.height.map(f64::from))?
        .map_or(f.height, |v| v as u32);
    f.contexts = r
        .count(RangeKey::OutputRenderContexts, o.render_contexts)?
        .unwrap_or(f.contexts);
    f.child_timeout_s = r
        .num(RangeKey::OutputChildTimeoutS, o.child_timeout_s)?
        .unwrap_or(f.child_timeout_s);
    f.camera = o.camera.unwrap_or(f.camera);
    if o.quality.is_some() {
        f.quality = o.quality;
    }
    f.compression = o.png_compression.unwrap_or(f.compression);
    let out = &mut walk.output;
    if let Some(dir) = o.dir {
        if dir.as_os_str().is_empty() {
            return Err(r.err("output.dir", "is empty: name a folder (e.g. \"out/walk\")"));
        }
        out.dir = Some(dir);
    } else {
        out.dir = Some(PathBuf::from("out/walk"));
    }
    out.telemetry_hz = r
        .num(RangeKey::OutputTelemetryHz, o.telemetry_hz)?
        .unwrap_or(out.telemetry_hz);
    if let Some(v) = r.num(RangeKey::OutputMaxFrames, o.max_frames.map(|v| v as f64))? {
        out.max_frames = v as u64;
    }
    if let Some(v) = r.num(RangeKey::OutputMaxOutputMib, o.max_output_mib)? {
        out.max_output_bytes = (v * 1048576.0) as u64;
    }
    out.video = o.video.unwrap_or(out.video);
    out.plots = o.plots.unwrap_or(out.plots);
    out.page = o.page.unwrap_or(out.page);
    Ok((f, o.render.unwrap_or(true)))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(text: &str) -> Result<Scenario, ScenarioError> {
        Scenario::parse(text, Path::new("scenarios/test.toml"))
    }

    #[test]
    fn empty_file_is_the_default_walk() {
        let s = parse("").unwrap();
        assert_eq!(s.walk.start, "s0");
        assert_eq!(s.walk.goal, Goal::Route(vec!["s1".into(), "s2".into()]));
        assert_eq!(
            s.walk.model,
            Path::new("scenarios/../models/stationarm.xml")
        );
        assert!(s.render && s.frames.fps == 30.0);
    }

    #[test]
    fn type_errors_name_key_and_line() {
        let e = parse("[output]\nwidth = 320\nfps = \"fast\"\n").unwrap_err();
        assert_eq!(e.key.as_deref(), Some("output.fps"));
        assert_eq!(e.line, Some(3));
        assert!(
            e.to_string()
                .starts_with("scenario scenarios/test.toml, line 3, key `output.fps`: "),
            "{e}"
        );
    }

    #[test]
    fn unknown_keys_are_refused() {
        let e = parse("[goal]\nsockett = \"s3\"\n").unwrap_err();
        assert!(e.message.contains("unknown field `sockett`"), "{e}");
        assert_eq!(e.line, Some(2));
    }

    #[test]
    fn semantic_errors_name_key_and_line() {
        let e = parse("[output]\n\nfps = 0\n").unwrap_err();
        assert_eq!((e.key.as_deref(), e.line), (Some("output.fps"), Some(3)));
        let e = parse("[goal]\nsocket = \"s3\"\nroute = [\"s1\"]\n").unwrap_err();
        assert!(e.message.contains("not both"), "{e}");
    }

    #[test]
    fn a_section_header_with_a_trailing_comment_keeps_the_line() {
        let e = parse("[output]   # what the run writes\nwidth = 320\nfps = -1\n").unwrap_err();
        assert_eq!(
            (e.key.as_deref(), e.line),
            (Some("output.fps"), Some(3)),
            "{e}"
        );
    }

    #[test]
    fn syntax_errors_give_the_line() {
        let e = parse("[start]\nsocket = \n").unwrap_err();
        assert_eq!(e.line, Some(2), "{e}");
    }

    #[test]
    fn runaway_values_are_refused_with_their_range() {
        for (text, key) in [
            ("[output]\ntelemetry_hz = 1e9\n", "output.telemetry_hz"),
            ("[output]\nfps = 1e9\n", "output.fps"),
            ("[step]\nsettle_s = 1e9\n", "step.settle_s"),
            ("[step]\nline_speed_m_s = 1e-9\n", "step.line_speed_m_s"),
            (
                "[step]\njoint_velocity_rad_s = 1e-9\n",
                "step.joint_velocity_rad_s",
            ),
            ("[perturb]\ngain_error = 5\n", "perturb.gain_error"),
            ("[step]\nhold_s = nan\n", "step.hold_s"),
        ] {
            let e = parse(text).unwrap_err();
            assert_eq!(e.key.as_deref(), Some(key), "{text}: {e}");
            assert!(e.message.starts_with("must be in "), "{e}");
        }
    }

    #[test]
    fn an_empty_output_folder_is_refused() {
        let e = parse("[output]\ndir = \"\"\n").unwrap_err();
        assert_eq!(e.key.as_deref(), Some("output.dir"), "{e}");
    }

    #[test]
    fn seeds_beyond_2_pow_53_are_refused() {
        let e = parse("[perturb]\nseed = 9007199254740992\n").unwrap_err();
        assert_eq!(e.key.as_deref(), Some("perturb.seed"), "{e}");
    }
}

//! Scenario files (TOML): one run described in full — model, socket network, start, goal,
//! timing, speed limits, clearance, outputs — turned into a [`WalkConfig`].
//!
//! Every key is optional; a missing key keeps the default walk's value (the values spelled out
//! in `scenarios/default.toml`). Unknown keys are errors. Paths in the file (`model`) are
//! relative to the file's folder; the output folder is relative to where the run starts, like
//! the command line's.

use std::path::{Path, PathBuf};

use serde::Deserialize;

use crate::plan::StepSettings;
use crate::render::{Quality, RenderSettings};
use crate::sim::Foot;
use crate::tour::SafetySettings;
use crate::trajectory::{JointLimits, Profile};
use crate::walk::{Goal, WalkConfig};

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

/// Foot names in scenario files.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "lowercase")]
enum FootName {
    A,
    B,
}

/// Time-law names in scenario files.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "lowercase")]
enum ProfileName {
    Trapezoid,
    Quintic,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
struct File {
    model: Option<PathBuf>,
    sockets: Option<Vec<String>>,
    max_steps: Option<usize>,
    #[serde(default)]
    start: Start,
    #[serde(default)]
    goal: GoalSection,
    #[serde(default)]
    step: Step,
    #[serde(default)]
    safety: Safety,
    #[serde(default)]
    capture: Capture,
    #[serde(default)]
    output: Output,
    perturb: Option<Perturb>,
    #[serde(default)]
    magnet: Magnet,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
struct Perturb {
    seed: Option<u64>,
    socket_position_mm: Option<f64>,
    socket_angle_deg: Option<f64>,
    joint_offset_deg: Option<f64>,
    gain_error: Option<f64>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
struct Magnet {
    force_n: Option<f64>,
    torque_nm: Option<f64>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
struct Start {
    socket: Option<String>,
    foot: Option<FootName>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
struct GoalSection {
    socket: Option<String>,
    route: Option<Vec<String>>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
struct Step {
    lift_m: Option<f64>,
    approach_m: Option<f64>,
    line_speed_m_s: Option<f64>,
    profile: Option<ProfileName>,
    joint_velocity_rad_s: Option<f64>,
    joint_acceleration_rad_s2: Option<f64>,
    settle_s: Option<f64>,
    hold_s: Option<f64>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
struct Safety {
    clearance_mm: Option<f64>,
    self_clearance_mm: Option<f64>,
    via_heights_m: Option<Vec<f64>>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
struct Capture {
    position_mm: Option<f64>,
    orientation_deg: Option<f64>,
    retries: Option<usize>,
    correction_range_mm: Option<f64>,
    correction_range_deg: Option<f64>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
struct Output {
    dir: Option<PathBuf>,
    render: Option<bool>,
    fps: Option<f64>,
    width: Option<u32>,
    height: Option<u32>,
    camera: Option<String>,
    telemetry_hz: Option<f64>,
    quality: Option<QualityName>,
    video: Option<bool>,
    plots: Option<bool>,
}

/// Quality preset names in scenario files.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "lowercase")]
enum QualityName {
    Draft,
    Default,
    High,
}

/// A loaded scenario: the walk it describes plus its output choices.
#[derive(Debug, Clone)]
pub struct Scenario {
    /// The file it came from.
    pub path: PathBuf,
    /// The walk, with `out_dir` and `render` filled from `[output]`.
    pub walk: WalkConfig,
    /// Output folder.
    pub out_dir: PathBuf,
    /// Whether to render frames.
    pub render: bool,
    /// Frame rate, frames per simulated second.
    pub fps: f64,
    /// Renderer settings.
    pub render_settings: RenderSettings,
    /// Whether to write a video too.
    pub video: bool,
    /// Whether to write plots.
    pub plots: bool,
}

/// Line (1-based) of `key` in section `section` of a TOML text, found by scanning.
fn line_of(text: &str, section: &str, key: &str) -> Option<usize> {
    let mut current = String::new();
    for (i, line) in text.lines().enumerate() {
        let t = line.trim();
        if let Some(name) = t.strip_prefix('[').and_then(|r| r.strip_suffix(']')) {
            current = name.trim().to_string();
        } else if current == section {
            let lhs = t.split('=').next().unwrap_or_default().trim();
            if lhs == key {
                return Some(i + 1);
            }
        }
    }
    None
}

impl Scenario {
    /// Reads and checks a scenario file.
    pub fn load(path: &Path) -> Result<Scenario, ScenarioError> {
        let text = std::fs::read_to_string(path).map_err(|e| ScenarioError {
            path: path.to_path_buf(),
            key: None,
            line: None,
            message: format!("cannot read it: {e}"),
        })?;
        Scenario::parse(&text, path)
    }

    /// Parses scenario text; `path` names it in errors and anchors relative paths.
    pub fn parse(text: &str, path: &Path) -> Result<Scenario, ScenarioError> {
        let de = toml::Deserializer::new(text);
        let file: File = serde_path_to_error::deserialize(de).map_err(|e| {
            let key = e.path().to_string();
            let inner = e.into_inner();
            let line = inner
                .span()
                .map(|s| text[..s.start.min(text.len())].matches('\n').count() + 1);
            ScenarioError {
                path: path.to_path_buf(),
                key: (key != "." && !key.is_empty()).then_some(key),
                line,
                message: inner
                    .message()
                    .lines()
                    .map(str::trim)
                    .filter(|l| !l.is_empty())
                    .collect::<Vec<_>>()
                    .join("; "),
            }
        })?;
        let err = |section: &str, key: &str, message: String| ScenarioError {
            path: path.to_path_buf(),
            key: Some(if section.is_empty() {
                key.to_string()
            } else {
                format!("{section}.{key}")
            }),
            line: line_of(text, section, key),
            message,
        };
        let positive =
            |section: &str, key: &str, v: Option<f64>| -> Result<Option<f64>, ScenarioError> {
                match v {
                    Some(x) if !(x.is_finite() && x > 0.0) => Err(err(
                        section,
                        key,
                        format!("must be a positive number, got {x}"),
                    )),
                    other => Ok(other),
                }
            };

        let base_dir = path.parent().unwrap_or(Path::new("."));
        let model = match file.model {
            Some(m) => base_dir.join(m),
            None => base_dir.join("../models/stationarm.xml"),
        };
        let mut walk = WalkConfig::new(model);
        if let Some(s) = file.start.socket {
            walk.start = s;
        }
        if let Some(f) = file.start.foot {
            walk.start_foot = match f {
                FootName::A => Foot::A,
                FootName::B => Foot::B,
            };
        }
        walk.goal = match (file.goal.socket, file.goal.route) {
            (Some(_), Some(_)) => {
                return Err(err(
                    "goal",
                    "socket",
                    "give either `goal.socket` or `goal.route`, not both".into(),
                ))
            }
            (Some(s), None) => Goal::Socket(s),
            (None, Some(r)) if r.is_empty() => {
                return Err(err("goal", "route", "the route names no socket".into()))
            }
            (None, Some(r)) => Goal::Route(r),
            (None, None) => walk.goal,
        };
        if let Some(sockets) = file.sockets {
            if sockets.is_empty() {
                return Err(err("", "sockets", "the socket list is empty".into()));
            }
            walk.sockets = Some(sockets);
        }
        if let Some(n) = file.max_steps {
            if n == 0 {
                return Err(err("", "max_steps", "must be at least 1".into()));
            }
            walk.max_steps = n;
        }

        let st = &file.step;
        let d = StepSettings::default();
        walk.step = StepSettings {
            lift: positive("step", "lift_m", st.lift_m)?.unwrap_or(d.lift),
            approach: positive("step", "approach_m", st.approach_m)?.unwrap_or(d.approach),
            line_speed: positive("step", "line_speed_m_s", st.line_speed_m_s)?
                .unwrap_or(d.line_speed),
            profile: match st.profile {
                Some(ProfileName::Trapezoid) => Profile::Trapezoid,
                Some(ProfileName::Quintic) => Profile::Quintic,
                None => d.profile,
            },
            joint_limits: JointLimits {
                velocity: positive("step", "joint_velocity_rad_s", st.joint_velocity_rad_s)?
                    .unwrap_or(d.joint_limits.velocity),
                acceleration: positive(
                    "step",
                    "joint_acceleration_rad_s2",
                    st.joint_acceleration_rad_s2,
                )?
                .unwrap_or(d.joint_limits.acceleration),
            },
            ..d
        };
        if let Some(v) = positive("step", "settle_s", st.settle_s)? {
            walk.settle = v;
        }
        if let Some(v) = positive("step", "hold_s", st.hold_s)? {
            walk.hold = v;
        }

        let sd = SafetySettings::default();
        let via_heights = match &file.safety.via_heights_m {
            Some(v) if v.is_empty() || v.iter().any(|h| !(h.is_finite() && *h >= 0.0)) => {
                return Err(err(
                    "safety",
                    "via_heights_m",
                    "must be a non-empty list of heights >= 0".into(),
                ))
            }
            Some(v) => v.clone(),
            None => sd.via_heights.clone(),
        };
        walk.safety = SafetySettings {
            margin: positive("safety", "clearance_mm", file.safety.clearance_mm)?
                .map_or(sd.margin, |v| v / 1000.0),
            self_margin: positive("safety", "self_clearance_mm", file.safety.self_clearance_mm)?
                .map_or(sd.self_margin, |v| v / 1000.0),
            via_heights,
            ..sd
        };
        if let Some(v) = positive("capture", "position_mm", file.capture.position_mm)? {
            walk.capture_position_mm = v;
        }
        if let Some(v) = positive("capture", "orientation_deg", file.capture.orientation_deg)? {
            walk.capture_orientation_deg = v;
        }
        if let Some(v) = file.capture.retries {
            walk.capture_retries = v;
        }
        if let Some(v) = positive(
            "capture",
            "correction_range_mm",
            file.capture.correction_range_mm,
        )? {
            walk.correction_range_mm = v;
        }
        if let Some(v) = positive(
            "capture",
            "correction_range_deg",
            file.capture.correction_range_deg,
        )? {
            walk.correction_range_deg = v;
        }
        if let Some(p) = &file.perturb {
            let non_negative = |key: &str, v: Option<f64>| -> Result<f64, ScenarioError> {
                match v {
                    Some(x) if !(x.is_finite() && x >= 0.0) => Err(err(
                        "perturb",
                        key,
                        format!("must be a number >= 0, got {x}"),
                    )),
                    other => Ok(other.unwrap_or(0.0)),
                }
            };
            walk.perturb = Some(crate::sim::Perturbation {
                seed: p.seed.unwrap_or(0),
                socket_position: non_negative("socket_position_mm", p.socket_position_mm)? / 1000.0,
                socket_angle: non_negative("socket_angle_deg", p.socket_angle_deg)?.to_radians(),
                joint_offset: non_negative("joint_offset_deg", p.joint_offset_deg)?.to_radians(),
                gain_error: non_negative("gain_error", p.gain_error)?,
            });
        }
        walk.magnet_force_n = positive("magnet", "force_n", file.magnet.force_n)?;
        walk.magnet_torque_nm = positive("magnet", "torque_nm", file.magnet.torque_nm)?;

        let o = &file.output;
        let fps = positive("output", "fps", o.fps)?.unwrap_or(30.0);
        if let Some(v) = positive("output", "telemetry_hz", o.telemetry_hz)? {
            walk.telemetry_hz = v;
        }
        for (key, v) in [("width", o.width), ("height", o.height)] {
            if v == Some(0) {
                return Err(err("output", key, "must be at least 1 pixel".into()));
            }
        }
        let render_settings = RenderSettings {
            width: o.width.unwrap_or(640),
            height: o.height.unwrap_or(480),
            camera: o.camera.clone().unwrap_or_else(|| "overview".into()),
            compression: png::Compression::Fast,
            quality: Some(match o.quality {
                Some(QualityName::Draft) => Quality::Draft,
                Some(QualityName::High) => Quality::High,
                Some(QualityName::Default) | None => Quality::Default,
            }),
        };
        let out_dir = o.dir.clone().unwrap_or_else(|| PathBuf::from("out/walk"));
        let render = o.render.unwrap_or(true);
        walk.out_dir = Some(out_dir.clone());
        walk.render = render.then(|| (render_settings.clone(), fps));
        let (video, plots) = (o.video.unwrap_or(false), o.plots.unwrap_or(true));
        walk.video = video;
        walk.plots = plots;
        Ok(Scenario {
            path: path.to_path_buf(),
            walk,
            out_dir,
            render,
            fps,
            render_settings,
            video,
            plots,
        })
    }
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
        assert!(s.render && s.fps == 30.0);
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
    fn syntax_errors_give_the_line() {
        let e = parse("[start]\nsocket = \n").unwrap_err();
        assert_eq!(e.line, Some(2), "{e}");
    }
}

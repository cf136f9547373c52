//! Checks a whole [`WalkConfig`] against the documented ranges before any work: what scenario
//! files and the command line check on their way in, checked again for library users who build
//! a config by hand. Errors name the scenario key.

use super::bounds::{check, range, OutOfRange};
use super::walk_config::{Goal, WalkConfig};

/// A setting outside its range, or a list that cannot be used.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum ConfigError {
    /// A number outside its range.
    #[error("`{key}` {source}")]
    OutOfRange {
        /// Scenario key.
        key: &'static str,
        /// The range and the value.
        source: OutOfRange,
    },
    /// A list is empty or too long.
    #[error("`{key}` must list between {min} and {max} entries, got {len}")]
    ListLength {
        /// Scenario key.
        key: &'static str,
        /// Fewest entries.
        min: usize,
        /// Most entries.
        max: usize,
        /// Entries given.
        len: usize,
    },
}

fn num(key: &'static str, v: f64) -> Result<(), ConfigError> {
    check(key, v)
        .map(|_| ())
        .map_err(|source| ConfigError::OutOfRange { key, source })
}

fn list(key: &'static str, len: usize) -> Result<(), ConfigError> {
    let r = range(key);
    let (min, max) = (r.min as usize, r.max as usize);
    if len < min || len > max {
        return Err(ConfigError::ListLength { key, min, max, len });
    }
    Ok(())
}

/// Checks every bounded setting of `cfg`.
pub fn validate(cfg: &WalkConfig) -> Result<(), ConfigError> {
    num("max_steps", cfg.max_steps as f64)?;
    if let Some(s) = &cfg.sockets {
        list("sockets", s.len())?;
    }
    if let Goal::Route(r) = &cfg.goal {
        list("goal.route", r.len())?;
    }
    num("planning.budget_s", cfg.planning_budget_s)?;
    let s = &cfg.step;
    num("step.lift_m", s.lift_m)?;
    num("step.approach_m", s.approach_m)?;
    num("step.line_speed_m_s", s.line_speed_m_s)?;
    num("step.joint_velocity_rad_s", s.joint_velocity_rad_s)?;
    num(
        "step.joint_acceleration_rad_s2",
        s.joint_acceleration_rad_s2,
    )?;
    num(
        "step.blend_acceleration_rad_s2",
        s.blend_acceleration_rad_s2,
    )?;
    num("step.settle_s", s.settle_s)?;
    num("step.hold_s", s.hold_s)?;
    let f = &cfg.safety;
    num("safety.clearance_mm", f.clearance_m * 1000.0)?;
    num("safety.self_clearance_mm", f.self_clearance_m * 1000.0)?;
    if f.via_heights_m.is_empty() || f.via_heights_m.len() > 16 {
        return Err(ConfigError::ListLength {
            key: "safety.via_heights_m",
            min: 1,
            max: 16,
            len: f.via_heights_m.len(),
        });
    }
    for h in &f.via_heights_m {
        num("safety.via_heights_m", *h)?;
    }
    validate_capture(cfg)?;
    if let Some(p) = &cfg.perturb {
        num("perturb.seed", p.seed as f64)?;
        num("perturb.socket_position_mm", p.socket_position * 1000.0)?;
        num("perturb.socket_angle_deg", p.socket_angle.to_degrees())?;
        num("perturb.joint_offset_deg", p.joint_offset.to_degrees())?;
        num("perturb.gain_error", p.gain_error)?;
    }
    if let Some(v) = cfg.magnet.force_n {
        num("magnet.force_n", v)?;
    }
    if let Some(v) = cfg.magnet.torque_nm {
        num("magnet.torque_nm", v)?;
    }
    validate_output(cfg)
}

fn validate_capture(cfg: &WalkConfig) -> Result<(), ConfigError> {
    let c = &cfg.capture;
    num("capture.position_mm", c.position_m * 1000.0)?;
    num("capture.orientation_deg", c.orientation_rad.to_degrees())?;
    num("capture.retries", c.retries as f64)?;
    num("capture.correction_range_mm", c.correction_range_m * 1000.0)?;
    num(
        "capture.correction_range_deg",
        c.correction_range_rad.to_degrees(),
    )?;
    num("capture.look_s", c.look_s)
}

fn validate_output(cfg: &WalkConfig) -> Result<(), ConfigError> {
    let o = &cfg.output;
    num("output.telemetry_hz", o.telemetry_hz)?;
    num("output.telemetry_hz", o.clearance_hz)?;
    num("output.max_frames", o.max_frames as f64)?;
    num(
        "output.max_output_mib",
        o.max_output_bytes as f64 / 1048576.0,
    )?;
    if let Some(fr) = &o.frames {
        num("output.fps", fr.fps)?;
        num("output.width", f64::from(fr.width))?;
        num("output.height", f64::from(fr.height))?;
        num("output.render_contexts", fr.contexts as f64)?;
        num("output.child_timeout_s", fr.child_timeout_s)?;
    }
    Ok(())
}

//! Checks a whole [`WalkConfig`] against the documented ranges before any work: what scenario
//! files and the command line check on their way in, checked again for library users who build
//! a config by hand. Errors name the scenario key.

use super::bounds::{check, OutOfRange, RangeKey};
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

fn num(key: RangeKey, v: f64) -> Result<(), ConfigError> {
    check(key, v)
        .map(|_| ())
        .map_err(|source| ConfigError::OutOfRange {
            key: key.as_str(),
            source,
        })
}

fn list(key: RangeKey, len: usize) -> Result<(), ConfigError> {
    let r = key.range();
    let (min, max) = (r.min as usize, r.max as usize);
    if len < min || len > max {
        return Err(ConfigError::ListLength {
            key: key.as_str(),
            min,
            max,
            len,
        });
    }
    Ok(())
}

/// Checks every bounded setting of `cfg`.
pub fn validate(cfg: &WalkConfig) -> Result<(), ConfigError> {
    num(RangeKey::MaxSteps, cfg.max_steps as f64)?;
    if let Some(s) = &cfg.sockets {
        list(RangeKey::Sockets, s.len())?;
    }
    if let Goal::Route(r) = &cfg.goal {
        list(RangeKey::GoalRoute, r.len())?;
    }
    num(RangeKey::PlanningMaxPlans, cfg.planning_max_plans as f64)?;
    num(RangeKey::PlanningBudgetS, cfg.planning_budget_s)?;
    validate_step(cfg)?;
    validate_safety(cfg)?;
    validate_capture(cfg)?;
    validate_perturb(cfg)?;
    validate_servo(cfg)?;
    if let Some(v) = cfg.magnet.force_n {
        num(RangeKey::MagnetForceN, v)?;
    }
    if let Some(v) = cfg.magnet.torque_nm {
        num(RangeKey::MagnetTorqueNm, v)?;
    }
    validate_output(cfg)
}

fn validate_step(cfg: &WalkConfig) -> Result<(), ConfigError> {
    let s = &cfg.step;
    num(RangeKey::StepLiftM, s.lift_m)?;
    num(RangeKey::StepApproachM, s.approach_m)?;
    num(RangeKey::StepLineSpeedMS, s.line_speed_m_s)?;
    num(RangeKey::StepJointVelocityRadS, s.joint_velocity_rad_s)?;
    num(
        RangeKey::StepJointAccelerationRadS2,
        s.joint_acceleration_rad_s2,
    )?;
    num(
        RangeKey::StepBlendAccelerationRadS2,
        s.blend_acceleration_rad_s2,
    )?;
    num(RangeKey::StepSettleS, s.settle_s)?;
    num(RangeKey::StepHoldS, s.hold_s)
}

fn validate_safety(cfg: &WalkConfig) -> Result<(), ConfigError> {
    let f = &cfg.safety;
    num(RangeKey::SafetyClearanceMm, f.clearance_m * 1000.0)?;
    num(RangeKey::SafetySelfClearanceMm, f.self_clearance_m * 1000.0)?;
    if f.via_heights_m.is_empty() || f.via_heights_m.len() > 16 {
        return Err(ConfigError::ListLength {
            key: RangeKey::SafetyViaHeightsM.as_str(),
            min: 1,
            max: 16,
            len: f.via_heights_m.len(),
        });
    }
    for h in &f.via_heights_m {
        num(RangeKey::SafetyViaHeightsM, *h)?;
    }
    Ok(())
}

fn validate_perturb(cfg: &WalkConfig) -> Result<(), ConfigError> {
    let Some(p) = &cfg.perturb else {
        return Ok(());
    };
    num(RangeKey::PerturbSeed, p.seed as f64)?;
    num(
        RangeKey::PerturbSocketPositionMm,
        p.socket_position * 1000.0,
    )?;
    num(RangeKey::PerturbSocketAngleDeg, p.socket_angle.to_degrees())?;
    num(RangeKey::PerturbJointOffsetDeg, p.joint_offset.to_degrees())?;
    num(RangeKey::PerturbGainError, p.gain_error)?;
    num(
        RangeKey::PerturbCameraPositionMm,
        p.camera_position * 1000.0,
    )?;
    num(RangeKey::PerturbCameraAngleDeg, p.camera_angle.to_degrees())?;
    num(RangeKey::PerturbPixelNoise, p.pixel_noise)
}

fn validate_servo(cfg: &WalkConfig) -> Result<(), ConfigError> {
    let s = &cfg.servo;
    for (key, v) in [
        (RangeKey::ServoControlHz, s.control_hz),
        (RangeKey::ServoDelayS, s.delay_s),
        (RangeKey::CaptureCameraHz, cfg.capture.camera_hz),
        (RangeKey::ServoTorqueLimitNm, s.torque_limit_nm),
        (
            RangeKey::ServoEncoderNoiseDeg,
            s.encoder_noise_rad.map(f64::to_degrees),
        ),
        (
            RangeKey::ServoEncoderResolutionDeg,
            s.encoder_resolution_rad.map(f64::to_degrees),
        ),
    ] {
        if let Some(v) = v {
            num(key, v)?;
        }
    }
    Ok(())
}

fn validate_capture(cfg: &WalkConfig) -> Result<(), ConfigError> {
    let c = &cfg.capture;
    num(RangeKey::CapturePositionMm, c.position_m * 1000.0)?;
    num(
        RangeKey::CaptureOrientationDeg,
        c.orientation_rad.to_degrees(),
    )?;
    num(RangeKey::CaptureRetries, c.retries as f64)?;
    num(
        RangeKey::CaptureCorrectionRangeMm,
        c.correction_range_m * 1000.0,
    )?;
    num(
        RangeKey::CaptureCorrectionRangeDeg,
        c.correction_range_rad.to_degrees(),
    )?;
    num(RangeKey::CaptureLookS, c.look_s)?;
    num(RangeKey::CaptureLooks, c.looks as f64)?;
    num(RangeKey::CaptureCameraWidth, f64::from(c.camera_size.0))?;
    num(RangeKey::CaptureCameraHeight, f64::from(c.camera_size.1))?;
    num(RangeKey::CaptureCameraLatencyS, c.camera_latency_s)
}

fn validate_output(cfg: &WalkConfig) -> Result<(), ConfigError> {
    let o = &cfg.output;
    num(RangeKey::OutputTelemetryHz, o.telemetry_hz)?;
    num(RangeKey::OutputTelemetryHz, o.clearance_hz)?;
    num(RangeKey::OutputMaxFrames, o.max_frames as f64)?;
    num(
        RangeKey::OutputMaxOutputMib,
        o.max_output_bytes as f64 / 1048576.0,
    )?;
    if let Some(fr) = &o.frames {
        num(RangeKey::OutputFps, fr.fps)?;
        num(RangeKey::OutputWidth, f64::from(fr.width))?;
        num(RangeKey::OutputHeight, f64::from(fr.height))?;
        num(RangeKey::OutputRenderContexts, fr.contexts as f64)?;
        num(RangeKey::OutputChildTimeoutS, fr.child_timeout_s)?;
    }
    Ok(())
}

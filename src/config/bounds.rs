//! The documented range of every number a run takes — rates, durations, sizes, speeds,
//! counts — checked before any work. One table serves the scenario files, the command line and
//! library users; README's scenario reference lists the same ranges (a test compares them).
//! A setting is named by a [`RangeKey`], so a key that is not in the table does not compile;
//! its text ([`RangeKey::as_str`]) is the scenario key (dotted), or the sweep flag for
//! sweep-only settings, as messages and README write it.

/// The range of one setting.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Range {
    /// The setting.
    pub key: RangeKey,
    /// Smallest value.
    pub min: f64,
    /// Whether `min` itself is excluded.
    pub min_open: bool,
    /// Largest value (always included).
    pub max: f64,
    /// Unit, as README writes it.
    pub unit: &'static str,
}

const fn closed(key: RangeKey, min: f64, max: f64, unit: &'static str) -> Range {
    Range {
        key,
        min,
        min_open: false,
        max,
        unit,
    }
}

const fn open(key: RangeKey, min: f64, max: f64, unit: &'static str) -> Range {
    Range {
        key,
        min,
        min_open: true,
        max,
        unit,
    }
}

/// The table: each line a [`RangeKey`] variant, `closed` or `open` (at its minimum), the key's
/// text, the minimum, the maximum and the unit. It defines the enum, its text and its range in
/// one place, so no key lacks a range.
macro_rules! ranges {
    ($($variant:ident = $kind:ident($key:literal, $min:expr, $max:expr, $unit:literal);)*) => {
        /// A setting with a documented range: the scenario key (dotted), or the sweep flag for
        /// sweep-only settings.
        #[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
        pub enum RangeKey {
            $(
                #[doc = concat!("`", $key, "`")]
                $variant,
            )*
        }

        impl RangeKey {
            /// Every key, in the table's order.
            pub const ALL: &'static [RangeKey] = &[$(RangeKey::$variant),*];

            /// The key as scenario files, messages and README write it (`output.max_frames`,
            /// `--runs`).
            pub const fn as_str(self) -> &'static str {
                match self {
                    $(RangeKey::$variant => $key,)*
                }
            }

            /// Its range.
            pub const fn range(self) -> Range {
                match self {
                    $(RangeKey::$variant => $kind(self, $min, $max, $unit),)*
                }
            }
        }
    };
}

impl std::fmt::Display for RangeKey {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.as_str())
    }
}

/// Largest seed: seeds stay below 2^53, so they fit JSON numbers and TOML integers exactly.
pub const MAX_SEED: u64 = (1 << 53) - 1;

ranges! {
    MaxSteps = closed("max_steps", 1.0, 64.0, "steps");
    Sockets = closed("sockets", 1.0, 10_000.0, "names");
    GoalRoute = closed("goal.route", 1.0, 1_000.0, "sockets");
    StepLiftM = open("step.lift_m", 0.0, 0.5, "m");
    StepApproachM = open("step.approach_m", 0.0, 0.5, "m");
    StepLineSpeedMS = closed("step.line_speed_m_s", 0.001, 1.0, "m/s");
    StepJointVelocityRadS = closed("step.joint_velocity_rad_s", 0.01, 10.0, "rad/s");
    StepJointAccelerationRadS2 = closed("step.joint_acceleration_rad_s2", 0.01, 100.0, "rad/s²");
    StepBlendAccelerationRadS2 = closed("step.blend_acceleration_rad_s2", 0.01, 100.0, "rad/s²");
    StepSettleS = closed("step.settle_s", 0.0, 60.0, "s");
    StepHoldS = closed("step.hold_s", 0.0, 60.0, "s");
    PlanningMaxPlans = closed("planning.max_plans", 1.0, 100000.0, "steps");
    PlanningBudgetS = open("planning.budget_s", 0.0, 3600.0, "s");
    SafetyClearanceMm = closed("safety.clearance_mm", 0.0, 100.0, "mm");
    SafetySelfClearanceMm = closed("safety.self_clearance_mm", 0.0, 100.0, "mm");
    SafetyViaHeightsM = closed("safety.via_heights_m", 0.0, 1.0, "m");
    CapturePositionMm = open("capture.position_mm", 0.0, 100.0, "mm");
    CaptureOrientationDeg = open("capture.orientation_deg", 0.0, 90.0, "deg");
    CaptureRetries = closed("capture.retries", 0.0, 10.0, "retries");
    CaptureCorrectionRangeMm = closed("capture.correction_range_mm", 0.0, 500.0, "mm");
    CaptureCorrectionRangeDeg = closed("capture.correction_range_deg", 0.0, 90.0, "deg");
    CaptureLookS = closed("capture.look_s", 0.0, 10.0, "s");
    CaptureLooks = closed("capture.looks", 1.0, 10.0, "looks");
    CaptureCameraWidth = closed("capture.camera_width", 16.0, 4096.0, "px");
    CaptureCameraHeight = closed("capture.camera_height", 16.0, 4096.0, "px");
    PerturbSeed = closed("perturb.seed", 0.0, MAX_SEED as f64, "integer");
    PerturbSocketPositionMm = closed("perturb.socket_position_mm", 0.0, 100.0, "mm");
    PerturbSocketAngleDeg = closed("perturb.socket_angle_deg", 0.0, 45.0, "deg");
    PerturbJointOffsetDeg = closed("perturb.joint_offset_deg", 0.0, 10.0, "deg");
    PerturbGainError = closed("perturb.gain_error", 0.0, 0.9, "fraction");
    PerturbCameraPositionMm = closed("perturb.camera_position_mm", 0.0, 50.0, "mm");
    PerturbCameraAngleDeg = closed("perturb.camera_angle_deg", 0.0, 10.0, "deg");
    PerturbPixelNoise = closed("perturb.pixel_noise", 0.0, 64.0, "gray levels");
    MagnetForceN = open("magnet.force_n", 0.0, 1e6, "N");
    ServoControlHz = closed("servo.control_hz", 1.0, 100_000.0, "Hz");
    ServoTorqueLimitNm = open("servo.torque_limit_nm", 0.0, 1e4, "N·m");
    ServoEncoderNoiseDeg = closed("servo.encoder_noise_deg", 0.0, 1.0, "deg");
    ServoEncoderResolutionDeg = closed("servo.encoder_resolution_deg", 0.0, 1.0, "deg");
    CaptureCameraLatencyS = closed("capture.camera_latency_s", 0.0, 1.0, "s");
    CaptureCameraHz = closed("capture.camera_hz", 0.1, 1000.0, "Hz");
    ServoDelayS = closed("servo.delay_s", 0.0, 1.0, "s");
    MagnetTorqueNm = open("magnet.torque_nm", 0.0, 1e6, "N·m");
    OutputFps = open("output.fps", 0.0, 1000.0, "frames per simulated second");
    OutputWidth = closed("output.width", 1.0, 8192.0, "px");
    OutputHeight = closed("output.height", 1.0, 8192.0, "px");
    OutputTelemetryHz = open("output.telemetry_hz", 0.0, 1000.0, "rows per simulated second");
    OutputMaxFrames = closed("output.max_frames", 1.0, 10_000_000.0, "frames");
    OutputMaxOutputMib = closed("output.max_output_mib", 1.0, 1_000_000.0, "MiB");
    OutputRenderContexts = closed("output.render_contexts", 1.0, 16.0, "contexts");
    // Bounds one frame; a render worker's start-up is allowed at least 10 s
    // (`media::WORKER_STARTUP_ALLOWANCE`), or this where it is larger.
    OutputChildTimeoutS = closed("output.child_timeout_s", 0.1, 3600.0, "s");
    Runs = closed("--runs", 1.0, 100_000_000.0, "runs");
    Threads = closed("--threads", 1.0, 1024.0, "threads");
    Verify = closed("--verify", 1.0, 100_000.0, "records");
    ToleranceMm = open("--tolerance-mm", 0.0, 1000.0, "mm");
    ToleranceDeg = open("--tolerance-deg", 0.0, 180.0, "deg");
}

/// A value outside its range.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("must be {} {}, got {value}", range.describe(), range.unit)]
pub struct OutOfRange {
    /// The range broken.
    pub range: Range,
    /// The value given.
    pub value: f64,
}

impl Range {
    /// `in (0, 1000]`, `in [1, 64]`.
    pub fn describe(&self) -> String {
        let lo = if self.min_open { "(" } else { "[" };
        format!("in {lo}{}, {}]", fmt(self.min), fmt(self.max))
    }

    /// Whether `v` is finite and within the range.
    pub fn contains(&self, v: f64) -> bool {
        v.is_finite() && (v > self.min || (!self.min_open && v == self.min)) && v <= self.max
    }
}

fn fmt(v: f64) -> String {
    if v == MAX_SEED as f64 {
        "2^53 - 1".into()
    } else if v.abs() >= 1e5 {
        format!("{v:e}")
    } else {
        format!("{v}")
    }
}

/// Checks `value` against `key`'s range.
pub fn check(key: RangeKey, value: f64) -> Result<f64, OutOfRange> {
    let range = key.range();
    if range.contains(value) {
        Ok(value)
    } else {
        Err(OutOfRange { range, value })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ranges_refuse_nan_infinity_and_their_open_ends() {
        let fps = RangeKey::OutputFps.range();
        assert!(!fps.contains(f64::NAN) && !fps.contains(f64::INFINITY));
        assert!(!fps.contains(0.0) && fps.contains(1e-3) && fps.contains(1000.0));
        assert!(!fps.contains(1000.1) && !fps.contains(-1.0));
        let hold = RangeKey::StepHoldS.range();
        assert!(hold.contains(0.0) && !hold.contains(-1e-9));
        assert_eq!(
            check(RangeKey::OutputFps, 1e9).unwrap_err().to_string(),
            "must be in (0, 1000] frames per simulated second, got 1000000000"
        );
    }

    #[test]
    fn every_key_is_unique_and_names_its_own_range() {
        for (i, k) in RangeKey::ALL.iter().enumerate() {
            assert!(
                RangeKey::ALL[i + 1..]
                    .iter()
                    .all(|o| o.as_str() != k.as_str()),
                "{k} twice"
            );
            let r = k.range();
            assert_eq!(r.key, *k);
            assert!(r.min <= r.max, "{k}");
        }
    }
}

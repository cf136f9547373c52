//! The documented range of every number a run takes — rates, durations, sizes, speeds,
//! counts — checked before any work. One table serves the scenario files, the command line and
//! library users; README's scenario reference lists the same ranges (a test compares them).

/// The range of one setting.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Range {
    /// The scenario key (dotted), or the sweep flag for sweep-only settings.
    pub key: &'static str,
    /// Smallest value.
    pub min: f64,
    /// Whether `min` itself is excluded.
    pub min_open: bool,
    /// Largest value (always included).
    pub max: f64,
    /// Unit, as README writes it.
    pub unit: &'static str,
}

const fn closed(key: &'static str, min: f64, max: f64, unit: &'static str) -> Range {
    Range {
        key,
        min,
        min_open: false,
        max,
        unit,
    }
}

const fn open(key: &'static str, min: f64, max: f64, unit: &'static str) -> Range {
    Range {
        key,
        min,
        min_open: true,
        max,
        unit,
    }
}

/// Largest seed: seeds stay below 2^53, so they fit JSON numbers and TOML integers exactly.
pub const MAX_SEED: u64 = (1 << 53) - 1;

/// Every range, by key.
pub const RANGES: &[Range] = &[
    closed("max_steps", 1.0, 64.0, "steps"),
    closed("sockets", 1.0, 10_000.0, "names"),
    closed("goal.route", 1.0, 1_000.0, "sockets"),
    open("step.lift_m", 0.0, 0.5, "m"),
    open("step.approach_m", 0.0, 0.5, "m"),
    closed("step.line_speed_m_s", 0.001, 1.0, "m/s"),
    closed("step.joint_velocity_rad_s", 0.01, 10.0, "rad/s"),
    closed("step.joint_acceleration_rad_s2", 0.01, 100.0, "rad/s²"),
    closed("step.blend_acceleration_rad_s2", 0.01, 100.0, "rad/s²"),
    closed("step.settle_s", 0.0, 60.0, "s"),
    closed("step.hold_s", 0.0, 60.0, "s"),
    open("planning.budget_s", 0.0, 3600.0, "s"),
    closed("safety.clearance_mm", 0.0, 100.0, "mm"),
    closed("safety.self_clearance_mm", 0.0, 100.0, "mm"),
    closed("safety.via_heights_m", 0.0, 1.0, "m"),
    open("capture.position_mm", 0.0, 100.0, "mm"),
    open("capture.orientation_deg", 0.0, 90.0, "deg"),
    closed("capture.retries", 0.0, 10.0, "retries"),
    closed("capture.correction_range_mm", 0.0, 500.0, "mm"),
    closed("capture.correction_range_deg", 0.0, 90.0, "deg"),
    closed("capture.look_s", 0.0, 10.0, "s"),
    closed("perturb.seed", 0.0, MAX_SEED as f64, "integer"),
    closed("perturb.socket_position_mm", 0.0, 100.0, "mm"),
    closed("perturb.socket_angle_deg", 0.0, 45.0, "deg"),
    closed("perturb.joint_offset_deg", 0.0, 10.0, "deg"),
    closed("perturb.gain_error", 0.0, 0.9, "fraction"),
    open("magnet.force_n", 0.0, 1e6, "N"),
    open("magnet.torque_nm", 0.0, 1e6, "N·m"),
    open("output.fps", 0.0, 1000.0, "frames per simulated second"),
    closed("output.width", 1.0, 8192.0, "px"),
    closed("output.height", 1.0, 8192.0, "px"),
    open(
        "output.telemetry_hz",
        0.0,
        1000.0,
        "rows per simulated second",
    ),
    closed("output.max_frames", 1.0, 10_000_000.0, "frames"),
    closed("output.max_output_mib", 1.0, 1_000_000.0, "MiB"),
    closed("output.render_contexts", 1.0, 16.0, "contexts"),
    // Bounds one frame; a render worker's start-up is allowed at least 10 s
    // (`media::WORKER_STARTUP_ALLOWANCE`), or this where it is larger.
    closed("output.child_timeout_s", 0.1, 3600.0, "s"),
    closed("--runs", 1.0, 100_000_000.0, "runs"),
    closed("--threads", 1.0, 1024.0, "threads"),
    closed("--verify", 1.0, 100_000.0, "records"),
    open("--tolerance-mm", 0.0, 1000.0, "mm"),
    open("--tolerance-deg", 0.0, 180.0, "deg"),
];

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

/// The range of `key`.
///
/// # Panics
/// When `key` is not in [`RANGES`] (a programming error, caught by the tests).
pub fn range(key: &str) -> Range {
    *RANGES
        .iter()
        .find(|r| r.key == key)
        .unwrap_or_else(|| panic!("no range for `{key}`"))
}

/// Checks `value` against `key`'s range.
pub fn check(key: &str, value: f64) -> Result<f64, OutOfRange> {
    let range = range(key);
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
        let fps = range("output.fps");
        assert!(!fps.contains(f64::NAN) && !fps.contains(f64::INFINITY));
        assert!(!fps.contains(0.0) && fps.contains(1e-3) && fps.contains(1000.0));
        assert!(!fps.contains(1000.1) && !fps.contains(-1.0));
        let hold = range("step.hold_s");
        assert!(hold.contains(0.0) && !hold.contains(-1e-9));
        assert_eq!(
            check("output.fps", 1e9).unwrap_err().to_string(),
            "must be in (0, 1000] frames per simulated second, got 1000000000"
        );
    }

    #[test]
    fn every_key_is_unique() {
        for (i, r) in RANGES.iter().enumerate() {
            assert!(
                RANGES[i + 1..].iter().all(|o| o.key != r.key),
                "{} twice",
                r.key
            );
            assert!(r.min <= r.max, "{}", r.key);
        }
    }
}

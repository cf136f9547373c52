//! Rest-to-rest time laws `s(t): [0, T] → [0, 1]` and the synchronised point-to-point move.
//!
//! - Trapezoidal velocity (linear segment with parabolic blends, LSPB): constant acceleration
//!   `A` for `t_b`, cruise at `V`, constant deceleration (Spong, *Robot Modeling and Control*,
//!   §5.5.2). Falls back to a triangle when `V` is never reached.
//! - Quintic (minimum jerk): `s = 10τ³ − 15τ⁴ + 6τ⁵`, zero velocity and acceleration at both
//!   ends; peak `ṡ = 1.875/T`, peak `s̈ = 10/√3 /T²`.

use super::{check_limits, check_waypoints, JointLimits, JointTrajectory, TrajectoryError};

/// Which time law a move uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[cfg_attr(feature = "clap", derive(clap::ValueEnum))]
#[serde(rename_all = "lowercase")]
pub enum Profile {
    /// Trapezoidal velocity (LSPB).
    #[default]
    Trapezoid,
    /// Quintic polynomial (minimum jerk).
    Quintic,
}

/// A normalised rest-to-rest time law.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TimeLaw {
    profile: Profile,
    /// Duration, s.
    duration: f64,
    /// Blend (acceleration) time of the trapezoid, s.
    blend: f64,
}

/// Largest normalised limit (1/s, 1/s²) a move uses, so that `s̈` of a tiny move, about the
/// square of it, stays finite.
const NORMALISED_LIMIT_CAP: f64 = 1e300;

const QUINTIC_PEAK_VEL: f64 = 1.875;
/// 10/√3: peak of |d²s/dτ²| for the quintic.
const QUINTIC_PEAK_ACC: f64 = 5.773_502_691_896_258;

impl TimeLaw {
    /// The fastest law from 0 to 1 with `|ṡ| ≤ v_max` (1/s) and `|s̈| ≤ a_max` (1/s²).
    pub fn fastest(profile: Profile, v_max: f64, a_max: f64) -> Self {
        match profile {
            Profile::Trapezoid => {
                if v_max * v_max / a_max >= 1.0 {
                    let blend = (1.0 / a_max).sqrt();
                    TimeLaw {
                        profile,
                        duration: 2.0 * blend,
                        blend,
                    }
                } else {
                    let blend = v_max / a_max;
                    TimeLaw {
                        profile,
                        duration: 1.0 / v_max + blend,
                        blend,
                    }
                }
            }
            Profile::Quintic => {
                let duration = (QUINTIC_PEAK_VEL / v_max).max((QUINTIC_PEAK_ACC / a_max).sqrt());
                TimeLaw {
                    profile,
                    duration,
                    blend: 0.0,
                }
            }
        }
    }

    /// The same law stretched to last at least `duration` seconds. Peak `ṡ` (1/s) and `s̈`
    /// (1/s²) only drop: by `k` and `k²` for a trapezoid stretched `k` times (its blend fraction
    /// is kept). A `duration` that is not longer, or not finite (NaN, ∞), leaves the law as it
    /// is. A law of duration 0 s (a zero move) becomes a triangle of the given duration.
    pub fn stretched_to(self, duration: f64) -> Self {
        if !(duration.is_finite() && duration > self.duration) {
            return self;
        }
        if self.duration <= 0.0 {
            return TimeLaw {
                duration,
                blend: 0.5 * duration,
                ..self
            };
        }
        match self.profile {
            Profile::Trapezoid => {
                // Keep the blend fraction: V and A both drop.
                let k = duration / self.duration;
                TimeLaw {
                    duration,
                    blend: self.blend * k,
                    ..self
                }
            }
            Profile::Quintic => TimeLaw { duration, ..self },
        }
    }

    /// Duration, s.
    pub fn duration(&self) -> f64 {
        self.duration
    }

    /// `(s, ṡ, s̈)` at time `t` (clamped to `[0, T]`).
    pub fn eval(&self, t: f64) -> (f64, f64, f64) {
        let big_t = self.duration;
        if big_t <= 0.0 {
            return (1.0, 0.0, 0.0);
        }
        let t = t.clamp(0.0, big_t);
        match self.profile {
            Profile::Trapezoid => {
                let tb = self.blend;
                let v = 1.0 / (big_t - tb);
                let a = v / tb;
                if t < tb {
                    (0.5 * a * t * t, a * t, a)
                } else if t <= big_t - tb {
                    (0.5 * a * tb * tb + v * (t - tb), v, 0.0)
                } else {
                    let r = big_t - t;
                    (1.0 - 0.5 * a * r * r, a * r, -a)
                }
            }
            Profile::Quintic => {
                let tau = t / big_t;
                let (t2, t3) = (tau * tau, tau * tau * tau);
                let s = t3 * (10.0 - 15.0 * tau + 6.0 * t2);
                let ds = 30.0 * t2 * (1.0 - 2.0 * tau + t2) / big_t;
                let dds = 60.0 * tau * (1.0 - 3.0 * tau + 2.0 * t2) / (big_t * big_t);
                (s, ds, dds)
            }
        }
    }
}

/// A straight line in joint space from `start` to `goal`, all joints on one time law, so they
/// start and stop together (time-synchronised). The joint that needs longest sets the pace.
#[derive(Debug, Clone, PartialEq)]
pub struct PointToPoint {
    start: Vec<f64>,
    delta: Vec<f64>,
    law: TimeLaw,
}

impl PointToPoint {
    /// The fastest synchronised move from `start` to `goal` (rad) within `limits`.
    ///
    /// A zero move has duration 0 s; any other move, however tiny, has a finite positive
    /// duration (the normalised limits are capped at 1e300 so that moves of
    /// sub-normal size do not overflow them). Limits so small that the duration overflows are
    /// [`TrajectoryError::DurationNotFinite`]; durations are otherwise not bounded here.
    pub fn new(
        start: &[f64],
        goal: &[f64],
        limits: &[JointLimits],
        profile: Profile,
    ) -> Result<Self, TrajectoryError> {
        let n = check_waypoints(&[start, goal])?;
        check_limits(limits, n)?;
        let delta: Vec<f64> = goal.iter().zip(start).map(|(g, s)| g - s).collect();
        // Normalised limits: |ṡ|·|Δq_i| ≤ v_i and |s̈|·|Δq_i| ≤ a_i for every joint.
        let mut v_max = f64::INFINITY;
        let mut a_max = f64::INFINITY;
        for (d, l) in delta.iter().zip(limits) {
            if d.abs() > 0.0 {
                v_max = v_max.min(l.velocity / d.abs()).min(NORMALISED_LIMIT_CAP);
                a_max = a_max
                    .min(l.acceleration / d.abs())
                    .min(NORMALISED_LIMIT_CAP);
            }
        }
        let law = if v_max.is_finite() {
            TimeLaw::fastest(profile, v_max, a_max)
        } else {
            TimeLaw {
                profile,
                duration: 0.0,
                blend: 0.0,
            }
        };
        if !law.duration.is_finite() {
            return Err(TrajectoryError::DurationNotFinite);
        }
        Ok(Self {
            start: start.to_vec(),
            delta,
            law,
        })
    }

    /// The same move made to last at least `duration` seconds (see [`TimeLaw::stretched_to`]:
    /// peak speed and acceleration only drop).
    pub fn stretched_to(mut self, duration: f64) -> Self {
        self.law = self.law.stretched_to(duration);
        self
    }
}

impl JointTrajectory for PointToPoint {
    fn duration(&self) -> f64 {
        self.law.duration()
    }

    fn position(&self, t: f64) -> Vec<f64> {
        let (s, _, _) = self.law.eval(t);
        self.start
            .iter()
            .zip(&self.delta)
            .map(|(q, d)| q + s * d)
            .collect()
    }

    fn velocity(&self, t: f64) -> Vec<f64> {
        let (_, ds, _) = self.law.eval(t);
        self.delta.iter().map(|d| ds * d).collect()
    }

    /// `s̈(t)·Δq`, rad/s². For the trapezoid the corners belong to the cruise phase (0) and
    /// `t = 0` / `t = T` to the blends (`±A`).
    fn acceleration(&self, t: f64) -> Vec<f64> {
        let (_, _, dds) = self.law.eval(t);
        self.delta.iter().map(|d| dds * d).collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn laws_go_from_zero_to_one_within_limits() {
        for profile in [Profile::Trapezoid, Profile::Quintic] {
            for (v, a) in [(0.5, 2.0), (3.0, 1.0), (1.0, 1.0)] {
                let law = TimeLaw::fastest(profile, v, a);
                assert_relative_eq!(law.eval(0.0).0, 0.0);
                assert_relative_eq!(law.eval(law.duration()).0, 1.0, epsilon = 1e-12);
                for k in 0..=1000 {
                    let (_, ds, dds) = law.eval(law.duration() * k as f64 / 1000.0);
                    assert!(ds <= v * (1.0 + 1e-9) && dds.abs() <= a * (1.0 + 1e-9));
                }
            }
        }
    }
}

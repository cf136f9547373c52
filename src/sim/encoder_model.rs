//! The joint encoders as on orbit: each reading is the true angle plus the perturbation's bias,
//! plus Gaussian noise drawn for that joint at that physics step, rounded to the encoder's
//! resolution. The noise is a function of (seed, physics step, joint) — a SplitMix64 hash
//! turned normal by Box–Muller — so a reading is the same however often it is taken, and a run
//! is the same on every machine.

/// Noise and resolution of the encoders (both 0: ideal, the reading is the biased angle).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct EncoderModel {
    /// Standard deviation of each reading's noise, rad.
    pub noise_rad: f64,
    /// Resolution: a reading is a whole multiple of this, rad (0: continuous).
    pub resolution_rad: f64,
    /// Seed of the noise.
    pub seed: u64,
}

/// SplitMix64's finaliser: a well-mixed 64-bit hash of `x`.
fn mix(mut x: u64) -> u64 {
    x = x.wrapping_add(0x9e37_79b9_7f4a_7c15);
    x = (x ^ (x >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    x = (x ^ (x >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    x ^ (x >> 31)
}

/// A uniform in (0, 1] from a hash.
fn unit(h: u64) -> f64 {
    ((h >> 11) as f64 + 1.0) / (1u64 << 53) as f64
}

impl EncoderModel {
    /// Whether readings are the biased angles themselves.
    pub fn is_ideal(&self) -> bool {
        self.noise_rad == 0.0 && self.resolution_rad == 0.0
    }

    /// The reading of joint `joint` whose biased true angle is `angle` (rad), at physics step
    /// `tick`.
    pub fn read(&self, angle: f64, tick: u64, joint: usize) -> f64 {
        let mut v = angle;
        if self.noise_rad > 0.0 {
            let h = mix(self.seed ^ mix(tick ^ mix(joint as u64 + 1)));
            let (u1, u2) = (unit(h), unit(mix(h)));
            v += self.noise_rad * (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos();
        }
        if self.resolution_rad > 0.0 {
            v = (v / self.resolution_rad).round() * self.resolution_rad;
        }
        v
    }
}

#[cfg(test)]
mod tests {
    use super::EncoderModel;

    #[test]
    fn readings_are_whole_counts_with_the_noise_asked_for_and_the_same_when_read_again() {
        let enc = EncoderModel {
            noise_rad: 1e-3,
            resolution_rad: 0.0,
            seed: 4,
        };
        let n = 20_000;
        let errs: Vec<f64> = (0..n).map(|t| enc.read(0.5, t, 2) - 0.5).collect();
        let mean = errs.iter().sum::<f64>() / n as f64;
        let sd = (errs.iter().map(|e| (e - mean).powi(2)).sum::<f64>() / n as f64).sqrt();
        assert!(mean.abs() < 5e-5 && (sd - 1e-3).abs() < 5e-5, "{mean} {sd}");
        assert_eq!(enc.read(0.5, 17, 2), enc.read(0.5, 17, 2));
        assert_ne!(
            enc.read(0.5, 17, 2),
            enc.read(0.5, 17, 3),
            "each joint its own noise"
        );
        assert_ne!(
            enc.read(0.5, 17, 2),
            EncoderModel { seed: 5, ..enc }.read(0.5, 17, 2)
        );
        let counts = EncoderModel {
            noise_rad: 0.0,
            resolution_rad: 1e-4,
            seed: 0,
        };
        for a in [0.12345678, -1.00004999, 3.0] {
            let r = counts.read(a, 0, 0);
            assert!((r / 1e-4 - (r / 1e-4).round()).abs() < 1e-6, "{r}");
            assert!((r - a).abs() <= 0.5e-4 + 1e-12, "{a} read {r}");
        }
        assert!(EncoderModel::default().is_ideal());
        assert_eq!(EncoderModel::default().read(0.7, 3, 1), 0.7);
    }
}

//! The targets of a six-joint closed form as the redundant joint turns:
//! `H(r) = H₀ + cos r·H_c + sin r·H_s` ([the IK guide](crate::ik_guide), §4), so that a sample
//! costs one `sin_cos` and a few dozen multiplications.

use nalgebra::{Isometry3, Matrix3, Vector3};

use super::rigid::Rigid;

/// `H(r) = H₀ + cos r·H_c + sin r·H_s` (module documentation).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Family {
    r: [Matrix3<f64>; 3],
    t: [Vector3<f64>; 3],
}

impl Family {
    /// The family of `h`, which must be of the form of the module documentation (a product of
    /// fixed transforms and one turn by `±r` about a fixed line).
    pub fn new(h: impl Fn(f64) -> Isometry3<f64>) -> Family {
        let [f0, f1, f2] = [0.0, std::f64::consts::FRAC_PI_2, std::f64::consts::PI]
            .map(|r| Rigid::from_isometry(&h(r)));
        // r = 0: H₀ + H_c; r = π/2: H₀ + H_s; r = π: H₀ − H_c.
        let r0 = (f0.r + f2.r) * 0.5;
        let t0 = (f0.t + f2.t) * 0.5;
        Family {
            r: [r0, (f0.r - f2.r) * 0.5, f1.r - r0],
            t: [t0, (f0.t - f2.t) * 0.5, f1.t - t0],
        }
    }

    /// `H(r)`.
    #[inline]
    pub fn at(&self, r: f64) -> Rigid {
        let (s, c) = r.sin_cos();
        Rigid {
            r: self.r[0] + self.r[1] * c + self.r[2] * s,
            t: self.t[0] + self.t[1] * c + self.t[2] * s,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Point3, Translation3, Unit, UnitQuaternion};

    #[test]
    fn matches_the_product_at_any_angle() {
        let a = Isometry3::from_parts(
            Translation3::new(0.2, 0.1, -0.3),
            UnitQuaternion::from_euler_angles(0.4, 0.2, -0.9),
        );
        let axis = Unit::new_normalize(Vector3::new(0.3, -1.0, 0.5));
        let p = Vector3::new(0.05, 0.3, 0.1);
        let turn = |r: f64| {
            let q = UnitQuaternion::from_axis_angle(&axis, -r);
            Isometry3::from_parts(Translation3::from(p - q * p), q)
        };
        let h = |r: f64| (turn(r) * a).inverse();
        let fam = Family::new(h);
        let x = Vector3::new(0.4, -0.7, 0.25);
        for r in [-4.0, -1.3, 0.0, 0.6, 2.9, 7.5] {
            let f = fam.at(r);
            let want = (h(r) * Point3::from(x)).coords;
            assert!(f.apply(&x).relative_eq(&want, 1e-14, 1e-14), "r = {r}");
        }
    }
}

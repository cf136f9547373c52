//! The targets of a six-joint closed form as the redundant joint turns:
//! `H(r) = H₀ + cos r·H_c + sin r·H_s` ([the IK guide](crate::ik_guide), §4), so that a sample
//! costs one `sin_cos` and a few dozen multiplications.

use std::f64::consts::{FRAC_PI_2, PI};

use nalgebra::{Isometry3, Matrix3, Rotation3, Translation3, Vector3};

use super::geom::Rigid;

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
        let parts = |h: Isometry3<f64>| (*h.rotation.to_rotation_matrix().matrix(), h.translation);
        let [(r0, t0), (r1, t1), (r2, t2)] = [0.0, FRAC_PI_2, PI].map(|r| parts(h(r)));
        // r = 0: H₀ + H_c; r = π/2: H₀ + H_s; r = π: H₀ − H_c.
        let (rm, tm) = ((r0 + r2) * 0.5, (t0.vector + t2.vector) * 0.5);
        Family {
            r: [rm, (r0 - r2) * 0.5, r1 - rm],
            t: [tm, (t0.vector - t2.vector) * 0.5, t1.vector - tm],
        }
    }

    /// `H(r)`.
    #[inline]
    pub fn at(&self, r: f64) -> Rigid {
        let (s, c) = r.sin_cos();
        Rigid::from_parts(
            Translation3::from(self.t[0] + self.t[1] * c + self.t[2] * s),
            Rotation3::from_matrix_unchecked(self.r[0] + self.r[1] * c + self.r[2] * s),
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Point3, Unit, UnitQuaternion};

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
            let (got, want) = (fam.at(r) * Point3::from(x), h(r) * Point3::from(x));
            assert!((got - want).norm() < 1e-14, "r = {r}");
        }
    }
}

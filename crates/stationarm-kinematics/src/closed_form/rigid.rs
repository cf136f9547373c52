//! A rigid transform held as a rotation matrix and a translation: what the closed form applies
//! to points and directions many times per solve (a matrix product is cheaper than turning by
//! a quaternion).

use nalgebra::{Isometry3, Matrix3, Vector3};

/// `x ↦ R x + t`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Rigid {
    /// Rotation.
    pub r: Matrix3<f64>,
    /// Translation.
    pub t: Vector3<f64>,
}

impl Rigid {
    /// The same transform as `iso`.
    pub fn from_isometry(iso: &Isometry3<f64>) -> Rigid {
        Rigid {
            r: *iso.rotation.to_rotation_matrix().matrix(),
            t: iso.translation.vector,
        }
    }

    /// The point `x` transformed.
    #[inline]
    pub fn apply(&self, x: &Vector3<f64>) -> Vector3<f64> {
        self.r * x + self.t
    }

    /// The direction `v` turned (`R v`).
    #[inline]
    pub fn rotate(&self, v: &Vector3<f64>) -> Vector3<f64> {
        self.r * v
    }

    /// The direction `v` turned back (`Rᵀ v`).
    #[inline]
    pub fn unrotate(&self, v: &Vector3<f64>) -> Vector3<f64> {
        self.r.tr_mul(v)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Point3, UnitQuaternion};

    #[test]
    fn acts_as_the_isometry() {
        let iso = Isometry3::from_parts(
            Vector3::new(0.1, -0.4, 0.3).into(),
            UnitQuaternion::from_euler_angles(0.3, -1.1, 2.0),
        );
        let f = Rigid::from_isometry(&iso);
        let x = Vector3::new(0.7, 0.2, -0.5);
        assert!(f
            .apply(&x)
            .relative_eq(&(iso * Point3::from(x)).coords, 1e-15, 1e-15));
        assert!(f.rotate(&x).relative_eq(&(iso.rotation * x), 1e-15, 1e-15));
        let back = iso.rotation.inverse_transform_vector(&x);
        assert!(f.unrotate(&x).relative_eq(&back, 1e-15, 1e-15));
    }
}

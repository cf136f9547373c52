//! A serial chain of revolute joints: `T(q) = base · Π_i (Rot(axis_i, q_i) · then_i)`.
//!
//! This is the one representation every arm compiles to — a D-H table (standard or modified),
//! or the joints read from a MuJoCo model — and the one the IK works on. Reversing a chain
//! gives the same arm seen from its other end, so a symmetric walking arm can use either foot
//! as its base.

use nalgebra::{Isometry3, Matrix6xX, Point3, Unit, UnitQuaternion, Vector3};

/// Why a chain cannot be built or evaluated.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum ChainError {
    /// A joint's limits are NaN, or the lower one is above the upper one.
    #[error(
        "joint `{joint}`: limits ({lower}, {upper}) are not an interval (lower <= upper, no NaN)"
    )]
    BadLimits {
        /// Joint name.
        joint: String,
        /// Lower limit given, rad.
        lower: f64,
        /// Upper limit given, rad.
        upper: f64,
    },
    /// A fixed transform or axis holds NaN or infinity.
    #[error("joint `{joint}`: its axis or fixed transform is not finite")]
    NotFinite {
        /// Joint name (or `base`).
        joint: String,
    },
    /// The joint vector does not match the chain.
    #[error("joint vector has {got} values but the chain has {expected} joints")]
    DimensionMismatch {
        /// Joints of the chain.
        expected: usize,
        /// Values given.
        got: usize,
    },
}

/// One revolute joint and the fixed transform that follows it.
#[derive(Debug, Clone, PartialEq)]
pub struct Joint {
    /// Joint name (as in the MJCF model).
    pub name: String,
    /// Rotation axis, unit vector in the joint's own frame.
    pub axis: Unit<Vector3<f64>>,
    /// Lower and upper position limits, radians; `(-∞, ∞)` for a continuous joint.
    pub limits: (f64, f64),
    /// Fixed transform from this joint's (rotated) frame to the next joint's frame.
    pub then: Isometry3<f64>,
}

impl Joint {
    /// A revolute joint about `axis` (need not be unit length) with `limits` (rad), followed by
    /// the fixed transform `then`.
    pub fn revolute(
        name: impl Into<String>,
        axis: Vector3<f64>,
        limits: (f64, f64),
        then: Isometry3<f64>,
    ) -> Self {
        Self {
            name: name.into(),
            axis: Unit::new_normalize(axis),
            limits,
            then,
        }
    }

    /// Whether the joint turns without limits.
    pub fn is_continuous(&self) -> bool {
        self.limits.0 == f64::NEG_INFINITY && self.limits.1 == f64::INFINITY
    }
}

/// A serial chain of revolute joints, any number of them (zero is a rigid transform). Plain
/// data: the solvers keep whatever they derive from it (the IK solver its closed-form layout).
#[derive(Debug, Clone, PartialEq)]
pub struct Chain {
    base: Isometry3<f64>,
    joints: Vec<Joint>,
}

fn iso_finite(t: &Isometry3<f64>) -> bool {
    t.translation.vector.iter().all(|v| v.is_finite())
        && t.rotation.coords.iter().all(|v| v.is_finite())
}

impl Chain {
    /// A chain from its base transform and joints, base to tip. Limits must be intervals
    /// (`lower <= upper`, no NaN; infinite bounds make a continuous joint), axes and transforms
    /// finite.
    pub fn new(base: Isometry3<f64>, joints: Vec<Joint>) -> Result<Self, ChainError> {
        if !iso_finite(&base) {
            return Err(ChainError::NotFinite {
                joint: "base".into(),
            });
        }
        for j in &joints {
            let (lo, hi) = j.limits;
            if lo.is_nan() || hi.is_nan() || lo > hi {
                return Err(ChainError::BadLimits {
                    joint: j.name.clone(),
                    lower: lo,
                    upper: hi,
                });
            }
            if !iso_finite(&j.then) || !j.axis.iter().all(|v| v.is_finite()) {
                return Err(ChainError::NotFinite {
                    joint: j.name.clone(),
                });
            }
        }
        Ok(Self { base, joints })
    }

    /// Transform from the chain's base frame to the first joint's frame.
    pub fn base(&self) -> &Isometry3<f64> {
        &self.base
    }

    /// Joints from base to tip; the last `then` ends at the tool (tip) frame.
    pub fn joints(&self) -> &[Joint] {
        &self.joints
    }

    /// Number of joints.
    pub fn dof(&self) -> usize {
        self.joints.len()
    }

    /// Joint names, base to tip.
    pub fn names(&self) -> Vec<&str> {
        self.joints.iter().map(|j| j.name.as_str()).collect()
    }

    fn check_len(&self, q: &[f64]) -> Result<(), ChainError> {
        if q.len() == self.dof() {
            Ok(())
        } else {
            Err(ChainError::DimensionMismatch {
                expected: self.dof(),
                got: q.len(),
            })
        }
    }

    /// Pose of the tip frame in the base frame for joint vector `q` (radians).
    pub fn fk(&self, q: &[f64]) -> Result<Isometry3<f64>, ChainError> {
        self.check_len(q)?;
        Ok(self.fk_unchecked(q))
    }

    /// [`Chain::fk`] for a vector already known to have `dof()` values.
    pub(crate) fn fk_unchecked(&self, q: &[f64]) -> Isometry3<f64> {
        self.joints.iter().zip(q).fold(self.base, |t, (j, &qi)| {
            t * UnitQuaternion::from_axis_angle(&j.axis, qi) * j.then
        })
    }

    /// Poses of every joint frame (before its rotation) and of the tip, in the base frame.
    /// Element `i` is the frame in which joint `i`'s axis is expressed; the last is the tip.
    pub fn joint_poses(&self, q: &[f64]) -> Result<Vec<Isometry3<f64>>, ChainError> {
        self.check_len(q)?;
        Ok(self.joint_poses_unchecked(q))
    }

    pub(crate) fn joint_poses_unchecked(&self, q: &[f64]) -> Vec<Isometry3<f64>> {
        let mut out = Vec::with_capacity(self.dof() + 1);
        let mut t = self.base;
        for (j, &qi) in self.joints.iter().zip(q) {
            out.push(t);
            t = t * UnitQuaternion::from_axis_angle(&j.axis, qi) * j.then;
        }
        out.push(t);
        out
    }

    /// Geometric Jacobian of the tip, 6 × dof, expressed in the base frame: rows 0..3 map joint
    /// rates (rad/s) to the tip's linear velocity (m/s), rows 3..6 to its angular velocity
    /// (rad/s). Returns the tip pose as well.
    pub fn jacobian(&self, q: &[f64]) -> Result<(Isometry3<f64>, Matrix6xX<f64>), ChainError> {
        self.check_len(q)?;
        Ok(self.jacobian_unchecked(q))
    }

    pub(crate) fn jacobian_unchecked(&self, q: &[f64]) -> (Isometry3<f64>, Matrix6xX<f64>) {
        let frames = self.joint_poses_unchecked(q);
        let tip = frames[frames.len() - 1];
        let p_tip = tip.translation.vector;
        let mut jac = Matrix6xX::zeros(self.dof());
        for (i, (frame, joint)) in frames.iter().zip(&self.joints).enumerate() {
            let w = frame.rotation * joint.axis.into_inner();
            let v = w.cross(&(p_tip - frame.translation.vector));
            jac.fixed_view_mut::<3, 1>(0, i).copy_from(&v);
            jac.fixed_view_mut::<3, 1>(3, i).copy_from(&w);
        }
        (tip, jac)
    }

    /// The same arm seen from its tip: `reversed().fk(rev(q)) == fk(q).inverse()`, where
    /// `rev(q)` is `q` in reverse order. Joint values keep their meaning (the same MuJoCo qpos).
    pub fn reversed(&self) -> Chain {
        let n = self.dof();
        let mut joints = Vec::with_capacity(n);
        for k in (0..n).rev() {
            let prev_then = if k == 0 {
                self.base
            } else {
                self.joints[k - 1].then
            };
            joints.push(Joint {
                name: self.joints[k].name.clone(),
                axis: -self.joints[k].axis,
                limits: self.joints[k].limits,
                then: prev_then.inverse(),
            });
        }
        let base = match self.joints.last() {
            Some(last) => last.then.inverse(),
            None => self.base.inverse(),
        };
        Chain { base, joints }
    }

    /// Upper bound on the distance from the base origin that the tip origin can reach, metres.
    pub fn reach_bound(&self) -> f64 {
        self.base.translation.vector.norm()
            + self
                .joints
                .iter()
                .map(|j| j.then.translation.vector.norm())
                .sum::<f64>()
    }

    /// Joint limits as (lower, upper) pairs, radians.
    pub fn limits(&self) -> Vec<(f64, f64)> {
        self.joints.iter().map(|j| j.limits).collect()
    }

    /// Whether every element of `q` lies within its joint's limits (inclusive, with `tol` rad).
    pub fn within_limits(&self, q: &[f64], tol: f64) -> bool {
        q.len() == self.dof()
            && self
                .joints
                .iter()
                .zip(q)
                .all(|(j, &qi)| qi >= j.limits.0 - tol && qi <= j.limits.1 + tol)
    }

    /// World positions of the joint origins and the tip for `q`, given the base frame's pose.
    pub fn joint_points(
        &self,
        world_from_base: &Isometry3<f64>,
        q: &[f64],
    ) -> Result<Vec<Point3<f64>>, ChainError> {
        Ok(self
            .joint_poses(q)?
            .iter()
            .map(|f| world_from_base * Point3::from(f.translation.vector))
            .collect())
    }

    /// Largest disagreement between this chain's tip pose and `other`'s over `samples`
    /// joint vectors (each a full vector for both chains): `(metres, radians)`.
    pub fn disagreement(
        &self,
        other: &Chain,
        samples: &[Vec<f64>],
    ) -> Result<(f64, f64), ChainError> {
        let mut worst = (0.0f64, 0.0f64);
        for q in samples {
            let (a, b) = (self.fk(q)?, other.fk(q)?);
            let dp = (a.translation.vector - b.translation.vector).norm();
            let dr = (a.rotation.inverse() * b.rotation).angle();
            worst = (worst.0.max(dp), worst.1.max(dr));
        }
        Ok(worst)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    fn planar_2r() -> Chain {
        let z = Vector3::z();
        Chain::new(
            Isometry3::identity(),
            vec![
                Joint::revolute("j1", z, (-3.0, 3.0), Isometry3::translation(1.0, 0.0, 0.0)),
                Joint::revolute("j2", z, (-3.0, 3.0), Isometry3::translation(0.5, 0.0, 0.0)),
            ],
        )
        .unwrap()
    }

    #[test]
    fn planar_two_link_matches_closed_form() {
        let chain = planar_2r();
        let (a, b) = (0.3_f64, -0.7_f64);
        let t = chain.fk(&[a, b]).unwrap();
        assert_relative_eq!(
            t.translation.x,
            a.cos() + 0.5 * (a + b).cos(),
            epsilon = 1e-12
        );
        assert_relative_eq!(
            t.translation.y,
            a.sin() + 0.5 * (a + b).sin(),
            epsilon = 1e-12
        );
        assert_relative_eq!(t.rotation.angle(), (a + b).abs(), epsilon = 1e-12);
    }

    #[test]
    fn reversed_chain_is_the_inverse() {
        let chain = crate::fixtures::stationarm();
        let rev = chain.reversed();
        let q = [0.3, -0.2, 0.9, 1.1, -0.4, 0.25, -1.3];
        let mut qr = q;
        qr.reverse();
        let a = chain.fk(&q).unwrap().inverse();
        let b = rev.fk(&qr).unwrap();
        assert_relative_eq!(a.to_homogeneous(), b.to_homogeneous(), epsilon = 1e-12);
        assert_relative_eq!(
            rev.reversed().fk(&q).unwrap().to_homogeneous(),
            chain.fk(&q).unwrap().to_homogeneous(),
            epsilon = 1e-12
        );
    }

    #[test]
    fn jacobian_matches_finite_differences() {
        let chain = crate::fixtures::stationarm();
        let q = [0.1, 0.5, -0.3, 1.2, 0.7, -0.6, 0.2];
        let (tip, jac) = chain.jacobian(&q).unwrap();
        let h = 1e-7;
        for i in 0..7 {
            let mut qp = q;
            qp[i] += h;
            let tp = chain.fk(&qp).unwrap();
            let dv = (tp.translation.vector - tip.translation.vector) / h;
            let dw = (tp.rotation * tip.rotation.inverse()).scaled_axis() / h;
            for r in 0..3 {
                assert_relative_eq!(jac[(r, i)], dv[r], epsilon = 1e-5);
                assert_relative_eq!(jac[(r + 3, i)], dw[r], epsilon = 1e-5);
            }
        }
    }

    #[test]
    fn inverted_or_nan_limits_are_refused_when_the_chain_is_built() {
        for limits in [(1.0, -1.0), (f64::NAN, 1.0)] {
            let j = Joint::revolute("j", Vector3::z(), limits, Isometry3::identity());
            let err = Chain::new(Isometry3::identity(), vec![j]).unwrap_err();
            assert!(matches!(err, ChainError::BadLimits { .. }), "{err}");
        }
        let j = Joint::revolute(
            "free",
            Vector3::z(),
            (f64::NEG_INFINITY, f64::INFINITY),
            Isometry3::identity(),
        );
        assert!(j.is_continuous());
        assert!(Chain::new(Isometry3::identity(), vec![j]).is_ok());
    }

    #[test]
    fn fk_frames_and_jacobian_refuse_a_wrong_length_vector() {
        let chain = planar_2r();
        let want = ChainError::DimensionMismatch {
            expected: 2,
            got: 3,
        };
        assert_eq!(chain.fk(&[0.0; 3]).unwrap_err(), want);
        assert_eq!(chain.joint_poses(&[0.0; 3]).unwrap_err(), want);
        assert_eq!(chain.jacobian(&[0.0; 3]).unwrap_err(), want);
    }
}

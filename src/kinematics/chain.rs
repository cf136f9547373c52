//! A serial chain of revolute joints: `T(q) = base · Π_i (Rot(axis_i, q_i) · then_i)`.
//!
//! This is the one representation every table (standard or modified D-H) compiles to, and the
//! one the IK works on. Reversing a chain gives the same arm seen from its other end, so a
//! symmetric walking arm can use either foot as its base.

use nalgebra::{Isometry3, Matrix6xX, Point3, Unit, UnitQuaternion, Vector3};

/// One revolute joint and the fixed transform that follows it.
#[derive(Debug, Clone, PartialEq)]
pub struct Joint {
    /// Joint name (as in the MJCF model).
    pub name: String,
    /// Rotation axis, unit vector in the joint's own frame.
    pub axis: Unit<Vector3<f64>>,
    /// Lower and upper position limits, radians.
    pub limits: (f64, f64),
    /// Fixed transform from this joint's (rotated) frame to the next joint's frame.
    pub then: Isometry3<f64>,
}

/// A serial chain of revolute joints, any number of them.
#[derive(Debug, Clone, PartialEq)]
pub struct Chain {
    /// Transform from the chain's base frame to the first joint's frame.
    pub base: Isometry3<f64>,
    /// Joints from base to tip; the last `then` ends at the tool (tip) frame.
    pub joints: Vec<Joint>,
}

impl Chain {
    /// Number of joints.
    pub fn dof(&self) -> usize {
        self.joints.len()
    }

    /// Pose of the tip frame in the base frame for joint vector `q` (radians).
    ///
    /// # Panics
    /// When `q.len() != self.dof()`.
    pub fn fk(&self, q: &[f64]) -> Isometry3<f64> {
        assert_eq!(
            q.len(),
            self.dof(),
            "joint vector length must equal the chain's dof"
        );
        self.joints.iter().zip(q).fold(self.base, |t, (j, &qi)| {
            t * UnitQuaternion::from_axis_angle(&j.axis, qi) * j.then
        })
    }

    /// Poses of every joint frame (before its rotation) and of the tip, in the base frame.
    /// Element `i` is the frame in which joint `i`'s axis is expressed; the last is the tip.
    pub fn frames(&self, q: &[f64]) -> Vec<Isometry3<f64>> {
        assert_eq!(
            q.len(),
            self.dof(),
            "joint vector length must equal the chain's dof"
        );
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
    pub fn jacobian(&self, q: &[f64]) -> (Isometry3<f64>, Matrix6xX<f64>) {
        let frames = self.frames(q);
        let tip = *frames.last().expect("frames always holds the tip");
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
        self.joints
            .iter()
            .zip(q)
            .all(|(j, &qi)| qi >= j.limits.0 - tol && qi <= j.limits.1 + tol)
    }

    /// World positions of the joint origins and the tip for `q`, given the base frame's pose.
    pub fn joint_points(&self, world_from_base: &Isometry3<f64>, q: &[f64]) -> Vec<Point3<f64>> {
        self.frames(q)
            .iter()
            .map(|f| world_from_base * Point3::from(f.translation.vector))
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    fn planar_2r() -> Chain {
        let z = Vector3::z_axis();
        Chain {
            base: Isometry3::identity(),
            joints: vec![
                Joint {
                    name: "j1".into(),
                    axis: z,
                    limits: (-3.0, 3.0),
                    then: Isometry3::translation(1.0, 0.0, 0.0),
                },
                Joint {
                    name: "j2".into(),
                    axis: z,
                    limits: (-3.0, 3.0),
                    then: Isometry3::translation(0.5, 0.0, 0.0),
                },
            ],
        }
    }

    #[test]
    fn planar_two_link_matches_closed_form() {
        let chain = planar_2r();
        let (a, b) = (0.3_f64, -0.7_f64);
        let t = chain.fk(&[a, b]);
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
        let chain = crate::kinematics::stationarm_chain();
        let rev = chain.reversed();
        let q = [0.3, -0.2, 0.9, 1.1, -0.4, 0.25, -1.3];
        let mut qr = q;
        qr.reverse();
        let a = chain.fk(&q).inverse();
        let b = rev.fk(&qr);
        assert_relative_eq!(a.to_homogeneous(), b.to_homogeneous(), epsilon = 1e-12);
        assert_relative_eq!(
            rev.reversed().fk(&q).to_homogeneous(),
            chain.fk(&q).to_homogeneous(),
            epsilon = 1e-12
        );
    }

    #[test]
    fn jacobian_matches_finite_differences() {
        let chain = crate::kinematics::stationarm_chain();
        let q = [0.1, 0.5, -0.3, 1.2, 0.7, -0.6, 0.2];
        let (tip, jac) = chain.jacobian(&q);
        let h = 1e-7;
        for i in 0..7 {
            let mut qp = q;
            qp[i] += h;
            let tp = chain.fk(&qp);
            let dv = (tp.translation.vector - tip.translation.vector) / h;
            let dw = (tp.rotation * tip.rotation.inverse()).scaled_axis() / h;
            for r in 0..3 {
                assert_relative_eq!(jac[(r, i)], dv[r], epsilon = 1e-5);
                assert_relative_eq!(jac[(r + 3, i)], dw[r], epsilon = 1e-5);
            }
        }
    }
}

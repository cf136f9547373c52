//! What an IK target asks of the tip: [`Task`] (documented there with the error vector and
//! Jacobian rows of each task), and the [`Objective`] that evaluates them for the solver.

use nalgebra::{Isometry3, Matrix6xX, Unit, Vector3, Vector6};

use super::solution::pose_error;

/// What a target asks of the chain's tip. The target itself is always an `Isometry3<f64>` in
/// the chain's base frame; a task says which parts of it count. The error rows of each task,
/// and the residuals it reports, are in [the IK guide](crate::ik_guide), §1.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum Task {
    /// The full pose: position and orientation (6 equations).
    #[default]
    Pose,
    /// The tip origin's position only; the target's rotation is ignored (3 equations).
    Position,
    /// The tip origin's position and the direction of one tool axis, rotation about that axis
    /// free (5 equations), e.g. a symmetric tool held by a 5-joint arm.
    PositionAxis {
        /// The tool axis, in the tip frame; the target's rotation applied to it gives the wanted
        /// direction in the base frame.
        axis: Unit<Vector3<f64>>,
    },
}

impl Task {
    /// Position plus the direction of the tip frame's z axis.
    pub fn position_and_z_axis() -> Self {
        Task::PositionAxis {
            axis: Vector3::z_axis(),
        }
    }

    /// Number of equations the task imposes with a positive rotation weight (the rows of its
    /// Jacobian): 6, 3 or 5.
    pub fn dimension(&self) -> usize {
        row_weights(self, 1.0).iter().filter(|w| **w != 0.0).count()
    }

    /// Why the task cannot be used, if it cannot: an axis not finite.
    pub(crate) fn invalid(&self) -> Option<&'static str> {
        match self {
            Task::PositionAxis { axis } if !axis.iter().all(|x| x.is_finite()) => {
                Some("task axis must be finite")
            }
            _ => None,
        }
    }
}

/// Weights of the six rows `e` for `task` with rotation weight `rho`.
fn row_weights(task: &Task, rho: f64) -> [f64; 6] {
    match task {
        Task::Pose => [1.0, 1.0, 1.0, rho, rho, rho],
        Task::Position => [1.0, 1.0, 1.0, 0.0, 0.0, 0.0],
        Task::PositionAxis { .. } => [1.0, 1.0, 1.0, rho, rho, 0.0],
    }
}

/// Residuals of one configuration for a task.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Residual {
    /// Position residual, metres.
    pub position: f64,
    /// Orientation residual, radians.
    pub orientation: f64,
    /// `|e_W|²`, what the solver minimises.
    pub merit: f64,
}

/// A task bound to its target and weights: evaluates errors and Jacobian rows.
#[derive(Debug, Clone)]
pub(crate) struct Objective {
    task: Task,
    target: Isometry3<f64>,
    weights: [f64; 6],
    /// Rows whose plain error goes into the residuals.
    measured: [bool; 6],
    /// Indices of the rows with a non-zero weight.
    rows: Vec<usize>,
}

impl Objective {
    /// The objective of `task` toward `target` with rotation weight `rho` (m/rad).
    pub fn new(task: Task, target: &Isometry3<f64>, rho: f64) -> Self {
        let weights = row_weights(&task, rho);
        let measured = match task {
            Task::Pose => [true; 6],
            _ => row_weights(&task, 1.0).map(|w| w != 0.0),
        };
        let rows = (0..6).filter(|&i| weights[i] != 0.0).collect();
        Self {
            task,
            target: *target,
            weights,
            measured,
            rows,
        }
    }

    /// Number of equations (rows of `J_W`).
    pub fn dims(&self) -> usize {
        self.rows.len()
    }

    /// Whether all three position rows take part (the reach bound then applies).
    pub fn constrains_full_position(&self) -> bool {
        (0..3).all(|i| self.weights[i] != 0.0)
    }

    /// Whether `res` meets the tolerances on the residuals the task's rows include.
    pub fn accepts(&self, res: &Residual, position_tol: f64, orientation_tol: f64) -> bool {
        let pos_on = self.rows.iter().any(|&i| i < 3);
        let rot_on = self.rows.iter().any(|&i| i >= 3);
        (!pos_on || res.position <= position_tol) && (!rot_on || res.orientation <= orientation_tol)
    }

    /// Residuals of the tip pose `tip`.
    pub fn residual(&self, tip: &Isometry3<f64>) -> Residual {
        let (e, _) = self.rows6(tip, None);
        self.residual_of(&e)
    }

    /// Weighted errors `e_W`, Jacobian rows `J_W` and residuals at `tip` with the geometric
    /// Jacobian `jac`; all six rows, fixed-size, a row the task leaves out zero in both (in
    /// `J_W J_Wᵀ + μI` it holds only the damping and solves to 0).
    pub fn linearize(
        &self,
        tip: &Isometry3<f64>,
        jac: Matrix6xX<f64>,
    ) -> (Vector6<f64>, Matrix6xX<f64>, Residual) {
        let (e, a) = self.rows6(tip, Some(jac));
        let mut jw = a.expect("rows6 returns the rows of the Jacobian it is given");
        let mut ew = e;
        for (i, w) in self.weights.iter().enumerate() {
            ew[i] *= w;
            jw.row_mut(i).scale_mut(*w);
        }
        (ew, jw, self.residual_of(&e))
    }

    fn residual_of(&self, e: &Vector6<f64>) -> Residual {
        let sq = |range: std::ops::Range<usize>| {
            range
                .filter(|&i| self.measured[i])
                .fold(0.0, |acc, i| acc + e[i] * e[i])
        };
        let merit = self
            .rows
            .iter()
            .fold(0.0, |acc, &i| acc + (self.weights[i] * e[i]).powi(2));
        Residual {
            position: sq(0..3).sqrt(),
            orientation: sq(3..6).sqrt(),
            merit,
        }
    }

    /// The six errors `e` and, when `jac` is given, the six rows `A` (see the module docs).
    fn rows6(
        &self,
        tip: &Isometry3<f64>,
        jac: Option<Matrix6xX<f64>>,
    ) -> (Vector6<f64>, Option<Matrix6xX<f64>>) {
        let Task::PositionAxis { axis } = self.task else {
            return (pose_error(tip, &self.target), jac);
        };
        let a_w = tip.rotation * axis.into_inner();
        let a_t = self.target.rotation * axis.into_inner();
        let (u, v) = normal_basis(&a_w);
        let r = rotation_between(&a_w, &a_t, &u);
        let dp = self.target.translation.vector - tip.translation.vector;
        let e = Vector6::new(dp.x, dp.y, dp.z, u.dot(&r), v.dot(&r), 0.0);
        let a = jac.map(|j| {
            let mut a = Matrix6xX::zeros(j.ncols());
            let jw = j.fixed_rows::<3>(3);
            a.fixed_rows_mut::<3>(0).copy_from(&j.fixed_rows::<3>(0));
            a.row_mut(3).copy_from(&(u.transpose() * jw));
            a.row_mut(4).copy_from(&(v.transpose() * jw));
            a
        });
        (e, a)
    }
}

/// An orthonormal pair `(u, v)` normal to the unit vector `a`.
fn normal_basis(a: &Vector3<f64>) -> (Vector3<f64>, Vector3<f64>) {
    let k = a.iamin();
    let u = a.cross(&Vector3::ith(k, 1.0)).normalize();
    (u, a.cross(&u))
}

/// Rotation vector of the smallest rotation taking unit `from` onto unit `to`; about `fallback`
/// (normal to `from`) when they are opposite.
fn rotation_between(
    from: &Vector3<f64>,
    to: &Vector3<f64>,
    fallback: &Vector3<f64>,
) -> Vector3<f64> {
    let c = from.cross(to);
    let s = c.norm();
    let theta = s.atan2(from.dot(to));
    if s > 1e-12 {
        c * (theta / s)
    } else if theta > 1.0 {
        fallback * theta
    } else {
        c
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn axis_rows_match_finite_differences() {
        let chain = crate::fixtures::stationarm();
        let q = [0.1, 0.5, -0.3, 1.2, 0.7, -0.6, 0.2];
        let target = chain.fk(&[0.3, 0.2, -0.1, 1.0, 0.5, -0.4, 0.9]).unwrap();
        let obj = Objective::new(Task::position_and_z_axis(), &target, 1.0);
        let (tip, jac) = chain.jacobian(&q).unwrap();
        let (e, j, res) = obj.linearize(&tip, jac);
        assert_eq!(obj.dims(), 5);
        assert_eq!((e[5], j.row(5).norm()), (0.0, 0.0), "the free row is zero");
        assert_relative_eq!(res.orientation, e.rows(3, 2).norm(), epsilon = 1e-12);
        // The axis angle shrinks at the rate the rows predict: θ̇ = −(r/θ)·(J_r q̇).
        let h = 1e-7;
        for i in 0..7 {
            let mut qp = q;
            qp[i] += h;
            let rp = obj.residual(&chain.fk(&qp).unwrap());
            let predicted = -(e.rows(3, 2).dot(&j.view((3, i), (2, 1)))) / res.orientation;
            assert_relative_eq!(
                (rp.orientation - res.orientation) / h,
                predicted,
                epsilon = 1e-5
            );
        }
    }

    #[test]
    fn opposite_axes_give_a_half_turn() {
        let r = rotation_between(&Vector3::z(), &-Vector3::z(), &Vector3::x());
        assert_relative_eq!(r, Vector3::x() * std::f64::consts::PI, epsilon = 1e-12);
    }
}

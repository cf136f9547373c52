//! Straight Cartesian lines of the swing foot (lift-off and docking along the socket axis),
//! turned into joint trajectories by tracking IK on a fine grid.
//!
//! The line's pose at path parameter `s ∈ [0, 1]` interpolates position linearly (orientation
//! is slerped, constant for pure translations). IK solves it every `grid` metres, warm-started
//! from the previous point, so the foot leaves the line by far less than a micrometre between
//! grid points. A rest-to-rest time law drives `s(t)` within the joint limits and a Cartesian
//! speed limit.

use nalgebra::Isometry3;

use super::profile::{Profile, TimeLaw};
use super::{check_limits, JointLimits, JointTrajectory, TrajectoryError};
use crate::kinematics::{Chain, IkSolver};

/// Largest joint change accepted between neighbouring grid points, radians.
const MAX_GRID_JUMP: f64 = 0.25;

/// A straight-line motion of a chain's tip, as a joint trajectory.
#[derive(Debug, Clone, PartialEq)]
pub struct CartesianLine {
    /// Joint vectors at evenly spaced path parameters.
    grid: Vec<Vec<f64>>,
    law: TimeLaw,
}

impl CartesianLine {
    /// Tracks the tip from its pose at `q_start` to `goal` (both in the chain's base frame).
    /// `speed` bounds the tip's linear speed (m/s); `grid` is the IK spacing along the line, m.
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        chain: &Chain,
        solver: &IkSolver,
        q_start: &[f64],
        goal: &Isometry3<f64>,
        limits: &[JointLimits],
        profile: Profile,
        speed: f64,
        grid: f64,
    ) -> Result<Self, TrajectoryError> {
        check_limits(limits, chain.dof())?;
        let start = chain.fk(q_start);
        let length = (goal.translation.vector - start.translation.vector).norm();
        let steps = ((length / grid).ceil() as usize).max(1);
        let mut points = vec![q_start.to_vec()];
        for k in 1..=steps {
            let s = k as f64 / steps as f64;
            let pose = start.lerp_slerp(goal, s);
            let prev = points.last().expect("grid starts with q_start");
            let sol = solver.track(chain, &pose, prev).map_err(|source| {
                TrajectoryError::LineNotTrackable {
                    fraction: 100.0 * s,
                    source,
                }
            })?;
            let jump = sol
                .q
                .iter()
                .zip(prev)
                .map(|(a, b)| (a - b).abs())
                .fold(0.0, f64::max);
            if jump > MAX_GRID_JUMP {
                return Err(TrajectoryError::LineDiscontinuous {
                    fraction: 100.0 * s,
                    jump,
                });
            }
            points.push(sol.q);
        }
        // dq/ds per joint (finite differences), and its change (for the acceleration bound).
        let ds = 1.0 / steps as f64;
        let mut v_max = if length > 0.0 {
            speed / length
        } else {
            f64::INFINITY
        };
        let mut a_max = f64::INFINITY;
        for (j, l) in limits.iter().enumerate() {
            let mut slope: f64 = 0.0;
            for pair in points.windows(2) {
                slope = slope.max((pair[1][j] - pair[0][j]).abs() / ds);
            }
            if slope > 0.0 {
                v_max = v_max.min(l.velocity / slope);
                // q̈ = q'·s̈ + q''·ṡ²; the lines are short and nearly straight in joint space,
                // so half the acceleration budget goes to q'·s̈ and the rest is margin.
                a_max = a_max.min(0.5 * l.acceleration / slope);
            }
        }
        let law = if v_max.is_finite() && a_max.is_finite() {
            TimeLaw::fastest(profile, v_max, a_max)
        } else {
            TimeLaw::fastest(profile, 1.0, 1.0)
        };
        Ok(Self { grid: points, law })
    }

    /// Joint vector at the end of the line.
    pub fn end(&self) -> &[f64] {
        self.grid.last().expect("grid is never empty")
    }

    fn at(&self, s: f64) -> (usize, f64) {
        let n = self.grid.len() - 1;
        let x = (s.clamp(0.0, 1.0) * n as f64).min(n as f64);
        let i = (x.floor() as usize).min(n.saturating_sub(1));
        (i, x - i as f64)
    }
}

impl JointTrajectory for CartesianLine {
    fn duration(&self) -> f64 {
        self.law.duration()
    }

    fn position(&self, t: f64) -> Vec<f64> {
        let (s, _, _) = self.law.eval(t);
        if self.grid.len() == 1 {
            return self.grid[0].clone();
        }
        let (i, f) = self.at(s);
        self.grid[i]
            .iter()
            .zip(&self.grid[i + 1])
            .map(|(a, b)| a + f * (b - a))
            .collect()
    }

    fn velocity(&self, t: f64) -> Vec<f64> {
        let (s, ds, _) = self.law.eval(t);
        if self.grid.len() == 1 {
            return vec![0.0; self.grid[0].len()];
        }
        let n = (self.grid.len() - 1) as f64;
        let (i, _) = self.at(s);
        self.grid[i]
            .iter()
            .zip(&self.grid[i + 1])
            .map(|(a, b)| (b - a) * n * ds)
            .collect()
    }
}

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
use crate::{Chain, IkSolver};

/// Largest joint change accepted between neighbouring grid points, radians.
const MAX_GRID_JUMP: f64 = 0.25;

/// Most IK grid points a line may have (one IK solve each): a line of length `L` m with grid
/// spacing `g` m needs `⌈L/g⌉ + 1` points, and more than this is
/// [`TrajectoryError::GridTooFine`] before anything is allocated or solved.
pub const MAX_GRID_POINTS: usize = 1_000_000;

/// A straight-line motion of a chain's tip, as a joint trajectory.
///
/// Joint positions are linear in the path parameter `s` between grid points, so `q'(s)` is
/// the slope of the grid cell and `q''(s)` is, strictly, a train of impulses at the grid
/// points. [`JointTrajectory::acceleration`] reports `q̈ = s̈·q'(s) + ṡ²·q''(s)` with `q'` the
/// cell slope (as [`JointTrajectory::velocity`] uses) and `q''` the grid's second difference,
/// `(q[k+1] − 2q[k] + q[k−1])·N²` at grid point `k` of `N` cells, interpolated linearly across
/// each cell (end points take their neighbour's value): the acceleration a finite difference of
/// `velocity()` over several grid cells measures. The time law is chosen so that this value
/// stays within the joint limits: `|s̈|·max|q'| ≤ A/2` and `ṡ²·max|q''| ≤ A/2`.
#[derive(Debug, Clone, PartialEq)]
pub struct CartesianLine {
    /// Joint vectors at evenly spaced path parameters.
    grid: Vec<Vec<f64>>,
    law: TimeLaw,
}

impl CartesianLine {
    /// Tracks the tip from its pose at `q_start` (rad) to `goal` (both in the chain's base
    /// frame). `speed` bounds the tip's linear speed (m/s); `grid` is the IK spacing along the
    /// line, m. Both must be positive and finite ([`TrajectoryError::BadLineParameter`]); a
    /// line needing more than [`MAX_GRID_POINTS`] grid points is
    /// [`TrajectoryError::GridTooFine`]. The duration is not bounded here (a speed of
    /// 1e-12 m/s gives ~1e10 s for 4 cm); one that overflows is
    /// [`TrajectoryError::DurationNotFinite`].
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
        let positive = |x: f64| x.is_finite() && x > 0.0;
        if !(positive(speed) && positive(grid)) {
            return Err(TrajectoryError::BadLineParameter { speed, grid });
        }
        let start = chain.fk(q_start)?;
        let length = (goal.translation.vector - start.translation.vector).norm();
        let cells = (length / grid).ceil().max(1.0);
        if cells >= MAX_GRID_POINTS as f64 {
            return Err(TrajectoryError::GridTooFine {
                points: cells + 1.0,
                max: MAX_GRID_POINTS,
            });
        }
        let points = track(chain, solver, q_start, &start, goal, cells as usize)?;
        let v_line = if length > 0.0 {
            speed / length
        } else {
            f64::INFINITY
        };
        let law = time_law(&points, limits, profile, v_line);
        if !law.duration().is_finite() {
            return Err(TrajectoryError::DurationNotFinite);
        }
        Ok(Self { grid: points, law })
    }

    /// Joint vector at the end of the line, rad.
    pub fn end(&self) -> &[f64] {
        self.grid.last().expect("grid is never empty")
    }

    /// Cell containing path parameter `s` (clamped to `[0, 1]`) and the fraction into it.
    fn at(&self, s: f64) -> (usize, f64) {
        let n = self.grid.len() - 1;
        let x = (s.clamp(0.0, 1.0) * n as f64).min(n as f64);
        let i = (x.floor() as usize).min(n.saturating_sub(1));
        (i, x - i as f64)
    }

    /// Second difference of joint `j` at grid point `k` (interior points; the end points take
    /// their neighbour's value), rad per unit path parameter squared.
    fn curvature(&self, k: usize, j: usize) -> f64 {
        let n = self.grid.len() - 1;
        if n < 2 {
            return 0.0;
        }
        let k = k.clamp(1, n - 1);
        let g = &self.grid;
        (g[k + 1][j] - 2.0 * g[k][j] + g[k - 1][j]) * (n * n) as f64
    }
}

/// IK along the line from `start` (the pose at `q_start`) to `goal` in `cells` equal steps,
/// warm-started from the previous grid point; refuses joint jumps above [`MAX_GRID_JUMP`].
fn track(
    chain: &Chain,
    solver: &IkSolver,
    q_start: &[f64],
    start: &Isometry3<f64>,
    goal: &Isometry3<f64>,
    cells: usize,
) -> Result<Vec<Vec<f64>>, TrajectoryError> {
    let mut points = Vec::with_capacity(cells + 1);
    points.push(q_start.to_vec());
    for k in 1..=cells {
        let s = k as f64 / cells as f64;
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
    Ok(points)
}

/// The fastest law for `s(t)` with `ṡ ≤ v_line` (1/s) and every joint within its limits:
/// `ṡ·max|q'| ≤ V`, `|s̈|·max|q'| ≤ A/2` and `ṡ²·max|q''| ≤ A/2`, so that
/// `|q̈| ≤ |s̈||q'| + ṡ²|q''| ≤ A` for the `q''` that [`CartesianLine`] reports.
fn time_law(points: &[Vec<f64>], limits: &[JointLimits], profile: Profile, v_line: f64) -> TimeLaw {
    let n = points.len() - 1;
    let cells = n as f64;
    let mut v_max = v_line;
    let mut a_max = f64::INFINITY;
    for (j, l) in limits.iter().enumerate() {
        let slope = points
            .windows(2)
            .map(|p| (p[1][j] - p[0][j]).abs() * cells)
            .fold(0.0, f64::max);
        let curvature = points
            .windows(3)
            .map(|p| (p[2][j] - 2.0 * p[1][j] + p[0][j]).abs() * cells * cells)
            .fold(0.0, f64::max);
        if slope > 0.0 {
            v_max = v_max.min(l.velocity / slope);
            a_max = a_max.min(0.5 * l.acceleration / slope);
        }
        if curvature > 0.0 {
            v_max = v_max.min((0.5 * l.acceleration / curvature).sqrt());
        }
    }
    if v_max.is_finite() && a_max.is_finite() {
        TimeLaw::fastest(profile, v_max, a_max)
    } else {
        TimeLaw::fastest(profile, 1.0, 1.0)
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

    /// `ṡ·q'(s)` with `q'` the slope of the grid cell containing `s`, rad/s.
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

    /// `s̈·q'(s) + ṡ²·q''(s)`, rad/s², with `q''` from the grid's second differences (see
    /// [`CartesianLine`]).
    fn acceleration(&self, t: f64) -> Vec<f64> {
        let (s, ds, dds) = self.law.eval(t);
        if self.grid.len() == 1 {
            return vec![0.0; self.grid[0].len()];
        }
        let n = (self.grid.len() - 1) as f64;
        let (i, f) = self.at(s);
        (0..self.grid[0].len())
            .map(|j| {
                let slope = (self.grid[i + 1][j] - self.grid[i][j]) * n;
                let curv = (1.0 - f) * self.curvature(i, j) + f * self.curvature(i + 1, j);
                dds * slope + ds * ds * curv
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::time_law;
    use crate::trajectory::{JointLimits, Profile, TimeLaw};

    /// Joint 0 along `q = c·s²` and joint 1 along `q = d·s` on `n` equal cells of `s ∈ [0, 1]`:
    /// cell slopes of joint 0 are `c·(2k + 1)/n` (largest `c·(2n − 1)/n`), its second
    /// differences `2c/n²` (times `n²`: `2c`); joint 1's slope is `d`, its curvature 0.
    fn grid(c: f64, d: f64, n: usize) -> Vec<Vec<f64>> {
        (0..=n)
            .map(|k| {
                let s = k as f64 / n as f64;
                vec![c * s * s, d * s]
            })
            .collect()
    }

    fn limits(v: [f64; 2], a: [f64; 2]) -> Vec<JointLimits> {
        (0..2)
            .map(|j| JointLimits {
                velocity: v[j],
                acceleration: a[j],
            })
            .collect()
    }

    /// The time law's duration against the fastest law for `v` (1/s) and `a` (1/s²).
    fn assert_law(points: &[Vec<f64>], l: &[JointLimits], v_line: f64, v: f64, a: f64) {
        for profile in [Profile::Trapezoid, Profile::Quintic] {
            let (got, want) = (
                time_law(points, l, profile, v_line).duration(),
                TimeLaw::fastest(profile, v, a).duration(),
            );
            assert!(
                (got - want).abs() <= 1e-12 * want,
                "{profile:?}: {got} s, the fastest law for ṡ ≤ {v}, |s̈| ≤ {a} takes {want} s"
            );
        }
    }

    #[test]
    fn the_time_law_is_the_fastest_the_tightest_of_the_line_speed_and_each_joints_limits_allow() {
        let (c, d, n) = (0.8, 0.3, 10);
        let points = grid(c, d, n);
        let slope0 = c * (2 * n - 1) as f64 / n as f64;
        let curv0 = 2.0 * c;
        // Joint 0's speed limit binds ṡ; its acceleration limit binds s̈ (joint 1 is slack).
        let l = limits([0.1, 10.0], [1.0, 100.0]);
        let v = 0.1 / slope0;
        assert!(v < (0.5 * 1.0 / curv0).sqrt());
        assert_law(&points, &l, 1e9, v, 0.5 * 1.0 / slope0);
        // Its curvature binds ṡ: ṡ²·|q''| ≤ A/2.
        let l = limits([10.0, 10.0], [0.02, 100.0]);
        let v = (0.5 * 0.02 / curv0).sqrt();
        assert!(v < 10.0 / slope0);
        assert_law(&points, &l, 1e9, v, 0.5 * 0.02 / slope0);
        // Joint 1 binds both (its slope d, no curvature).
        let l = limits([10.0, 0.01], [100.0, 0.05]);
        assert_law(&points, &l, 1e9, 0.01 / d, 0.5 * 0.05 / d);
        // The line's own speed binds ṡ.
        let l = limits([10.0, 10.0], [100.0, 100.0]);
        assert_law(&points, &l, 0.5, 0.5, 0.5 * 100.0 / slope0);
    }

    #[test]
    fn a_line_that_does_not_move_a_joint_gets_a_finite_law() {
        // No slope, no curvature: nothing bounds the law but the line's speed (or nothing).
        let points = grid(0.0, 0.0, 4);
        let l = limits([1.0, 1.0], [1.0, 1.0]);
        for v_line in [f64::INFINITY, 0.5] {
            let law = time_law(&points, &l, Profile::Trapezoid, v_line);
            assert_eq!(
                law,
                TimeLaw::fastest(Profile::Trapezoid, 1.0, 1.0),
                "{v_line}"
            );
        }
    }
}

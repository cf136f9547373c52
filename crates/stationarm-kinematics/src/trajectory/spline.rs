//! Clamped cubic spline through joint-space waypoints, at rest at both ends, timed to the
//! joint limits.
//!
//! Knot velocities solve the tridiagonal system of C² continuity with zero end velocities
//! (de Boor, *A Practical Guide to Splines*, ch. IV; Thomas algorithm). Segment durations start
//! from each segment's trapezoidal time and are then scaled uniformly until every joint's peak
//! speed and acceleration (found exactly per cubic segment) is within its limits. Written by
//! hand: the Rust spline crates found interpolate scalars without end-derivative control.

use super::profile::{PointToPoint, Profile};
use super::{check_limits, check_waypoints, JointLimits, JointTrajectory, TrajectoryError};

/// A C²-continuous cubic spline through waypoints, zero velocity at the ends.
#[derive(Debug, Clone, PartialEq)]
pub struct CubicSpline {
    /// Knot times, s (first is 0).
    times: Vec<f64>,
    /// Waypoints, one joint vector per knot.
    points: Vec<Vec<f64>>,
    /// Knot velocities, rad/s.
    velocities: Vec<Vec<f64>>,
}

impl CubicSpline {
    /// The spline through `waypoints` (at least two, rad), fastest within `limits` for the
    /// shape its initial segment durations give (all durations are scaled by one factor, so it
    /// is not the time-optimal spline). Waypoints that are all equal give a spline at rest of
    /// 1 ms per segment. Limits so small that the duration overflows are
    /// [`TrajectoryError::DurationNotFinite`].
    pub fn through(
        waypoints: &[Vec<f64>],
        limits: &[JointLimits],
    ) -> Result<Self, TrajectoryError> {
        let n = check_waypoints(waypoints)?;
        check_limits(limits, n)?;
        // Initial segment durations: each segment's own synchronised trapezoid time.
        let mut durations = Vec::with_capacity(waypoints.len() - 1);
        for pair in waypoints.windows(2) {
            let p2p = PointToPoint::new(&pair[0], &pair[1], limits, Profile::Trapezoid)?;
            durations.push(p2p.duration().max(1e-3));
        }
        let mut spline = Self::with_durations(waypoints, &durations);
        // Speed scales as 1/k and acceleration as 1/k² when all durations scale by k.
        let (v_ratio, a_ratio) = spline.limit_ratios(limits);
        let k = v_ratio.max(a_ratio.sqrt());
        // k = 0: no joint moves at all; keep the 1 ms segments.
        if k > 0.0 && (k - 1.0).abs() > 1e-12 {
            let scaled: Vec<f64> = durations.iter().map(|d| d * k).collect();
            if !scaled.iter().sum::<f64>().is_finite() {
                return Err(TrajectoryError::DurationNotFinite);
            }
            spline = Self::with_durations(waypoints, &scaled);
        }
        Ok(spline)
    }

    /// The spline with the given segment durations (s), knot velocities from the C² system.
    fn with_durations(points: &[Vec<f64>], durations: &[f64]) -> Self {
        let m = points.len();
        let n = points[0].len();
        let mut times = vec![0.0];
        for d in durations {
            times.push(times.last().copied().unwrap_or(0.0) + d);
        }
        let mut velocities = vec![vec![0.0; n]; m];
        if m > 2 {
            for j in 0..n {
                let column: Vec<f64> = points.iter().map(|p| p[j]).collect();
                let interior = interior_velocities(&column, durations);
                for (r, v) in interior.into_iter().enumerate() {
                    velocities[r + 1][j] = v;
                }
            }
        }
        Self {
            times,
            points: points.to_vec(),
            velocities,
        }
    }

    /// Hermite coefficients of segment `s`, joint `j`: `q(τ) = c0 + c1 τ + c2 τ² + c3 τ³`.
    fn coeffs(&self, s: usize, j: usize) -> [f64; 4] {
        let h = self.times[s + 1] - self.times[s];
        let (p0, p1) = (self.points[s][j], self.points[s + 1][j]);
        let (v0, v1) = (self.velocities[s][j], self.velocities[s + 1][j]);
        let c2 = (3.0 * (p1 - p0) / h - 2.0 * v0 - v1) / h;
        let c3 = (2.0 * (p0 - p1) / h + v0 + v1) / (h * h);
        [p0, v0, c2, c3]
    }

    /// Largest `peak / limit` ratios of speed and acceleration over all joints and segments.
    fn limit_ratios(&self, limits: &[JointLimits]) -> (f64, f64) {
        let mut v_ratio: f64 = 0.0;
        let mut a_ratio: f64 = 0.0;
        for s in 0..self.times.len() - 1 {
            let h = self.times[s + 1] - self.times[s];
            for (j, l) in limits.iter().enumerate() {
                let [_, c1, c2, c3] = self.coeffs(s, j);
                // Velocity c1 + 2c2τ + 3c3τ²: extremes at the ends or the vertex.
                let vel = |t: f64| c1 + 2.0 * c2 * t + 3.0 * c3 * t * t;
                let mut vmax = vel(0.0).abs().max(vel(h).abs());
                if c3.abs() > 0.0 {
                    let tv = -c2 / (3.0 * c3);
                    if tv > 0.0 && tv < h {
                        vmax = vmax.max(vel(tv).abs());
                    }
                }
                // Acceleration 2c2 + 6c3τ is linear: extremes at the ends.
                let amax = (2.0 * c2).abs().max((2.0 * c2 + 6.0 * c3 * h).abs());
                v_ratio = v_ratio.max(vmax / l.velocity);
                a_ratio = a_ratio.max(amax / l.acceleration);
            }
        }
        (v_ratio, a_ratio)
    }

    /// Segment containing `t` (s, clamped) and the time into it, s; a knot belongs to the
    /// segment it starts, the last knot to the last segment.
    fn locate(&self, t: f64) -> (usize, f64) {
        let t = t.clamp(0.0, self.duration());
        let s = match self.times.iter().position(|&k| k > t) {
            Some(0) => 0,
            Some(i) => i - 1,
            None => self.times.len() - 2,
        };
        (s, t - self.times[s])
    }

    /// Knot times, s: the spline passes through waypoint `i` at `knot_times()[i]`.
    pub fn knot_times(&self) -> &[f64] {
        &self.times
    }
}

impl JointTrajectory for CubicSpline {
    fn duration(&self) -> f64 {
        *self.times.last().expect("a spline has at least two knots")
    }

    fn position(&self, t: f64) -> Vec<f64> {
        let (s, tau) = self.locate(t);
        (0..self.points[0].len())
            .map(|j| {
                let [c0, c1, c2, c3] = self.coeffs(s, j);
                c0 + tau * (c1 + tau * (c2 + tau * c3))
            })
            .collect()
    }

    fn velocity(&self, t: f64) -> Vec<f64> {
        let (s, tau) = self.locate(t);
        (0..self.points[0].len())
            .map(|j| {
                let [_, c1, c2, c3] = self.coeffs(s, j);
                c1 + tau * (2.0 * c2 + 3.0 * c3 * tau)
            })
            .collect()
    }

    /// `2c₂ + 6c₃τ` of the segment containing `t`, rad/s² (piecewise linear and, by the C²
    /// construction, continuous across the knots).
    fn acceleration(&self, t: f64) -> Vec<f64> {
        let (s, tau) = self.locate(t);
        (0..self.points[0].len())
            .map(|j| {
                let [_, _, c2, c3] = self.coeffs(s, j);
                2.0 * c2 + 6.0 * c3 * tau
            })
            .collect()
    }
}

/// Velocities (rad/s) at the interior knots `1..m-1` of one joint's positions `p` (rad) with
/// segment durations `h` (s), zero at both ends. C² at knot `i` reads
/// `h[i]·v[i-1] + 2(h[i-1] + h[i])·v[i] + h[i-1]·v[i+1]
///   = 3(h[i-1]/h[i]·(p[i+1] - p[i]) + h[i]/h[i-1]·(p[i] - p[i-1]))`.
fn interior_velocities(p: &[f64], h: &[f64]) -> Vec<f64> {
    let k = p.len() - 2;
    let mut diag = vec![0.0; k];
    let mut lower = vec![0.0; k];
    let mut upper = vec![0.0; k];
    let mut rhs = vec![0.0; k];
    for r in 0..k {
        let i = r + 1;
        diag[r] = 2.0 * (h[i - 1] + h[i]);
        lower[r] = h[i];
        upper[r] = h[i - 1];
        rhs[r] = 3.0 * (h[i - 1] / h[i] * (p[i + 1] - p[i]) + h[i] / h[i - 1] * (p[i] - p[i - 1]));
    }
    solve_tridiagonal(&lower, diag, &upper, rhs)
}

/// Thomas algorithm for `lower[r]·x[r-1] + diag[r]·x[r] + upper[r]·x[r+1] = rhs[r]`
/// (`lower[0]` and the last `upper` unused). Stable without pivoting here: the C² system is
/// strictly diagonally dominant (`2(h₀ + h₁) > h₀ + h₁`).
fn solve_tridiagonal(
    lower: &[f64],
    mut diag: Vec<f64>,
    upper: &[f64],
    mut rhs: Vec<f64>,
) -> Vec<f64> {
    let k = diag.len();
    for r in 1..k {
        let w = lower[r] / diag[r - 1];
        diag[r] -= w * upper[r - 1];
        rhs[r] -= w * rhs[r - 1];
    }
    let mut x = vec![0.0; k];
    for r in (0..k).rev() {
        let next = if r + 1 < k { upper[r] * x[r + 1] } else { 0.0 };
        x[r] = (rhs[r] - next) / diag[r];
    }
    x
}

//! Linear segments with parabolic blends through via points — the seed report's trajectory
//! method (its appendix's `parabolicBlends` / `LinearParabolicBlends`), made rest to rest and
//! timed to the joint limits.
//!
//! Follows Craig, *Introduction to Robotics: Mechanics and Control* (3rd ed.), §7.3, "Linear
//! function with parabolic blends for a path with via points":
//!
//! - every segment `i` (waypoint `i` to `i + 1`) lasts `h_i` seconds, the same for all joints,
//!   so the joints are synchronised at the via times `t_k = h_0 + … + h_{k-1}`;
//! - between blends a joint moves linearly; at an interior via point the two neighbouring
//!   lines meet at `(t_k, θ_k)` and a parabolic blend of constant acceleration `±a` (rad/s²)
//!   centred at `t_k` joins them, lasting `|θ̇_out − θ̇_in| / a` seconds;
//! - the first blend starts at `t = 0` at rest at `θ_0` and the first line, extended, passes
//!   through `θ_1` at `t_1` (Craig's first-segment equations: the blend lasts
//!   `h − √(h² − 2|Δθ|/a)` for a first segment of `h` s); the last blend mirrors it and ends
//!   at rest exactly at the last waypoint at `t = T`.
//!
//! With two waypoints this is the classic trapezoidal-velocity (LSPB) move of each joint
//! stretched to the common duration with its own blend acceleration (Spong, *Robot Modeling
//! and Control*, §5.5.2).
//!
//! Unlike the report's code, whose first and last blends are centred on the end times (so at
//! `t_0` its curve is neither at the first waypoint nor at rest), the ends here are exact. The
//! blend acceleration here is `q̈` in the blend: the report's `a` in `y = ax² + bx + c` is half
//! of it.

use super::{check_limits, check_waypoints, JointLimits, JointTrajectory, TrajectoryError};

/// Shortest segment `through` uses, s (a segment where no joint moves).
const MIN_SEGMENT: f64 = 1e-6;
/// Relative slack for rounding in the feasibility checks.
const SLACK: f64 = 1e-9;
/// Growth rounds of the timing before every segment still in conflict jumps to its bound.
const MAX_ROUNDS: usize = 10_000;

/// The acceleration of the parabolic blends, rad/s²: one value for every joint or one per
/// joint. `2.0.into()` and `vec![…].into()` both work.
#[derive(Debug, Clone, PartialEq)]
pub enum BlendAcceleration {
    /// The same blend acceleration for every joint, rad/s².
    Uniform(f64),
    /// One blend acceleration per joint, rad/s².
    PerJoint(Vec<f64>),
}

impl From<f64> for BlendAcceleration {
    fn from(a: f64) -> Self {
        BlendAcceleration::Uniform(a)
    }
}

impl From<Vec<f64>> for BlendAcceleration {
    fn from(a: Vec<f64>) -> Self {
        BlendAcceleration::PerJoint(a)
    }
}

impl From<&[f64]> for BlendAcceleration {
    fn from(a: &[f64]) -> Self {
        BlendAcceleration::PerJoint(a.to_vec())
    }
}

impl BlendAcceleration {
    /// One positive finite value per joint (rad/s²) for `n` joints.
    fn resolve(&self, n: usize) -> Result<Vec<f64>, TrajectoryError> {
        let values = match self {
            BlendAcceleration::Uniform(a) => vec![*a; n],
            BlendAcceleration::PerJoint(a) if a.len() == n => a.clone(),
            BlendAcceleration::PerJoint(a) => {
                return Err(TrajectoryError::DimensionMismatch {
                    expected: n,
                    got: a.len(),
                })
            }
        };
        for (joint, &value) in values.iter().enumerate() {
            if !(value.is_finite() && value > 0.0) {
                return Err(TrajectoryError::BadBlendAcceleration { joint, value });
            }
        }
        Ok(values)
    }
}

/// Linear segments joined by parabolic blends through via points, at rest at both ends, all
/// joints on the same via times (Craig §7.3; see the module documentation).
///
/// **It passes near, not through, the interior via points**: at the via time `t_k` joint `j`
/// is off its waypoint by `(θ̇_out − θ̇_in)² / (8a_j)` rad, where `θ̇_in`, `θ̇_out` (rad/s) are
/// the speeds of the lines before and after and `a_j` the blend acceleration (rad/s²). With
/// speeds within the limit `V_j` this is at most `V_j² / (2a_j)` rad; it is also the largest
/// gap between the blend and the corner of the piecewise-linear path. The first and last
/// waypoints are met exactly, at rest. Velocity is continuous (C¹); acceleration is `±a_j` in
/// the blends and 0 on the lines.
#[derive(Debug, Clone, PartialEq)]
pub struct ParabolicBlend {
    /// Via (knot) times, s: 0, then the end of each segment.
    times: Vec<f64>,
    /// One plan per joint.
    joints: Vec<JointBlends>,
}

/// One joint's corners, lines and blends.
#[derive(Debug, Clone, PartialEq)]
struct JointBlends {
    /// Corner times, s: the via times inside, the centres of the first and last blends at the
    /// ends.
    corners: Vec<f64>,
    /// Corner positions (the waypoints), rad.
    positions: Vec<f64>,
    /// Speeds of the lines from corner `k` to `k + 1`, rad/s.
    speeds: Vec<f64>,
    /// Half-width of the blend centred at each corner, s.
    half: Vec<f64>,
    /// Signed acceleration of each blend, rad/s².
    acc: Vec<f64>,
}

impl ParabolicBlend {
    /// The near-fastest blend trajectory through `waypoints` (at least two, rad) with blend
    /// acceleration `blend` (rad/s²), every line within the joints' velocity limits (rad/s)
    /// and every blend at `blend ≤` the acceleration limit (rad/s²).
    ///
    /// A blend acceleration above a joint's acceleration limit is refused
    /// ([`TrajectoryError::BlendAboveLimit`]), not clamped; zero, negative or NaN is
    /// [`TrajectoryError::BadBlendAcceleration`]. A small blend acceleration is never an error
    /// here: the segments are *stretched* until the blends fit (so a weak blend gives a slow
    /// trajectory). Segment durations start at each segment's speed-limited time (the
    /// trapezoid time for the first and last) and grow where blends overlap; this is not the
    /// time-optimal timing. The duration is not bounded here (the config layer bounds the
    /// limits); one that overflows is [`TrajectoryError::DurationNotFinite`].
    pub fn through(
        waypoints: &[Vec<f64>],
        limits: &[JointLimits],
        blend: impl Into<BlendAcceleration>,
    ) -> Result<Self, TrajectoryError> {
        let n = check_waypoints(waypoints)?;
        check_limits(limits, n)?;
        let accel = blend.into().resolve(n)?;
        for (joint, (l, &a)) in limits.iter().zip(&accel).enumerate() {
            if a > l.acceleration {
                return Err(TrajectoryError::BlendAboveLimit {
                    joint,
                    blend: a,
                    limit: l.acceleration,
                });
            }
        }
        let durations = timing(waypoints, limits, &accel);
        if !durations.iter().sum::<f64>().is_finite() {
            return Err(TrajectoryError::DurationNotFinite);
        }
        Self::build(waypoints, &durations, &accel)
    }

    /// The blend trajectory with given segment durations (s, one per pair of neighbouring
    /// waypoints), as the seed report plans it (it gives the via times). No velocity limits
    /// are applied. A blend acceleration too small for the timing — neighbouring blends would
    /// overlap, or the first/last blend cannot reach its line in time (`h² < 2|Δθ|/a`, or
    /// `h² < 4|Δθ|/a` for a single segment) — is [`TrajectoryError::BlendTooWeak`].
    pub fn with_durations(
        waypoints: &[Vec<f64>],
        durations: &[f64],
        blend: impl Into<BlendAcceleration>,
    ) -> Result<Self, TrajectoryError> {
        let n = check_waypoints(waypoints)?;
        if durations.len() != waypoints.len() - 1 {
            return Err(TrajectoryError::DimensionMismatch {
                expected: waypoints.len() - 1,
                got: durations.len(),
            });
        }
        for (segment, &value) in durations.iter().enumerate() {
            if !(value.is_finite() && value > 0.0) {
                return Err(TrajectoryError::BadDuration { segment, value });
            }
        }
        let accel = blend.into().resolve(n)?;
        Self::build(waypoints, durations, &accel)
    }

    /// Lays out every joint; refuses overlapping blends.
    fn build(
        waypoints: &[Vec<f64>],
        durations: &[f64],
        accel: &[f64],
    ) -> Result<Self, TrajectoryError> {
        let mut times = vec![0.0];
        for h in durations {
            times.push(times.last().copied().unwrap_or(0.0) + h);
        }
        let mut joints = Vec::with_capacity(accel.len());
        for (joint, &a) in accel.iter().enumerate() {
            let theta: Vec<f64> = waypoints.iter().map(|w| w[joint]).collect();
            let (plan, gaps) = JointBlends::layout(&theta, durations, a);
            if let Some(segment) = (0..gaps.len()).find(|&i| gaps[i] < -SLACK * durations[i]) {
                return Err(TrajectoryError::BlendTooWeak { joint, segment });
            }
            joints.push(plan);
        }
        Ok(Self { times, joints })
    }

    /// Via times, s: the trajectory is near waypoint `i` at `knot_times()[i]` (exactly at the
    /// first and last).
    pub fn knot_times(&self) -> &[f64] {
        &self.times
    }

    /// The largest blend acceleration each joint uses, rad/s²: the blend acceleration asked
    /// for (up to rounding), or 0 for a joint that never changes speed.
    pub fn blend_accelerations(&self) -> Vec<f64> {
        self.joints
            .iter()
            .map(|j| j.acc.iter().fold(0.0, |m: f64, a| m.max(a.abs())))
            .collect()
    }

    /// `(q, q̇, q̈)` per joint at `t` (s, clamped to `[0, T]`).
    fn eval(&self, t: f64) -> Vec<(f64, f64, f64)> {
        let total = self.duration();
        let t = t.clamp(0.0, total);
        self.joints.iter().map(|j| j.eval(t, total)).collect()
    }
}

/// Where the first (or, mirrored, the last) blend of a joint is centred, s from its end of the
/// trajectory, for a move of `delta` rad over a segment of `h` s at blend acceleration `a`
/// (rad/s²). The blend lasts `2x` and reaches the line's speed `2a·x`; the line passes the
/// waypoint at the segment's other end at `h` (Craig §7.3: `2a·x·(h − x) = |Δ|`), or, when
/// both end blends share the one segment (`shared`), the line runs between the two blend
/// centres (`2a·x·(h − 2x) = |Δ|`). Returns `(x, shortfall)`: the shortfall (s) is how much
/// longer `h` must be for a real solution (0 when there is one).
fn end_corner(delta: f64, h: f64, a: f64, shared: bool) -> (f64, f64) {
    let c = if shared { 4.0 } else { 2.0 } * delta.abs() / a;
    let disc = h * h - c;
    if disc < -SLACK * h * h {
        return (0.5 * h / if shared { 2.0 } else { 1.0 }, c.sqrt() - h);
    }
    // x = (h − √disc)/2 (or /4), written without cancellation.
    let x = delta.abs() / (a * (h + disc.max(0.0).sqrt()));
    (x, 0.0)
}

impl JointBlends {
    /// Corners, lines and blends of one joint through `theta` (rad) with segment durations
    /// `h` (s) and blend acceleration `a` (rad/s²), and each segment's free time between its
    /// two blends (s, negative where they overlap or cannot fit).
    fn layout(theta: &[f64], h: &[f64], a: f64) -> (Self, Vec<f64>) {
        let mut corners = vec![0.0];
        for d in h {
            corners.push(corners.last().copied().unwrap_or(0.0) + d);
        }
        let last = theta.len() - 1;
        // The same sum as ParabolicBlend::build's knot times.
        let total = corners[last];
        let shared = last == 1;
        let (x0, short0) = end_corner(theta[1] - theta[0], h[0], a, shared);
        let (x1, short1) = end_corner(theta[last] - theta[last - 1], h[last - 1], a, shared);
        corners[0] = x0;
        corners[last] = total - x1;
        let speeds: Vec<f64> = (0..last)
            .map(|k| (theta[k + 1] - theta[k]) / (corners[k + 1] - corners[k]))
            .collect();
        let (half, acc) = blends(&speeds, a, x0, x1);
        let mut gaps: Vec<f64> = (0..last)
            .map(|k| (corners[k + 1] - half[k + 1]) - (corners[k] + half[k]))
            .collect();
        gaps[0] = gaps[0].min(-short0);
        gaps[last - 1] = gaps[last - 1].min(-short1);
        let plan = JointBlends {
            corners,
            positions: theta.to_vec(),
            speeds,
            half,
            acc,
        };
        (plan, gaps)
    }

    /// `(q, q̇, q̈)` at `t` in `[0, total]` s (rad, rad/s, rad/s²); exactly the last waypoint,
    /// at rest, at `total`.
    fn eval(&self, t: f64, total: f64) -> (f64, f64, f64) {
        let last = self.corners.len() - 1;
        if t >= total {
            return (self.positions[last], 0.0, self.acc[last]);
        }
        // The last corner whose blend has started (blend starts are increasing).
        let started = (0..=last)
            .rev()
            .find(|&k| self.corners[k] - self.half[k] <= t);
        let Some(k) = started else {
            return (self.positions[0], 0.0, 0.0);
        };
        let w = t - self.corners[k];
        if w <= self.half[k] {
            let v_in = if k == 0 { 0.0 } else { self.speeds[k - 1] };
            let u = w + self.half[k];
            let q = self.positions[k] + v_in * w + 0.5 * self.acc[k] * u * u;
            (q, v_in + self.acc[k] * u, self.acc[k])
        } else {
            let v = self.speeds.get(k).copied().unwrap_or(0.0);
            (self.positions[k] + v * w, v, 0.0)
        }
    }
}

/// Half-widths (s) and signed accelerations (rad/s²) of the blends at the corners between
/// lines of `speeds` (rad/s), at rest before the first and after the last corner: `±a` inside;
/// the end blends have half-widths `x0` and `x1` (s, from [`end_corner`]; taken as given, not
/// as a difference of times, which would lose digits for short blends late in a long
/// trajectory).
fn blends(speeds: &[f64], a: f64, x0: f64, x1: f64) -> (Vec<f64>, Vec<f64>) {
    let last = speeds.len();
    let mut half = vec![0.0; last + 1];
    let mut acc = vec![0.0; last + 1];
    for k in 0..=last {
        let v_in = if k == 0 { 0.0 } else { speeds[k - 1] };
        let v_out = speeds.get(k).copied().unwrap_or(0.0);
        let dv = v_out - v_in;
        half[k] = if k == 0 {
            x0
        } else if k == last {
            x1
        } else {
            dv.abs() / (2.0 * a)
        };
        if half[k] > 0.0 && dv != 0.0 {
            acc[k] = dv / (2.0 * half[k]);
        }
    }
    (half, acc)
}

/// Segment durations (s) for `through`: start from lower bounds (speed limits; the trapezoid
/// time for the end segments) and grow the segments whose blends overlap, at least 1 % a round,
/// up to a bound at which they are known to fit: with every line within `V_j` (which the lower
/// bounds ensure, and growing keeps), the blend half-widths beside a segment are at most
/// `V_j/a_j` each, so a segment of `2·max_j V_j/a_j` s always has room. Terminates: each round
/// grows some segment by ≥ 1 % toward its bound, and after [`MAX_ROUNDS`] the rest jump there.
fn timing(waypoints: &[Vec<f64>], limits: &[JointLimits], accel: &[f64]) -> Vec<f64> {
    let m = waypoints.len();
    let mut h: Vec<f64> = (0..m - 1)
        .map(|i| lower_bound(waypoints, limits, accel, i))
        .collect();
    let fit = limits
        .iter()
        .zip(accel)
        .map(|(l, a)| 2.0 * l.velocity / a)
        .fold(0.0, f64::max);
    let caps: Vec<f64> = h.iter().map(|&d| d.max(fit) * (1.0 + SLACK)).collect();
    for round in 0..=MAX_ROUNDS {
        let need = shortfalls(waypoints, limits, accel, &h);
        let mut grew = false;
        for i in 0..h.len() {
            let (short, ratio) = need[i];
            if (short > SLACK * h[i] || ratio > 1.0 + SLACK) && h[i] < caps[i] {
                let target = if round == MAX_ROUNDS {
                    caps[i]
                } else {
                    (h[i] * 1.01).max(h[i] + short).max(h[i] * ratio)
                };
                h[i] = target.min(caps[i]);
                grew = true;
            }
        }
        if !grew {
            break;
        }
    }
    h
}

/// Per segment: the most any joint's blends overlap or fall short (s, 0 if none) and the
/// largest line speed over the velocity limit.
fn shortfalls(
    waypoints: &[Vec<f64>],
    limits: &[JointLimits],
    accel: &[f64],
    h: &[f64],
) -> Vec<(f64, f64)> {
    let mut need = vec![(0.0_f64, 0.0_f64); h.len()];
    for (j, (l, &a)) in limits.iter().zip(accel).enumerate() {
        let theta: Vec<f64> = waypoints.iter().map(|w| w[j]).collect();
        let (plan, gaps) = JointBlends::layout(&theta, h, a);
        for (i, n) in need.iter_mut().enumerate() {
            n.0 = n.0.max(-gaps[i]);
            n.1 = n.1.max(plan.speeds[i].abs() / l.velocity);
        }
    }
    need
}

/// A lower bound on segment `i`'s duration (s) over all joints: the speed-limited time
/// `|Δθ|/V` inside, and the time to accelerate at `a` into a line that passes the next
/// waypoint within the speed limit at the ends (for one segment: the trapezoid time).
fn lower_bound(waypoints: &[Vec<f64>], limits: &[JointLimits], accel: &[f64], i: usize) -> f64 {
    let m = waypoints.len();
    let end = i == 0 || i == m - 2;
    let mut h = MIN_SEGMENT;
    for (j, (l, &a)) in limits.iter().zip(accel).enumerate() {
        let d = (waypoints[i + 1][j] - waypoints[i][j]).abs();
        let v = l.velocity;
        let t = if m == 2 {
            // LSPB: triangle below v²/a, trapezoid above.
            if d * a <= v * v {
                2.0 * (d / a).sqrt()
            } else {
                d / v + v / a
            }
        } else if end {
            if 2.0 * a * d <= v * v {
                (2.0 * d / a).sqrt()
            } else {
                d / v + v / (2.0 * a)
            }
        } else {
            d / v
        };
        h = h.max(t);
    }
    h
}

impl JointTrajectory for ParabolicBlend {
    fn duration(&self) -> f64 {
        *self.times.last().expect("at least two knots")
    }

    fn position(&self, t: f64) -> Vec<f64> {
        self.eval(t).into_iter().map(|(q, _, _)| q).collect()
    }

    fn velocity(&self, t: f64) -> Vec<f64> {
        self.eval(t).into_iter().map(|(_, v, _)| v).collect()
    }

    /// `±a_j` inside a blend, 0 on a line, rad/s²; a blend's end points belong to the blend,
    /// and `t = T` to the last blend.
    fn acceleration(&self, t: f64) -> Vec<f64> {
        self.eval(t).into_iter().map(|(_, _, a)| a).collect()
    }
}

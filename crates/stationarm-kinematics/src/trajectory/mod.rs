//! Pure trajectory planning in joint space: time laws, point-to-point moves, splines through
//! via points, and straight Cartesian lines tracked by IK.
//!
//! Every trajectory here starts and ends at rest, is time-synchronised across joints, and
//! respects per-joint velocity and acceleration limits ([`JointLimits`]).
//!
//! | type | through via points | position continuity | acceleration |
//! |---|---|---|---|
//! | [`PointToPoint`] | no (start, goal) | C¹ trapezoid, C² quintic | exact |
//! | [`CubicSpline`] | exactly through | C² | exact, piecewise linear |
//! | [`ParabolicBlend`] | near (blends round the corners) | C¹ | exact, piecewise constant |
//! | [`Polyline`] | exactly, on straight segments, at rest at each | C¹ trapezoid, C² quintic | exact |
//! | [`CartesianLine`] | a straight tip line | C⁰ on its IK grid | from the grid (see there) |
//!
//! Runaway protection: construction is O(1) in the duration for every type, and
//! [`CartesianLine`]'s IK grid is refused above [`MAX_GRID_POINTS`] points. Durations
//! themselves are *not* bounded here — limits of 1e-12 rad/s give durations of ~1e12 s; the
//! configuration layer bounds speeds. A duration that overflows to infinity is a typed error
//! ([`TrajectoryError::DurationNotFinite`]).

mod blend;
mod cartesian;
mod polyline;
mod profile;
mod spline;

pub use blend::{BlendAcceleration, ParabolicBlend};
pub use cartesian::{CartesianLine, MAX_GRID_POINTS};
pub use polyline::Polyline;
pub use profile::{PointToPoint, Profile, TimeLaw};
pub use spline::CubicSpline;

/// Per-joint kinematic limits used for timing, rad/s and rad/s².
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JointLimits {
    /// Largest speed, rad/s.
    pub velocity: f64,
    /// Largest acceleration, rad/s².
    pub acceleration: f64,
}

/// Errors of trajectory construction.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum TrajectoryError {
    /// Waypoints, limits or the joint vector disagree in length.
    #[error("expected {expected} joint values, got {got}")]
    DimensionMismatch {
        /// Joints expected.
        expected: usize,
        /// Values given.
        got: usize,
    },
    /// A limit is zero, negative or not finite.
    #[error("joint {joint}: velocity and acceleration limits must be positive and finite")]
    BadLimit {
        /// Index of the joint.
        joint: usize,
    },
    /// A spline or blend needs at least two waypoints.
    #[error("a trajectory through via points needs at least two waypoints, got {0}")]
    TooFewWaypoints(usize),
    /// A blend acceleration (rad/s²) is zero, negative or not finite.
    #[error("joint {joint}: blend acceleration {value} rad/s^2 must be positive and finite")]
    BadBlendAcceleration {
        /// Index of the joint.
        joint: usize,
        /// Value given, rad/s².
        value: f64,
    },
    /// A blend acceleration is above the joint's acceleration limit (refused, not clamped).
    #[error(
        "joint {joint}: blend acceleration {blend} rad/s^2 is above the limit {limit} rad/s^2"
    )]
    BlendAboveLimit {
        /// Index of the joint.
        joint: usize,
        /// Blend acceleration given, rad/s².
        blend: f64,
        /// The joint's acceleration limit, rad/s².
        limit: f64,
    },
    /// With fixed segment durations, a joint's blends do not fit: the blend acceleration is too
    /// small for the timing (the blends would overlap, or the first/last blend cannot reach the
    /// linear segment's speed in time).
    #[error("joint {joint}: blend acceleration too small for the duration of segment {segment}")]
    BlendTooWeak {
        /// Index of the joint.
        joint: usize,
        /// Index of the segment (0 is between waypoints 0 and 1).
        segment: usize,
    },
    /// A given segment duration (s) is zero, negative or not finite.
    #[error("segment {segment}: duration {value} s must be positive and finite")]
    BadDuration {
        /// Index of the segment.
        segment: usize,
        /// Value given, s.
        value: f64,
    },
    /// A Cartesian speed (m/s) or grid spacing (m) is zero, negative or not finite.
    #[error("Cartesian line: speed {speed} m/s and grid {grid} m must be positive and finite")]
    BadLineParameter {
        /// Tip speed limit given, m/s.
        speed: f64,
        /// IK grid spacing given, m.
        grid: f64,
    },
    /// The Cartesian line would need more IK grid points than [`MAX_GRID_POINTS`].
    #[error("Cartesian line needs {points:.3e} grid points, more than the {max} allowed")]
    GridTooFine {
        /// Grid points the line would need.
        points: f64,
        /// Largest number allowed.
        max: usize,
    },
    /// A waypoint or start configuration holds NaN or infinity.
    #[error("waypoint {waypoint}, joint {joint}: position is not finite")]
    NonFiniteWaypoint {
        /// Index of the waypoint (0 for a start, 1 for a goal).
        waypoint: usize,
        /// Index of the joint.
        joint: usize,
    },
    /// The limits are so small that the duration (s) overflows to infinity.
    #[error("the limits make the duration infinite")]
    DurationNotFinite,
    /// The start configuration does not fit the chain.
    #[error(transparent)]
    Chain(#[from] crate::ChainError),
    /// The IK could not follow a Cartesian line.
    #[error("straight-line motion broke off at {fraction:.0}% of the line")]
    LineNotTrackable {
        /// Fraction of the line reached, percent.
        fraction: f64,
        /// Why the IK failed there.
        source: crate::IkError,
    },
    /// The IK followed the line but a joint jumped (a singularity or a branch change).
    #[error(
        "straight-line motion needs a joint jump of {jump:.3} rad at {fraction:.0}% of the line"
    )]
    LineDiscontinuous {
        /// Fraction of the line, percent.
        fraction: f64,
        /// Largest joint change between neighbouring grid points, radians.
        jump: f64,
    },
}

/// A joint-space trajectory: positions, velocities and accelerations at any time in
/// `[0, duration]`.
pub trait JointTrajectory: std::fmt::Debug + Send + Sync {
    /// Duration, seconds.
    fn duration(&self) -> f64;
    /// Joint positions (rad) at time `t` seconds, clamped to `[0, duration]`.
    fn position(&self, t: f64) -> Vec<f64>;
    /// Joint velocities (rad/s) at time `t` seconds, clamped to `[0, duration]`.
    fn velocity(&self, t: f64) -> Vec<f64>;
    /// Joint accelerations (rad/s²) at time `t` seconds, clamped to `[0, duration]`. Where the
    /// acceleration jumps (the corners of a trapezoid or a blend) the value of the phase that
    /// contains `t` is returned; see each type for which side.
    fn acceleration(&self, t: f64) -> Vec<f64>;
}

/// Checks that `limits` has `n` entries, each positive and finite (rad/s, rad/s²).
pub(crate) fn check_limits(limits: &[JointLimits], n: usize) -> Result<(), TrajectoryError> {
    if limits.len() != n {
        return Err(TrajectoryError::DimensionMismatch {
            expected: n,
            got: limits.len(),
        });
    }
    for (joint, l) in limits.iter().enumerate() {
        let ok = |v: f64| v.is_finite() && v > 0.0;
        if !(ok(l.velocity) && ok(l.acceleration)) {
            return Err(TrajectoryError::BadLimit { joint });
        }
    }
    Ok(())
}

/// Checks that there are at least two waypoints, all of the first one's length and finite
/// (rad); returns the number of joints.
pub(crate) fn check_waypoints<W: AsRef<[f64]>>(waypoints: &[W]) -> Result<usize, TrajectoryError> {
    if waypoints.len() < 2 {
        return Err(TrajectoryError::TooFewWaypoints(waypoints.len()));
    }
    let n = waypoints[0].as_ref().len();
    for (waypoint, w) in waypoints.iter().enumerate() {
        let w = w.as_ref();
        if w.len() != n {
            return Err(TrajectoryError::DimensionMismatch {
                expected: n,
                got: w.len(),
            });
        }
        if let Some(joint) = w.iter().position(|q| !q.is_finite()) {
            return Err(TrajectoryError::NonFiniteWaypoint { waypoint, joint });
        }
    }
    Ok(n)
}

//! Pure trajectory planning in joint space: time laws, point-to-point moves, splines through
//! via points, and straight Cartesian lines tracked by IK.
//!
//! Every trajectory here starts and ends at rest, is time-synchronised across joints, and
//! respects per-joint velocity and acceleration limits ([`JointLimits`]).

mod cartesian;
mod profile;
mod spline;

pub use cartesian::CartesianLine;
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
    /// A spline needs at least two waypoints.
    #[error("a spline needs at least two waypoints, got {0}")]
    TooFewWaypoints(usize),
    /// The IK could not follow a Cartesian line.
    #[error("straight-line motion broke off at {fraction:.0}% of the line")]
    LineNotTrackable {
        /// Fraction of the line reached, percent.
        fraction: f64,
        /// Why the IK failed there.
        source: crate::kinematics::IkError,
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

/// A joint-space trajectory: positions and velocities at any time in `[0, duration]`.
pub trait JointTrajectory: std::fmt::Debug + Send + Sync {
    /// Duration, seconds.
    fn duration(&self) -> f64;
    /// Joint positions (rad) at time `t` seconds, clamped to `[0, duration]`.
    fn position(&self, t: f64) -> Vec<f64>;
    /// Joint velocities (rad/s) at time `t`.
    fn velocity(&self, t: f64) -> Vec<f64>;
}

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

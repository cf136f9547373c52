//! A joint-space polyline that stops at every corner: one synchronised point-to-point move per
//! segment, so the joints follow each straight segment exactly. What a path planner that checked
//! the segments (and nothing else) for collisions can hand on without re-checking a rounded
//! corner.

use super::{check_limits, check_waypoints, JointLimits, JointTrajectory, TrajectoryError};
use super::{PointToPoint, Profile};

/// Straight segments between waypoints, at rest at each waypoint.
#[derive(Debug, Clone, PartialEq)]
pub struct Polyline {
    segments: Vec<PointToPoint>,
    /// Start time of each segment, s, and the total duration last.
    starts: Vec<f64>,
}

impl Polyline {
    /// The fastest motion through `waypoints` (rad, at least two) within `limits`, each
    /// segment on `profile`'s time law.
    pub fn through<W: AsRef<[f64]>>(
        waypoints: &[W],
        limits: &[JointLimits],
        profile: Profile,
    ) -> Result<Self, TrajectoryError> {
        let n = check_waypoints(waypoints)?;
        check_limits(limits, n)?;
        let mut segments = Vec::with_capacity(waypoints.len() - 1);
        let mut starts = vec![0.0];
        for pair in waypoints.windows(2) {
            let segment = PointToPoint::new(pair[0].as_ref(), pair[1].as_ref(), limits, profile)?;
            let end = starts[starts.len() - 1] + segment.duration();
            if !end.is_finite() {
                return Err(TrajectoryError::DurationNotFinite);
            }
            starts.push(end);
            segments.push(segment);
        }
        Ok(Self { segments, starts })
    }

    /// The segment that holds `t` (clamped to the duration) and the time into it.
    fn at(&self, t: f64) -> (&PointToPoint, f64) {
        let t = t.clamp(0.0, self.duration());
        let k = self.starts[1..]
            .iter()
            .position(|&end| t < end)
            .unwrap_or(self.segments.len() - 1);
        (&self.segments[k], t - self.starts[k])
    }
}

impl JointTrajectory for Polyline {
    fn duration(&self) -> f64 {
        self.starts[self.starts.len() - 1]
    }

    fn position(&self, t: f64) -> Vec<f64> {
        let (segment, local) = self.at(t);
        segment.position(local)
    }

    fn velocity(&self, t: f64) -> Vec<f64> {
        let (segment, local) = self.at(t);
        segment.velocity(local)
    }

    /// The acceleration of the segment that holds `t`; at a corner, the next segment's start.
    fn acceleration(&self, t: f64) -> Vec<f64> {
        let (segment, local) = self.at(t);
        segment.acceleration(local)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const LIMITS: [JointLimits; 2] = [JointLimits {
        velocity: 0.5,
        acceleration: 0.8,
    }; 2];

    #[test]
    fn it_passes_every_corner_at_rest_and_stays_on_the_segments() {
        let w = [[0.0, 0.0], [1.0, 0.0], [1.0, -0.5], [0.2, 0.3]];
        let p = Polyline::through(&w, &LIMITS, Profile::Trapezoid).unwrap();
        for (k, corner) in w.iter().enumerate() {
            let t = p.starts[k];
            let q = p.position(t);
            assert!((q[0] - corner[0]).abs() < 1e-12 && (q[1] - corner[1]).abs() < 1e-12);
            assert!(p.velocity(t).iter().all(|v| v.abs() < 1e-12), "corner {k}");
        }
        // Every sample lies on its segment: collinear with the segment's ends.
        for i in 0..=300 {
            let t = p.duration() * i as f64 / 300.0;
            let (seg, _) = p.at(t);
            let k = p
                .segments
                .iter()
                .position(|s| std::ptr::eq(s, seg))
                .unwrap();
            let (a, b, q) = (w[k], w[k + 1], p.position(t));
            let cross = (b[0] - a[0]) * (q[1] - a[1]) - (b[1] - a[1]) * (q[0] - a[0]);
            assert!(cross.abs() < 1e-12, "t = {t}");
            let v = p.velocity(t);
            assert!(v.iter().all(|x| x.abs() <= 0.5 + 1e-12));
        }
    }

    #[test]
    fn one_waypoint_is_refused() {
        let err = Polyline::through(&[[0.0, 0.0]], &LIMITS, Profile::Quintic).unwrap_err();
        assert_eq!(err, TrajectoryError::TooFewWaypoints(1));
    }
}

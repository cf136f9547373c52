//! The live viewer's clock: simulated time shown against wall time at a chosen speed, counted
//! from the first frame, with the time paused left out. A frame later than its time by up to
//! [`MAX_LAG`] keeps the clock ahead, so the frames it is late for are skipped and the walk keeps
//! to the clock however slowly the window draws; beyond that the clock waits for the walk (one
//! that simulates slower than the speed), so the frames never thin out. Pure: the wall time is
//! given, so it is tested without a window.

use std::time::{Duration, Instant};

/// How far the clock may run ahead of the walk, wall time. A window that draws slowly is late
/// by about one drawing; a walk that simulates slower than the chosen speed would fall further
/// behind at every frame, so beyond this the clock waits for it.
pub const MAX_LAG: Duration = Duration::from_millis(250);

/// Simulated time against wall time.
#[derive(Debug, Clone)]
pub struct PaceClock {
    /// Simulated seconds per wall second.
    speed: f64,
    /// The first frame: its wall time and simulated time.
    start: Option<(Instant, f64)>,
    /// Wall time left out since: paused, or waiting for a slow walk.
    left_out: Duration,
}

impl PaceClock {
    /// A clock at `speed` simulated seconds per wall second, started by its first frame.
    pub fn new(speed: f64) -> PaceClock {
        PaceClock {
            speed,
            start: None,
            left_out: Duration::ZERO,
        }
    }

    /// The wall time after the clock's start at which simulated time `t` is due (`now`: the
    /// first frame, when the clock has not started).
    pub fn due(&mut self, t: f64, now: Instant) -> Duration {
        let (_, start) = *self.start.get_or_insert((now, t));
        Duration::from_secs_f64(((t - start) / self.speed).max(0.0))
    }

    /// The wall time shown since the start at `now`, what was left out not counted.
    pub fn shown(&self, now: Instant) -> Duration {
        self.start.map_or(Duration::ZERO, |(wall, _)| {
            now.saturating_duration_since(wall)
                .saturating_sub(self.left_out)
        })
    }

    /// Leaves `pause` out of the clock.
    pub fn leave_out(&mut self, pause: Duration) {
        self.left_out += pause;
    }

    /// After a frame due at `due` was shown at `now`: lateness beyond [`MAX_LAG`] is left out,
    /// so the clock never runs further ahead of the walk.
    pub fn shown_late(&mut self, due: Duration, now: Instant) {
        if let Some(excess) = self.shown(now).saturating_sub(due).checked_sub(MAX_LAG) {
            self.left_out += excess;
        }
    }

    /// The simulated time the clock has reached at `now`, s (minus infinity before the first
    /// frame). A frame due before it is late and is skipped.
    pub fn sim_time(&self, now: Instant) -> f64 {
        self.start.map_or(f64::NEG_INFINITY, |(_, start)| {
            start + self.shown(now).as_secs_f64() * self.speed
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const S: fn(f64) -> Duration = Duration::from_secs_f64;

    #[test]
    fn the_clock_starts_with_the_first_frame_and_runs_at_the_speed() {
        let t0 = Instant::now();
        let mut c = PaceClock::new(2.0);
        assert_eq!(c.sim_time(t0), f64::NEG_INFINITY);
        assert_eq!(
            c.due(5.0, t0 + S(3.0)),
            Duration::ZERO,
            "the first frame starts it"
        );
        assert_eq!(c.due(6.0, t0), S(0.5));
        assert!((c.sim_time(t0 + S(4.0)) - 7.0).abs() < 1e-9);
    }

    #[test]
    fn a_pause_is_left_out() {
        let t0 = Instant::now();
        let mut c = PaceClock::new(1.0);
        c.due(0.0, t0);
        c.leave_out(S(10.0));
        assert!((c.sim_time(t0 + S(12.0)) - 2.0).abs() < 1e-9);
    }

    #[test]
    fn a_frame_a_little_late_keeps_the_clock_ahead_and_a_slow_walk_is_waited_for() {
        let t0 = Instant::now();
        let mut c = PaceClock::new(2.0);
        c.due(0.0, t0);
        // Due at 1 s, shown at 1.1 s (a slow drawing): the clock stays 0.1 s ahead, so the
        // frames of the next 0.2 simulated s are skipped.
        let due = c.due(2.0, t0);
        c.shown_late(due, t0 + S(1.1));
        assert!((c.sim_time(t0 + S(1.1)) - 2.2).abs() < 1e-9);
        // Shown 3 s late (a walk slower than the speed): the clock is held MAX_LAG ahead.
        let due = c.due(3.0, t0);
        c.shown_late(due, t0 + S(4.5));
        let ahead = c.sim_time(t0 + S(4.5)) - 3.0;
        assert!(
            (ahead - 2.0 * MAX_LAG.as_secs_f64()).abs() < 1e-9,
            "{ahead}"
        );
    }
}

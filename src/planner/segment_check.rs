//! A sound check of a straight joint-space segment: no configuration on it touches the station
//! or the arm's own links, and every configuration measured on it keeps the margins.
//!
//! Turning the joints by `Δq` moves no point of the arm by more than `E·Σ|Δqᵢ|` (`E`: the arm's
//! extent, [`Sim::arm_extent`](crate::sim::Sim::arm_extent)), so a distance changes by at most
//! that along a segment. Every configuration of a segment lies within half its length of one
//! of its ends: where both ends keep the margins with more than `E·Σ|Δqᵢ|/2` to spare, every
//! configuration of the segment keeps them. Otherwise its middle is measured and both halves
//! are checked the same way, down to [`MIN_SEGMENT`]. A segment through an obstacle thinner than
//! the margin is thereby found, however thin, where sampling a handful of points would miss it;
//! and the executor's sampled check of a path made of such segments cannot fail. The work is
//! bounded: past [`MAX_PROBES`] measurements every further segment is taken as blocked.

use super::clearance_probe::ClearanceProbe;
use crate::model::ChainJoints;
use crate::sim::Clearance;

/// Joint travel (rad, `Σ|Δqᵢ|`) below which a segment is not halved again: one that still
/// needs halving is taken as blocked.
const MIN_SEGMENT: f64 = 1e-5;

/// Most configurations one checker measures (memoised ones not counted).
const MAX_PROBES: usize = 40_000;

/// Checks segments on a probe.
pub struct SegmentCheck<'p, 's> {
    probe: &'p mut ClearanceProbe<'s>,
    /// The arm's extent, m.
    extent: f64,
    /// Station and self margins, m.
    margins: (f64, f64),
    /// Segments checked so far.
    pub segments: usize,
    /// Configurations measured so far.
    probes: usize,
}

impl<'p, 's> SegmentCheck<'p, 's> {
    /// Checks on `probe` with the arm's `extent` (m) and the `margins` (station, own links; m)
    /// every measured configuration must keep.
    pub fn new(probe: &'p mut ClearanceProbe<'s>, extent: f64, margins: (f64, f64)) -> Self {
        Self {
            probe,
            extent,
            margins,
            segments: 0,
            probes: 0,
        }
    }

    /// The clearance at `q` when it keeps the margins.
    fn keeps(&mut self, q: &[f64]) -> Option<Clearance> {
        self.probes += 1;
        if self.probes > MAX_PROBES {
            return None;
        }
        let c = self.probe.at(&ChainJoints::new(q));
        (c.station >= self.margins.0 && c.self_links >= self.margins.1).then_some(c)
    }

    /// Whether configuration `q` keeps the margins.
    pub fn point(&mut self, q: &[f64]) -> bool {
        self.keeps(q).is_some()
    }

    /// Whether the straight segment from `a` to `b` is clear (module documentation).
    pub fn segment(&mut self, a: &[f64], b: &[f64]) -> bool {
        self.segments += 1;
        match (self.keeps(a), self.keeps(b)) {
            (Some(ca), Some(cb)) => self.halves(a, ca, b, cb),
            _ => false,
        }
    }

    fn halves(&mut self, a: &[f64], ca: Clearance, b: &[f64], cb: Clearance) -> bool {
        let travel: f64 = a.iter().zip(b).map(|(x, y)| (x - y).abs()).sum();
        let spare = |c: &Clearance| (c.station - self.margins.0).min(c.self_links - self.margins.1);
        let room = spare(&ca).min(spare(&cb));
        if self.extent * travel / 2.0 < room {
            return true;
        }
        if travel < MIN_SEGMENT {
            return false;
        }
        let mid: Vec<f64> = a.iter().zip(b).map(|(x, y)| 0.5 * (x + y)).collect();
        let Some(cm) = self.keeps(&mid) else {
            return false;
        };
        self.halves(a, ca, &mid, cm) && self.halves(&mid, cm, b, cb)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::Foot;
    use crate::test_support::{thin_plate, yawed};

    #[test]
    fn a_segment_through_a_plate_thinner_than_the_margin_is_refused_though_its_ends_clear() {
        let mut sim = thin_plate();
        let pose = sim.nominal_socket_pose(sim.socket_index("s0").unwrap());
        let extent = sim.arm_extent();
        let mut probe = ClearanceProbe::new(&mut sim, Foot::A, pose);
        let mut check = SegmentCheck::new(&mut probe, extent, (0.005, 0.003));
        let (a, b) = (yawed(0.3), yawed(-0.3));
        assert!(
            check.point(&a) && check.point(&b),
            "both ends keep the margins"
        );
        assert!(!check.point(&yawed(0.0)), "the middle is in the plate");
        assert!(!check.segment(&a, &b));
        // A segment that stays on one side is clear, and so is every point measured on it.
        assert!(check.segment(&yawed(0.3), &yawed(0.25)));
    }
}

//! What is watched during a step, every physics step: the base foot's drift from its socket,
//! unexpected contacts, the latch loads; every `1 / clearance_hz`: the clearance to the station
//! and between the arm's links (a self-penetration counts as a contact). A clearance
//! measurement is skipped when the arm has moved too little since the last one to come closer
//! than the smallest distances already seen ([`Sim::motion_since`]): the minima are those of
//! measuring every time.

use std::collections::BTreeSet;

use crate::model::Foot;
use crate::planner::CLEARANCE_REACH;
use crate::sim::{ArmPose, Clearance, Sim};

/// The smallest and largest values seen during one step.
#[derive(Debug, Clone, PartialEq)]
pub struct StepWatch {
    /// Base foot and socket.
    pub base: Option<(Foot, usize)>,
    /// Largest base drift, mm.
    pub drift_mm: f64,
    /// Smallest arm–station distance, m.
    pub station_m: f64,
    /// Smallest distance between the arm's links, m.
    pub self_m: f64,
    /// Distinct geom pairs (arm, other) that touched.
    pub contacts: BTreeSet<(usize, usize)>,
    /// Largest latch force, N.
    pub force_n: f64,
    /// Largest latch torque, N·m.
    pub torque_nm: f64,
    /// The last clearance measured and the arm's configuration then.
    last: Option<(Clearance, ArmPose)>,
    /// Set when a measurement brings the arm closer to the station than before in this step:
    /// the distance, m, and the pair (arm geom, station geom); taken by the runner.
    pub closer: Option<(f64, (usize, usize))>,
    /// Clearance measurements made (the rest were skipped as unable to set a new minimum).
    pub clearance_measurements: usize,
}

impl Default for StepWatch {
    fn default() -> Self {
        Self {
            base: None,
            drift_mm: 0.0,
            station_m: CLEARANCE_REACH,
            self_m: CLEARANCE_REACH,
            contacts: BTreeSet::new(),
            force_n: 0.0,
            torque_nm: 0.0,
            closer: None,
            last: None,
            clearance_measurements: 0,
        }
    }
}

impl StepWatch {
    /// A watch of a step whose base foot is `foot` on `socket`.
    pub fn on(foot: Foot, socket: usize) -> Self {
        Self {
            base: Some((foot, socket)),
            ..Self::default()
        }
    }

    /// Measures after a physics step; clearance too when `with_clearance`.
    pub fn measure(&mut self, sim: &mut Sim, with_clearance: bool) {
        let Some((foot, socket)) = self.base else {
            return;
        };
        let (fp, sp) = (
            sim.foot_pose(foot).translation.vector,
            sim.socket_pose(socket).translation.vector,
        );
        self.drift_mm = self.drift_mm.max((fp - sp).norm() * 1000.0);
        let contacts = &mut self.contacts;
        sim.for_each_unexpected_contact(|a, b| {
            contacts.insert((a, b));
        });
        for (force, torque) in sim.latch_loads().into_iter().flatten() {
            self.force_n = self.force_n.max(force);
            self.torque_nm = self.torque_nm.max(torque);
        }
        if with_clearance && !self.cannot_come_closer(sim) {
            let c = sim.clearance_now(foot, CLEARANCE_REACH);
            self.clearance_measurements += 1;
            if c.station < self.station_m {
                self.closer = Some((c.station, c.station_pair));
            }
            self.station_m = self.station_m.min(c.station);
            self.self_m = self.self_m.min(c.self_links);
            if c.self_links < 0.0 {
                self.contacts.insert(c.self_pair);
            }
            self.last = Some((c, sim.arm_pose()));
        }
    }

    /// Whether the arm moved too little since the last measurement for either distance to
    /// drop below its minimum so far (or the links' below zero).
    fn cannot_come_closer(&self, sim: &Sim) -> bool {
        self.last.as_ref().is_some_and(|(c, pose)| {
            let moved = sim.motion_since(pose);
            c.station - moved.world >= self.station_m
                && c.self_links - moved.links >= self.self_m.max(0.0)
        })
    }
}

#[cfg(test)]
mod tests {
    use super::StepWatch;
    use crate::model::{Foot, ModelJoints};
    use crate::sim::Sim;
    use crate::test_support::shipped;

    /// Foot A on socket 0, the arm swept kinematically through `n` configurations: the shoulder
    /// pitch swings the arm towards the hull and back three times, the wrist yaw brings foot B
    /// towards the shoulder and back five times, each swing wider than the last (so each comes
    /// closer than the one before, after a retreat).
    fn sweep(n: usize, mut at_each: impl FnMut(&mut Sim)) {
        let mut sim = shipped();
        sim.reset_home(Foot::A, 0).unwrap();
        let (root, home) = (sim.root_pose(), sim.joint_positions());
        for k in 0..n {
            let s = k as f64 / n as f64;
            let tau = std::f64::consts::TAU;
            let mut q = home.clone();
            q[2] += (0.195 + 0.04 * s) * (tau * 3.0 * s).sin();
            q[5] += (0.5 + 0.4 * s) * (tau * 2.5 * s).sin();
            sim.set_configuration(&root, &q);
            at_each(&mut sim);
        }
    }

    #[test]
    fn the_base_drift_is_the_foot_to_socket_distance_in_millimetres() {
        let mut sim = shipped();
        let on = sim.nominal_socket_pose(0);
        let mut drift_at = |shift: nalgebra::Translation3<f64>| {
            sim.set_configuration(&(shift * on), &ModelJoints::new([0.0; 7]));
            let mut watch = StepWatch::on(Foot::A, 0);
            watch.measure(&mut sim, false);
            watch.drift_mm
        };
        assert!(drift_at(nalgebra::Translation3::identity()) < 1e-9);
        let d = drift_at(nalgebra::Translation3::new(0.0, 0.003, 0.004));
        assert!((d - 5.0).abs() < 1e-9, "{d} mm");
    }

    #[test]
    fn links_that_pass_through_each_other_are_a_contact() {
        // MuJoCo's contacts leave out the arm's own pairs: only the clearance sees links
        // pass through each other. Fold the elbow until they do.
        let mut sim = shipped();
        let on = sim.nominal_socket_pose(0);
        let mut folded = None;
        for k in 0..=300 {
            let mut q = ModelJoints::new([0.0; 7]);
            q[3] = std::f64::consts::PI * k as f64 / 300.0;
            sim.set_configuration(&on, &q);
            let c = sim.clearance_now(Foot::A, 0.05);
            if c.self_links < 0.0 {
                folded = Some(c.self_pair);
                break;
            }
        }
        let pair = folded.expect("folding the elbow never makes two links overlap");
        let mut watch = StepWatch::on(Foot::A, 0);
        watch.measure(&mut sim, true);
        assert!(watch.self_m < 0.0, "{}", watch.self_m);
        assert!(watch.contacts.contains(&pair), "{:?}", watch.contacts);
    }

    #[test]
    fn the_watch_has_the_minima_of_measuring_every_time_at_every_moment() {
        let (mut skipping, mut every) = (StepWatch::on(Foot::A, 0), StepWatch::on(Foot::A, 0));
        let mut tick = 0;
        sweep(3000, |sim| {
            skipping.measure(sim, true);
            every.last = None; // nothing to skip against: measures each time
            every.measure(sim, true);
            let minima = |w: &StepWatch| (w.station_m, w.self_m);
            assert_eq!(minima(&skipping), minima(&every), "tick {tick}");
            tick += 1;
        });
        assert_eq!(every.clearance_measurements, 3000);
        assert_eq!(skipping.contacts, every.contacts);
        assert!(
            skipping.clearance_measurements < every.clearance_measurements,
            "nothing skipped"
        );
    }
}

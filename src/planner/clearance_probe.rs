//! Clearance of planned configurations, measured in MuJoCo's probe data, memoised by exact
//! configuration: the shipped planner measures many candidate paths, and the executor's own
//! check of the chosen one finds every sample already measured. The path sampling is shared, so
//! both look at the same configurations.

use std::collections::HashMap;

use nalgebra::Isometry3;

use super::planned_step::PlannedStep;
use crate::model::{ChainJoints, Foot};
use crate::sim::{Clearance, Sim};

/// Distances beyond this are not resolved, m.
pub const CLEARANCE_REACH: f64 = 0.05;

/// Measures planned configurations for one step: `base` latched at `base_pose`.
pub struct ClearanceProbe<'s> {
    sim: &'s mut Sim,
    base: Foot,
    base_pose: Isometry3<f64>,
    cache: HashMap<Vec<u64>, Clearance>,
    measured: usize,
}

impl<'s> ClearanceProbe<'s> {
    /// A probe of `sim` for steps with `base` latched at `base_pose` (world).
    pub fn new(sim: &'s mut Sim, base: Foot, base_pose: Isometry3<f64>) -> Self {
        Self {
            sim,
            base,
            base_pose,
            cache: HashMap::new(),
            measured: 0,
        }
    }

    /// Clearance of the arm at `q` (chain order for the base foot).
    pub fn at(&mut self, q: &ChainJoints) -> Clearance {
        let key: Vec<u64> = q.iter().map(|v| v.to_bits()).collect();
        if let Some(c) = self.cache.get(&key) {
            return *c;
        }
        let q_model = q.to_model(self.base);
        let c = self
            .sim
            .probe_clearance(self.base, &self.base_pose, &q_model, CLEARANCE_REACH);
        self.measured += 1;
        self.cache.insert(key, c);
        c
    }

    /// Configurations measured (not found in the memo).
    pub fn measured(&self) -> usize {
        self.measured
    }

    /// Name of geom `id`.
    pub fn geom_name(&self, id: usize) -> String {
        self.sim.geom_name(id)
    }

    /// The simulation behind the probe (for load predictions).
    pub fn sim(&mut self) -> &mut Sim {
        self.sim
    }

    /// The configurations along `plan` from `q_start`, each with its phase's name: every phase
    /// sampled every `dt` seconds (at least once), its end included, and the joint travel (rad,
    /// sum of |Δq|).
    fn samples(
        plan: &PlannedStep,
        q_start: &ChainJoints,
        dt: f64,
    ) -> (Vec<(&'static str, ChainJoints)>, f64) {
        let mut out = Vec::new();
        let mut travel = 0.0;
        let mut prev = q_start.clone();
        for phase in &plan.phases {
            let traj = &phase.trajectory;
            let n = (traj.duration() / dt).ceil().clamp(1.0, 1e6) as usize;
            for k in 1..=n {
                let q = ChainJoints::new(traj.position(traj.duration() * k as f64 / n as f64));
                travel += q.iter().zip(&prev).map(|(a, b)| (a - b).abs()).sum::<f64>();
                prev.clone_from(&q);
                out.push((phase.name, q));
            }
        }
        (out, travel)
    }

    /// The smallest clearances along `plan` (to the station and between links, each the
    /// minimum over the samples, with its pair) and its joint travel (rad, sum of |Δq|),
    /// starting from `q_start`: every phase sampled every `dt` seconds (at least once), its end
    /// included.
    pub fn along(
        &mut self,
        plan: &PlannedStep,
        q_start: &ChainJoints,
        dt: f64,
    ) -> (Clearance, f64) {
        let (samples, travel) = Self::samples(plan, q_start, dt);
        let worst = samples
            .iter()
            .fold(NONE, |w, (_, q)| w.min_each(&self.at(q)));
        (worst, travel)
    }

    /// Whether `plan` keeps `margins` (station, own links; m) at every sample of
    /// [`ClearanceProbe::along`]: `Ok((smallest clearance, travel))` when it does, `Err` with
    /// the first sample found below a margin and its phase's name when it does not. Samples
    /// are looked at coarse to fine (every 8th, then the 4th, 2nd and the rest), so a blocked
    /// path is usually found after a few measurements.
    pub fn clears(
        &mut self,
        plan: &PlannedStep,
        q_start: &ChainJoints,
        dt: f64,
        margins: (f64, f64),
    ) -> Result<(Clearance, f64), (Clearance, &'static str)> {
        let (samples, travel) = Self::samples(plan, q_start, dt);
        let mut worst = NONE;
        for i in coarse_to_fine(samples.len()) {
            let (phase, q) = &samples[i];
            let c = self.at(q);
            if c.station < margins.0 || c.self_links < margins.1 {
                return Err((c, phase));
            }
            worst = worst.min_each(&c);
        }
        Ok((worst, travel))
    }
}

/// Nothing within reach.
const NONE: Clearance = Clearance {
    station: CLEARANCE_REACH,
    self_links: CLEARANCE_REACH,
    station_pair: (0, 0),
    self_pair: (0, 0),
};

/// The indices `0..n`, each once: multiples of 8 first, then of 4, of 2, then the rest.
fn coarse_to_fine(n: usize) -> impl Iterator<Item = usize> {
    [8usize, 4, 2, 1]
        .into_iter()
        .enumerate()
        .flat_map(move |(level, stride)| {
            (0..n)
                .step_by(stride)
                .filter(move |i| level == 0 || i % (2 * stride) != 0)
        })
}

#[cfg(test)]
mod tests {
    use stationarm_kinematics::trajectory::{JointLimits, PointToPoint, Profile};

    use super::*;
    use crate::planner::planned_step::Phase;
    use crate::test_support::{thin_plate, yawed};

    /// A phase named `name` from `a` to `b`, the stationarm's joints turned from foot A.
    fn phase(name: &'static str, a: &[f64], b: &[f64]) -> Phase {
        let limits = [JointLimits {
            velocity: 1.0,
            acceleration: 2.0,
        }; 7];
        let trajectory = PointToPoint::new(a, b, &limits, Profile::Trapezoid).unwrap();
        Phase {
            name,
            trajectory: Box::new(trajectory),
        }
    }

    #[test]
    fn a_blocked_path_is_refused_with_the_phase_of_its_first_sample_below_a_margin() {
        let mut sim = thin_plate();
        let pose = sim.nominal_socket_pose(sim.socket_index("s0").unwrap());
        let mut probe = ClearanceProbe::new(&mut sim, Foot::A, pose);
        let plan = |second: Vec<f64>| PlannedStep {
            phases: vec![
                phase("lift-off", &yawed(0.3), &yawed(0.25)),
                phase("approach", &yawed(0.25), &second),
            ],
            q_goal: ChainJoints::new(second.clone()),
            pre_approach_q: ChainJoints::new(yawed(0.25)),
            via_height_m: 0.0,
            transfer_path: Vec::new(),
        };
        let (start, margins) = (ChainJoints::new(yawed(0.3)), (0.005, 0.003));
        let through = probe.clears(&plan(yawed(-0.3)), &start, 0.01, margins);
        let Err((clearance, phase)) = through else {
            panic!("the path through the plate clears")
        };
        assert_eq!(phase, "approach");
        assert!(clearance.station < margins.0, "{clearance:?}");
        // The same path stopping short of the plate clears.
        assert!(probe
            .clears(&plan(yawed(0.2)), &start, 0.01, margins)
            .is_ok());
    }

    #[test]
    fn coarse_to_fine_visits_every_index_once_coarse_first() {
        for n in [0, 1, 7, 8, 9, 33] {
            let order: Vec<usize> = coarse_to_fine(n).collect();
            let mut sorted = order.clone();
            sorted.sort_unstable();
            assert_eq!(sorted, (0..n).collect::<Vec<_>>(), "n = {n}");
            let first: Vec<usize> = (0..n).step_by(8).collect();
            assert_eq!(order[..first.len()], first[..], "n = {n}");
        }
    }
}

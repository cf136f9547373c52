//! Clearance of planned configurations, measured in MuJoCo's probe data, memoised by exact
//! configuration: the shipped planner measures many candidate paths, and the executor's own
//! check of the chosen one finds every sample already measured. The path sampling is shared, so
//! both look at the same configurations.

use std::collections::HashMap;

use nalgebra::Isometry3;

use super::step_geometry::StepPlan;
use crate::model::{chain_order, Foot};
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
    pub fn at(&mut self, q: &[f64]) -> Clearance {
        let key: Vec<u64> = q.iter().map(|v| v.to_bits()).collect();
        if let Some(c) = self.cache.get(&key) {
            return *c;
        }
        let q_model = chain_order(self.base, q);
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

    /// The smallest clearance along `plan` and its joint travel (rad, sum of |Δq|), starting
    /// from `q_start`: every phase sampled every `dt` seconds (at least once), its end included.
    pub fn along(&mut self, plan: &StepPlan, q_start: &[f64], dt: f64) -> (Clearance, f64) {
        let mut worst: Option<Clearance> = None;
        let mut travel = 0.0;
        let mut prev = q_start.to_vec();
        for phase in &plan.phases {
            let traj = &phase.trajectory;
            let n = (traj.duration() / dt).ceil().clamp(1.0, 1e6) as usize;
            for k in 1..=n {
                let q = traj.position(traj.duration() * k as f64 / n as f64);
                travel += q.iter().zip(&prev).map(|(a, b)| (a - b).abs()).sum::<f64>();
                let c = self.at(&q);
                if worst.is_none_or(|w| c.min() < w.min()) {
                    worst = Some(c);
                }
                prev = q;
            }
        }
        let none = Clearance {
            station: CLEARANCE_REACH,
            self_links: CLEARANCE_REACH,
            station_pair: (0, 0),
            self_pair: (0, 0),
        };
        (worst.unwrap_or(none), travel)
    }
}

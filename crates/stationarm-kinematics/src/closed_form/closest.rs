//! The solves of [`RedundantUr`]: the configuration closest to the current one, and the
//! closest point of every branch, each found by the grid search over the redundant joint
//! (`roll_grid.rs`) in the parametrisation suited to the configuration first.

use nalgebra::Isometry3;

use super::redundant::{RedundantUr, Q7};
use super::roll_grid::RollGrid;
use crate::chain::Chain;
use crate::ik::solution::{distance, DISTINCT};

/// An answer closer than this (rad) to the current configuration and at least [`CLEARANCE`]
/// (`1 − |cos|` of the angle between wrist roll and parallel triple) from both
/// parametrisations' wrist singularities is taken without asking the second one.
const CONFIDENT: f64 = 0.2;
const CLEARANCE: f64 = 0.05;

impl RedundantUr {
    /// A configuration reaching `target` (in the chain's base frame) to
    /// [`POSE_TOLERANCE`](crate::POSE_TOLERANCE) within the limits, as close to `q_current`
    /// (brought within limits) as the grid search over the redundant joint finds; `None` when
    /// none is found or the inputs are wrong. `chain` must be the chain this was detected from.
    pub fn solve(
        &self,
        chain: &Chain,
        target: &Isometry3<f64>,
        q_current: &[f64],
    ) -> Option<Vec<f64>> {
        // The parametrisation farther from its singularity first, then the other within the
        // distance found: cheap when the answer is near `q_current`.
        let q_ref = self.reference(chain, target, q_current)?;
        let mut best: Option<(f64, Q7)> = None;
        for which in self.search_order(chain, &q_ref) {
            // A nearby answer well clear of both parametrisations' singularities needs no
            // second opinion.
            let clear = |q: &Q7| self.clearances(chain, q).iter().all(|&c| c > CLEARANCE);
            if best.is_some_and(|(d2, q)| d2 < CONFIDENT * CONFIDENT && clear(&q)) {
                break;
            }
            let bound = best.map_or(f64::INFINITY, |b| b.0);
            let grid = RollGrid::new(self, chain, target, &q_ref, which);
            if let Some(&(_, d2, q)) = grid.closest(bound).first() {
                if d2 < bound {
                    best = Some((d2, q));
                }
            }
        }
        best.map(|(_, q)| q.to_vec())
    }

    /// For each parametrisation and closed-form branch, its point nearest `q_current` over the
    /// redundant joint's whole range (within limits, verified; two where equally close, as
    /// mirror images are); distinct ones (1e-3 rad apart), closest first. For a planner
    /// comparing branches; it costs a few times a [`RedundantUr::solve`].
    pub fn branches(
        &self,
        chain: &Chain,
        target: &Isometry3<f64>,
        q_current: &[f64],
    ) -> Vec<Vec<f64>> {
        let Some(q_ref) = self.reference(chain, target, q_current) else {
            return Vec::new();
        };
        let mut all: Vec<(f64, Q7)> = Vec::new();
        for which in self.search_order(chain, &q_ref) {
            let grid = RollGrid::new(self, chain, target, &q_ref, which);
            all.extend(grid.per_branch().into_iter().map(|(_, d2, q)| (d2, q)));
        }
        all.sort_by(|a, b| a.0.total_cmp(&b.0));
        let mut out: Vec<Vec<f64>> = Vec::new();
        for (_, q) in all {
            if out.iter().all(|o| distance(o, &q) > DISTINCT) {
                out.push(q.to_vec());
            }
        }
        out
    }
}

//! The seven-joint arm: a UR-type chain behind (or before) one extra revolute joint, the
//! redundancy parameter `r` (the stationarm's shoulder roll, or its wrist roll seen from
//! foot B).
//!
//! For each `r` the other six joints have up to 8 closed-form branches `q_b(r)`; as `r` turns,
//! each branch traces a piece of the self-motion manifold. [`RedundantUr::solve`] minimises
//! the joint-space distance to the reference (the current configuration)
//! `D_b(r)² = (r − r_ref)² + Σ_i (q_b,i(r) − q_ref,i)²` over `r` and `b` within the joint
//! limits — the point the numeric solver's null-space descent converges to, when that descent
//! starts in the right basin — by the search of `search.rs`. Joint values are taken, by whole
//! turns, to the value within limits closest to the reference; a branch with a joint outside
//! its limits is infeasible at that `r`.

use nalgebra::Isometry3;

use super::family::Family;
use super::geom::{wrap_pi, Line};
use super::search::{Cand, Search};
use super::ur::{Oriented, UrParams};
use super::{distance, polish, PolishTarget, POSE_TOLERANCE};
use crate::chain::Chain;

/// Seven joint values, radians, in the chain's order.
pub type Q7 = [f64; 7];

/// An answer closer than this (rad) to the current configuration and at least [`CLEARANCE`]
/// (`1 − |cos|` of the angle between wrist roll and parallel triple) from both
/// parametrisations' wrist singularities is taken without asking the second one.
const CONFIDENT: f64 = 0.2;
const CLEARANCE: f64 = 0.05;

/// Joint-space speed `|dq/dr|` of the answer's branch above which [`RedundantUr::solve`]
/// settles the minimum again in the other parametrisation.
const RESETTLE_SPEED: f64 = 20.0;

/// Solutions closer than this (rad) count as the same in [`RedundantUr::branches`].
const DISTINCT: f64 = 1e-3;

/// A seven-joint chain recognised as a UR-type chain plus a redundant roll (see
/// [`RedundantUr::detect`]), with closed-form inverse kinematics that resolves the redundancy
/// toward the current configuration.
#[derive(Debug, Clone, PartialEq)]
pub struct RedundantUr {
    /// The ways to fix one joint and solve the others (one or two: first and last joint).
    pub(crate) params: Vec<Param>,
    pub(crate) home_inv: Isometry3<f64>,
    pub(crate) limits: [(f64, f64); 7],
}

/// One parametrisation of the self-motion: the joint held (`fixed`, its axis `line` at
/// `q = 0`) and the closed form of the other six.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Param {
    pub(crate) solver: Oriented,
    pub(crate) fixed: usize,
    line: Line,
    /// Chain indices of a joint of the parallel triple and of the closed form's last joint
    /// (its wrist roll): they are parallel at the closed form's wrist singularity.
    u_joint: usize,
    roll_joint: usize,
}

impl RedundantUr {
    pub(crate) fn new(chain: &Chain, params: Vec<Param>) -> Self {
        let mut limits = [(0.0, 0.0); 7];
        limits.copy_from_slice(&chain.limits());
        Self {
            params,
            home_inv: chain.fk_unchecked(&[0.0; 7]).inverse(),
            limits,
        }
    }

    /// Index of the redundant joint of the primary parametrisation: 0 (the first joint; the
    /// stationarm from either foot) or 6.
    pub fn redundant_joint(&self) -> usize {
        self.params[0].fixed
    }

    /// The joints that can serve as the redundancy parameter (0 and/or 6; both on the
    /// stationarm). [`RedundantUr::solve`] holds the one whose closed form is farther from its
    /// wrist singularity at the current configuration.
    pub fn redundant_joints(&self) -> Vec<usize> {
        self.params.iter().map(|p| p.fixed).collect()
    }

    /// Equivalent parameters of the six-joint UR-type part of the primary parametrisation.
    pub fn params(&self) -> UrParams {
        UrParams::of(&self.params[0].solver)
    }

    /// The parametrisations (indices into `params`) in the order a search from `q` tries them:
    /// first the one whose wrist roll is farthest from parallel to its parallel triple (its
    /// wrist singularity), by `1 − |w_roll · w_u|` at `q`. `None` when `q` has the wrong
    /// length or is not finite.
    fn search_order(&self, chain: &Chain, q: &[f64]) -> Option<Vec<usize>> {
        if q.len() != chain.dof() || !q.iter().all(|v| v.is_finite()) {
            return None;
        }
        if self.params.len() == 1 {
            return Some(vec![0]);
        }
        let frames = chain.frames(q).ok()?;
        let axis = |i: usize| frames[i].rotation * chain.joints()[i].axis.into_inner();
        let clearance = |p: &Param| 1.0 - axis(p.roll_joint).dot(&axis(p.u_joint)).abs();
        let mut order: Vec<usize> = (0..self.params.len()).collect();
        order.sort_by(|&a, &b| clearance(&self.params[b]).total_cmp(&clearance(&self.params[a])));
        Some(order)
    }

    /// Whether `q` is at least [`CLEARANCE`] away from the wrist singularity of every
    /// parametrisation (see [`RedundantUr::search_order`]).
    fn clear(&self, chain: &Chain, q: &Q7) -> bool {
        let Ok(frames) = chain.frames(q) else {
            return false;
        };
        let axis = |i: usize| frames[i].rotation * chain.joints()[i].axis.into_inner();
        self.params
            .iter()
            .all(|p| 1.0 - axis(p.roll_joint).dot(&axis(p.u_joint)).abs() > CLEARANCE)
    }

    /// Every branch (up to 8) with the redundant joint held at `roll`: the other joints wrapped
    /// into (−π, π], not checked against limits, each verified by forward kinematics to
    /// [`POSE_TOLERANCE`]. `chain` must be the chain this was detected from.
    pub fn solve_at(&self, chain: &Chain, target: &Isometry3<f64>, roll: f64) -> Vec<Q7> {
        let p = &self.params[0];
        let goal = PolishTarget::new(chain, target, Some(p.fixed));
        let h = p.h(&(target * self.home_inv), roll);
        p.solver
            .solve(&h, None)
            .q
            .into_iter()
            .flatten()
            .filter_map(|q6| {
                let mut q = p.insert(roll, &q6);
                let ok = polish(&goal, &mut q) <= POSE_TOLERANCE;
                ok.then(|| p.insert(roll, &p.remove(&q).map(wrap_pi)))
            })
            .collect()
    }

    /// The configuration reaching `target` (tip pose in the chain's base frame) within the
    /// joint limits that is closest (Euclidean, radians) to `q_current` — the point of the
    /// self-motion manifold nearest the current configuration (module documentation) — with
    /// residuals at most [`POSE_TOLERANCE`]. `q_current` is first brought within limits as the
    /// numeric solver does. `None` when the target is not reached, or `q_current` has the
    /// wrong length or is not finite. `chain` must be the chain this was detected from.
    pub fn solve(
        &self,
        chain: &Chain,
        target: &Isometry3<f64>,
        q_current: &[f64],
    ) -> Option<Vec<f64>> {
        // The parametrisation suited to the current configuration first, then the other one
        // (where the first is ill-conditioned, near its singularities, the other is not),
        // pruned by the distance found: cheap when the answer is near `q_current`.
        let order = self.search_order(chain, q_current)?;
        let mut best: Option<(f64, Q7, usize, f64)> = None;
        for &which in &order {
            let seed = best.map_or(f64::INFINITY, |b| b.0);
            // A nearby answer well clear of both parametrisations' singularities needs no
            // second opinion.
            if best.is_some_and(|b| b.0 < CONFIDENT * CONFIDENT && self.clear(chain, &b.1)) {
                break;
            }
            let search = Search::new(self, chain, target, q_current, which)?;
            let mut found: Vec<Cand> = search.closest(true, seed).into_iter().flatten().collect();
            found.retain(|c| c.d2 < seed);
            found.sort_by(|a, b| a.d2.total_cmp(&b.d2));
            let mut speed = 0.0;
            if let Some(first) = found.first_mut() {
                (*first, speed) = search.settle(*first);
            }
            if let Some(q) = found.iter().find_map(|c| search.verified(c)) {
                let d2 = search.distance2(&q);
                if best.is_none_or(|b| d2 < b.0) {
                    best = Some((d2, q, which, speed));
                }
            }
        }
        let (d2, q, which, speed) = best?;
        if speed > RESETTLE_SPEED {
            // Ill-conditioned there: settle the minimum again in the other parametrisation.
            for &other in order.iter().filter(|&&o| o != which) {
                let search = Search::new(self, chain, target, q_current, other)?;
                let again = search.locate(&q).map(|c| search.settle(c).0);
                if let Some(q2) = again.and_then(|c| search.verified(&c)) {
                    if search.distance2(&q2) <= d2 {
                        return Some(q2.to_vec());
                    }
                }
            }
        }
        Some(q.to_vec())
    }

    /// The closest configuration of every branch: for each parametrisation and each of its
    /// closed-form branches, the point of that branch nearest `q_current` over the whole range
    /// of the redundant joint (within limits, verified); distinct ones only (closer than 1e-3
    /// rad counts as the same), closest first. The first is as close as
    /// [`RedundantUr::solve`]'s answer or closer. For a planner comparing branches; it costs a
    /// few times a [`RedundantUr::solve`].
    pub fn branches(
        &self,
        chain: &Chain,
        target: &Isometry3<f64>,
        q_current: &[f64],
    ) -> Vec<Vec<f64>> {
        let mut all: Vec<(f64, Q7)> = Vec::new();
        for which in self.search_order(chain, q_current).unwrap_or_default() {
            let Some(search) = Search::new(self, chain, target, q_current, which) else {
                continue;
            };
            for c in search.closest(false, f64::INFINITY).into_iter().flatten() {
                if let Some(q) = search.verified(&search.settle(c).0) {
                    all.push((search.distance2(&q), q));
                }
            }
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

impl Param {
    pub(crate) fn new(chain_lines: &[Line], solver: Oriented, fixed: usize) -> Param {
        // Canonical joint k of the closed form is the k-th remaining joint, or the (5−k)-th
        // when the closed form runs the chain reversed.
        let rest: Vec<usize> = (0..7).filter(|&i| i != fixed).collect();
        let chain_index = |k: usize| if solver.flipped { rest[5 - k] } else { rest[k] };
        Param {
            u_joint: chain_index(1),
            roll_joint: chain_index(5),
            line: chain_lines[fixed],
            solver,
            fixed,
        }
    }

    /// `e^{ξ₁q₁}⋯` of the six-joint part for the target written as `tg = T·T(0)⁻¹`, with the
    /// redundant joint at `r`: `e^{−ξ_r r}·tg` (first joint) or `tg·e^{−ξ_r r}` (last).
    pub(crate) fn h(&self, tg: &Isometry3<f64>, r: f64) -> Isometry3<f64> {
        let undo = self.line.rotation(-r);
        if self.fixed == 0 {
            undo * tg
        } else {
            tg * undo
        }
    }

    /// The targets of the closed form as the redundant joint turns, for `tg = T·T(0)⁻¹`.
    pub(crate) fn family(&self, tg: &Isometry3<f64>) -> Family {
        Family::new(|r| self.solver.canonical(&self.h(tg, r)))
    }

    pub(crate) fn insert(&self, r: f64, q6: &[f64; 6]) -> Q7 {
        let mut q = [r; 7];
        let rest = (0..7).filter(|&i| i != self.fixed);
        for (i, v) in rest.zip(q6) {
            q[i] = *v;
        }
        q
    }

    fn remove(&self, q: &Q7) -> [f64; 6] {
        let mut out = [0.0; 6];
        let rest = (0..7).filter(|&i| i != self.fixed);
        for (o, i) in out.iter_mut().zip(rest) {
            *o = q[i];
        }
        out
    }
}

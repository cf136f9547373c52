//! The search over the redundancy parameter `r` for the configuration closest to a reference.
//!
//! Each closed-form branch `b` traces a curve `q_b(r)` in joint space; the search keeps, per
//! branch, a polyline of samples of that curve (`polyline.rs`) and minimises
//! `D_b(r)² = |q_b(r) − q_ref|²`:
//! 1. scan: samples of all branches at `r_ref`, then outward every [`GRID_STEP`], alternately
//!    above and below, each side until `|r − r_ref| ≥ D*` (`D*`: best distance so far; the last
//!    sample of a side lies at exactly that offset): no point farther in `r` can be closer,
//!    since the redundant joint alone is that far;
//! 2. islands: where a branch does not exist at neighbouring samples but its existence margin
//!    is close to zero, it may exist in between: probed by halving (`resolve.rs`);
//! 3. resolve: branch and bound over the stretches between samples, smallest lower bound first
//!    (the bound of a stretch comes from its chord, `polyline.rs`). A stretch that could hold
//!    a point closer than `D*` is split until its chord is short, and a short chord whose
//!    nearest point is inside is sampled there. Near a wrist singularity `q_b(r)` turns by up
//!    to half a turn within a tiny range of `r`: there chords are long (or a joint jumps by
//!    more than a quarter turn), so they are split down to where it happens. Where a stretch
//!    crosses a joint limit, or the branch ends (it merges with its partner branch, e.g. where
//!    the elbow straightens), that point is located by Brent's root finder, and at a branch end
//!    the partner is sampled too, so that the curve is followed through the merge. A stretch
//!    outside the limits at both ends is dropped when no joint can come inside its limits
//!    along it (its margin rises at most by half its turn, plus the chord's sagitta
//!    allowance), else searched for a feasible point;
//! 4. minima: each sample closer than its two neighbours on its branch is refined by Brent's
//!    method between them, the best one then settled by a Newton step on `D²′(r) = 0`.
//!
//! Joint values are taken, by whole turns, to the value within limits closest to the
//! reference; a configuration with a joint outside its limits is infeasible (but still a point
//! of its branch's curve, used for the bounds).

use std::cell::Cell;

use nalgebra::Isometry3;

use super::family::Family;
use super::geom::wrap_pi;
use super::polyline::{Sample, State};
use super::redundant::{Param, RedundantUr, Q7};
use super::ur::Branches;
use super::{
    clamp_to_limits, nearest_in_limits, polish, PolishTarget, LIMIT_SLACK, POSE_TOLERANCE,
};
use crate::chain::Chain;

/// Largest step (rad) of the scan over the redundancy parameter.
const GRID_STEP: f64 = 0.8;
/// Refinement of the scan when no sample of the coarse one is feasible.
const FINE_FACTOR: f64 = 8.0;
/// Newton steps and difference step (rad of `r`) of [`Search::settle`].
const ARGMIN_ITERATIONS: usize = 3;
const ARGMIN_STEP: f64 = 1e-6;

/// One configuration: its branch label, joint values and squared distance to the reference;
/// `feasible`: within limits (otherwise each joint is at its whole-turn value nearest the
/// reference, outside a limit for at least one: still a point of the branch's curve).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Cand {
    pub branch: usize,
    pub q: Q7,
    pub d2: f64,
    pub feasible: bool,
}

/// The best feasible configuration found on each branch.
pub(crate) type PerBranch = [Option<Cand>; 8];

/// One search: the target, the reference configuration and the range of the redundant joint.
pub(crate) struct Search<'a> {
    pub(super) ur: &'a RedundantUr,
    /// The parametrisation searched.
    pub(super) p: &'a Param,
    chain: &'a Chain,
    target: &'a Isometry3<f64>,
    /// The closed form's targets as the redundant joint turns.
    family: Family,
    pub(super) q_ref: Q7,
    /// Range searched of the redundant joint.
    pub(super) range: (f64, f64),
    evals: Cell<usize>,
}

impl<'a> Search<'a> {
    /// A search for `target` from `q_current` (brought within limits as the numeric solver
    /// does) with parametrisation `which`; `None` when the lengths do not match or a value is
    /// not finite.
    pub(crate) fn new(
        ur: &'a RedundantUr,
        chain: &'a Chain,
        target: &'a Isometry3<f64>,
        q_current: &[f64],
        which: usize,
    ) -> Option<Self> {
        let finite = target.to_homogeneous().iter().all(|v| v.is_finite())
            && q_current.iter().all(|v| v.is_finite());
        if q_current.len() != 7 || chain.dof() != 7 || !finite {
            return None;
        }
        let mut q_ref = [0.0; 7];
        q_ref.copy_from_slice(&clamp_to_limits(chain, q_current));
        let p = &ur.params[which];
        // Beyond a full turn from the reference an equivalent, closer value of the redundant
        // joint exists: an unbounded side needs no more than that.
        let (lo, hi) = ur.limits[p.fixed];
        let r_ref = q_ref[p.fixed];
        let (pi, tau) = (std::f64::consts::PI, std::f64::consts::TAU);
        let range = match (lo.is_finite(), hi.is_finite()) {
            (true, true) => (lo, hi),
            (true, false) => (lo, r_ref + tau),
            (false, true) => (r_ref - tau, hi),
            (false, false) => (r_ref - pi, r_ref + pi),
        };
        Some(Search {
            ur,
            p,
            chain,
            target,
            family: p.family(&(target * ur.home_inv)),
            q_ref,
            range,
            evals: Cell::new(0),
        })
    }

    /// Squared distance of `q` to the reference.
    pub(crate) fn distance2(&self, q: &Q7) -> f64 {
        q.iter()
            .zip(&self.q_ref)
            .map(|(a, b)| (a - b).powi(2))
            .sum()
    }

    /// Branch solves spent so far.
    pub(super) fn evals(&self) -> usize {
        self.evals.get()
    }

    /// The best configuration found on each branch (module documentation); `global`: prune
    /// against the best of all branches (else of each branch); `seed`: a squared distance
    /// already achieved (by another parametrisation), pruning too.
    pub(crate) fn closest(&self, global: bool, seed: f64) -> PerBranch {
        let mut st = State::new(global, seed);
        for step in [GRID_STEP, GRID_STEP / FINE_FACTOR] {
            self.scan(step, &mut st);
            if st.best.iter().any(Option::is_some) || st.seed.is_finite() {
                break;
            }
        }
        self.probe_islands(&mut st);
        self.resolve(&mut st);
        self.refine_minima(&mut st);
        st.best
    }

    /// The samples of all branches at `r`, placed within limits near the reference.
    fn at(&self, r: f64) -> [Sample; 8] {
        self.evals.set(self.evals.get() + 1);
        let sols = self.p.solver.solve_canonical(&self.family.at(r), None);
        std::array::from_fn(|b| self.make_sample(r, b, &sols))
    }

    /// The sample of branch `b` at `r` (only that branch solved).
    pub(super) fn sample(&self, r: f64, b: usize) -> Sample {
        self.evals.set(self.evals.get() + 1);
        let sols = self.p.solver.solve_canonical(&self.family.at(r), Some(b));
        self.make_sample(r, b, &sols)
    }

    fn make_sample(&self, r: f64, b: usize, sols: &Branches) -> Sample {
        let c = sols.q[b].map(|q6| {
            let (q, feasible) = self.place(r, &q6);
            Cand {
                branch: b,
                q,
                d2: self.distance2(&q),
                feasible,
            }
        });
        Sample {
            r,
            c,
            exist: sols.margin[b],
            partner_bit: sols.partner_bit[b],
        }
    }

    /// The full vector for `r` and the six closed-form angles, each moved by whole turns to the
    /// value within limits closest to the reference, and whether all fit (a joint that does
    /// not is left at its value nearest the reference).
    fn place(&self, r: f64, q6: &[f64; 6]) -> (Q7, bool) {
        let mut q = self.p.insert(r, q6);
        let mut feasible = true;
        for (i, qi) in q.iter_mut().enumerate() {
            if i == self.p.fixed {
                continue;
            }
            let (lo, hi) = self.ur.limits[i];
            let (x, reference) = (*qi, self.q_ref[i]);
            // Fast path: within limits and within half a turn of the reference is nearest.
            if x >= lo && x <= hi && (x - reference).abs() <= std::f64::consts::PI {
                continue;
            }
            match nearest_in_limits(x, reference, (lo, hi)) {
                Some(v) => *qi = v,
                None => {
                    *qi = reference + wrap_pi(x - reference);
                    feasible = false;
                }
            }
        }
        (q, feasible)
    }

    fn record_row(&self, r: f64, st: &mut State) {
        for (b, s) in self.at(r).into_iter().enumerate() {
            st.record(b, s);
        }
    }

    /// Step 1: samples outward from `r_ref`, alternately above and below, each side while it
    /// can still beat the best distance (the last sample of a side lies at that distance).
    fn scan(&self, step: f64, st: &mut State) {
        let (lo, hi) = self.range;
        let r0 = self.q_ref[self.p.fixed].clamp(lo, hi);
        if st.at(0, r0).is_none() {
            self.record_row(r0, st);
        }
        // Per side: the offset reached, and whether the side is done.
        let mut sides = [(0.0f64, r0 >= hi), (0.0f64, r0 <= lo)];
        while sides.iter().any(|s| !s.1) {
            for (k, dir) in [(0, 1.0), (1, -1.0)] {
                let (offset, done) = sides[k];
                let window = if st.global {
                    st.bound(0).sqrt()
                } else {
                    f64::INFINITY
                };
                if done || offset >= window {
                    sides[k].1 = true;
                    continue;
                }
                let next = (offset + step).min(window);
                let r = (r0 + dir * next).clamp(lo, hi);
                self.record_row(r, st);
                sides[k] = (next, r == lo || r == hi);
            }
        }
    }

    /// `c` moved to the exact minimum of its branch's distance nearby: Newton steps on
    /// `D²′(r) = 0` with central differences (`h` = [`ARGMIN_STEP`]), kept while they lower the
    /// distance and stay feasible; Brent's method leaves the minimiser within about `sqrt(ε)`
    /// of a flat minimum, this gets it to rounding. Also returns the branch's joint-space speed
    /// `|dq/dr|` there: large where this parametrisation is ill-conditioned (where `r` turns
    /// back along the self-motion), so that `r` must be known very precisely.
    pub(crate) fn settle(&self, c: Cand) -> (Cand, f64) {
        let (mut best, mut speed) = (c, 0.0);
        for _ in 0..ARGMIN_ITERATIONS {
            let r = best.q[self.p.fixed];
            let h = ARGMIN_STEP;
            let near = |x: f64| self.sample(x, best.branch).feasible();
            let (Some(m), Some(p)) = (near(r - h), near(r + h)) else {
                break;
            };
            let turn = |i: usize| {
                if i == self.p.fixed {
                    p.q[i] - m.q[i]
                } else {
                    wrap_pi(p.q[i] - m.q[i])
                }
            };
            speed = (0..7).map(|i| turn(i).powi(2)).sum::<f64>().sqrt() / (2.0 * h);
            let g = (p.d2 - m.d2) / (2.0 * h);
            let curv = (p.d2 - 2.0 * best.d2 + m.d2) / (h * h);
            let step = -g / curv;
            if curv.is_nan() || curv <= 0.0 || step.abs() > 1e-3 {
                break;
            }
            match near(r + step) {
                Some(n) if n.d2 <= best.d2 => best = n,
                _ => break,
            }
            // Newton's error is of the order of the step squared.
            if step.abs() < 1e-8 {
                break;
            }
        }
        (best, speed)
    }

    /// The feasible configuration of this parametrisation that equals `q` (to 1e-6 rad), with
    /// its branch label: `q` found on this parametrisation's branches.
    pub(crate) fn locate(&self, q: &Q7) -> Option<Cand> {
        self.at(q[self.p.fixed])
            .iter()
            .filter_map(|s| s.feasible())
            .map(|c| {
                (
                    c,
                    c.q.iter()
                        .zip(q)
                        .map(|(a, b)| (a - b).abs())
                        .fold(0.0, f64::max),
                )
            })
            .filter(|(_, e)| *e < 1e-6)
            .min_by(|a, b| a.1.total_cmp(&b.1))
            .map(|(c, _)| c)
    }

    /// `c` polished (the redundant joint held) and checked: residuals within
    /// [`POSE_TOLERANCE`] and joints within limits.
    pub(crate) fn verified(&self, c: &Cand) -> Option<Q7> {
        let goal = PolishTarget::new(self.chain, self.target, Some(self.p.fixed));
        let mut q = c.q;
        if polish(&goal, &mut q) > POSE_TOLERANCE {
            return None;
        }
        for (qi, &(lo, hi)) in q.iter_mut().zip(&self.ur.limits) {
            if *qi < lo - LIMIT_SLACK || *qi > hi + LIMIT_SLACK {
                return None;
            }
            *qi = qi.clamp(lo, hi);
        }
        Some(q)
    }
}

//! The search over the redundancy parameter `r` (the held roll) for the configuration closest
//! to a reference: a grid over `r` across all closed-form branches, the best minima refined.
//!
//! Each closed-form branch `b` traces a curve `q_b(r)` in joint space as the held joint turns;
//! the search minimises `D_b(r)² = |q_b(r) − q_ref|²` over the branches and the joint's range:
//! 1. grid: all branches at `r_ref` (the reference's value of the held joint), then outward,
//!    alternately above and below, at offsets that double from [`GRID_STEP`]/4 to the step and
//!    then grow by it (finest where a nearby start's answer lies). For the closest point only,
//!    each side stops once `|r − r_ref| ≥ D*` (`D*`: the smallest distance sampled so far, or
//!    found by the other parametrisation): the held joint alone is that far beyond it. Where
//!    no sample is within limits, the grid is run again eight times finer. For the closest
//!    point of every branch, a stretch across which a joint turns by more than a quarter turn
//!    (the branch passes near a singularity, where its distance can dip sharply) is halved.
//! 2. minima: a sample within limits no farther than its neighbours on its branch (a neighbour
//!    where the branch does not exist or leaves the limits counts as farther). Within a step of
//!    `r_ref`, a sample outside the limits that is closer than every minimum and no farther
//!    outside than its neighbours may hide a stretch within them: golden-section search looks.
//! 3. refine: Brent's method between the minimum's neighbours (it also converges onto the edge
//!    of a stretch within limits), then Newton steps on `D²′(r) = 0`. Where the branch ends
//!    inside (it merges with a partner branch, e.g. as the elbow straightens) the curve goes on
//!    in the partner, which is refined too.
//!
//! Joint values are taken, by whole turns, to the value within limits closest to the reference.
//! A minimum on a stretch narrower than the grid (a branch that exists, or stays within limits,
//! only briefly; a branch turning fast near a wrist singularity) can be missed: the answer is
//! then the closest of the minima found, not necessarily the global one.

use nalgebra::Isometry3;

use super::family::Family;
use super::geom::wrap_pi;
use super::minimize::brent;
use super::polish::polish;
use super::redundant::{Param, RedundantUr, Q7};
use super::ur::Q6;
use crate::chain::Chain;
use crate::ik::solution::{distance, nearest_turn, LIMIT_SLACK, POSE_TOLERANCE};

/// Step of the grid over the redundancy parameter (rad), its first offset from the reference
/// (a fraction of the step), and its refinement where no sample is within limits.
const GRID_STEP: f64 = 0.25;
const FIRST_OFFSET: f64 = 0.25;
const FINE_FACTOR: f64 = 8.0;
/// Abscissa tolerance (rad of `r`) of Brent's refinement, and its evaluation budget.
const REFINE_TOLERANCE: f64 = 1e-8;
const REFINE_EVALS: usize = 60;
/// Newton steps and difference step (rad of `r`) of [`RollGrid::settle`].
const SETTLE_ITERATIONS: usize = 3;
const SETTLE_STEP: f64 = 1e-6;
/// Golden-section steps looking for a point within limits between samples outside them.
const PROBE_STEPS: usize = 12;
/// Sampled minima refined at most by [`RollGrid::closest`], and how much farther (rad) than
/// the best refined one a sampled minimum may be and still be refined.
const MAX_REFINED: usize = 3;
const REFINE_SLACK: f64 = GRID_STEP;
/// A joint turning by more than this (rad) between neighbouring samples marks a stretch to
/// halve, down to this width (rad of `r`), with at most this many samples per branch.
const JUMP: f64 = std::f64::consts::FRAC_PI_2;
const JUMP_WIDTH: f64 = GRID_STEP / 64.0;
const JUMP_EVALS: usize = 24;
/// Minima of a branch this close in distance (rad) are equally close.
const TIE: f64 = 1e-6;
/// Two branches this close (rad) at the end of one of them have merged there.
const MERGED: f64 = 1e-2;

/// A configuration of one branch, its squared distance to the reference, and how far (rad) its
/// farthest joint is outside its limits (0: within limits).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Cand {
    pub branch: usize,
    pub q: Q7,
    pub d2: f64,
    pub outside: f64,
}

impl Cand {
    /// The squared distance within limits, `+∞` outside them.
    fn cost(&self) -> f64 {
        if self.outside == 0.0 {
            self.d2
        } else {
            f64::INFINITY
        }
    }
}

/// The samples of one branch, sorted by `r` (`None`: the branch does not exist there).
type Samples = Vec<(f64, Option<Cand>)>;

/// A minimum to refine: a configuration within limits and the bracket around it.
struct Minimum {
    c: Cand,
    r: f64,
    bracket: (f64, f64),
}

/// One search over one parametrisation of the redundancy.
pub(crate) struct RollGrid<'a> {
    ur: &'a RedundantUr,
    p: &'a Param,
    chain: &'a Chain,
    target: &'a Isometry3<f64>,
    /// The closed form's targets as the held joint turns.
    family: Family,
    q_ref: &'a Q7,
    /// Range searched of the held joint, and the reference's value in it.
    range: (f64, f64),
    r0: f64,
}

impl<'a> RollGrid<'a> {
    /// The search of parametrisation `which` for `target` from `q_ref` (within limits).
    pub fn new(
        ur: &'a RedundantUr,
        chain: &'a Chain,
        target: &'a Isometry3<f64>,
        q_ref: &'a Q7,
        which: usize,
    ) -> Self {
        let p = &ur.params[which];
        let (lo, hi) = ur.limits[p.fixed];
        let r_ref = q_ref[p.fixed];
        // Beyond a full turn from the reference an equivalent, closer value of the held joint
        // exists: an unbounded side needs no more than that.
        let (pi, tau) = (std::f64::consts::PI, std::f64::consts::TAU);
        let range = match (lo.is_finite(), hi.is_finite()) {
            (true, true) => (lo, hi),
            (true, false) => (lo, r_ref + tau),
            (false, true) => (r_ref - tau, hi),
            (false, false) => (r_ref - pi, r_ref + pi),
        };
        RollGrid {
            ur,
            p,
            chain,
            target,
            family: p.family(&(target * ur.home_inv)),
            q_ref,
            range,
            r0: r_ref.clamp(range.0, range.1),
        }
    }

    /// Squared distance of `q` to the reference.
    pub fn distance2(&self, q: &Q7) -> f64 {
        q.iter().zip(self.q_ref).map(|(a, b)| (a - b).powi(2)).sum()
    }

    /// Branch `b`'s configuration at `r` from its six closed-form angles, each moved by whole
    /// turns to the value within limits closest to the reference; a joint that has none is
    /// left at its value nearest the reference, and `outside` says by how much it misses.
    fn place(&self, r: f64, b: usize, q6: &Q6) -> Cand {
        let mut q = self.p.insert(r, q6);
        let mut outside = 0.0f64;
        for (i, x) in q.iter_mut().enumerate() {
            let (lo, hi) = self.ur.limits[i];
            if i == self.p.fixed {
                continue;
            }
            match nearest_turn(lo, hi, *x, self.q_ref[i]) {
                Some(v) => *x = v,
                None => {
                    // No equivalent fits, so the range is narrower than a turn.
                    let (mid, half) = (0.5 * (lo + hi), 0.5 * (hi - lo));
                    let miss = wrap_pi(*x - mid).abs() - half;
                    outside = outside.max(miss.max(f64::MIN_POSITIVE));
                    *x = self.q_ref[i] + wrap_pi(*x - self.q_ref[i]);
                }
            }
        }
        Cand {
            branch: b,
            d2: self.distance2(&q),
            q,
            outside,
        }
    }

    /// Branch `b` at `r` (only that branch solved).
    fn one(&self, r: f64, b: usize) -> Option<Cand> {
        let sols = self.p.solver.solve_canonical(&self.family.at(r), Some(b));
        sols[b].map(|q6| self.place(r, b, &q6))
    }

    /// Step 1 with `step`: every branch's samples; `bound`: with `Some(d2)`, each side stops
    /// where it can no longer beat the smaller of `d2` and the best sample (module docs).
    fn scan(&self, step: f64, bound: Option<f64>) -> [Samples; 8] {
        let (lo, hi) = self.range;
        let mut best = bound.unwrap_or(f64::INFINITY);
        // Above the reference, outward; below it, outward (reversed at the end).
        let mut sides: [[Samples; 8]; 2] = Default::default();
        let mut sample = |r: f64, side: usize, best: &mut f64| {
            let sols = self.p.solver.solve_canonical(&self.family.at(r), None);
            for (b, list) in sides[side].iter_mut().enumerate() {
                let c = sols[b].map(|q6| self.place(r, b, &q6));
                *best = c.map_or(*best, |c| best.min(c.cost()));
                list.push((r, c));
            }
        };
        sample(self.r0, 0, &mut best);
        // Per side: the offset reached, and whether the side is done.
        let mut reach = [(0.0f64, self.r0 >= hi), (0.0f64, self.r0 <= lo)];
        while reach.iter().any(|s| !s.1) {
            for (side, dir) in [(0, 1.0), (1, -1.0)] {
                let (offset, done) = reach[side];
                let window = bound.map_or(f64::INFINITY, |_| best.sqrt());
                if done || offset >= window {
                    reach[side].1 = true;
                    continue;
                }
                let next = if offset < step {
                    (2.0 * offset).clamp(step * FIRST_OFFSET, step)
                } else {
                    offset + step
                };
                let next = next.min(window);
                let r = (self.r0 + dir * next).clamp(lo, hi);
                sample(r, side, &mut best);
                reach[side] = (next, r == lo || r == hi);
            }
        }
        let [mut above, below] = sides;
        for (up, mut down) in above.iter_mut().zip(below) {
            down.reverse();
            down.append(up);
            *up = down;
        }
        above
    }

    /// Step 1: every branch's samples, eight times finer where the first grid has none within
    /// limits; and, for `per_branch`, where a joint turns by more than [`JUMP`] between
    /// neighbouring samples (the branch passes near a singularity, where its distance can dip
    /// sharply), the stretch is halved until it does not or is [`JUMP_WIDTH`] wide.
    fn samples(&self, bound: Option<f64>, per_branch: bool) -> [Samples; 8] {
        let mut lists = self.scan(GRID_STEP, bound);
        if !lists
            .iter()
            .flatten()
            .any(|(_, c)| c.is_some_and(|c| c.outside == 0.0))
        {
            lists = self.scan(GRID_STEP / FINE_FACTOR, bound);
        }
        for (b, list) in lists.iter_mut().enumerate().filter(|_| per_branch) {
            let (mut i, mut budget) = (0, JUMP_EVALS);
            while i + 1 < list.len() {
                let ((r0, c0), (r1, c1)) = (list[i], list[i + 1]);
                let jumps = c0.zip(c1).is_some_and(|(x, y)| self.turn(&x, &y) > JUMP);
                if jumps && r1 - r0 > JUMP_WIDTH && budget > 0 {
                    budget -= 1;
                    let r = 0.5 * (r0 + r1);
                    list.insert(i + 1, (r, self.one(r, b)));
                } else {
                    i += 1;
                }
            }
        }
        lists
    }

    /// The largest turn of a joint between two configurations, rad.
    fn turn(&self, x: &Cand, y: &Cand) -> f64 {
        (0..7)
            .filter(|&i| i != self.p.fixed)
            .map(|i| wrap_pi(x.q[i] - y.q[i]).abs())
            .fold(0.0, f64::max)
    }

    /// Step 2: the minima to refine on every branch, closest first: each sample within limits
    /// no farther than its neighbours; and, next to the reference, where a sample outside the
    /// limits is closer than every minimum (of its own branch, with `per_branch`) and no farther
    /// outside than its neighbours (which are outside too), what a search between those
    /// neighbours finds within them.
    fn minima(&self, samples: &[Samples; 8], bound: f64, per_branch: bool) -> Vec<Minimum> {
        let cost = |n: Option<Cand>| n.map_or(f64::INFINITY, |n| n.cost());
        let miss = |n: Option<Cand>| n.map_or(f64::INFINITY, |n| n.outside);
        let mut out = Vec::new();
        let mut dips = Vec::new();
        for list in samples {
            for (i, &(r, c)) in list.iter().enumerate() {
                let Some(c) = c else { continue };
                let prev = i.checked_sub(1).and_then(|j| list[j].1);
                let next = list.get(i + 1).and_then(|s| s.1);
                let bracket = (
                    list[i.saturating_sub(1)].0,
                    list[(i + 1).min(list.len() - 1)].0,
                );
                if c.outside == 0.0 && c.cost() <= cost(prev) && c.cost() <= cost(next) {
                    out.push(Minimum { c, r, bracket });
                } else if (r - self.r0).abs() <= GRID_STEP
                    && c.outside > 0.0
                    && c.outside <= miss(prev).min(miss(next))
                    && cost(prev).min(cost(next)).is_infinite()
                {
                    dips.push((c, bracket));
                }
            }
        }
        // Closer than every minimum (of its own branch, for `per_branch`).
        let best = |b: usize| {
            out.iter()
                .filter(|m| !per_branch || m.c.branch == b)
                .fold(bound, |d, m| d.min(m.c.d2))
        };
        let found: Vec<Minimum> = dips
            .into_iter()
            .filter(|(c, _)| c.d2 < best(c.branch))
            .filter_map(|(c, bracket)| self.probe(c.branch, bracket))
            .collect();
        out.extend(found);
        out.sort_by(|x, y| x.c.d2.total_cmp(&y.c.d2));
        out
    }

    /// Golden-section search of branch `b` over `bracket` for the least excursion outside the
    /// limits, stopped at the first configuration within them.
    fn probe(&self, b: usize, (mut lo, mut hi): (f64, f64)) -> Option<Minimum> {
        const GOLDEN: f64 = 0.381_966_011_250_105_1;
        let bracket = (lo, hi);
        let f = |r: f64| {
            let c = self.one(r, b);
            (c.map_or(f64::INFINITY, |c| c.outside), c)
        };
        let (mut x, mut y) = (lo + GOLDEN * (hi - lo), hi - GOLDEN * (hi - lo));
        let ((mut fx, mut cx), (mut fy, mut cy)) = (f(x), f(y));
        for _ in 0..PROBE_STEPS {
            for (r, c) in [(x, cx), (y, cy)] {
                if let Some(c) = c.filter(|c| c.outside == 0.0) {
                    return Some(Minimum { c, r, bracket });
                }
            }
            if fx <= fy {
                (hi, y, fy, cy) = (y, x, fx, cx);
                x = lo + GOLDEN * (hi - lo);
                (fx, cx) = f(x);
            } else {
                (lo, x, fx, cx) = (x, y, fy, cy);
                y = hi - GOLDEN * (hi - lo);
                (fy, cy) = f(y);
            }
        }
        None
    }

    /// Brent's method on the minimum's branch over its bracket: the best point seen and, where
    /// the branch ends inside the bracket (where it merges with a partner branch, e.g. as the
    /// elbow straightens), the partner's best point too, since the curve goes on there.
    fn refine(&self, m: &Minimum, follow: bool) -> Vec<Cand> {
        let (mut best, mut ends) = (m.c, false);
        let mut cost = |r: f64| {
            let c = self.one(r, m.c.branch);
            ends |= c.is_none();
            let d2 = c.map_or(f64::INFINITY, |c| c.cost());
            if d2 < best.d2 {
                best = c.unwrap_or(best);
            }
            d2
        };
        brent(
            &mut cost,
            m.bracket,
            (m.r, m.c.d2),
            REFINE_TOLERANCE,
            REFINE_EVALS,
        );
        let mut out = vec![self.settle(best)];
        if ends && follow {
            let r = best.q[self.p.fixed];
            let partners = [1, 2, 4].map(|bit| self.one(r, best.branch ^ bit));
            for c in partners.into_iter().flatten() {
                if c.outside == 0.0 && distance(&c.q, &best.q) < MERGED {
                    let again = Minimum {
                        c,
                        r,
                        bracket: m.bracket,
                    };
                    out.extend(self.refine(&again, false));
                }
            }
        }
        out
    }

    /// `c` moved to the exact minimum of its branch's distance nearby: Newton steps on
    /// `D²′(r) = 0` with central differences (step [`SETTLE_STEP`]), kept while they lower the
    /// distance and stay within limits. Brent's method leaves a flat minimum within about its
    /// tolerance, which on a branch turning fast is still far from stationary; this gets it to
    /// rounding. A minimum on a limit or a branch end is left as it is.
    fn settle(&self, mut c: Cand) -> Cand {
        let h = SETTLE_STEP;
        for _ in 0..SETTLE_ITERATIONS {
            let r = c.q[self.p.fixed];
            let cost = |x: f64| self.one(x, c.branch).map_or(f64::INFINITY, |c| c.cost());
            let (below, above) = (cost(r - h), cost(r + h));
            let curvature = (above - 2.0 * c.d2 + below) / (h * h);
            let step = -(above - below) / (2.0 * h) / curvature;
            if !(curvature > 0.0 && step.abs() <= 1e-3) {
                break;
            }
            match self.one(r + step, c.branch) {
                Some(n) if n.cost() <= c.d2 => c = n,
                _ => break,
            }
            // Newton's error is of the order of the step squared.
            if step.abs() < 1e-8 {
                break;
            }
        }
        c
    }

    /// The closest configurations: sampled minima refined, closest first, while they can still
    /// beat the best refined one (at most [`MAX_REFINED`]). `bound`: a squared distance already
    /// achieved (by the other parametrisation).
    pub fn closest(&self, bound: f64) -> Vec<Cand> {
        let samples = self.samples(Some(bound), false);
        let mut found: Vec<Cand> = Vec::new();
        for m in self.minima(&samples, bound, false) {
            let best = found.iter().fold(bound, |b, c| b.min(c.d2)).sqrt();
            if found.len() >= MAX_REFINED || m.c.d2.sqrt() > best + REFINE_SLACK {
                break;
            }
            found.extend(self.refine(&m, true));
        }
        found.sort_by(|x, y| x.d2.total_cmp(&y.d2));
        found
    }

    /// The closest configuration found on each branch, over the whole range of the held joint:
    /// its two closest sampled minima refined, the closer kept, and the other too where it is
    /// as close (to [`TIE`] rad; e.g. the mirror images of a symmetric pose).
    pub fn per_branch(&self) -> Vec<Cand> {
        let minima = self.minima(&self.samples(None, true), f64::INFINITY, true);
        let mut found: Vec<Cand> = (0..8)
            .flat_map(|b| minima.iter().filter(move |m| m.c.branch == b).take(2))
            .flat_map(|m| self.refine(m, true))
            .collect();
        found.sort_by(|x, y| x.d2.total_cmp(&y.d2));
        let mut best = [f64::INFINITY; 8];
        found.retain(|c| {
            let d = c.d2.sqrt();
            let keep = d <= best[c.branch] + TIE;
            best[c.branch] = best[c.branch].min(d);
            keep
        });
        found
    }

    /// `c` polished (the held joint fixed) and checked: residuals within [`POSE_TOLERANCE`] and
    /// joints within limits; with its squared distance to the reference.
    pub fn verified(&self, c: &Cand) -> Option<(f64, Q7)> {
        let mut q = c.q;
        if polish(self.chain, self.target, Some(self.p.fixed), &mut q) > POSE_TOLERANCE {
            return None;
        }
        for (x, &(lo, hi)) in q.iter_mut().zip(&self.ur.limits) {
            if *x < lo - LIMIT_SLACK || *x > hi + LIMIT_SLACK {
                return None;
            }
            *x = x.clamp(lo, hi);
        }
        Some((self.distance2(&q), q))
    }
}

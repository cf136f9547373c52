//! The search over the held roll `r` for the configuration closest to a reference: a grid over
//! `r` across all closed-form branches, its minima refined along their branch ([the IK
//! guide](crate::ik_guide), §4, numbers the steps below).

use nalgebra::Isometry3;

use super::family::Family;
use super::geom::wrap_pi;
use super::redundant::{Param, RedundantUr, Q7};
use super::ur::Q6;
use crate::chain::Chain;
use crate::ik::numeric::polish_pose;
use crate::ik::solution::nearest_turn;

/// The grid's step (rad), its first offset (a fraction of the step), its refinement where no
/// sample is within limits.
const GRID_STEP: f64 = 0.25;
const FIRST_OFFSET: f64 = 0.25;
const FINE_FACTOR: f64 = 8.0;
/// Sampled minima refined at most by [`RollGrid::closest`], and how much farther (rad) than
/// the best refined one a sampled minimum may be and still be refined.
const MAX_REFINED: usize = 3;
const REFINE_SLACK: f64 = GRID_STEP;
/// The refinement's steps, difference step, and end (rad of `r`): a Newton step or bracket
/// this short.
const REFINE_STEPS: usize = 40;
const STEP: f64 = 1e-6;
const NEWTON_TOLERANCE: f64 = 1e-10;
const BRACKET_TOLERANCE: f64 = 1e-8;
/// A joint turning by more than this (rad) between samples marks a stretch to halve, down to
/// this width, at most this many times per branch.
const JUMP: f64 = std::f64::consts::FRAC_PI_2;
const JUMP_WIDTH: f64 = GRID_STEP / 64.0;
const JUMP_EVALS: usize = 24;
/// What [`Cand::merit`] adds to a configuration outside the limits: more than any squared
/// distance of seven joints within a turn or two of the reference.
const OUTSIDE: f64 = 1e6;
/// Minima of a branch this close in distance (rad) are equally close.
const TIE: f64 = 1e-6;

/// A configuration of one branch, its squared distance to the reference, and how far (rad) its
/// farthest joint is outside its limits (0: within).
#[derive(Debug, Clone, Copy)]
struct Cand {
    branch: usize,
    q: Q7,
    d2: f64,
    outside: f64,
}

impl Cand {
    /// What the search lowers: the squared distance within limits, and outside them
    /// [`OUTSIDE`] plus the excursion, so that it first moves into the limits.
    fn merit(&self) -> f64 {
        if self.outside == 0.0 {
            self.d2
        } else {
            OUTSIDE + self.outside
        }
    }
}

/// The samples of one branch, sorted by `r` (`None`: the branch does not exist there).
type Samples = Vec<(f64, Option<Cand>)>;

/// A sample to refine and the bracket around it (its neighbouring samples).
struct Minimum {
    c: Cand,
    bracket: (f64, f64),
}

/// A refined configuration: branch, squared distance to the reference, joint values.
pub(crate) type Found = (usize, f64, Q7);

/// One search over one parametrisation of the redundancy.
pub(crate) struct RollGrid<'a> {
    ur: &'a RedundantUr,
    p: &'a Param,
    chain: &'a Chain,
    target: &'a Isometry3<f64>,
    family: Family,
    q_ref: &'a Q7,
    /// The held joint's range searched, and the reference's value in it.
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

    fn distance2(&self, q: &[f64]) -> f64 {
        q.iter().zip(self.q_ref).map(|(a, b)| (a - b).powi(2)).sum()
    }

    /// Branch `b` at `r` from its six closed-form angles, each moved by whole turns to the value
    /// within limits closest to the reference (one with none: nearest the reference, its miss
    /// in `outside`).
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

    /// Every branch at `r`.
    fn at(&self, r: f64) -> [Option<Cand>; 8] {
        let sols = self.p.solver.solve_canonical(&self.family.at(r), None);
        std::array::from_fn(|b| sols[b].map(|q6| self.place(r, b, &q6)))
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
            for (list, c) in sides[side].iter_mut().zip(self.at(r)) {
                *best = c.map_or(*best, |c| best.min(c.merit()));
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

    /// Step 1: every branch's samples, finer where the grid has none within limits; for
    /// `per_branch`, stretches where a joint turns by over [`JUMP`] halved (to [`JUMP_WIDTH`]).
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

    /// Step 2: the samples to refine, closest first (module documentation); a sample outside
    /// the limits must be closer than every minimum (of its own branch, with `per_branch`).
    fn minima(&self, samples: &[Samples; 8], bound: f64, per_branch: bool) -> Vec<Minimum> {
        let merit = |n: Option<Cand>| n.map_or(f64::INFINITY, |n| n.merit());
        let (mut out, mut dips) = (Vec::new(), Vec::new());
        for list in samples {
            for (i, &(r, c)) in list.iter().enumerate() {
                let Some(c) = c else { continue };
                let prev = merit(i.checked_sub(1).and_then(|j| list[j].1));
                let near = prev.min(merit(list.get(i + 1).and_then(|s| s.1)));
                let bracket = (
                    list[i.saturating_sub(1)].0,
                    list[(i + 1).min(list.len() - 1)].0,
                );
                // A minimum within limits; or, near the reference with no neighbour within
                // them, the least excursion.
                if c.outside == 0.0 && c.d2 <= near {
                    out.push(Minimum { c, bracket });
                } else if (r - self.r0).abs() <= GRID_STEP && near >= OUTSIDE && c.merit() <= near {
                    dips.push(Minimum { c, bracket });
                }
            }
        }
        let best = |b: usize| {
            out.iter()
                .filter(|m| !per_branch || m.c.branch == b)
                .fold(bound, |d, m| d.min(m.c.d2))
        };
        let dips: Vec<Minimum> = dips
            .into_iter()
            .filter(|m| m.c.d2 < best(m.c.branch))
            .collect();
        out.extend(dips);
        out.sort_by(|x, y| x.c.d2.total_cmp(&y.c.d2));
        out
    }

    /// Step 3: the least [`Cand::merit`] of `m`'s branch in its bracket, polished onto the pose:
    /// Newton steps from central differences, or the half of the bracket the merit falls toward
    /// where a step leaves it, does not descend or meets the branch's end; the shrinking bracket
    /// converges onto the edge of a stretch within limits too, or from outside into one.
    fn refine(&self, m: &Minimum) -> Option<Found> {
        let b = m.c.branch;
        let cost = |r: f64| self.one(r, b).map_or(f64::INFINITY, |c| c.merit());
        let ((mut lo, mut hi), mut c) = (m.bracket, m.c);
        let mut around = (f64::NAN, 0.0, 0.0); // `r` and the costs at `r ∓ STEP`
        for _ in 0..REFINE_STEPS {
            let r = c.q[self.p.fixed];
            if around.0 != r {
                around = (r, cost(r - STEP), cost(r + STEP));
            }
            let (_, below, above) = around;
            let slope = (above - below) / (2.0 * STEP);
            let curvature = (above - 2.0 * c.merit() + below) / (STEP * STEP);
            if above < below {
                lo = r;
            } else {
                hi = r.max(lo);
            }
            let newton = r - slope / curvature;
            let x = if curvature > 0.0 && newton > lo && newton < hi {
                newton
            } else {
                0.5 * (lo + hi)
            };
            match self.one(x, b) {
                Some(n) if n.merit() < c.merit() => c = n,
                _ if x > r => hi = x,
                _ => lo = x,
            }
            if hi - lo < BRACKET_TOLERANCE || (x - r).abs() < NEWTON_TOLERANCE {
                break;
            }
        }
        let q = polish_pose(self.chain, self.target, c.q.to_vec())?;
        let q: Q7 = q.try_into().ok()?;
        Some((b, self.distance2(&q), q))
    }

    /// The closest configurations: sampled minima refined, closest first, while they can still
    /// beat the best refined one (at most [`MAX_REFINED`]) or `bound` (a squared distance the
    /// other parametrisation achieved).
    pub fn closest(&self, bound: f64) -> Vec<Found> {
        let samples = self.samples(Some(bound), false);
        let mut found: Vec<Found> = Vec::new();
        for m in self.minima(&samples, bound, false) {
            let best = found.iter().fold(bound, |b, c| b.min(c.1)).sqrt();
            if found.len() >= MAX_REFINED || m.c.d2.sqrt() > best + REFINE_SLACK {
                break;
            }
            found.extend(self.refine(&m));
        }
        found.sort_by(|x, y| x.1.total_cmp(&y.1));
        found
    }

    /// The closest configuration on each branch over the held joint's whole range: its two
    /// closest sampled minima refined, both kept where as close (to [`TIE`]; mirror images).
    pub fn per_branch(&self) -> Vec<Found> {
        let minima = self.minima(&self.samples(None, true), f64::INFINITY, true);
        let mut found: Vec<Found> = (0..8)
            .flat_map(|b| minima.iter().filter(move |m| m.c.branch == b).take(2))
            .filter_map(|m| self.refine(m))
            .collect();
        found.sort_by(|x, y| x.1.total_cmp(&y.1));
        let mut best = [f64::INFINITY; 8];
        found.retain(|&(b, d2, _)| {
            let keep = d2.sqrt() <= best[b] + TIE;
            best[b] = best[b].min(d2.sqrt());
            keep
        });
        found
    }
}

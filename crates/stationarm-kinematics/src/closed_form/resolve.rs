//! Steps 2 and 3 of the search (module `search`): the branch and bound over the stretches
//! between samples, the location of limit crossings, branch ends and islands of existence,
//! and Brent's method around the sampled minima.

use super::geom::wrap_pi;
use super::minimize::{brent, zero};
use super::polyline::{chord, gone_alike, Chord, Node, Sample, State, Step, FAST};
use super::queue::Queue;
use super::search::{Cand, Search};

/// A chord this short (rad, joint space) stands for its stretch of the curve.
const RESOLVED: f64 = 0.5;
/// Narrowest stretch (rad of `r`) that is still split.
const MIN_WIDTH: f64 = 1e-12;
/// Limit crossings and branch ends are located to this width (rad of `r`).
const EDGE_WIDTH: f64 = 1e-8;
/// Step (rad of `r`) into the feasible side of a limit, to see whether the distance falls.
const EDGE_STEP: f64 = 1e-7;
/// Iterations of the search for a limit crossing or branch end.
const EDGE_ITERATIONS: usize = 40;
/// Existence margin per radian of `r` that an island of existence may rise by (see
/// [`Search::probe_islands`]), and the narrowest stretch probed.
const ISLAND_SLOPE: f64 = 0.3;
const ISLAND_MIN_WIDTH: f64 = 1e-4;
/// Golden-section steps looking for a feasible point between two infeasible samples.
const REACH_ITERATIONS: usize = 12;
/// Abscissa tolerance (rad) of Brent's refinement, and its evaluation budget.
const REFINE_TOLERANCE: f64 = 1e-8;
const REFINE_EVALS: usize = 60;
/// Evaluation budget of one search (branch solves), against pathological inputs.
const MAX_EVALS: usize = 4000;

impl Search<'_> {
    fn chord(&self, x: &Sample, y: &Sample) -> Option<Chord> {
        let (a, b) = (x.c?, y.c?);
        Some(chord((&a.q, x.r), (&b.q, y.r), &self.q_ref, self.p.fixed))
    }

    /// The stretch between two samples of branch `b` with its bound; `None` when the branch
    /// exists at neither end. Where it ends inside, the curve goes on, through the merge, into
    /// the partner branch back to the same `r`: the chord to the partner's sample there bounds
    /// both (0 while that sample is not known).
    fn node(&self, st: &State, b: usize, lo: Sample, hi: Sample, predicted: bool) -> Option<Node> {
        let chord = self.chord(&lo, &hi);
        let lb = match (lo.c.is_some(), hi.c.is_some()) {
            (true, true) => chord?.lb,
            (true, false) | (false, true) => self.end_bound(st, b, lo, hi),
            (false, false) => return None,
        };
        Some(Node {
            lb,
            b,
            lo,
            hi,
            predicted,
            chord,
        })
    }

    /// `n` when it could still beat the bound (the bound only falls: a stretch that cannot beat
    /// it now never will).
    fn live(&self, st: &State, n: Option<Node>) -> Option<Node> {
        n.filter(|n| n.lb * n.lb < st.bound(n.b))
    }

    /// Bound of a stretch where branch `b` ends inside: the curve goes on, through the merge,
    /// into the partner branch back to the same `r`, so the chord from the existing end to the
    /// partner's sample there bounds both, provided the branch runs calmly into that end (the
    /// chord from the end's other neighbour is neither long, fast nor jumpy); 0 otherwise,
    /// and while that sample is not known.
    fn end_bound(&self, st: &State, b: usize, lo: Sample, hi: Sample) -> f64 {
        let (end, gone) = if lo.c.is_some() { (lo, hi) } else { (hi, lo) };
        let list = st.samples(b);
        let i = list.first_from(end.r);
        let other = if gone.r > end.r {
            i.checked_sub(1).map(|j| list.at(j))
        } else {
            list.get(i + 1)
        };
        let calm = other.and_then(|o| self.chord(&o, &end)).is_some_and(|ch| {
            !ch.jumpy && ch.len2 <= (FAST * (end.r - other.map_or(end.r, |o| o.r))).powi(2)
        });
        let partner = b ^ usize::from(gone.partner_bit);
        match st.at(partner, end.r).and_then(|p| self.chord(&end, &p)) {
            Some(ch) if calm => ch.lb,
            _ => 0.0,
        }
    }

    /// What to do with a stretch (module documentation, step 2).
    fn next_step(&self, n: &Node) -> Step {
        let width = n.hi.r - n.lo.r;
        let located = n.predicted || width <= EDGE_WIDTH;
        let Some(ch) = n.chord else {
            return if located { Step::Done } else { Step::End };
        };
        let outside = !(n.lo.d2().is_finite() || n.hi.d2().is_finite());
        // Outside the limits at both ends and unable to come inside them: done, however long.
        if outside && !ch.jumpy && !self.may_enter_limits(n, &ch) {
            return Step::Done;
        }
        if (ch.jumpy || ch.len2 > RESOLVED * RESOLVED) && width > MIN_WIDTH {
            return Step::Split(0.5 * (n.lo.r + n.hi.r), false);
        }
        match (n.lo.d2().is_finite(), n.hi.d2().is_finite()) {
            (true, false) | (false, true) => {
                return if located { Step::Done } else { Step::Limit };
            }
            (false, false) => {
                // It may come inside the limits in between: look for a feasible point.
                return if located || !self.may_enter_limits(n, &ch) {
                    Step::Done
                } else {
                    Step::Reach
                };
            }
            (true, true) => {}
        }
        let inside = ch.t > 1e-3 && ch.t < 1.0 - 1e-3;
        let promising = ch.dist2 < n.lo.d2().min(n.hi.d2());
        if !n.predicted && inside && promising {
            Step::Split(n.lo.r + ch.t * width, true)
        } else {
            Step::Done
        }
    }

    /// Whether the curve between the ends of `n` (both outside the limits, a calm chord `ch`)
    /// could come within every limit: along the chord a joint's margin (as in
    /// [`Search::limit_margin`]) rises at most to the mean of its end margins plus half its
    /// turn, and the curve strays from the chord by at most the chord's slack.
    fn may_enter_limits(&self, n: &Node, ch: &Chord) -> bool {
        let (Some(a), Some(b)) = (n.lo.c, n.hi.c) else {
            return true;
        };
        (0..7).filter(|&i| i != self.p.fixed).all(|i| {
            let (lo, hi) = self.ur.limits[i];
            if !(lo.is_finite() && hi.is_finite()) {
                return true;
            }
            let (mid, half) = (0.5 * (lo + hi), 0.5 * (hi - lo));
            let margin = |x: f64| half - wrap_pi(x - mid).abs();
            let turn = wrap_pi(b.q[i] - a.q[i]).abs();
            0.5 * (margin(a.q[i]) + margin(b.q[i]) + turn) + ch.slack >= 0.0
        })
    }

    /// Signed distance (rad) to the tightest joint limit, each joint taken at its whole-turn
    /// value nearest the middle of its range (so that it is continuous in `r`): ≥ 0 within
    /// limits.
    fn limit_margin(&self, s: &Sample) -> f64 {
        let Some(c) = s.c else { return -1.0 };
        (0..7)
            .filter(|&i| i != self.p.fixed)
            .map(|i| {
                let (lo, hi) = self.ur.limits[i];
                if !(lo.is_finite() && hi.is_finite()) {
                    return f64::INFINITY;
                }
                let mid = 0.5 * (lo + hi);
                0.5 * (hi - lo) - wrap_pi(c.q[i] - mid).abs()
            })
            .fold(f64::INFINITY, f64::min)
    }

    /// Where `margin` changes sign between the ends of `n` (≥ 0 at one), by Brent's root
    /// finder, to [`EDGE_WIDTH`]; returns the samples taken (the last two bracket the point).
    fn crossing(&self, n: &Node, margin: impl Fn(&Sample) -> f64) -> Vec<Sample> {
        let mut out = Vec::new();
        let mut f = |r: f64| {
            let s = self.sample(r, n.b);
            out.push(s);
            // Zero counts as inside: shift so that the root is on the inside.
            let m = margin(&s);
            if m >= 0.0 {
                m.max(f64::MIN_POSITIVE)
            } else {
                m
            }
        };
        let lo = (
            n.lo.r,
            margin(&n.lo).max(f64::MIN_POSITIVE).copysign(margin(&n.lo)),
        );
        let hi = (
            n.hi.r,
            margin(&n.hi).max(f64::MIN_POSITIVE).copysign(margin(&n.hi)),
        );
        zero(&mut f, lo, hi, EDGE_WIDTH, EDGE_ITERATIONS);
        out
    }

    /// A stretch of branch `n.b` outside the limits at both ends may dip inside them in
    /// between: golden-section search for the largest [`Search::limit_margin`], stopped at the
    /// first feasible sample (the limit crossings are then located as for any other stretch).
    /// Returns the samples taken.
    fn reach(&self, n: &Node) -> Vec<Sample> {
        const GOLDEN: f64 = 0.381_966_011_250_105_1;
        let mut out = Vec::new();
        let (mut a, mut b) = (n.lo.r, n.hi.r);
        let probe = |r: f64, out: &mut Vec<Sample>| {
            let s = self.sample(r, n.b);
            out.push(s);
            (self.limit_margin(&s), s.d2().is_finite())
        };
        let (mut x, mut y) = (a + GOLDEN * (b - a), b - GOLDEN * (b - a));
        let (mut fx, found) = probe(x, &mut out);
        if found {
            return out;
        }
        let (mut fy, found) = probe(y, &mut out);
        for _ in 0..REACH_ITERATIONS {
            if found || b - a < ISLAND_MIN_WIDTH {
                break;
            }
            if fx >= fy {
                (b, y, fy) = (y, x, fx);
                x = a + GOLDEN * (b - a);
                let (m, f) = probe(x, &mut out);
                fx = m;
                if f {
                    break;
                }
            } else {
                (a, x, fx) = (x, y, fy);
                y = b - GOLDEN * (b - a);
                let (m, f) = probe(y, &mut out);
                fy = m;
                if f {
                    break;
                }
            }
        }
        out
    }

    /// Records `s` on branch `b` and queues the stretches on either side of it.
    fn insert(&self, st: &mut State, heap: &mut Queue, b: usize, s: Sample, p: bool) {
        let (prev, next) = st.record(b, s);
        for (lo, hi) in [(prev, s), (s, next)] {
            if lo.r < hi.r {
                heap.push(self.live(st, self.node(st, b, lo, hi, p)));
            }
        }
    }

    /// Where a branch exists only in a range of `r` narrower than the scan's step: between two
    /// neighbouring samples where it does not exist (failing at the same step), it is sampled
    /// again, halving the stretch, while the larger existence margin of the two ends is within
    /// `ISLAND_SLOPE · width` of zero (it could rise above zero in between).
    pub(super) fn probe_islands(&self, st: &mut State) {
        for b in 0..8 {
            let list = st.samples(b);
            let mut stack: Vec<(Sample, Sample)> = (1..list.len())
                .map(|i| (list.at(i - 1), list.at(i)))
                .filter(|(x, y)| gone_alike(x, y))
                .collect();
            while let Some((lo, hi)) = stack.pop() {
                let width = hi.r - lo.r;
                let r_ref = self.q_ref[self.p.fixed];
                let gap = (lo.r - r_ref).max(r_ref - hi.r).max(0.0);
                if width < ISLAND_MIN_WIDTH
                    || lo.exist.max(hi.exist) < -ISLAND_SLOPE * width
                    || gap * gap >= st.bound(b)
                {
                    continue;
                }
                let mid = self.sample(0.5 * (lo.r + hi.r), b);
                st.record(b, mid);
                // Failing there, the branch's partner at that step fails alike.
                let partner = b ^ usize::from(mid.partner_bit);
                if mid.c.is_none() && st.at(partner, mid.r).is_none() {
                    st.record(partner, mid);
                }
                stack.extend(
                    [(lo, mid), (mid, hi)]
                        .into_iter()
                        .filter(|(x, y)| gone_alike(x, y)),
                );
            }
        }
    }

    /// Step 2: branch and bound over the stretches between samples.
    pub(super) fn resolve(&self, st: &mut State) {
        let mut heap = Queue::new();
        for b in 0..8 {
            let list = st.samples(b);
            for i in 1..list.len() {
                let (lo, hi) = (list.at(i - 1), list.at(i));
                heap.push(self.live(st, self.node(st, b, lo, hi, false)));
            }
        }
        while let Some(n) = heap.pop() {
            if n.lb * n.lb >= st.bound(n.b) || self.evals() > MAX_EVALS {
                continue;
            }
            match self.next_step(&n) {
                Step::Done => {}
                Step::Split(r, predicted) => {
                    let s = self.sample(r, n.b);
                    self.insert(st, &mut heap, n.b, s, predicted);
                }
                Step::Limit => {
                    let found = self.crossing(&n, |s| self.limit_margin(s));
                    for s in found {
                        self.insert(st, &mut heap, n.b, s, true);
                    }
                }
                Step::End => self.follow_merge(st, &mut heap, &n),
                Step::Reach => {
                    for s in self.reach(&n) {
                        self.insert(st, &mut heap, n.b, s, true);
                    }
                }
            }
        }
    }

    /// A stretch of branch `n.b` that ends inside: first the partner's sample at the existing
    /// end (for the bound), then the end itself, with the partner sampled there.
    fn follow_merge(&self, st: &mut State, heap: &mut Queue, n: &Node) {
        let (end, gone) = if n.lo.c.is_some() {
            (n.lo, n.hi)
        } else {
            (n.hi, n.lo)
        };
        let partner = n.b ^ usize::from(gone.partner_bit);
        if st.at(partner, end.r).is_none() {
            let p = self.sample(end.r, partner);
            self.insert(st, heap, partner, p, false);
            heap.push(self.live(st, self.node(st, n.b, n.lo, n.hi, n.predicted)));
            return;
        }
        let samples = self.crossing(n, |s| s.exist);
        // The existing sample nearest the end: the farthest from the existing end of `n`.
        let last = samples
            .iter()
            .filter(|s| s.c.is_some())
            .max_by(|x, y| (x.r - end.r).abs().total_cmp(&(y.r - end.r).abs()));
        if let Some(m) = last.copied() {
            let p = self.sample(m.r, partner);
            self.insert(st, heap, partner, p, false);
        }
        for s in samples {
            // Where the branch fails at the merging step, so does its partner, alike.
            if s.c.is_none() && s.partner_bit == gone.partner_bit && st.at(partner, s.r).is_none() {
                self.insert(st, heap, partner, s, true);
            }
            self.insert(st, heap, n.b, s, true);
        }
    }

    /// Step 3: Brent's method around every sample closer than its neighbours on its branch.
    pub(super) fn refine_minima(&self, st: &mut State) {
        let mut minima = self.sampled_minima(st);
        minima.sort_by(|x, y| x.0.total_cmp(&y.0));
        for (_, b, prev, here, next) in minima {
            let sides = [
                self.node(st, b, prev, here, false),
                self.node(st, b, here, next, false),
            ];
            let lb = sides
                .iter()
                .flatten()
                .map(|n| n.lb)
                .fold(f64::INFINITY, f64::min);
            if lb * lb >= st.bound(b) || next.r - prev.r < 1e-9 {
                continue;
            }
            let best = self.refine(b, (prev.r, next.r), here);
            st.offer(Some(best));
        }
    }

    /// `(distance², branch, previous, sample, next)` of every feasible sample no farther than
    /// its neighbours on its branch. Next to a limit crossing, only when the distance still
    /// falls going inside (else the minimum is at the limit, already located).
    fn sampled_minima(&self, st: &State) -> Vec<(f64, usize, Sample, Sample, Sample)> {
        let mut minima = Vec::new();
        for b in 0..8 {
            let s = st.samples(b);
            for i in 0..s.len() {
                let here = s.at(i);
                let prev = if i > 0 { s.at(i - 1) } else { here };
                let next = s.get(i + 1).unwrap_or(here);
                let d = here.d2();
                let edge =
                    |o: &Sample| o.feasible().is_none() && (o.r - here.r).abs() < 2.0 * EDGE_WIDTH;
                let lower = |o: &Sample| o.r == here.r || d <= o.d2();
                if !(d.is_finite() && lower(&prev) && lower(&next)) {
                    continue;
                }
                match (edge(&prev), edge(&next)) {
                    (false, false) => minima.push((d, b, prev, here, next)),
                    (true, true) => {}
                    (at_prev, _) => {
                        let other = if at_prev { next } else { prev };
                        let step = (other.r - here.r).signum() * EDGE_STEP;
                        if (other.r - here.r).abs() > 2.0 * EDGE_STEP {
                            let inside = self.sample(here.r + step, b);
                            if inside.d2() < d {
                                let (lo, hi) = if at_prev {
                                    (here, other)
                                } else {
                                    (other, here)
                                };
                                minima.push((inside.d2(), b, lo, inside, hi));
                            }
                        }
                    }
                }
            }
        }
        minima
    }

    /// Brent's method on branch `b` over `bracket`, from the sample `start`; the best point seen.
    fn refine(&self, b: usize, bracket: (f64, f64), start: Sample) -> Cand {
        let mut best = start
            .feasible()
            .expect("refinement starts from a feasible sample");
        let mut cost = |r: f64| match self.sample(r, b).feasible() {
            Some(c) => {
                if c.d2 < best.d2 {
                    best = c;
                }
                c.d2
            }
            None => f64::INFINITY,
        };
        let x0 = (start.r, start.d2());
        brent(&mut cost, bracket, x0, REFINE_TOLERANCE, REFINE_EVALS);
        best
    }
}

#[cfg(test)]
mod tests {
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    use super::*;
    use crate::closed_form::RedundantUr;
    use crate::fixtures;

    /// Whenever a calm stretch outside the limits at both ends is dropped as unable to come
    /// inside them, no point of it is inside them: sampled densely on random poses, both
    /// parametrisations, short and long stretches.
    #[test]
    fn dropped_stretches_have_no_feasible_point() {
        let mut rng = ChaCha8Rng::seed_from_u64(21);
        let (mut dropped, mut kept) = (0usize, 0usize);
        for chain in [fixtures::stationarm(), fixtures::stationarm().reversed()] {
            let ur = RedundantUr::detect(&chain).unwrap();
            let limits = chain.limits();
            let mut random_q = || -> Vec<f64> {
                limits
                    .iter()
                    .map(|&(lo, hi)| rng.gen_range(lo.max(-3.1)..hi.min(3.1)))
                    .collect()
            };
            for _ in 0..12 {
                let target = chain.fk(&random_q()).unwrap();
                let start = random_q();
                for which in 0..2 {
                    let s = Search::new(&ur, &chain, &target, &start, which).unwrap();
                    let st = State::new(true, f64::INFINITY);
                    for step in [0.1, 0.8] {
                        for b in 0..8 {
                            let mut r = s.range.0;
                            while r + step <= s.range.1 {
                                let (lo, hi) = (s.sample(r, b), s.sample(r + step, b));
                                r += step;
                                let Some(n) = s.node(&st, b, lo, hi, false) else {
                                    continue;
                                };
                                let Some(ch) = n.chord else { continue };
                                let outside = !(lo.d2().is_finite() || hi.d2().is_finite());
                                if !outside || ch.jumpy {
                                    continue;
                                }
                                if s.may_enter_limits(&n, &ch) {
                                    kept += 1;
                                    continue;
                                }
                                dropped += 1;
                                for k in 1..100 {
                                    let x = lo.r + step * k as f64 / 100.0;
                                    let m = s.sample(x, b);
                                    assert!(
                                        m.feasible().is_none(),
                                        "feasible at r = {x} on branch {b} of a dropped stretch"
                                    );
                                }
                            }
                        }
                    }
                }
            }
        }
        println!("dropped {dropped}, kept {kept}");
        assert!(dropped > 100 && kept > 10, "dropped {dropped}, kept {kept}");
    }
}

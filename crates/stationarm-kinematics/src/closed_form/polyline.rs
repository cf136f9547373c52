//! The samples of the branches' curves kept by the search, and the bounds drawn from them: a
//! chord between two samples of a branch bounds from below the distance from the reference to
//! that stretch of the curve.

use super::geom::wrap_pi;
use super::redundant::Q7;
use super::search::{Cand, PerBranch};

/// A joint turning more than this (rad) between samples makes their chord meaningless.
pub(super) const JUMP: f64 = std::f64::consts::FRAC_PI_2;
/// Sagitta allowance per squared chord length (rad⁻¹), see [`chord`].
const SAGITTA: f64 = 0.25;
/// Joint-space speed `|dq/dr|` above which a branch counts as turning fast (see [`chord`]).
pub(super) const FAST: f64 = 8.0;

/// A sample of one branch at `r`: the configuration (`None`: the branch does not exist there),
/// the branch's existence margin and the label bit of its partner at the nearest merge.
#[derive(Debug, Clone, Copy)]
pub(super) struct Sample {
    pub(super) r: f64,
    pub(super) c: Option<Cand>,
    pub(super) exist: f64,
    pub(super) partner_bit: u8,
}

impl Sample {
    /// Squared distance of a feasible sample; `+∞` otherwise.
    pub(super) fn d2(&self) -> f64 {
        self.feasible().map_or(f64::INFINITY, |c| c.d2)
    }

    pub(super) fn feasible(&self) -> Option<Cand> {
        self.c.filter(|c| c.feasible)
    }
}

/// A stretch of branch `b` between two samples, with a lower bound `lb` (rad) on the distance
/// of its points to the reference; `predicted`: made by sampling a chord's nearest point or by
/// locating a limit crossing or branch end (not to be done twice).
#[derive(Debug, Clone, Copy)]
pub(super) struct Node {
    pub(super) lb: f64,
    pub(super) b: usize,
    pub(super) lo: Sample,
    pub(super) hi: Sample,
    pub(super) predicted: bool,
    /// The chord between the ends, where the branch exists at both.
    pub(super) chord: Option<Chord>,
}

/// The chord between two samples of a branch, seen from the reference.
#[derive(Debug, Clone, Copy)]
pub(super) struct Chord {
    /// Squared distance from the reference to the chord's nearest point, and that point's
    /// parameter.
    pub(super) dist2: f64,
    pub(super) t: f64,
    /// Squared length of the chord (rad², joint space).
    pub(super) len2: f64,
    /// Whether a joint turns by more than [`JUMP`] along it.
    pub(super) jumpy: bool,
    /// Lower bound on the distance from the reference to the curve along the chord.
    pub(super) lb: f64,
    /// How far (rad) the curve may stray from the chord, as the bound allows.
    pub(super) slack: f64,
}

/// Nearest point of the segment `a + t·d`, `t ∈ [0, 1]`, to the origin, over the coordinates
/// marked in `mask`, from the sums `ad = Σ aᵢdᵢ` and `dd = Σ dᵢ²` over them:
/// `(squared distance, t, squared segment length)`.
fn segment(a: &Q7, d: &Q7, mask: &[bool; 7], (ad, dd): (f64, f64)) -> (f64, f64, f64) {
    let t = if dd > 0.0 {
        (-ad / dd).clamp(0.0, 1.0)
    } else {
        0.0
    };
    let mut near2 = 0.0;
    for i in 0..7 {
        if mask[i] {
            near2 += (a[i] + t * d[i]).powi(2);
        }
    }
    (near2, t, dd)
}

/// The chord from `a` (at `r_a`) to `b` (at `r_b`), joint turns taken the short way and
/// distances modulo full turns, so bounds hold whichever whole-turn values the limits later
/// impose. The bound is separable: the redundant joint (`fixed`) is exactly `r`, so it
/// contributes its gap from `[r_a, r_b]` to `r_ref`; the others contribute the distance to the
/// chord of those that do not jump, less a sagitta allowance `min(len/2, SAGITTA·len²)` (a
/// curve of curvature up to `8·SAGITTA` rad⁻¹ stays that close to its chord), or `len/2` where
/// the branch moves faster than [`FAST`].
pub(super) fn chord(a: (&Q7, f64), b: (&Q7, f64), q_ref: &Q7, fixed: usize) -> Chord {
    let (mut delta, mut v, mut calm) = ([0.0; 7], [0.0; 7], [false; 7]);
    let (mut all, mut rest_sums, mut jumpy) = ((0.0, 0.0), (0.0, 0.0), false);
    for i in 0..7 {
        let (d, x) = if i == fixed {
            (b.0[i] - a.0[i], a.0[i] - q_ref[i])
        } else {
            (wrap_pi(b.0[i] - a.0[i]), wrap_pi(a.0[i] - q_ref[i]))
        };
        (delta[i], v[i]) = (d, x);
        all = (all.0 + x * d, all.1 + d * d);
        jumpy |= d.abs() > JUMP;
        calm[i] = i != fixed && d.abs() <= JUMP;
        if calm[i] {
            rest_sums = (rest_sums.0 + x * d, rest_sums.1 + d * d);
        }
    }
    let (dist2, t, len2) = segment(&v, &delta, &[true; 7], all);
    let (rest2, _, rest_len2) = segment(&v, &delta, &calm, rest_sums);
    let (rest, rest_len) = (rest2.sqrt(), rest_len2.sqrt());
    let fast = rest_len > FAST * (b.1 - a.1).abs();
    let sag = if fast { 0.5 } else { SAGITTA * rest_len }.min(0.5);
    let slack = sag * rest_len;
    let rest = (rest - slack).max(0.0);
    let r_ref = q_ref[fixed];
    let gap = (a.1.min(b.1) - r_ref).max(r_ref - a.1.max(b.1)).max(0.0);
    Chord {
        dist2,
        t,
        len2,
        jumpy,
        lb: (gap * gap + rest * rest).sqrt(),
        slack,
    }
}

/// Whether the branch exists at neither sample, failing at the same step.
pub(super) fn gone_alike(x: &Sample, y: &Sample) -> bool {
    x.c.is_none() && y.c.is_none() && x.partner_bit == y.partner_bit
}

/// What the branch and bound does with a stretch.
pub(super) enum Step {
    /// Nothing: resolved, or it cannot beat the bound.
    Done,
    /// Sample there (`true`: at a chord's nearest point).
    Split(f64, bool),
    /// Locate the limit crossed inside.
    Limit,
    /// Locate where the branch ends inside.
    End,
    /// Look for a feasible point inside (the branch exists at both ends, outside the limits).
    Reach,
}

/// Samples per branch (sorted by `r`) and the best configuration per branch, while a search
/// runs. The samples are kept once, in the order taken; each branch keeps their indices.
pub(super) struct State {
    arena: Vec<Sample>,
    /// Per branch: `r` and arena index of each sample, sorted by `r`.
    order: [Vec<(f64, u32)>; 8],
    pub(super) best: PerBranch,
    /// The smallest squared distance in `best` and `seed`.
    least: f64,
    /// Prune against the best of all branches (`solve`) or of each branch (`branches`).
    pub(super) global: bool,
    /// A squared distance achieved elsewhere, pruning as well.
    pub(super) seed: f64,
}

/// The samples of one branch, sorted by `r`.
#[derive(Clone, Copy)]
pub(super) struct Samples<'a> {
    arena: &'a [Sample],
    order: &'a [(f64, u32)],
}

impl Samples<'_> {
    pub(super) fn len(&self) -> usize {
        self.order.len()
    }

    /// The `i`-th sample (by `r`); panics past the end.
    pub(super) fn at(&self, i: usize) -> Sample {
        self.arena[self.order[i].1 as usize]
    }

    pub(super) fn get(&self, i: usize) -> Option<Sample> {
        self.order.get(i).map(|&(_, k)| self.arena[k as usize])
    }

    /// Index of the first sample at or above `r`.
    pub(super) fn first_from(&self, r: f64) -> usize {
        self.order.partition_point(|&(x, _)| x < r)
    }
}

impl State {
    pub(super) fn new(global: bool, seed: f64) -> State {
        State {
            arena: Vec::with_capacity(256),
            order: std::array::from_fn(|_| Vec::with_capacity(32)),
            best: [None; 8],
            least: seed,
            global,
            seed,
        }
    }

    /// The samples of branch `b`.
    pub(super) fn samples(&self, b: usize) -> Samples<'_> {
        Samples {
            arena: &self.arena,
            order: &self.order[b],
        }
    }

    /// Inserts `s` into branch `b`'s samples; returns its neighbours (itself where none).
    pub(super) fn record(&mut self, b: usize, s: Sample) -> (Sample, Sample) {
        self.offer(s.c);
        let i = self.samples(b).first_from(s.r);
        self.order[b].insert(i, (s.r, self.arena.len() as u32));
        self.arena.push(s);
        let list = self.samples(b);
        let prev = if i > 0 { list.at(i - 1) } else { s };
        (prev, list.get(i + 1).unwrap_or(s))
    }

    pub(super) fn offer(&mut self, c: Option<Cand>) {
        if let Some(c) = c.filter(|c| c.feasible) {
            let slot = &mut self.best[c.branch];
            if slot.is_none_or(|s| c.d2 < s.d2) {
                *slot = Some(c);
                self.least = self.least.min(c.d2);
            }
        }
    }

    /// Squared distance a stretch of branch `b` must beat to be worth looking into.
    pub(super) fn bound(&self, b: usize) -> f64 {
        let d2 = |c: &Option<Cand>| c.map_or(f64::INFINITY, |c| c.d2);
        if self.global {
            self.least
        } else {
            d2(&self.best[b]).min(self.seed)
        }
    }

    /// The sample of branch `b` at exactly `r`, if any.
    pub(super) fn at(&self, b: usize, r: f64) -> Option<Sample> {
        let list = self.samples(b);
        list.get(list.first_from(r)).filter(|s| s.r == r)
    }
}

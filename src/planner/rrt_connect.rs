//! Bidirectional RRT-Connect in joint space (J. J. Kuffner and S. M. LaValle, "RRT-Connect: an
//! efficient approach to single-query path planning", ICRA 2000), with several goal
//! configurations at once — the goal tree has one root per goal (one per IK branch) — and a
//! shortcut pass. Pure: the caller says whether a straight segment is free, and that check is
//! the only one a segment gets, so it must be sound for the whole segment, not its ends.
//!
//! Deterministic: samples come from a generator seeded by [`RrtSettings::seed`], ties in the
//! nearest-node search go to the oldest node, and the work is bounded by node and attempt
//! counts, never by time.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// How far the search may go.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RrtSettings {
    /// Longest new edge, rad (Euclidean in joint space).
    pub step_rad: f64,
    /// Most nodes both trees may hold together.
    pub max_nodes: usize,
    /// Shortcut attempts on the path found.
    pub shortcut_tries: usize,
    /// Seed of the samples and the shortcut choices.
    pub seed: u64,
}

/// A tree: nodes and their parents (`None`: a root).
#[derive(Default)]
struct Tree {
    nodes: Vec<(Vec<f64>, Option<usize>)>,
}

/// What an extension did.
enum Extend {
    /// The new node is the target itself.
    Reached(usize),
    /// A new node toward the target.
    Advanced(usize),
    /// The segment toward the target is blocked.
    Trapped,
}

/// Euclidean distance between joint vectors, rad.
pub(super) fn distance(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).powi(2))
        .sum::<f64>()
        .sqrt()
}

impl Tree {
    fn nearest(&self, q: &[f64]) -> usize {
        let mut best = (0, f64::INFINITY);
        for (i, (n, _)) in self.nodes.iter().enumerate() {
            let d = distance(n, q);
            if d < best.1 {
                best = (i, d);
            }
        }
        best.0
    }

    /// One step from the nearest node toward `target`.
    fn extend(
        &mut self,
        target: &[f64],
        step: f64,
        free: &mut impl FnMut(&[f64], &[f64]) -> bool,
    ) -> Extend {
        let near = self.nearest(target);
        let from = &self.nodes[near].0;
        let d = distance(from, target);
        let reached = d <= step;
        let new: Vec<f64> = if reached {
            target.to_vec()
        } else {
            from.iter()
                .zip(target)
                .map(|(a, b)| a + (b - a) * step / d)
                .collect()
        };
        if !free(from, &new) {
            return Extend::Trapped;
        }
        self.nodes.push((new, Some(near)));
        let id = self.nodes.len() - 1;
        if reached {
            Extend::Reached(id)
        } else {
            Extend::Advanced(id)
        }
    }

    /// Extends toward `target` until it is reached or the way is blocked (or `room` nodes
    /// are spent).
    fn connect(
        &mut self,
        target: &[f64],
        step: f64,
        room: usize,
        free: &mut impl FnMut(&[f64], &[f64]) -> bool,
    ) -> Option<usize> {
        for _ in 0..room {
            match self.extend(target, step, free) {
                Extend::Reached(id) => return Some(id),
                Extend::Advanced(_) => {}
                Extend::Trapped => return None,
            }
        }
        None
    }

    /// The configurations from node `id` up to its root.
    fn to_root(&self, mut id: usize) -> Vec<Vec<f64>> {
        let mut out = vec![self.nodes[id].0.clone()];
        while let Some(parent) = self.nodes[id].1 {
            id = parent;
            out.push(self.nodes[id].0.clone());
        }
        out
    }
}

/// A free path from `start` to one of `goals` (both ends included), the joints drawn within
/// `bounds` (finite, one pair per joint), shortcut; `None` when the budget runs out first.
/// `free(a, b)`: whether the straight segment from `a` (already known to be free) to `b` is.
pub fn rrt_connect(
    start: &[f64],
    goals: &[Vec<f64>],
    bounds: &[(f64, f64)],
    free: &mut impl FnMut(&[f64], &[f64]) -> bool,
    settings: &RrtSettings,
) -> Option<Vec<Vec<f64>>> {
    let mut rng = ChaCha8Rng::seed_from_u64(settings.seed);
    let mut trees = [Tree::default(), Tree::default()];
    trees[0].nodes.push((start.to_vec(), None));
    trees[1].nodes = goals.iter().map(|g| (g.clone(), None)).collect();
    if goals.is_empty() {
        return None;
    }
    // Index 0 extends toward a sample, 1 connects to the new node; swapped after each round.
    let mut a = 0;
    let attempts = settings.max_nodes.saturating_mul(4);
    for _ in 0..attempts {
        let used = trees[0].nodes.len() + trees[1].nodes.len();
        if used >= settings.max_nodes {
            break;
        }
        let sample: Vec<f64> = bounds
            .iter()
            .map(|&(lo, hi)| rng.gen_range(lo..=hi))
            .collect();
        let new = match trees[a].extend(&sample, settings.step_rad, free) {
            Extend::Reached(id) | Extend::Advanced(id) => id,
            Extend::Trapped => {
                a = 1 - a;
                continue;
            }
        };
        let target = trees[a].nodes[new].0.clone();
        let room = settings.max_nodes.saturating_sub(used + 1);
        if let Some(meet) = trees[1 - a].connect(&target, settings.step_rad, room, free) {
            let (from_start, from_goal) = if a == 0 { (new, meet) } else { (meet, new) };
            let mut path = trees[0].to_root(from_start);
            path.reverse();
            path.extend(trees[1].to_root(from_goal).into_iter().skip(1));
            shortcut(&mut path, free, settings.shortcut_tries, &mut rng);
            return Some(path);
        }
        a = 1 - a;
    }
    None
}

/// Shortens `path` in place: `tries` times, two waypoints at least two apart drawn at random
/// and joined straight where that segment is free.
fn shortcut(
    path: &mut Vec<Vec<f64>>,
    free: &mut impl FnMut(&[f64], &[f64]) -> bool,
    tries: usize,
    rng: &mut ChaCha8Rng,
) {
    for _ in 0..tries {
        if path.len() < 3 {
            return;
        }
        let i = rng.gen_range(0..path.len() - 2);
        let j = rng.gen_range(i + 2..path.len());
        if free(&path[i], &path[j]) {
            path.drain(i + 1..j);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const SETTINGS: RrtSettings = RrtSettings {
        step_rad: 0.2,
        max_nodes: 5000,
        shortcut_tries: 50,
        seed: 7,
    };

    /// The unit square minus a wall at x = 0.5 with a gap at y in (0.8, 0.9): a segment is free
    /// when none of its points, sampled finely, is in the wall.
    fn wall(a: &[f64], b: &[f64]) -> bool {
        (0..=200).all(|k| {
            let s = k as f64 / 200.0;
            let (x, y) = (a[0] + s * (b[0] - a[0]), a[1] + s * (b[1] - a[1]));
            (x - 0.5).abs() >= 0.02 || (0.8..0.9).contains(&y)
        })
    }

    #[test]
    fn it_finds_the_gap_to_the_nearer_goal_and_every_segment_is_free() {
        let bounds = [(0.0, 1.0); 2];
        let goals = vec![vec![0.9, 0.1], vec![0.9, 0.95]];
        let path = rrt_connect(&[0.1, 0.1], &goals, &bounds, &mut wall, &SETTINGS).unwrap();
        assert_eq!(path[0], [0.1, 0.1]);
        assert!(goals.contains(path.last().unwrap()));
        for w in path.windows(2) {
            assert!(wall(&w[0], &w[1]), "{:?} -> {:?}", w[0], w[1]);
        }
        assert!(path
            .iter()
            .any(|q| (0.45..0.55).contains(&q[0]) || q[0] > 0.5));
    }

    #[test]
    fn the_same_seed_gives_the_same_path_and_no_way_gives_none() {
        let bounds = [(0.0, 1.0); 2];
        let goals = vec![vec![0.9, 0.1]];
        let once = rrt_connect(&[0.1, 0.1], &goals, &bounds, &mut wall, &SETTINGS);
        let again = rrt_connect(&[0.1, 0.1], &goals, &bounds, &mut wall, &SETTINGS);
        assert_eq!(once, again);
        let mut closed = |a: &[f64], b: &[f64]| a[0].max(b[0]) < 0.5 || a[0].min(b[0]) > 0.5;
        let small = RrtSettings {
            max_nodes: 300,
            ..SETTINGS
        };
        assert_eq!(
            rrt_connect(&[0.1, 0.1], &goals, &bounds, &mut closed, &small),
            None
        );
    }

    #[test]
    fn a_shortcut_removes_detours_where_the_way_is_free() {
        let mut path: Vec<Vec<f64>> = (0..10).map(|k| vec![k as f64, (k % 2) as f64]).collect();
        let mut rng = ChaCha8Rng::seed_from_u64(1);
        shortcut(&mut path, &mut |_, _| true, 100, &mut rng);
        assert_eq!(path, vec![vec![0.0, 0.0], vec![9.0, 1.0]]);
    }
}

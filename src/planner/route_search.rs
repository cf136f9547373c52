//! Shortest routes over a graph whose edges are found on demand: fewest steps first, then least
//! cost (joint travel). Pure: the caller supplies the successors, each with the payload (e.g.
//! the arm's configuration) that the next expansion needs.
//!
//! This is Dijkstra's algorithm on the lexicographic cost `(steps, travel)`, label-setting: a
//! state's payload is the one of its best path, and each state is expanded once.

use std::cmp::Ordering;
use std::collections::{BinaryHeap, HashMap};
use std::hash::Hash;

/// A route: the states from start to goal with their payloads and the cost of each edge.
#[derive(Debug, Clone, PartialEq)]
pub struct Route<S, P> {
    /// States in order, the start first, each with its payload.
    pub states: Vec<(S, P)>,
    /// Number of edges (steps).
    pub steps: usize,
    /// Sum of edge costs.
    pub travel: f64,
}

/// No state satisfying the goal can be reached.
#[derive(Debug, Clone, PartialEq)]
pub struct NoRoute<S> {
    /// Every state reached from the start, in the order they were settled.
    pub reachable: Vec<S>,
}

struct Entry<S> {
    steps: usize,
    travel: f64,
    state: S,
    seq: usize,
}

impl<S> PartialEq for Entry<S> {
    fn eq(&self, other: &Self) -> bool {
        self.cmp(other) == Ordering::Equal
    }
}
impl<S> Eq for Entry<S> {}
impl<S> PartialOrd for Entry<S> {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}
impl<S> Ord for Entry<S> {
    /// Reversed, so the max-heap pops the cheapest; ties go to the earliest pushed.
    fn cmp(&self, other: &Self) -> Ordering {
        (other.steps, other.travel)
            .partial_cmp(&(self.steps, self.travel))
            .unwrap_or(Ordering::Equal)
            .then_with(|| other.seq.cmp(&self.seq))
    }
}

/// The search's state: every seen state's best label, the settled states, the queue.
struct Search<S, P> {
    /// Best known label of every seen state: (steps, travel, parent, payload).
    best: HashMap<S, (usize, f64, Option<S>, P)>,
    /// Settled states, in the order they were settled.
    settled: Vec<S>,
    done: HashMap<S, ()>,
    heap: BinaryHeap<Entry<S>>,
    seq: usize,
}

impl<S: Clone + Eq + Hash, P: Clone> Search<S, P> {
    /// A search with only `start` (and its `payload`) queued.
    fn new(start: S, payload: P) -> Self {
        let mut search = Search {
            best: HashMap::new(),
            settled: Vec::new(),
            done: HashMap::new(),
            heap: BinaryHeap::new(),
            seq: 0,
        };
        search.best.insert(start.clone(), (0, 0.0, None, payload));
        search.heap.push(Entry {
            steps: 0,
            travel: 0.0,
            state: start,
            seq: 0,
        });
        search
    }

    /// The path to the settled `state` through the parents of the best labels, start first.
    fn path_to(&self, state: S) -> Vec<(S, P)> {
        let mut states = Vec::new();
        let mut cur = Some(state);
        while let Some(s) = cur {
            let (_, _, parent, p) = self.best[&s].clone();
            states.push((s, p));
            cur = parent;
        }
        states.reverse();
        states
    }

    /// Labels `next` through `state` with `(steps, travel)` and queues it, when that is better
    /// than its best label so far (and it is not settled).
    fn relax(&mut self, state: &S, next: S, label: (usize, f64), payload: P) {
        if self.done.contains_key(&next) {
            return;
        }
        let better = self
            .best
            .get(&next)
            .is_none_or(|(s, t, _, _)| (label.0, label.1) < (*s, *t));
        if better {
            self.best.insert(
                next.clone(),
                (label.0, label.1, Some(state.clone()), payload),
            );
            self.seq += 1;
            self.heap.push(Entry {
                steps: label.0,
                travel: label.1,
                state: next,
                seq: self.seq,
            });
        }
    }
}

/// Finds the cheapest route from `start` (with `payload`) to any state where `is_goal` holds.
/// `successors(state, payload)` lists `(next, edge cost ≥ 0, next payload)`.
/// `max_steps` bounds the search depth.
pub fn shortest_route<S, P, G, F>(
    start: S,
    payload: P,
    is_goal: G,
    mut successors: F,
    max_steps: usize,
) -> Result<Route<S, P>, NoRoute<S>>
where
    S: Clone + Eq + Hash,
    P: Clone,
    G: Fn(&S) -> bool,
    F: FnMut(&S, &P) -> Vec<(S, f64, P)>,
{
    let mut search = Search::new(start, payload);
    while let Some(Entry {
        steps,
        travel,
        state,
        ..
    }) = search.heap.pop()
    {
        if search.done.contains_key(&state) {
            continue;
        }
        search.done.insert(state.clone(), ());
        search.settled.push(state.clone());
        if is_goal(&state) {
            return Ok(Route {
                states: search.path_to(state),
                steps,
                travel,
            });
        }
        if steps >= max_steps {
            continue;
        }
        let payload = search.best[&state].3.clone();
        for (next, cost, next_payload) in successors(&state, &payload) {
            search.relax(&state, next, (steps + 1, travel + cost), next_payload);
        }
    }
    Err(NoRoute {
        reachable: search.settled,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A graph from an edge list: (from, to, cost), directed.
    fn graph(edges: &[(u32, u32, f64)]) -> impl FnMut(&u32, &()) -> Vec<(u32, f64, ())> + '_ {
        move |s, _| {
            edges
                .iter()
                .filter(|e| e.0 == *s)
                .map(|e| (e.1, e.2, ()))
                .collect()
        }
    }

    fn names(r: &Route<u32, ()>) -> Vec<u32> {
        r.states.iter().map(|(s, _)| *s).collect()
    }

    #[test]
    fn fewest_steps_win_over_cheaper_longer_routes() {
        // 1 -> 4 directly costs 10; 1 -> 2 -> 3 -> 4 costs 3.
        let edges = [(1, 4, 10.0), (1, 2, 1.0), (2, 3, 1.0), (3, 4, 1.0)];
        let r = shortest_route(1, (), |s| *s == 4, graph(&edges), 10).unwrap();
        assert_eq!(names(&r), [1, 4]);
        assert_eq!((r.steps, r.travel), (1, 10.0));
    }

    #[test]
    fn ties_in_steps_go_to_least_travel() {
        let edges = [(1, 2, 5.0), (1, 3, 1.0), (2, 4, 1.0), (3, 4, 2.0)];
        let r = shortest_route(1, (), |s| *s == 4, graph(&edges), 10).unwrap();
        assert_eq!(names(&r), [1, 3, 4]);
        assert_eq!(r.travel, 3.0);
    }

    #[test]
    fn a_cheaper_label_found_later_replaces_the_first() {
        // 2 settles before 3 and labels 4 with travel 11; 3 then offers 4 at travel 3.
        let edges = [(1, 2, 1.0), (1, 3, 2.0), (2, 4, 10.0), (3, 4, 1.0)];
        let r = shortest_route(1, (), |s| *s == 4, graph(&edges), 10).unwrap();
        assert_eq!((names(&r), r.travel), (vec![1, 3, 4], 3.0));
    }

    #[test]
    fn ties_go_to_the_earliest_found() {
        // An equal label found later does not replace the parent ...
        let edges = [(1, 2, 1.0), (1, 3, 1.0), (2, 4, 1.0), (3, 4, 1.0)];
        let r = shortest_route(1, (), |s| *s == 4, graph(&edges), 10).unwrap();
        assert_eq!(names(&r), [1, 2, 4]);
        // ... and of many goals at the same cost, the first labelled is the route's, however
        // the heap was shuffled by the cheaper entries settled in between.
        let mut edges = Vec::new();
        for k in 0..8 {
            edges.push((0, 20 + k, 5.0));
            edges.push((0, 10 + k, 1.0 + k as f64 / 10.0));
        }
        let r = shortest_route(0, (), |s| *s >= 20, graph(&edges), 10).unwrap();
        assert_eq!(names(&r), [0, 20]);
    }

    #[test]
    fn entries_are_equal_exactly_when_they_order_equal() {
        let e = |steps, travel, seq| Entry {
            steps,
            travel,
            state: (),
            seq,
        };
        assert!(e(1, 2.0, 3) == e(1, 2.0, 3));
        assert!(e(1, 2.0, 3) != e(1, 2.0, 4));
        assert!(e(1, 2.0, 3) != e(2, 2.0, 3));
        // Cheaper first out of the max-heap: the cheaper entry is the greater.
        assert!(e(1, 1.0, 0) > e(1, 2.0, 0) && e(1, 9.0, 0) > e(2, 0.0, 0));
        assert!(e(1, 1.0, 0) > e(1, 1.0, 1), "the earlier pushed first");
    }

    #[test]
    fn no_route_lists_what_is_reachable() {
        let edges = [(1, 2, 1.0), (2, 1, 1.0), (2, 3, 1.0), (5, 6, 1.0)];
        let err = shortest_route(1, (), |s| *s == 6, graph(&edges), 10).unwrap_err();
        let mut reach = err.reachable.clone();
        reach.sort();
        assert_eq!(reach, [1, 2, 3]);
    }

    #[test]
    fn depth_bound_and_payloads_follow_the_best_path() {
        // Payload: the path so far, as a string.
        let edges = [(1, 2, 1.0), (2, 3, 1.0), (3, 4, 1.0)];
        let succ = |s: &u32, p: &String| -> Vec<(u32, f64, String)> {
            edges
                .iter()
                .filter(|e| e.0 == *s)
                .map(|e| (e.1, e.2, format!("{p}{}", e.1)))
                .collect()
        };
        let r = shortest_route(1, "1".to_string(), |s| *s == 4, succ, 10).unwrap();
        assert_eq!(r.states.last().unwrap().1, "1234");
        assert!(shortest_route(1, "1".to_string(), |s| *s == 4, succ, 2).is_err());
    }

    #[test]
    fn a_start_that_is_a_goal_is_a_route_of_no_steps() {
        let edges = [(1, 2, 1.0), (2, 1, 1.0)];
        let r = shortest_route(1, (), |s| *s == 1, graph(&edges), 10).unwrap();
        assert_eq!((names(&r), r.steps), (vec![1], 0));
    }
}

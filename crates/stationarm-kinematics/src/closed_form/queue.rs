//! The stretches waiting in the branch and bound, smallest lower bound first: the stretches
//! are kept once, in the order queued, and the heap orders their indices (a stretch holds two
//! samples; moving indices is cheaper than moving stretches).

use std::cmp::Ordering;
use std::collections::BinaryHeap;

use super::polyline::Node;

/// A stretch's bound and where it is kept.
#[derive(Debug, Clone, Copy)]
struct Entry {
    lb: f64,
    index: u32,
}

impl PartialEq for Entry {
    fn eq(&self, other: &Self) -> bool {
        self.lb == other.lb
    }
}
impl Eq for Entry {}
impl PartialOrd for Entry {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}
impl Ord for Entry {
    /// Smallest bound first out of a max-heap.
    fn cmp(&self, other: &Self) -> Ordering {
        other.lb.total_cmp(&self.lb)
    }
}

/// A priority queue of stretches, smallest bound first.
pub(super) struct Queue {
    nodes: Vec<Node>,
    heap: BinaryHeap<Entry>,
}

impl Queue {
    pub(super) fn new() -> Queue {
        Queue {
            nodes: Vec::with_capacity(256),
            heap: BinaryHeap::with_capacity(256),
        }
    }

    /// Queues `n`, when there is one.
    pub(super) fn push(&mut self, n: Option<Node>) {
        if let Some(n) = n {
            self.heap.push(Entry {
                lb: n.lb,
                index: self.nodes.len() as u32,
            });
            self.nodes.push(n);
        }
    }

    /// The stretch with the smallest bound, taken off the queue.
    pub(super) fn pop(&mut self) -> Option<Node> {
        self.heap.pop().map(|e| self.nodes[e.index as usize])
    }
}

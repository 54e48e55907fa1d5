//! The open list of the planner's best-first searches (the clearance grid, the A* layer,
//! the robot-alone lattice): a min-heap entry on `priority` whose ties go to the smaller
//! `key`, so that every search expands in the same order on any machine.

use std::cmp::Ordering;

/// An entry of a `BinaryHeap` used as a min-heap.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Open<K> {
    /// Cost so far plus the heuristic.
    pub(crate) priority: f64,
    /// Cost so far, when pushed (a later, cheaper push makes this entry stale).
    pub(crate) cost: f64,
    /// What is to be expanded.
    pub(crate) key: K,
}

impl<K: Ord> Eq for Open<K> {}
impl<K: Ord> PartialOrd for Open<K> {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}
impl<K: Ord> Ord for Open<K> {
    fn cmp(&self, other: &Self) -> Ordering {
        other
            .priority
            .total_cmp(&self.priority)
            .then_with(|| other.key.cmp(&self.key))
    }
}

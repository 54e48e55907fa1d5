//! An insert-only 2-D k-d tree for RRT*'s nearest-node and radius queries.
//!
//! A uniform grid over the map costs memory and time in proportion to the map's area; this
//! costs in proportion to the nodes inserted, whatever the map's size. RRT*'s nodes arrive
//! in random order, so the tree stays shallow (expected depth O(log n)) without
//! rebalancing. Ties in distance go to the smaller id, so queries are deterministic.

use push_mechanics::Vector2;

#[derive(Debug, Clone, Copy)]
struct Entry {
    point: Vector2<f64>,
    id: usize,
    /// Children in `entries` (`usize::MAX`: none): below and above the split.
    below: usize,
    above: usize,
}

const NONE: usize = usize::MAX;

/// Points with ids; split on x at even depths and y at odd ones.
#[derive(Debug, Clone, Default)]
pub(crate) struct PointTree {
    entries: Vec<Entry>,
    /// Scratch stack for queries.
    stack: Vec<(usize, usize)>,
}

fn coordinate(p: Vector2<f64>, depth: usize) -> f64 {
    if depth.is_multiple_of(2) {
        p.x
    } else {
        p.y
    }
}

impl PointTree {
    /// Inserts `point` (finite) with `id`.
    pub(crate) fn insert(&mut self, point: Vector2<f64>, id: usize) {
        let new = self.entries.len();
        self.entries.push(Entry {
            point,
            id,
            below: NONE,
            above: NONE,
        });
        if new == 0 {
            return;
        }
        let (mut at, mut depth) = (0, 0);
        loop {
            let e = self.entries[at];
            let below = coordinate(point, depth) < coordinate(e.point, depth);
            let next = if below { e.below } else { e.above };
            if next == NONE {
                let e = &mut self.entries[at];
                if below {
                    e.below = new;
                } else {
                    e.above = new;
                }
                return;
            }
            at = next;
            depth += 1;
        }
    }

    /// The id of the point nearest `p`, ties to the smaller id.
    pub(crate) fn nearest(&mut self, p: Vector2<f64>) -> Option<usize> {
        let mut best: Option<(f64, usize)> = None;
        self.stack.clear();
        if !self.entries.is_empty() {
            self.stack.push((0, 0));
        }
        while let Some((at, depth)) = self.stack.pop() {
            let e = self.entries[at];
            let d = (e.point - p).norm_squared();
            if best.is_none_or(|(bd, bid)| d < bd || (d == bd && e.id < bid)) {
                best = Some((d, e.id));
            }
            let gap = coordinate(p, depth) - coordinate(e.point, depth);
            let (near, far) = if gap < 0.0 {
                (e.below, e.above)
            } else {
                (e.above, e.below)
            };
            // The far side can hold a closer (or equally close) point only within `gap`.
            if far != NONE && best.is_none_or(|(bd, _)| gap * gap <= bd) {
                self.stack.push((far, depth + 1));
            }
            if near != NONE {
                self.stack.push((near, depth + 1));
            }
        }
        best.map(|b| b.1)
    }

    /// The ids of all points within `radius` of `p`, in increasing order, into `out`.
    pub(crate) fn within(&mut self, p: Vector2<f64>, radius: f64, out: &mut Vec<usize>) {
        out.clear();
        self.stack.clear();
        if !self.entries.is_empty() {
            self.stack.push((0, 0));
        }
        let r2 = radius * radius;
        while let Some((at, depth)) = self.stack.pop() {
            let e = self.entries[at];
            if (e.point - p).norm_squared() <= r2 {
                out.push(e.id);
            }
            let gap = coordinate(p, depth) - coordinate(e.point, depth);
            if e.below != NONE && gap < radius {
                self.stack.push((e.below, depth + 1));
            }
            if e.above != NONE && gap >= -radius {
                self.stack.push((e.above, depth + 1));
            }
        }
        out.sort_unstable();
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn brute_nearest(points: &[Vector2<f64>], p: Vector2<f64>) -> usize {
        let mut best = (f64::INFINITY, 0);
        for (i, q) in points.iter().enumerate() {
            let d = (q - p).norm_squared();
            if d < best.0 {
                best = (d, i);
            }
        }
        best.1
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(300))]

        /// Both queries equal brute force, duplicates and grid-aligned points included.
        #[test]
        fn queries_equal_brute_force(
            raw in prop::collection::vec((-20i32..20, -20i32..20), 1..200),
            queries in prop::collection::vec((-25.0f64..25.0, -25.0f64..25.0, 0.0f64..10.0), 1..20),
        ) {
            let points: Vec<Vector2<f64>> =
                raw.iter().map(|&(x, y)| Vector2::new(x as f64 * 0.5, y as f64 * 0.5)).collect();
            let mut tree = PointTree::default();
            for (i, &p) in points.iter().enumerate() {
                tree.insert(p, i);
            }
            let mut out = Vec::new();
            for &(x, y, r) in &queries {
                let p = Vector2::new(x, y);
                prop_assert_eq!(tree.nearest(p), Some(brute_nearest(&points, p)));
                tree.within(p, r, &mut out);
                let expected: Vec<usize> = (0..points.len())
                    .filter(|&i| (points[i] - p).norm_squared() <= r * r)
                    .collect();
                prop_assert_eq!(&out, &expected);
            }
        }
    }

    #[test]
    fn an_empty_tree_has_no_nearest() {
        let mut tree = PointTree::default();
        assert_eq!(tree.nearest(Vector2::new(0.0, 0.0)), None);
        let mut out = vec![7];
        tree.within(Vector2::new(0.0, 0.0), 1.0, &mut out);
        assert!(out.is_empty());
    }
}

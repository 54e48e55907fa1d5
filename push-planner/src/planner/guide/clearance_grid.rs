//! The default first layer: A\* over the cells of a grid laid on the map, each step kept as
//! clear as [`AskedClearance`] asks, on the clearance field's lower bound.
//!
//! The grid has at most `cells` cells whatever the map's size (its resolution follows the
//! area, never finer than [`FINEST_GUIDE_CELL`]), so its effort is bounded by a count, and it
//! finds a path wherever one exists at that resolution: no iteration budget or step to tune
//! per map, as RRT\* needs. The cell path is then pulled tight by line of sight.

use super::{AskedClearance, GuidePath};
use crate::open_list::Open;
use crate::planner::{Deadline, Planner};
use crate::{Error, NoPlan};
use push_mechanics::Vector2;
use std::collections::BinaryHeap;

/// The finest cell of the guide's grid (m): the clearance field's own resolution.
pub const FINEST_GUIDE_CELL: f64 = crate::index::clearance_field::FINEST;

/// The grid over the map's bounds: `cols × rows` cells of side `h`.
struct Lattice {
    origin: [f64; 2],
    h: f64,
    cols: usize,
    rows: usize,
}

impl Lattice {
    fn over(bounds: [f64; 4], cells: usize) -> Lattice {
        let (w, hgt) = (bounds[2] - bounds[0], bounds[3] - bounds[1]);
        let mut h = (w * hgt / cells as f64).sqrt().max(FINEST_GUIDE_CELL);
        loop {
            let cols = ((w / h).ceil() as usize).max(1);
            let rows = ((hgt / h).ceil() as usize).max(1);
            if cols.saturating_mul(rows) <= cells {
                // Spread the cells over the bounds exactly: centres stay inside the map.
                let h = (w / cols as f64).max(hgt / rows as f64);
                return Lattice {
                    origin: [bounds[0], bounds[1]],
                    h,
                    cols,
                    rows,
                };
            }
            h *= 1.01;
        }
    }
    fn len(&self) -> usize {
        self.cols * self.rows
    }
    fn centre(&self, id: usize) -> Vector2<f64> {
        let (i, j) = (id % self.cols, id / self.cols);
        Vector2::new(
            self.origin[0] + (i as f64 + 0.5) * self.h,
            self.origin[1] + (j as f64 + 0.5) * self.h,
        )
    }
    /// The cell holding `p` (clamped to the grid).
    fn cell(&self, p: Vector2<f64>) -> (usize, usize) {
        let f = |v: f64, o: f64, n: usize| crate::index::cell_index(v, o, self.h, n);
        (
            f(p.x, self.origin[0], self.cols),
            f(p.y, self.origin[1], self.rows),
        )
    }
    /// The cells of the 3 × 3 block around the one holding `p`.
    fn around(&self, p: Vector2<f64>) -> impl Iterator<Item = usize> + '_ {
        let (ci, cj) = self.cell(p);
        (-1i64..=1).flat_map(move |dj| {
            (-1i64..=1).filter_map(move |di| {
                let (i, j) = (ci as i64 + di, cj as i64 + dj);
                (i >= 0 && j >= 0 && (i as usize) < self.cols && (j as usize) < self.rows)
                    .then(|| j as usize * self.cols + i as usize)
            })
        })
    }
}

impl Planner {
    /// [`PathGuide::ClearanceGrid`](super::PathGuide::ClearanceGrid): the cheapest cell path
    /// (8-connected) from `start` to `goal` under the guide's edge cost, the ends joined to
    /// the centres of the cells around them by exact edges; [`NoPlan::NoGuidePath`] if the
    /// target cannot be reached on the grid.
    pub(super) fn clearance_grid(
        &self,
        start: Vector2<f64>,
        goal: Vector2<f64>,
        asked: &AskedClearance,
        cells: usize,
        deadline: Deadline,
    ) -> Result<GuidePath, Error> {
        let grid = Lattice::over(self.world.bounds(), cells);
        let n = grid.len();
        let (start_id, goal_id) = (n, n + 1);
        let point = |id: usize| match id {
            _ if id == start_id => start,
            _ if id == goal_id => goal,
            _ => grid.centre(id),
        };
        let goal_cells: Vec<usize> = grid.around(goal).collect();
        // Per cell, lazily: its clearance (a lower bound) and how far that exceeds what is
        // asked there; NaN until first needed.
        let mut clear = vec![f64::NAN; n];
        let mut spare = vec![f64::NAN; n];
        let cap = asked.full.max(1.0) + grid.h;
        // What a cell must have for every edge from it to pass on its side.
        let margin = (1.0 + asked.ramp) * 0.5 * grid.h * 2f64.sqrt();
        let mut look = |id: usize| {
            if clear[id].is_nan() {
                let p = grid.centre(id);
                let wanted = asked.at(p);
                let c = self.clearance_at(p, cap, wanted + margin);
                clear[id] = c;
                spare[id] = c - wanted;
            }
            (clear[id], spare[id])
        };
        // Whether a cell is within the ramp's reach of a tight end.
        let tight = |id: usize| asked.near_tight_end(grid.centre(id));
        let mut g = vec![f64::INFINITY; n + 2];
        let mut parent = vec![usize::MAX; n + 2];
        let mut closed = vec![false; n + 2];
        let mut heap = BinaryHeap::new();
        let h = |p: Vector2<f64>| (p - goal).norm();
        g[start_id] = 0.0;
        heap.push(Open {
            priority: h(start),
            cost: 0.0,
            key: start_id,
        });
        let weight = self.config.clearance_weight;
        let mut pops = 0usize;
        let mut best_distance = f64::INFINITY;
        let mut edges: Vec<(usize, f64)> = Vec::with_capacity(10);
        while let Some(Open { key: id, .. }) = heap.pop() {
            if closed[id] {
                continue;
            }
            closed[id] = true;
            pops += 1;
            if pops.is_multiple_of(4096) && deadline.passed() {
                return Err(Error::NoPlan(NoPlan::PathDeadline {
                    iterations: pops,
                    nodes: n,
                }));
            }
            if id == goal_id {
                break;
            }
            let here = point(id);
            best_distance = best_distance.min(h(here));
            edges.clear();
            if id == start_id {
                // Exact edges to the cells around the start, and to a goal beside it.
                for c in grid.around(start) {
                    if let Some(e) = self.edge_cost(start, grid.centre(c), asked) {
                        edges.push((c, e));
                    }
                }
                if (start - goal).norm() <= 3.0 * grid.h {
                    if let Some(e) = self.edge_cost(start, goal, asked) {
                        edges.push((goal_id, e));
                    }
                }
            } else {
                let (ca, sa) = look(id);
                let ta = tight(id);
                let (i, j) = ((id % grid.cols) as i64, (id / grid.cols) as i64);
                for (di, dj) in [
                    (1, 0),
                    (-1, 0),
                    (0, 1),
                    (0, -1),
                    (1, 1),
                    (-1, 1),
                    (1, -1),
                    (-1, -1),
                ] {
                    let (ni, nj) = (i + di, j + dj);
                    if ni < 0 || nj < 0 || ni >= grid.cols as i64 || nj >= grid.rows as i64 {
                        continue;
                    }
                    let m = nj as usize * grid.cols + ni as usize;
                    if closed[m] {
                        continue;
                    }
                    let (cb, sb) = look(m);
                    let d = grid.h * if di != 0 && dj != 0 { 2f64.sqrt() } else { 1.0 };
                    // A centre without what is asked there: no edge.
                    if sa.min(sb) < 0.0 {
                        continue;
                    }
                    // Near a tight end, where millimetres matter, the sampled edge check
                    // decides.
                    if ta || tight(m) {
                        if let Some(e) = self.edge_cost(here, grid.centre(m), asked) {
                            edges.push((m, e));
                        }
                        continue;
                    }
                    // Elsewhere as the sampled edge check, with the two centres as its
                    // samples: the clearance can dip d/2 between them, the asked clearance
                    // rise ramp·d/2.
                    if sa.min(sb) < (1.0 + asked.ramp) * 0.5 * d {
                        continue;
                    }
                    let lowest = (ca.min(cb) - 0.5 * d).max(1e-3);
                    edges.push((m, d * (1.0 + weight / lowest.min(1.0))));
                }
                if goal_cells.contains(&id) {
                    if let Some(e) = self.edge_cost(here, goal, asked) {
                        edges.push((goal_id, e));
                    }
                }
            }
            for &(m, e) in &edges {
                let total = g[id] + e;
                if total < g[m] {
                    g[m] = total;
                    parent[m] = id;
                    heap.push(Open {
                        priority: total + h(point(m)),
                        cost: total,
                        key: m,
                    });
                }
            }
        }
        if !closed[goal_id] {
            return Err(Error::NoPlan(NoPlan::NoGuidePath {
                cells: n,
                resolution: grid.h,
                best_distance,
            }));
        }
        let mut cell_path = vec![goal];
        let mut k = parent[goal_id];
        while k != start_id {
            cell_path.push(grid.centre(k));
            k = parent[k];
        }
        cell_path.push(start);
        cell_path.reverse();
        Ok(GuidePath {
            path: self.pulled_tight(&cell_path, asked),
            tree: Vec::new(),
            iterations: pops,
        })
    }

    /// The cell path with every corner dropped that a straight, clear edge can skip, looking
    /// ahead from the last kept point: O(points × length), where the farthest-visible
    /// shortcut after it would be O(points² × length) on hundreds of cells.
    fn pulled_tight(&self, path: &[Vector2<f64>], asked: &AskedClearance) -> Vec<Vector2<f64>> {
        let mut out = vec![path[0]];
        let mut anchor = path[0];
        for k in 1..path.len() - 1 {
            if self.edge_clearance(anchor, path[k + 1], asked).is_none() {
                out.push(path[k]);
                anchor = path[k];
            }
        }
        out.push(path[path.len() - 1]);
        out
    }
}

//! A bucket grid over the obstacles' bounding boxes, so that a query visits the obstacles
//! near it, not all of them.
//!
//! The cells are square, sized for a few obstacles each (between [`MIN_CELL`] and
//! [`MAX_CELL`] for the obstacle density, wider only to stay within [`MAX_CELLS`] whatever
//! the map's size), so memory is bounded by the map and the obstacle count. An
//! obstacle is listed in every cell its bounding box overlaps; a query may meet it more
//! than once, which is harmless for the minima and the overlap tests that use it.

/// Smallest cell side (m), for dense clutter.
pub const MIN_CELL: f64 = 0.05;
/// Largest cell side (m) the density asks for: about a footprint's size.
pub const MAX_CELL: f64 = 0.25;
/// Most cells of one grid.
pub const MAX_CELLS: usize = 1 << 16;

#[derive(Debug, Clone)]
pub(crate) struct ObstacleGrid {
    origin: [f64; 2],
    cell: f64,
    cols: usize,
    rows: usize,
    cells: Vec<Vec<u32>>,
}

impl ObstacleGrid {
    /// An empty grid over `bounds` `[x0, y0, x1, y1]` (finite, ordered) for about
    /// `obstacles` obstacles: about four per cell if they were spread evenly.
    pub(crate) fn new(bounds: [f64; 4], obstacles: usize) -> Self {
        let (w, h) = (bounds[2] - bounds[0], bounds[3] - bounds[1]);
        let for_density = (4.0 * w * h / obstacles.max(1) as f64).sqrt();
        let cell = for_density
            .clamp(MIN_CELL, MAX_CELL)
            .max((w * h / MAX_CELLS as f64).sqrt());
        // Rounding can add a row or column: keep within the cap by widening the cell.
        let mut cell = cell;
        let (mut cols, mut rows);
        loop {
            cols = ((w / cell).ceil() as usize).max(1);
            rows = ((h / cell).ceil() as usize).max(1);
            if cols.saturating_mul(rows) <= MAX_CELLS {
                break;
            }
            cell *= 1.01;
        }
        ObstacleGrid {
            origin: [bounds[0], bounds[1]],
            cell,
            cols,
            rows,
            cells: vec![Vec::new(); cols * rows],
        }
    }

    /// The cell range `[cx0, cy0, cx1, cy1]` (inclusive, clamped) a box overlaps.
    fn range(&self, aabb: [f64; 4]) -> [usize; 4] {
        let c = |v: f64, o: f64, n: usize| super::cell_index(v, o, self.cell, n);
        [
            c(aabb[0], self.origin[0], self.cols),
            c(aabb[1], self.origin[1], self.rows),
            c(aabb[2], self.origin[0], self.cols),
            c(aabb[3], self.origin[1], self.rows),
        ]
    }

    /// Lists obstacle `id` in the cells its bounding box overlaps.
    pub(crate) fn insert(&mut self, id: u32, aabb: [f64; 4]) {
        let [x0, y0, x1, y1] = self.range(aabb);
        for y in y0..=y1 {
            for x in x0..=x1 {
                self.cells[y * self.cols + x].push(id);
            }
        }
    }

    /// Calls `visit` with every obstacle listed in the cells `aabb` overlaps (an obstacle
    /// may come more than once); stops when `visit` returns `false`.
    pub(crate) fn visit_box(&self, aabb: [f64; 4], mut visit: impl FnMut(u32) -> bool) {
        let [x0, y0, x1, y1] = self.range(aabb);
        for y in y0..=y1 {
            for x in x0..=x1 {
                for &id in &self.cells[y * self.cols + x] {
                    if !visit(id) {
                        return;
                    }
                }
            }
        }
    }

    /// The smallest `distance(id, best)` over the obstacles within `cap` of `p`, or `cap` if
    /// none is nearer: rings of cells outwards from `p`'s, until no unvisited obstacle can be
    /// nearer than what was found (everything outside ring r is at least r cells away).
    /// `distance` is told the best so far, and may answer anything not below it for an
    /// obstacle it can tell is no nearer (a bounding-box cull).
    pub(crate) fn nearest_within(
        &self,
        p: [f64; 2],
        cap: f64,
        mut distance: impl FnMut(u32, f64) -> f64,
    ) -> f64 {
        let [cx, cy, _, _] = self.range([p[0], p[1], p[0], p[1]]);
        let mut best = cap;
        let max_ring = self.cols.max(self.rows);
        // How far `p` is inside its cell from the cell's nearest side: everything outside
        // ring r − 1 is at least that plus r − 1 cells away.
        let inside = {
            let x0 = self.origin[0] + cx as f64 * self.cell;
            let y0 = self.origin[1] + cy as f64 * self.cell;
            (p[0] - x0)
                .min(x0 + self.cell - p[0])
                .min(p[1] - y0)
                .min(y0 + self.cell - p[1])
                .max(0.0)
        };
        for ring in 0..=max_ring {
            if ring > 0 && (ring - 1) as f64 * self.cell + inside >= best {
                break;
            }
            let r = ring as isize;
            let (cx, cy) = (cx as isize, cy as isize);
            let mut visit = |x: isize, y: isize| {
                if x < 0 || y < 0 || x as usize >= self.cols || y as usize >= self.rows {
                    return;
                }
                // An obstacle listed here that is nearer than `best` also overlaps a cell
                // nearer than `best`, where it is met: a cell no nearer is skipped.
                let x0 = self.origin[0] + x as f64 * self.cell;
                let y0 = self.origin[1] + y as f64 * self.cell;
                let gap = (x0 - p[0])
                    .max(p[0] - x0 - self.cell)
                    .max(y0 - p[1])
                    .max(p[1] - y0 - self.cell);
                if gap < best {
                    for &id in &self.cells[y as usize * self.cols + x as usize] {
                        best = best.min(distance(id, best));
                    }
                }
            };
            if r == 0 {
                visit(cx, cy);
                continue;
            }
            for x in cx - r..=cx + r {
                visit(x, cy - r);
                visit(x, cy + r);
            }
            for y in cy - r + 1..=cy + r - 1 {
                visit(cx - r, y);
                visit(cx + r, y);
            }
        }
        best
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_grid_is_bounded_whatever_the_map() {
        for bounds in [
            [0.0, 0.0, 3.0, 2.5],
            [-1e6, -1e6, 1e6, 1e6],
            [0.0, 0.0, 1e9, 1e-3],
        ] {
            let g = ObstacleGrid::new(bounds, 100);
            assert!(g.cols * g.rows <= MAX_CELLS && g.cell >= MIN_CELL);
            assert!(g.cols as f64 * g.cell >= bounds[2] - bounds[0] - 1e-9);
            assert!(g.rows as f64 * g.cell >= bounds[3] - bounds[1] - 1e-9);
        }
    }

    #[test]
    fn nearest_within_finds_the_nearest_or_the_cap() {
        let mut g = ObstacleGrid::new([0.0, 0.0, 10.0, 10.0], 2);
        // Point obstacles at (1, 1) and (7, 7).
        let pts = [[1.0, 1.0], [7.0, 7.0]];
        for (i, q) in pts.iter().enumerate() {
            g.insert(i as u32, [q[0], q[1], q[0], q[1]]);
        }
        let d = |p: [f64; 2]| {
            move |id: u32| {
                let q = pts[id as usize];
                (p[0] - q[0]).hypot(p[1] - q[1])
            }
        };
        let p = [6.0, 6.5];
        assert!((g.nearest_within(p, 100.0, |id, _| d(p)(id)) - 1.0f64.hypot(0.5)).abs() < 1e-12);
        assert_eq!(g.nearest_within(p, 0.5, |id, _| d(p)(id)), 0.5);
        let mut seen = vec![];
        g.visit_box([0.5, 0.5, 1.5, 1.5], |id| {
            seen.push(id);
            true
        });
        assert_eq!(seen, vec![0]);
    }
}

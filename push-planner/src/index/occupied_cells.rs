//! The world as the authors' occupancy grid: cells of side h over the map, a cell occupied
//! when an obstacle comes within h/2 of its centre (a 5 cm wall on 5 cm cells marks its
//! own row, as a map image would), and exact distances from any point to the nearest
//! occupied cell's centre: what the authors' Alg. 1 keeps its point away from.
//!
//! Queries are exact. A distance transform over the centres (in cells, Felzenszwalb and
//! Huttenlocher's, O(cells)) answers a point far from every occupied centre in O(1):
//! with c the centre nearest p and D(c) its distance to the nearest occupied centre,
//! `D(p) ≥ D(c) − |p − c|` and `D(p) ≤ D(c) + |p − c|`; nearer points scan the centres
//! within that upper bound.

use super::clearance_field::{distance_transform, UNMARKED};
use crate::{CollisionWorld, Error};
use push_mechanics::Vector2;

/// Most cells of one grid (a bit and an f32 each: 20 MiB).
pub const MAX_OCCUPIED_CELLS: usize = 1 << 22;

#[derive(Debug, Clone)]
pub(crate) struct OccupiedCells {
    origin: [f64; 2],
    h: f64,
    cols: usize,
    rows: usize,
    occupied: Vec<bool>,
    /// Distance from each cell centre to the nearest occupied centre (m, rounded down).
    dist: Vec<f32>,
}

impl OccupiedCells {
    /// `world`'s obstacles on cells of side `h` (m) from the map's lower-left corner.
    pub(crate) fn new(world: &CollisionWorld, h: f64) -> Result<Self, Error> {
        let b = world.bounds();
        let (cols, rows) = (
            ((b[2] - b[0]) / h).ceil().max(1.0),
            ((b[3] - b[1]) / h).ceil().max(1.0),
        );
        if !(cols * rows).is_finite() || cols * rows > MAX_OCCUPIED_CELLS as f64 {
            return Err(Error::TooLarge {
                what: "occupancy cells of the authors' collision rule",
                size: cols * rows,
                limit: MAX_OCCUPIED_CELLS,
            });
        }
        let (cols, rows) = (cols as usize, rows as usize);
        let mut occupied = vec![false; cols * rows];
        for (i, cell) in occupied.iter_mut().enumerate() {
            let c = centre(b, h, i % cols, i / cols);
            // Strictly within h/2: an obstacle whose edge lies on a cell's side marks the
            // cell it covers, not its free neighbour.
            *cell = world.obstacle_distance_within(c, h) < 0.5 * h - 1e-12;
        }
        let f = occupied
            .iter()
            .map(|&o| if o { 0.0 } else { UNMARKED })
            .collect();
        let dist = distance_transform(f, cols, rows, h);
        Ok(OccupiedCells {
            origin: [b[0], b[1]],
            h,
            cols,
            rows,
            occupied,
            dist,
        })
    }

    /// The cell side (m).
    pub(crate) fn resolution(&self) -> f64 {
        self.h
    }

    /// `true` if cell `(x, y)` (from the map's lower-left corner) is occupied.
    #[cfg(test)]
    pub(crate) fn is_occupied(&self, x: usize, y: usize) -> bool {
        x < self.cols && y < self.rows && self.occupied[y * self.cols + x]
    }

    /// The distance (m) from `p` (world frame) to the nearest occupied cell's centre, or
    /// `cap` if none is nearer; 0 outside the map (or for a non-finite point).
    pub(crate) fn distance_within(&self, p: Vector2<f64>, cap: f64) -> f64 {
        let (w, hgt) = (self.cols as f64 * self.h, self.rows as f64 * self.h);
        let (u, v) = (p.x - self.origin[0], p.y - self.origin[1]);
        if !(u >= 0.0 && v >= 0.0 && u <= w && v <= hgt) {
            return 0.0;
        }
        let cell = |q: f64, n: usize| super::cell_index(q, 0.0, self.h, n);
        let (cx, cy) = (cell(u, self.cols), cell(v, self.rows));
        let off = (p - centre_of(self, cx, cy)).norm();
        let d = f64::from(self.dist[cy * self.cols + cx]);
        if d - off >= cap {
            return cap;
        }
        // Every nearest centre lies within D(c) + |p − c| (+ the f32 rounding) of p.
        let reach = (d + off + 1e-6).min(cap);
        let span = |q: f64, n: usize| (cell(q - reach, n), cell(q + reach, n));
        let ((x0, x1), (y0, y1)) = (span(u, self.cols), span(v, self.rows));
        let mut best2 = cap * cap;
        for y in y0..=y1 {
            for x in x0..=x1 {
                if self.occupied[y * self.cols + x] {
                    best2 = best2.min((p - centre_of(self, x, y)).norm_squared());
                }
            }
        }
        best2.sqrt()
    }
}

fn centre(b: [f64; 4], h: f64, x: usize, y: usize) -> Vector2<f64> {
    Vector2::new(b[0] + (x as f64 + 0.5) * h, b[1] + (y as f64 + 0.5) * h)
}

fn centre_of(cells: &OccupiedCells, x: usize, y: usize) -> Vector2<f64> {
    Vector2::new(
        cells.origin[0] + (x as f64 + 0.5) * cells.h,
        cells.origin[1] + (y as f64 + 0.5) * cells.h,
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::OccupancyGrid;

    #[test]
    fn the_arena_rasterises_as_the_authors_map() {
        let cells = OccupiedCells::new(&CollisionWorld::authors_arena(), 0.05).unwrap();
        let map = OccupancyGrid::authors_map();
        let (w, h) = map.size();
        assert_eq!((cells.cols, cells.rows), (w, h));
        for y in 0..h {
            for x in 0..w {
                assert_eq!(
                    cells.is_occupied(x, y),
                    map.is_occupied(x, y),
                    "cell {x}, {y}"
                );
            }
        }
    }

    #[test]
    fn distances_are_exact_against_every_centre() {
        let cells = OccupiedCells::new(&CollisionWorld::authors_arena(), 0.05).unwrap();
        let centres: Vec<Vector2<f64>> = (0..cells.rows)
            .flat_map(|y| (0..cells.cols).map(move |x| (x, y)))
            .filter(|&(x, y)| cells.is_occupied(x, y))
            .map(|(x, y)| centre_of(&cells, x, y))
            .collect();
        for i in 0..150 {
            for j in 0..125 {
                let p = Vector2::new(
                    -0.75 + i as f64 * 0.02 + 0.003,
                    -1.0 + j as f64 * 0.02 + 0.007,
                );
                let truth = centres.iter().map(|c| (p - c).norm()).fold(0.4, f64::min);
                let got = cells.distance_within(p, 0.4);
                assert!((got - truth).abs() < 1e-12, "{p:?}: {got} against {truth}");
            }
        }
        assert_eq!(cells.distance_within(Vector2::new(-2.0, 0.0), 0.4), 0.0);
        assert_eq!(cells.distance_within(Vector2::new(f64::NAN, 0.0), 0.4), 0.0);
    }
}

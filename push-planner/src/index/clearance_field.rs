//! A clearance field: an exact Euclidean distance transform of the obstacles rasterised at
//! resolution h, read as a lower bound on the true clearance in O(1) per query.
//!
//! A cell is marked when its centre lies within h·√2/2 of an obstacle, so every cell an
//! obstacle touches is marked. Then for any point p, with c the cell centre nearest p and
//! D(c) the distance from c to the nearest marked centre,
//! `clearance(p) ≥ D(c) − |p − c| − h·√2/2` (the nearest obstacle point's cell is marked,
//! and clearance is 1-Lipschitz). The transform is Felzenszwalb and Huttenlocher's
//! separable one, O(cells).

use push_mechanics::{ConvexPolygon, Vector2};

/// Most cells of one field (f32 each: 16 MiB).
pub const MAX_FIELD_CELLS: usize = 1 << 22;
/// Finest resolution (m).
pub const FINEST: f64 = 0.025;

#[derive(Debug, Clone)]
pub(crate) struct ClearanceField {
    origin: [f64; 2],
    h: f64,
    cols: usize,
    rows: usize,
    /// Distance from each cell centre to the nearest marked centre (m).
    dist: Vec<f32>,
}

/// Unmarked cells' value in [`distance_transform`]'s input: farther than any map.
pub(super) const UNMARKED: f64 = 1e18;

/// The exact Euclidean distance transform of `f` (`cols × rows` cells of side `h`, row-major
/// from the bottom; 0 on marked cells, [`UNMARKED`] elsewhere): each cell centre's distance
/// (m) to the nearest marked centre, rounded down to f32 (still a lower bound). Columns,
/// then rows, in cell units squared.
pub(super) fn distance_transform(mut f: Vec<f64>, cols: usize, rows: usize, h: f64) -> Vec<f32> {
    let n = cols.max(rows);
    let (mut line, mut out, mut v, mut z) = (
        vec![0.0; n],
        vec![0.0; n],
        vec![0usize; n],
        vec![0.0; n + 1],
    );
    for x in 0..cols {
        for y in 0..rows {
            line[y] = f[y * cols + x];
        }
        transform_1d(&line[..rows], &mut out[..rows], &mut v, &mut z);
        for y in 0..rows {
            f[y * cols + x] = out[y];
        }
    }
    let mut dist = vec![0f32; cols * rows];
    for y in 0..rows {
        transform_1d(
            &f[y * cols..(y + 1) * cols],
            &mut out[..cols],
            &mut v,
            &mut z,
        );
        for x in 0..cols {
            let d = out[x].min(UNMARKED).sqrt() * h;
            let d32 = d as f32;
            dist[y * cols + x] = if f64::from(d32) > d {
                f32::from_bits(d32.to_bits() - 1).max(0.0)
            } else {
                d32
            };
        }
    }
    dist
}

/// One dimension of the squared distance transform: `d[q] = min_p (q − p)² + f[p]`.
fn transform_1d(f: &[f64], d: &mut [f64], v: &mut [usize], z: &mut [f64]) {
    let n = f.len();
    let mut k = 0;
    v[0] = 0;
    z[0] = f64::NEG_INFINITY;
    z[1] = f64::INFINITY;
    for q in 1..n {
        let fq = f[q] + (q * q) as f64;
        // z[0] = −∞ ends the loop at k = 0 (the values are finite: unmarked cells are big).
        let s = loop {
            let p = v[k];
            let s = (fq - (f[p] + (p * p) as f64)) / (2.0 * (q as f64 - p as f64));
            if s <= z[k] {
                k -= 1;
            } else {
                break s;
            }
        };
        k += 1;
        v[k] = q;
        z[k] = s;
        z[k + 1] = f64::INFINITY;
    }
    k = 0;
    for (q, dq) in d.iter_mut().enumerate().take(n) {
        while z[k + 1] < q as f64 {
            k += 1;
        }
        let p = v[k];
        *dq = (q as f64 - p as f64).powi(2) + f[p];
    }
}

impl ClearanceField {
    /// The field of `obstacles` over `bounds`, as fine as [`FINEST`] within
    /// [`MAX_FIELD_CELLS`].
    pub(crate) fn new<'a>(
        bounds: [f64; 4],
        obstacles: impl Iterator<Item = (&'a ConvexPolygon, [f64; 4])>,
    ) -> Self {
        let (w, hgt) = (bounds[2] - bounds[0], bounds[3] - bounds[1]);
        let mut h = FINEST.max((w * hgt / MAX_FIELD_CELLS as f64).sqrt());
        let (mut cols, mut rows);
        loop {
            cols = ((w / h).ceil() as usize).max(1);
            rows = ((hgt / h).ceil() as usize).max(1);
            if cols.saturating_mul(rows) <= MAX_FIELD_CELLS {
                break;
            }
            h *= 1.01;
        }
        let mut f = vec![UNMARKED; cols * rows];
        let reach = h * std::f64::consts::FRAC_1_SQRT_2;
        let centre = |x: usize, y: usize| {
            Vector2::new(
                bounds[0] + (x as f64 + 0.5) * h,
                bounds[1] + (y as f64 + 0.5) * h,
            )
        };
        let index = |v: f64, o: f64, n: usize| super::cell_index(v, o, h, n);
        for (polygon, aabb) in obstacles {
            let (x0, x1) = (
                index(aabb[0] - reach, bounds[0], cols),
                index(aabb[2] + reach, bounds[0], cols),
            );
            let (y0, y1) = (
                index(aabb[1] - reach, bounds[1], rows),
                index(aabb[3] + reach, bounds[1], rows),
            );
            for y in y0..=y1 {
                for x in x0..=x1 {
                    if polygon.distance(centre(x, y)) <= reach {
                        f[y * cols + x] = 0.0;
                    }
                }
            }
        }
        let dist = distance_transform(f, cols, rows, h);
        ClearanceField {
            origin: [bounds[0], bounds[1]],
            h,
            cols,
            rows,
            dist,
        }
    }

    /// A lower bound on the distance from `p` to the nearest obstacle (not the map edge);
    /// never positive inside one.
    pub(crate) fn lower_bound(&self, p: Vector2<f64>) -> f64 {
        let (d, off) = self.at(p);
        d - off - self.h * std::f64::consts::FRAC_1_SQRT_2
    }

    /// The distance stored at the cell centre nearest `p`, and `p`'s distance from it.
    fn at(&self, p: Vector2<f64>) -> (f64, f64) {
        let cell = |v: f64, o: f64, n: usize| super::cell_index(v, o, self.h, n);
        let (x, y) = (
            cell(p.x, self.origin[0], self.cols),
            cell(p.y, self.origin[1], self.rows),
        );
        let c = Vector2::new(
            self.origin[0] + (x as f64 + 0.5) * self.h,
            self.origin[1] + (y as f64 + 0.5) * self.h,
        );
        (f64::from(self.dist[y * self.cols + x]), (p - c).norm())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_bound_holds_and_is_within_two_cells_of_the_truth() {
        let obstacles = [
            ConvexPolygon::rectangle(1.0, 1.0, 1.5, 2.0).unwrap(),
            ConvexPolygon::new(&[[3.0, 0.5], [3.8, 0.7], [3.2, 1.6]]).unwrap(),
        ];
        let aabb = |p: &ConvexPolygon| {
            p.vertices()
                .iter()
                .fold([f64::MAX, f64::MAX, f64::MIN, f64::MIN], |a, v| {
                    [a[0].min(v.x), a[1].min(v.y), a[2].max(v.x), a[3].max(v.y)]
                })
        };
        let field =
            ClearanceField::new([0.0, 0.0, 5.0, 3.0], obstacles.iter().map(|o| (o, aabb(o))));
        let mut worst_gap: f64 = 0.0;
        for i in 0..200 {
            for j in 0..120 {
                let p = Vector2::new(i as f64 * 0.025 + 0.01, j as f64 * 0.025 + 0.013);
                let truth = obstacles
                    .iter()
                    .map(|o| o.distance(p))
                    .fold(f64::INFINITY, f64::min);
                let bound = field.lower_bound(p);
                assert!(bound <= truth.max(0.0) + 1e-9, "{p:?}: {bound} > {truth}");
                if truth > 0.0 {
                    worst_gap = worst_gap.max(truth - bound);
                }
            }
        }
        assert!(
            worst_gap <= 2.0 * FINEST * std::f64::consts::SQRT_2 + 1e-9,
            "{worst_gap}"
        );
    }

    #[test]
    fn the_one_dimensional_transform_is_exact() {
        let f = [1e18, 0.0, 1e18, 1e18, 4.0, 1e18, 0.0];
        let brute: Vec<f64> = (0..f.len())
            .map(|q| {
                (0..f.len())
                    .map(|p| (q as f64 - p as f64).powi(2) + f[p])
                    .fold(f64::INFINITY, f64::min)
            })
            .collect();
        let (mut d, mut v, mut z) = (vec![0.0; 7], vec![0; 7], vec![0.0; 8]);
        transform_1d(&f, &mut d, &mut v, &mut z);
        assert_eq!(d, brute);
    }
}

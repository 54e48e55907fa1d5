//! Convex polygons in a fixed frame (obstacles), with distance queries.

use crate::error::Error;
use crate::shape::convex_ccw;
use nalgebra::Vector2;

/// A validated strictly convex polygon, vertices counter-clockwise, in the frame they were
/// given in (the world frame for obstacles). Unlike [`ObjectShape`](crate::ObjectShape) it is
/// not recentred.
///
/// ```
/// use push_mechanics::{ConvexPolygon, Vector2};
/// let wall = ConvexPolygon::new(&[[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]]).unwrap();
/// let (point, distance) = wall.closest_point(Vector2::new(2.0, 0.5));
/// assert_eq!((point.x, point.y, distance), (1.0, 0.5, 1.0));
/// assert!(wall.closest_point(Vector2::new(0.5, 0.5)).1 < 0.0); // inside: negative
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct ConvexPolygon {
    vertices: Vec<Vector2<f64>>,
}

impl ConvexPolygon {
    /// From vertices in order (either orientation).
    pub fn new(vertices: &[[f64; 2]]) -> Result<Self, Error> {
        Ok(ConvexPolygon {
            vertices: convex_ccw(vertices)?,
        })
    }

    /// An axis-aligned rectangle from its corners `(x0, y0)`–`(x1, y1)`.
    pub fn rectangle(x0: f64, y0: f64, x1: f64, y1: f64) -> Result<Self, Error> {
        Self::new(&[[x0, y0], [x1, y0], [x1, y1], [x0, y1]])
    }

    /// Vertices, counter-clockwise.
    pub fn vertices(&self) -> &[Vector2<f64>] {
        &self.vertices
    }

    /// The nearest boundary point to `p` and the signed distance to it (negative inside).
    pub fn closest_point(&self, p: Vector2<f64>) -> (Vector2<f64>, f64) {
        let n = self.vertices.len();
        let mut best = (self.vertices[0], f64::INFINITY);
        let mut inside = true;
        for i in 0..n {
            let a = self.vertices[i];
            let b = self.vertices[(i + 1) % n];
            let e = b - a;
            if e.perp(&(p - a)) < 0.0 {
                inside = false;
            }
            let t = ((p - a).dot(&e) / e.norm_squared()).clamp(0.0, 1.0);
            let q = a + e * t;
            let d = (p - q).norm();
            if d < best.1 {
                best = (q, d);
            }
        }
        if inside {
            (best.0, -best.1)
        } else {
            best
        }
    }

    /// Signed distance from `p` (negative inside).
    pub fn distance(&self, p: Vector2<f64>) -> f64 {
        self.closest_point(p).1
    }
}

/// The separating-axis gap between two convex polygons given counter-clockwise: the largest
/// separation of one from the other along either's edge normals. Positive: apart, and a
/// lower bound on their distance (exact unless the nearest features are two vertices);
/// negative: overlapping, by at least that much.
///
/// ```
/// use push_mechanics::{separation, ConvexPolygon};
/// let a = ConvexPolygon::rectangle(0.0, 0.0, 1.0, 1.0).unwrap();
/// let b = ConvexPolygon::rectangle(1.5, 0.0, 2.0, 1.0).unwrap();
/// assert!((separation(a.vertices(), b.vertices()) - 0.5).abs() < 1e-12);
/// ```
pub fn separation(a: &[Vector2<f64>], b: &[Vector2<f64>]) -> f64 {
    crate::collide::separation(a, b)
}

/// The distance between two convex polygons given counter-clockwise: exact when they are
/// apart (where [`separation`] only bounds it from below: two corners nearest, turned, can
/// be centimetres apart at a separating-axis gap of a millimetre); when they overlap, the
/// separating-axis depth, negative, as [`separation`].
///
/// ```
/// use push_mechanics::{polygon_distance, separation, ConvexPolygon};
/// let a = ConvexPolygon::rectangle(0.0, 0.0, 1.0, 1.0).unwrap();
/// // A diamond whose left corner points at a's top-right corner, 0.1 m off along the diagonal.
/// let d = 0.1 / 2f64.sqrt();
/// let b = ConvexPolygon::new(&[[1.0 + d, 1.0 + d], [1.5, 0.9], [2.0, 1.5], [1.1, 1.6]]).unwrap();
/// assert!((polygon_distance(a.vertices(), b.vertices()) - 0.1).abs() < 1e-12);
/// assert!(separation(a.vertices(), b.vertices()) < 0.1);
/// ```
pub fn polygon_distance(a: &[Vector2<f64>], b: &[Vector2<f64>]) -> f64 {
    let gap = separation(a, b);
    if gap <= 0.0 {
        return gap;
    }
    // Apart: one of the nearest points is a vertex of one polygon, the other on an edge of
    // the other.
    let mut best = f64::INFINITY;
    for (points, edges) in [(a, b), (b, a)] {
        let n = edges.len();
        for p in points {
            for i in 0..n {
                let (u, v) = (edges[i], edges[(i + 1) % n]);
                let e = v - u;
                let t = ((p - u).dot(&e) / e.norm_squared()).clamp(0.0, 1.0);
                best = best.min((p - (u + e * t)).norm_squared());
            }
        }
    }
    best.sqrt()
}

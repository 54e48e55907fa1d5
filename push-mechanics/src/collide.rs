//! Convex-polygon contact for the plant: separating axes and a two-point contact manifold
//! (reference face, clipped incident face), as in Box2D's polygon collider.

use crate::Pose2;
use nalgebra::Vector2;

/// Places `local` vertices at `pose` into `out` (cleared first; no allocation once sized).
pub(crate) fn place(local: &[Vector2<f64>], pose: Pose2, out: &mut Vec<Vector2<f64>>) {
    let (s, c) = pose.theta.sin_cos();
    out.clear();
    out.extend(
        local
            .iter()
            .map(|p| Vector2::new(pose.x + c * p.x - s * p.y, pose.y + s * p.x + c * p.y)),
    );
}

#[inline]
fn outward_normal(poly: &[Vector2<f64>], i: usize) -> Vector2<f64> {
    let d = poly[(i + 1) % poly.len()] - poly[i];
    Vector2::new(d.y, -d.x) / d.norm()
}

/// The largest separation of `b` from `a` along `a`'s edge normals, and that edge.
fn max_separation(a: &[Vector2<f64>], b: &[Vector2<f64>]) -> (f64, usize) {
    let mut best = (f64::NEG_INFINITY, 0);
    for i in 0..a.len() {
        let n = outward_normal(a, i);
        let v = a[i];
        let mut deepest = f64::INFINITY;
        for p in b {
            deepest = deepest.min(n.dot(&(p - v)));
        }
        if deepest > best.0 {
            best = (deepest, i);
        }
    }
    best
}

/// The larger of the two polygons' separations along their own normals.
pub(crate) fn separation(a: &[Vector2<f64>], b: &[Vector2<f64>]) -> f64 {
    let ab = max_separation(a, b).0;
    if ab > 0.0 {
        return ab;
    }
    ab.max(max_separation(b, a).0)
}

/// `true` if the convex polygons overlap by more than `tolerance` (m).
pub(crate) fn overlap(a: &[Vector2<f64>], b: &[Vector2<f64>], tolerance: f64) -> bool {
    max_separation(a, b).0 < -tolerance && max_separation(b, a).0 < -tolerance
}

/// Penetration depth of two convex polygons (0 when apart).
pub(crate) fn penetration(a: &[Vector2<f64>], b: &[Vector2<f64>]) -> f64 {
    (-(max_separation(a, b).0.max(max_separation(b, a).0))).max(0.0)
}

/// Up to two contact points between polygon `a` and polygon `b`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Manifold {
    /// Unit normal from `a` into `b`.
    pub normal: Vector2<f64>,
    /// Contact points (world) and their gaps along the normal (negative: penetration).
    pub points: [(Vector2<f64>, f64); 2],
    /// How many of `points` are used.
    pub count: usize,
}

/// The contact manifold of `a` and `b` if they are within `margin` of each other.
pub(crate) fn manifold(a: &[Vector2<f64>], b: &[Vector2<f64>], margin: f64) -> Option<Manifold> {
    let (sep_a, edge_a) = max_separation(a, b);
    if sep_a > margin {
        return None;
    }
    let (sep_b, edge_b) = max_separation(b, a);
    if sep_b > margin {
        return None;
    }
    // Prefer `a`'s face (the robot's bumper) unless `b`'s is clearly better.
    let (reference, incident, edge, flip) = if sep_b > sep_a + 1e-7 {
        (b, a, edge_b, true)
    } else {
        (a, b, edge_a, false)
    };
    let n = outward_normal(reference, edge);
    let v1 = reference[edge];
    let v2 = reference[(edge + 1) % reference.len()];
    // The incident edge: the one whose normal opposes n most.
    let mut inc = 0;
    let mut most = f64::INFINITY;
    for i in 0..incident.len() {
        let d = outward_normal(incident, i).dot(&n);
        if d < most {
            most = d;
            inc = i;
        }
    }
    let mut seg = [incident[inc], incident[(inc + 1) % incident.len()]];
    let t = (v2 - v1).normalize();
    // Clip the incident segment to the reference face's extent along t.
    let (lo, hi) = (t.dot(&v1), t.dot(&v2));
    for (bound, sign) in [(lo, 1.0), (hi, -1.0)] {
        let d0 = sign * (t.dot(&seg[0]) - bound);
        let d1 = sign * (t.dot(&seg[1]) - bound);
        if d0 < 0.0 && d1 < 0.0 {
            return None;
        }
        if d0 < 0.0 {
            seg[0] = seg[0] + (seg[1] - seg[0]) * (d0 / (d0 - d1));
        } else if d1 < 0.0 {
            seg[1] = seg[1] + (seg[0] - seg[1]) * (d1 / (d1 - d0));
        }
    }
    let mut out = Manifold {
        normal: if flip { -n } else { n },
        points: [(Vector2::zeros(), 0.0); 2],
        count: 0,
    };
    for p in seg {
        let gap = n.dot(&(p - v1));
        if gap <= margin {
            if out.count == 1 && (out.points[0].0 - p).norm() < 1e-9 {
                continue; // the clipped segment collapsed to a point
            }
            out.points[out.count] = (p, gap);
            out.count += 1;
        }
    }
    (out.count > 0).then_some(out)
}

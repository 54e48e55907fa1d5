//! Footprints: the convex parts (robot, object, both in contact) whose placements the
//! collision world checks, and how a part is placed at a pose.

use crate::world::parry_polygon;
use crate::Error;
use parry2d_f64::shape::ConvexPolygon as ParryPolygon;
use push_mechanics::{ConvexPolygon, ObjectShape, Pose2, PusherGeometry, SideContact, Vector2};

/// Most vertices a footprint part may have (placed on the stack in the hot path).
pub const MAX_PART_VERTICES: usize = 16;

/// A rigid body (or several) moving with one pose: convex parts in the body frame.
#[derive(Debug, Clone)]
pub struct Footprint {
    pub(crate) parts: Vec<Part>,
    radius: f64,
}

#[derive(Debug, Clone)]
pub(crate) struct Part {
    pub(crate) local: Vec<Vector2<f64>>,
    pub(crate) shape: ParryPolygon,
    /// The vertices' mean (body frame), and their largest distance from it (m): a circle
    /// that holds the part, for clearance-field culls.
    pub(crate) centre: Vector2<f64>,
    pub(crate) reach: f64,
}

impl Footprint {
    /// From convex parts given in the body frame.
    pub fn new(parts: &[ConvexPolygon]) -> Result<Self, Error> {
        if parts.is_empty() {
            return Err(Error::Config {
                field: "footprint",
                problem: "needs at least one part",
            });
        }
        let mut out = Vec::with_capacity(parts.len());
        for p in parts {
            if p.vertices().len() > MAX_PART_VERTICES {
                return Err(Error::Config {
                    field: "footprint",
                    problem: "parts may have at most 16 vertices",
                });
            }
            let local = p.vertices().to_vec();
            let centre = local.iter().sum::<Vector2<f64>>() / local.len() as f64;
            let reach = local
                .iter()
                .map(|v| (v - centre).norm())
                .fold(0.0, f64::max);
            out.push(Part {
                shape: parry_polygon(&local)?,
                local,
                centre,
                reach,
            });
        }
        let radius = out
            .iter()
            .flat_map(|p| p.local.iter().map(|v| v.norm()))
            .fold(0.0, f64::max);
        Ok(Footprint { parts: out, radius })
    }

    /// The object alone, in its frame (at its centroid).
    pub fn object(shape: &ObjectShape) -> Result<Self, Error> {
        let v: Vec<[f64; 2]> = shape.vertices().iter().map(|p| [p.x, p.y]).collect();
        Self::new(&[ConvexPolygon::new(&v)?])
    }

    /// The robot alone, in its frame (axle centre).
    pub fn robot(pusher: &PusherGeometry) -> Result<Self, Error> {
        Self::new(&[robot_part(pusher)?])
    }

    /// Robot and object in full-side contact on `contact`'s side, in the robot frame.
    pub fn in_contact(contact: &SideContact) -> Result<Self, Error> {
        let object = placed_object(contact, contact.lateral());
        Self::new(&[robot_part(contact.pusher())?, ConvexPolygon::new(&object)?])
    }

    /// Robot and object while `contact`'s side slides along the bumper from placement
    /// `from` to `to` (m, robot +y), in the robot frame: the robot, and the hull of the
    /// object at both placements (the slide is a straight line in the robot's frame, so
    /// the hull holds every object pose between).
    ///
    /// ```
    /// use push_planner::Footprint;
    /// use push_mechanics::*;
    /// let contact = SideContact::new(&ObjectShape::square(0.09).unwrap(), 2,
    ///     &PusherGeometry::turtlebot3_burger(), 0.2).unwrap();
    /// let sliding = Footprint::sliding_contact(&contact, 0.04, 0.0).unwrap();
    /// let object = sliding.parts().nth(1).unwrap();
    /// let ys = object.iter().map(|v| v.y);
    /// assert!((ys.clone().fold(f64::MIN, f64::max) - 0.085).abs() < 1e-12);
    /// assert!((ys.fold(f64::MAX, f64::min) + 0.045).abs() < 1e-12);
    /// ```
    pub fn sliding_contact(contact: &SideContact, from: f64, to: f64) -> Result<Self, Error> {
        let points: Vec<parry2d_f64::math::Vector> = [from, to]
            .into_iter()
            .flat_map(|lateral| placed_object(contact, lateral))
            .map(|[x, y]| parry2d_f64::math::Vector::new(x, y))
            .collect();
        // Parry's hull keeps points on its edges (two placements of a side share a line):
        // those are dropped, since a polygon here must be strictly convex.
        let hull = parry2d_f64::transformation::convex_hull(&points);
        let n = hull.len();
        let hull: Vec<[f64; 2]> = (0..n)
            .filter(|&i| {
                let (a, b, c) = (hull[(i + n - 1) % n], hull[i], hull[(i + 1) % n]);
                ((b - a).perp_dot(c - b)).abs() > 1e-12 * (1.0 + (c - a).length_squared())
            })
            .map(|i| [hull[i].x, hull[i].y])
            .collect();
        Self::new(&[robot_part(contact.pusher())?, ConvexPolygon::new(&hull)?])
    }

    /// The convex parts' vertices (footprint frame).
    pub fn parts(&self) -> impl Iterator<Item = &[Vector2<f64>]> + '_ {
        self.parts.iter().map(|p| p.local.as_slice())
    }

    /// Largest distance of any footprint point from the body origin (m).
    pub fn radius(&self) -> f64 {
        self.radius
    }
}

/// `part` placed at `pose` (world frame; its heading's sine and cosine given) into `placed`:
/// its vertices and their AABB.
pub(crate) fn place<'a>(
    part: &Part,
    pose: Pose2,
    (s, c): (f64, f64),
    placed: &'a mut [Vector2<f64>; MAX_PART_VERTICES],
) -> (&'a [Vector2<f64>], [f64; 4]) {
    let mut aabb = [f64::MAX, f64::MAX, f64::MIN, f64::MIN];
    for (dst, p) in placed.iter_mut().zip(&part.local) {
        *dst = Vector2::new(pose.x + c * p.x - s * p.y, pose.y + s * p.x + c * p.y);
        aabb = [
            aabb[0].min(dst.x),
            aabb[1].min(dst.y),
            aabb[2].max(dst.x),
            aabb[3].max(dst.y),
        ];
    }
    (&placed[..part.local.len()], aabb)
}

/// The object's vertices in the robot frame with `contact`'s side placed `lateral` (m)
/// along the bumper.
fn placed_object(contact: &SideContact, lateral: f64) -> Vec<[f64; 2]> {
    let o = contact.contact_offset();
    let y = o.y - contact.lateral() + lateral;
    let (s, c) = o.theta.sin_cos();
    contact
        .shape()
        .vertices()
        .iter()
        .map(|p| [o.x + c * p.x - s * p.y, y + s * p.x + c * p.y])
        .collect()
}

/// The robot's outline as a footprint part (robot frame).
fn robot_part(pusher: &PusherGeometry) -> Result<ConvexPolygon, Error> {
    let v: Vec<[f64; 2]> = pusher.footprint().iter().map(|p| [p.x, p.y]).collect();
    Ok(ConvexPolygon::new(&v)?)
}

//! Object shapes: validated convex polygons, their sides, area, and the limit-surface constant.

use crate::error::{finite, positive, Error};
use nalgebra::Vector2;

/// One side of an object, in the object frame (origin at the centroid).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Side {
    /// Index: side `i` runs from vertex `i` to vertex `i + 1`, counter-clockwise.
    pub index: usize,
    /// First vertex.
    pub start: Vector2<f64>,
    /// Second vertex.
    pub end: Vector2<f64>,
    /// Outward unit normal.
    pub normal: Vector2<f64>,
    /// Length (m).
    pub length: f64,
    /// Midpoint.
    pub midpoint: Vector2<f64>,
    /// Distance from the centroid to the side's line (m): the face offset.
    pub offset: f64,
}

impl Side {
    /// Unit vector along the side, from `start` to `end`.
    pub fn tangent(&self) -> Vector2<f64> {
        (self.end - self.start) / self.length
    }
}

/// A convex polygonal object with uniform density and uniform floor pressure.
///
/// Its frame is at the centroid (the centre of mass and of friction, the paper's Σ_o):
/// constructors place the vertices so. Vertices are kept counter-clockwise.
///
/// ```
/// use push_mechanics::ObjectShape;
/// let box9 = ObjectShape::square(0.09).unwrap();
/// assert_eq!(box9.sides().len(), 4);
/// assert!((box9.area() - 0.0081).abs() < 1e-15);
/// // c = m_max / f_max for uniform pressure: ≈ 0.3826 a for a square.
/// assert!((box9.limit_surface_c() / 0.09 - 0.3826).abs() < 1e-4);
/// assert_eq!(box9.side(0).unwrap().normal.x, 1.0);
/// ```
///
/// In a settings file (serde), one of `{"square": a}`, `{"rectangle": [length_x,
/// width_y]}`, `{"regular": {"sides": n, "circumradius": r}}` or `{"vertices": [[x, y],
/// …]}` (m, object frame), with an optional `"limit_surface_c"` (m); written back as its
/// vertices and c.
///
/// ```
/// use push_mechanics::ObjectShape;
/// let box9: ObjectShape = serde_json::from_str(r#"{"square": 0.09}"#).unwrap();
/// assert_eq!(box9, ObjectShape::square(0.09).unwrap());
/// let back: ObjectShape = serde_json::from_str(&serde_json::to_string(&box9).unwrap()).unwrap();
/// assert_eq!(back.vertices(), box9.vertices());
/// assert!(serde_json::from_str::<ObjectShape>(r#"{"square": 0.09, "regular": {"sides": 5, "circumradius": 0.1}}"#).is_err());
/// assert!(serde_json::from_str::<ObjectShape>(r#"{"square": -1}"#).is_err());
/// ```
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(try_from = "ShapeFile", into = "ShapeFile")]
pub struct ObjectShape {
    vertices: Vec<Vector2<f64>>,
    sides: Vec<Side>,
    area: f64,
    c: f64,
    radius: f64,
}

/// An object as a settings file writes it: exactly one of the outlines.
#[derive(Default, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
struct ShapeFile {
    #[serde(default, skip_serializing_if = "Option::is_none")]
    square: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    rectangle: Option<[f64; 2]>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    regular: Option<RegularFile>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    vertices: Option<Vec<[f64; 2]>>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    limit_surface_c: Option<f64>,
}

#[derive(serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
struct RegularFile {
    sides: usize,
    circumradius: f64,
}

impl TryFrom<ShapeFile> for ObjectShape {
    type Error = String;
    fn try_from(f: ShapeFile) -> Result<Self, String> {
        let given = [
            f.square.is_some(),
            f.rectangle.is_some(),
            f.regular.is_some(),
            f.vertices.is_some(),
        ];
        if given.iter().filter(|&&g| g).count() != 1 {
            return Err(
                "an object is exactly one of square, rectangle, regular or vertices".into(),
            );
        }
        let shape = if let Some(a) = f.square {
            ObjectShape::square(a)
        } else if let Some([x, y]) = f.rectangle {
            ObjectShape::rectangle(x, y)
        } else if let Some(r) = f.regular {
            ObjectShape::regular(r.sides, r.circumradius)
        } else {
            ObjectShape::from_vertices(f.vertices.as_deref().unwrap_or_default())
        };
        let shape = shape.map_err(|e| e.to_string())?;
        match f.limit_surface_c {
            Some(c) => shape.with_limit_surface_c(c).map_err(|e| e.to_string()),
            None => Ok(shape),
        }
    }
}

impl From<ObjectShape> for ShapeFile {
    fn from(s: ObjectShape) -> Self {
        ShapeFile {
            vertices: Some(s.vertices.iter().map(|v| [v.x, v.y]).collect()),
            limit_surface_c: Some(s.c),
            ..ShapeFile::default()
        }
    }
}

/// Most sides [`ObjectShape::regular`] builds.
pub const MAX_REGULAR_SIDES: usize = 4096;

impl ObjectShape {
    /// From vertices in order (either orientation), recentred on their centroid. Fails on
    /// fewer than 3 vertices, non-finite values, repeated or collinear vertices, and
    /// non-convex outlines.
    pub fn from_vertices(vertices: &[[f64; 2]]) -> Result<Self, Error> {
        let mut v = convex_ccw(vertices)?;
        let centroid = polygon_centroid(&v);
        for p in &mut v {
            *p -= centroid;
        }
        Self::from_ccw_centred(v)
    }

    /// Derives sides, area, limit-surface constant and circumradius; fails when a size is
    /// so large or small that one of them is not a positive finite number.
    fn from_ccw_centred(vertices: Vec<Vector2<f64>>) -> Result<Self, Error> {
        let n = vertices.len();
        let sides = (0..n)
            .map(|i| {
                let start = vertices[i];
                let end = vertices[(i + 1) % n];
                let d = end - start;
                let length = d.norm();
                let normal = Vector2::new(d.y, -d.x) / length;
                let midpoint = 0.5 * (start + end);
                Side {
                    index: i,
                    start,
                    end,
                    normal,
                    length,
                    midpoint,
                    offset: normal.dot(&start),
                }
            })
            .collect();
        let area = signed_area(&vertices);
        let c = mean_radius(&vertices);
        let radius = vertices.iter().map(|p| p.norm()).fold(0.0, f64::max);
        let shape = ObjectShape {
            vertices,
            sides,
            area,
            c,
            radius,
        };
        positive("object area", shape.area)?;
        positive("object limit-surface constant", shape.c)?;
        positive("object circumradius", shape.radius)?;
        for s in &shape.sides {
            positive("object side length", s.length)?;
            if !(s.normal.x.is_finite() && s.normal.y.is_finite() && s.offset.is_finite()) {
                return Err(Error::NotFinite {
                    what: "object side normal",
                    value: s.length,
                });
            }
        }
        Ok(shape)
    }

    /// A square of side `a`, axis-aligned; side 0 faces +x, then +y, −x, −y.
    pub fn square(a: f64) -> Result<Self, Error> {
        Self::rectangle(a, a)
    }

    /// A rectangle `length_x` × `width_y`, axis-aligned; side 0 faces +x, then +y, −x, −y.
    pub fn rectangle(length_x: f64, width_y: f64) -> Result<Self, Error> {
        let hx = 0.5 * positive("rectangle length", length_x)?;
        let hy = 0.5 * positive("rectangle width", width_y)?;
        Self::from_ccw_centred(vec![
            Vector2::new(hx, -hy),
            Vector2::new(hx, hy),
            Vector2::new(-hx, hy),
            Vector2::new(-hx, -hy),
        ])
    }

    /// A regular polygon with `n ≥ 3` sides and the given circumradius; side 0 faces +x.
    pub fn regular(n: usize, circumradius: f64) -> Result<Self, Error> {
        if n < 3 {
            return Err(Error::TooFewVertices(n));
        }
        if n > MAX_REGULAR_SIDES {
            return Err(Error::NotPositive {
                what: "regular polygon side count (at most MAX_REGULAR_SIDES)",
                value: n as f64,
            });
        }
        let r = positive("circumradius", circumradius)?;
        let step = 2.0 * std::f64::consts::PI / n as f64;
        let vertices = (0..n)
            .map(|i| {
                let a = -0.5 * step + step * i as f64;
                Vector2::new(r * a.cos(), r * a.sin())
            })
            .collect();
        Self::from_ccw_centred(vertices)
    }

    /// Replaces the computed limit-surface constant with a measured or assumed one (m),
    /// e.g. `a/√2` for a box whose floor support is at its corners.
    pub fn with_limit_surface_c(mut self, c: f64) -> Result<Self, Error> {
        self.c = positive("limit-surface constant c", c)?;
        Ok(self)
    }

    /// Vertices, counter-clockwise, in the object frame.
    pub fn vertices(&self) -> &[Vector2<f64>] {
        &self.vertices
    }

    /// The outline with the object at `pose` (world frame), e.g. as an obstacle for the
    /// robot alone; an error for a pose that is not finite.
    ///
    /// ```
    /// use push_mechanics::{ObjectShape, Pose2};
    /// let square = ObjectShape::square(0.09).unwrap();
    /// let outline = square.outline_at(Pose2::new(1.0, 0.0, 0.0).unwrap()).unwrap();
    /// assert!(outline.vertices().iter().all(|v| (v.x - 1.0).abs() <= 0.045 + 1e-12));
    /// ```
    pub fn outline_at(&self, pose: crate::Pose2) -> Result<crate::ConvexPolygon, Error> {
        let pose = pose.validated()?;
        let (s, c) = pose.theta.sin_cos();
        let placed: Vec<[f64; 2]> = self
            .vertices
            .iter()
            .map(|v| [pose.x + c * v.x - s * v.y, pose.y + s * v.x + c * v.y])
            .collect();
        crate::ConvexPolygon::new(&placed)
    }
    /// Sides in order.
    pub fn sides(&self) -> &[Side] {
        &self.sides
    }
    /// One side, or [`Error::NoSuchSide`].
    pub fn side(&self, index: usize) -> Result<&Side, Error> {
        self.sides.get(index).ok_or(Error::NoSuchSide {
            side: index,
            sides: self.sides.len(),
        })
    }
    /// Area (m²).
    pub fn area(&self) -> f64 {
        self.area
    }
    /// Centroid in the object frame: the origin, by construction.
    pub fn centroid(&self) -> Vector2<f64> {
        Vector2::zeros()
    }
    /// Distance from the centroid to the farthest vertex (m).
    pub fn circumradius(&self) -> f64 {
        self.radius
    }
    /// `c = m_max / f_max` of the ellipsoidal limit surface (m): for uniform pressure,
    /// the mean distance of the support area from the centroid, `(1/A) ∫ ‖r‖ dA`.
    pub fn limit_surface_c(&self) -> f64 {
        self.c
    }
}

/// Validates a strictly convex polygon and returns its vertices counter-clockwise.
pub(crate) fn convex_ccw(vertices: &[[f64; 2]]) -> Result<Vec<Vector2<f64>>, Error> {
    if vertices.len() < 3 {
        return Err(Error::TooFewVertices(vertices.len()));
    }
    let mut v: Vec<Vector2<f64>> = Vec::with_capacity(vertices.len());
    for p in vertices {
        v.push(Vector2::new(
            finite("vertex x", p[0])?,
            finite("vertex y", p[1])?,
        ));
    }
    let signed = signed_area(&v);
    let scale = v.iter().map(|p| p.norm()).fold(0.0, f64::max).max(1e-300);
    if signed.abs() <= 1e-12 * scale * scale {
        return Err(Error::Degenerate("zero area"));
    }
    if signed < 0.0 {
        v.reverse();
    }
    let n = v.len();
    let mut turning = 0.0;
    for i in 0..n {
        let (a, b, c) = (v[i], v[(i + 1) % n], v[(i + 2) % n]);
        if (b - a).norm() <= 1e-9 * scale {
            return Err(Error::Degenerate("repeated vertex"));
        }
        let (d0, d1) = (b - a, c - b);
        let cross = d0.perp(&d1);
        if cross <= 1e-12 * scale * scale {
            return Err(Error::NotConvex {
                vertex: (i + 1) % n,
            });
        }
        turning += cross.atan2(d0.dot(&d1));
    }
    // All turns left but winding more than once is a star, not a convex polygon.
    if (turning - 2.0 * std::f64::consts::PI).abs() > 1e-6 {
        return Err(Error::NotConvex { vertex: 0 });
    }
    Ok(v)
}

pub(crate) fn signed_area(v: &[Vector2<f64>]) -> f64 {
    let n = v.len();
    0.5 * (0..n).map(|i| v[i].perp(&v[(i + 1) % n])).sum::<f64>()
}

fn polygon_centroid(v: &[Vector2<f64>]) -> Vector2<f64> {
    let n = v.len();
    let a = signed_area(v);
    let mut c = Vector2::zeros();
    for i in 0..n {
        let (p, q) = (v[i], v[(i + 1) % n]);
        c += (p + q) * p.perp(&q);
    }
    c / (6.0 * a)
}

/// `(1/A) ∫ ‖r‖ dA` over a polygon containing the origin, exactly: the polygon is split
/// into triangles (0, p, q) and each is integrated in polar coordinates about its edge's
/// foot point, `∫ ρ³/3 dφ` with `ρ = d / cos ψ`, whose antiderivative is
/// `(d³/6)(sec ψ tan ψ + ln(sec ψ + tan ψ))`.
fn mean_radius(v: &[Vector2<f64>]) -> f64 {
    let n = v.len();
    let mut integral = 0.0;
    for i in 0..n {
        let (p, q) = (v[i], v[(i + 1) % n]);
        let e = q - p;
        let len = e.norm();
        let u = e / len;
        let d = p.perp(&q) / len; // signed distance of the edge's line from the origin
        if d.abs() < 1e-15 {
            continue;
        }
        let foot = p - u * p.dot(&u);
        let f = |t: f64| {
            let tau = t / d.abs();
            let s = (1.0 + tau * tau).sqrt();
            d.abs().powi(3) / 6.0 * (s * tau + (s + tau).ln())
        };
        let (tp, tq) = ((p - foot).dot(&u), (q - foot).dot(&u));
        integral += d.signum() * (f(tq) - f(tp));
    }
    integral / signed_area(v)
}

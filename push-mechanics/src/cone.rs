//! The stable-pushing motion cone: curvature bounds under which a flat line contact sticks.

use crate::error::{finite, non_negative, positive, Error};
use crate::{ObjectShape, PusherGeometry, Unicycle};

/// The set of robot motions (v, ω) that keep a flat bumper–object line contact sticking,
/// under Coulomb friction at the contact and an ellipsoidal limit surface for the floor.
///
/// With the object's centre at `(b, y0)` in the robot frame, its face at distance `h`
/// behind the centre, the contact segment spanning `y ∈ [y_min, y_max]` on the bumper, and
/// `K = c² + h·b`, a path of curvature κ = ω / v sticks when (Lynch & Mason's stable pushing,
/// for a velocity-controlled pusher):
///
/// * friction cone: `κ (b + μ y0) ≤ μ` turning left, `−κ (b − μ y0) ≤ μ` turning right;
/// * no pivoting about a contact end: `κ ≤ (y0 − y_min) / (K + y0 (y0 − y_min))` left,
///   `−κ ≤ (y_max − y0) / (K − y0 (y_max − y0))` right.
///
/// Centred (`y0 = 0`, segment `±w/2`) these are `|κ| ≤ μ / b` and `|κ| ≤ w / (2c² + 2hb)`;
/// with the paper's box (a = 0.09 m, b = 0.08 m, μ = 0.2) the friction bound wins and
/// R_min = b / μ = 0.40 m.
///
/// ```
/// use push_mechanics::{MotionCone, ObjectShape, PusherGeometry, Unicycle};
/// let cone = MotionCone::for_side(&ObjectShape::square(0.09).unwrap(), 2,
///     &PusherGeometry::turtlebot3_burger(), 0.2, 0.0).unwrap();
/// assert!((cone.min_radius() - 0.40).abs() < 1e-9);
/// assert!(cone.contains(Unicycle::new(0.05, 0.1)));
/// assert!(!cone.contains(Unicycle::new(0.05, 0.2)));
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MotionCone {
    kappa_left: f64,
    kappa_right: f64,
}

impl MotionCone {
    /// The cone from its physical parameters (see the type's docs). `mu` ≥ 0, `c` > 0,
    /// `face_offset` ≥ 0, `b` > 0, and the segment must contain `y0` strictly.
    pub fn new(
        mu: f64,
        c: f64,
        face_offset: f64,
        b: f64,
        y0: f64,
        segment: (f64, f64),
    ) -> Result<Self, Error> {
        let mu = non_negative("pusher-object friction", mu)?;
        let c = positive("limit-surface constant c", c)?;
        let h = non_negative("face offset", face_offset)?;
        let b = positive("contact distance b", b)?;
        let y0 = finite("lateral offset y0", y0)?;
        let (lo, hi) = (
            finite("contact segment", segment.0)?,
            finite("contact segment", segment.1)?,
        );
        if !(lo < y0 && y0 < hi) {
            return Err(Error::EmptyRange {
                what: "contact segment around the object's centre",
                low: lo - y0,
                high: hi - y0,
            });
        }
        let k = c * c + h * b;
        let bound = |num: f64, den: f64| if den > 0.0 { num / den } else { f64::INFINITY };
        let kappa_left = bound(mu, b + mu * y0).min(bound(y0 - lo, k + y0 * (y0 - lo)));
        let kappa_right = bound(mu, b - mu * y0).min(bound(hi - y0, k - y0 * (hi - y0)));
        Ok(MotionCone {
            kappa_left,
            kappa_right,
        })
    }

    /// The cone for `side` of `shape` on `pusher`'s bumper with friction `mu`, the object's
    /// centre displaced `y0` (m, robot +y) from the ideal centred contact. The contact
    /// segment is where the side and the bumper overlap.
    pub fn for_side(
        shape: &ObjectShape,
        side: usize,
        pusher: &PusherGeometry,
        mu: f64,
        y0: f64,
    ) -> Result<Self, Error> {
        let s = shape.side(side)?;
        let offset = crate::contact_offset(shape, side, pusher)?;
        let y_centre = offset.y + finite("lateral offset y0", y0)?;
        // The side is perpendicular to the robot's x axis: it spans ±length/2 about the
        // midpoint, which sits at y0 in the robot frame.
        let half_bumper = 0.5 * pusher.bumper_width();
        let mid = y0;
        let lo = (mid - 0.5 * s.length).max(-half_bumper);
        let hi = (mid + 0.5 * s.length).min(half_bumper);
        MotionCone::new(
            mu,
            shape.limit_surface_c(),
            s.offset,
            pusher.contact_distance(s),
            y_centre,
            (lo, hi),
        )
    }

    /// Largest left-turn curvature ω / v (1/m).
    pub fn kappa_left(&self) -> f64 {
        self.kappa_left
    }
    /// Largest right-turn curvature −ω / v (1/m).
    pub fn kappa_right(&self) -> f64 {
        self.kappa_right
    }
    /// Smallest left-turn radius R_L (m).
    pub fn radius_left(&self) -> f64 {
        1.0 / self.kappa_left
    }
    /// Smallest right-turn radius R_R (m).
    pub fn radius_right(&self) -> f64 {
        1.0 / self.kappa_right
    }
    /// R_min = max(R_L, R_R) (m): the turning radius a planner may use on both sides.
    pub fn min_radius(&self) -> f64 {
        self.radius_left().max(self.radius_right())
    }

    /// `true` if the motion keeps the contact sticking: v ≥ 0 and −v/R_R ≤ ω ≤ v/R_L
    /// (1e-12 slack for rounding).
    pub fn contains(&self, u: Unicycle) -> bool {
        self.constraint_rows()
            .iter()
            .all(|r| r[0] * u.v + r[1] * u.omega <= 1e-12)
    }

    /// The cone as linear constraints `row · (v, ω) ≤ 0` for an MPC:
    /// `ω − κ_L v ≤ 0`, `−ω − κ_R v ≤ 0`, `−v ≤ 0`.
    pub fn constraint_rows(&self) -> [[f64; 2]; 3] {
        [
            [-self.kappa_left, 1.0],
            [-self.kappa_right, -1.0],
            [-1.0, 0.0],
        ]
    }
}

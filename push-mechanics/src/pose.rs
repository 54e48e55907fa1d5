//! Planar poses and twists, and angle normalisation.

use crate::error::{at_most, finite, Error};
use nalgebra::{Isometry2, Vector2};
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

/// Wraps an angle to (−π, π].
///
/// ```
/// use push_mechanics::normalize_angle;
/// use std::f64::consts::PI;
/// assert_eq!(normalize_angle(PI), PI);
/// assert_eq!(normalize_angle(-PI), PI);
/// assert!((normalize_angle(3.0 * PI / 2.0) + PI / 2.0).abs() < 1e-12);
/// ```
pub fn normalize_angle(angle: f64) -> f64 {
    let mut a = angle % (2.0 * PI);
    if a <= -PI {
        a += 2.0 * PI;
    } else if a > PI {
        a -= 2.0 * PI;
    }
    a
}

/// A planar pose `{x, y, theta}` in metres and radians: the plain form for files and logs.
/// Which frame it is in is said where it is used (world frame unless stated).
///
/// Converts to and from `nalgebra::Isometry2<f64>`, the form of the public APIs.
///
/// ```
/// use push_mechanics::Pose2;
/// let p = Pose2::new(1.0, 2.0, 0.5).unwrap();
/// let iso = p.to_isometry();
/// assert_eq!(Pose2::from_isometry(&iso), p);
/// assert!(Pose2::new(f64::NAN, 0.0, 0.0).is_err());
/// // In files, `{x, y, theta}`; positions past ±MAX_COORDINATE are refused when read.
/// assert!(serde_json::from_str::<Pose2>(r#"{"x": 1e300, "y": 0, "theta": 0}"#).is_err());
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, Default)]
#[serde(try_from = "PoseFile")]
pub struct Pose2 {
    /// x position (m).
    pub x: f64,
    /// y position (m).
    pub y: f64,
    /// Heading (rad), in (−π, π] when made by this crate.
    pub theta: f64,
}

/// A pose as a file writes it, checked when read (finite, within ±[`MAX_COORDINATE`]; the
/// heading kept as written, so that a log reads back to the same bytes).
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct PoseFile {
    x: f64,
    y: f64,
    theta: f64,
}

impl TryFrom<PoseFile> for Pose2 {
    type Error = Error;
    fn try_from(f: PoseFile) -> Result<Self, Error> {
        Ok(Pose2 {
            x: at_most("pose x", f.x, MAX_COORDINATE)?,
            y: at_most("pose y", f.y, MAX_COORDINATE)?,
            theta: finite("pose theta", f.theta)?,
        })
    }
}

/// Largest position magnitude a validated pose may have (m): 10⁹, where an f64 still
/// resolves 0.1 µm, and far past any map.
pub const MAX_COORDINATE: f64 = 1e9;

impl Pose2 {
    /// A validated pose (finite values, positions within ±[`MAX_COORDINATE`]; the heading
    /// is normalised).
    pub fn new(x: f64, y: f64, theta: f64) -> Result<Self, Error> {
        Ok(Pose2 {
            x: at_most("pose x", x, MAX_COORDINATE)?,
            y: at_most("pose y", y, MAX_COORDINATE)?,
            theta: normalize_angle(finite("pose theta", theta)?),
        })
    }

    /// Checks a pose that came from outside (a file, a sensor): finite values.
    pub fn validated(self) -> Result<Self, Error> {
        Pose2::new(self.x, self.y, self.theta)
    }

    /// The isometry (rotation by `theta`, then translation).
    pub fn to_isometry(self) -> Isometry2<f64> {
        Isometry2::new(Vector2::new(self.x, self.y), self.theta)
    }

    /// From an isometry; the heading is normalised.
    pub fn from_isometry(iso: &Isometry2<f64>) -> Self {
        Pose2 {
            x: iso.translation.x,
            y: iso.translation.y,
            theta: normalize_angle(iso.rotation.angle()),
        }
    }

    /// Position as a vector.
    pub fn position(self) -> Vector2<f64> {
        Vector2::new(self.x, self.y)
    }

    /// `self ∘ other`: `other` (expressed in this pose's frame) in this pose's parent frame.
    pub fn compose(self, other: Pose2) -> Pose2 {
        let (s, c) = self.theta.sin_cos();
        Pose2 {
            x: self.x + c * other.x - s * other.y,
            y: self.y + s * other.x + c * other.y,
            theta: normalize_angle(self.theta + other.theta),
        }
    }

    /// The inverse pose.
    pub fn inverse(self) -> Pose2 {
        let (s, c) = self.theta.sin_cos();
        Pose2 {
            x: -(c * self.x + s * self.y),
            y: s * self.x - c * self.y,
            theta: normalize_angle(-self.theta),
        }
    }

    /// `other` expressed in this pose's frame (`self⁻¹ ∘ other`).
    pub fn relative(self, other: Pose2) -> Pose2 {
        self.inverse().compose(other)
    }

    /// Distance between positions (m).
    pub fn distance(self, other: Pose2) -> f64 {
        (self.x - other.x).hypot(self.y - other.y)
    }

    /// Heading difference `other − self`, wrapped to (−π, π].
    pub fn heading_error(self, other: Pose2) -> f64 {
        normalize_angle(other.theta - self.theta)
    }

    /// `true` if all fields are finite.
    pub fn is_finite(self) -> bool {
        self.x.is_finite() && self.y.is_finite() && self.theta.is_finite()
    }
}

impl From<Isometry2<f64>> for Pose2 {
    fn from(iso: Isometry2<f64>) -> Self {
        Pose2::from_isometry(&iso)
    }
}

impl From<Pose2> for Isometry2<f64> {
    fn from(p: Pose2) -> Self {
        p.to_isometry()
    }
}

/// A unicycle command or velocity: forward speed `v` (m/s) along the robot's heading and
/// turn rate `omega` (rad/s, positive counter-clockwise).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Unicycle {
    /// Forward speed (m/s).
    pub v: f64,
    /// Turn rate (rad/s).
    pub omega: f64,
}

impl Unicycle {
    /// A command; see [`Unicycle::validated`] for checking.
    pub const fn new(v: f64, omega: f64) -> Self {
        Unicycle { v, omega }
    }
    /// Standing still.
    pub const STOP: Unicycle = Unicycle { v: 0.0, omega: 0.0 };
    /// Checks that both fields are finite.
    pub fn validated(self) -> Result<Self, Error> {
        finite("command v", self.v)?;
        finite("command omega", self.omega)?;
        Ok(self)
    }
}

/// Moves a pose along a constant-(v, ω) arc for `dt` seconds, exactly.
///
/// ```
/// use push_mechanics::{integrate_arc, Pose2, Unicycle};
/// use std::f64::consts::PI;
/// // A half circle of radius 1 m.
/// let end = integrate_arc(Pose2::default(), Unicycle::new(1.0, 1.0), PI);
/// assert!((end.x).abs() < 1e-12 && (end.y - 2.0).abs() < 1e-12);
/// ```
pub fn integrate_arc(pose: Pose2, u: Unicycle, dt: f64) -> Pose2 {
    let (s, c) = arc_chord(pose.theta, u.omega, dt);
    Pose2 {
        x: pose.x + u.v * s,
        y: pose.y + u.v * c,
        theta: normalize_angle(pose.theta + u.omega * dt),
    }
}

/// `((sin θ' − sin θ)/ω, (cos θ − cos θ')/ω)` with θ' = θ + ω dt, without the ω → 0
/// singularity: the displacement of a unit-speed arc.
pub(crate) fn arc_chord(theta: f64, omega: f64, dt: f64) -> (f64, f64) {
    let half = 0.5 * omega * dt;
    let k = dt * sinc(half);
    let (s, c) = (theta + half).sin_cos();
    (k * c, k * s)
}

pub(crate) fn sinc(x: f64) -> f64 {
    if x.abs() < 1e-4 {
        1.0 - x * x / 6.0
    } else {
        x.sin() / x
    }
}

/// d sinc / dx.
pub(crate) fn sinc_derivative(x: f64) -> f64 {
    if x.abs() < 1e-4 {
        -x / 3.0 + x * x * x / 30.0
    } else {
        (x * x.cos() - x.sin()) / (x * x)
    }
}

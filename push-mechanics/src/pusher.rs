//! The pushing robot: bumper, footprint and velocity limits.

use crate::error::{positive, Error};
use crate::settings::Validate;
use crate::shape::convex_ccw;
use nalgebra::Vector2;
use serde::{Deserialize, Serialize};

/// Velocity and acceleration limits of a differential-drive robot (SI units).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct VelocityLimits {
    /// Largest forward speed (m/s); a pusher never reverses while pushing.
    pub v_max: f64,
    /// Largest turn rate magnitude (rad/s).
    pub omega_max: f64,
    /// Largest linear acceleration magnitude (m/s²).
    pub accel_max: f64,
    /// Largest angular acceleration magnitude (rad/s²).
    pub alpha_max: f64,
}

impl VelocityLimits {
    /// Turtlebot3 Burger: 0.22 m/s and 2.84 rad/s (its datasheet); the accelerations,
    /// 1.0 m/s² and 5.0 rad/s², are our assumption (the datasheet gives none).
    pub const TURTLEBOT3_BURGER: VelocityLimits = VelocityLimits {
        v_max: 0.22,
        omega_max: 2.84,
        accel_max: 1.0,
        alpha_max: 5.0,
    };
}

/// A robot with a flat front bumper, in its own frame: origin at the axle centre, x forward,
/// y to the left.
///
/// The bumper is the segment `x = bumper_x`, `|y| ≤ bumper_width / 2`, and the front edge
/// of the footprint; no part of the footprint lies ahead of it.
///
/// ```
/// use push_mechanics::{ObjectShape, PusherGeometry};
/// let robot = PusherGeometry::turtlebot3_burger();
/// let box9 = ObjectShape::square(0.09).unwrap();
/// // Axle centre to object centre in contact: the authors' b = 0.08 m.
/// assert!((robot.contact_distance(box9.side(2).unwrap()) - 0.08).abs() < 1e-12);
/// ```
///
/// In a settings file (serde): `"turtlebot3_burger"`, or the fields
/// `{"bumper_x": m, "bumper_width": m, "footprint": [[x, y], …], "limits": {"v_max",
/// "omega_max", "accel_max", "alpha_max"}}`, checked as [`PusherGeometry::new`] checks them.
///
/// ```
/// use push_mechanics::PusherGeometry;
/// let named: PusherGeometry = serde_json::from_str(r#""turtlebot3_burger""#).unwrap();
/// assert_eq!(named, PusherGeometry::turtlebot3_burger());
/// let text = serde_json::to_string(&named).unwrap();
/// assert_eq!(serde_json::from_str::<PusherGeometry>(&text).unwrap(), named);
/// let past_bumper = r#"{"bumper_x": 0.03, "bumper_width": 0.2,
///     "footprint": [[-0.1, -0.1], [0.05, -0.1], [0.05, 0.1], [-0.1, 0.1]],
///     "limits": {"v_max": 0.2, "omega_max": 2, "accel_max": 1, "alpha_max": 5}}"#;
/// assert!(serde_json::from_str::<PusherGeometry>(past_bumper).is_err());
/// ```
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "PusherFile", into = "PusherFile")]
pub struct PusherGeometry {
    bumper_x: f64,
    bumper_width: f64,
    footprint: Vec<Vector2<f64>>,
    limits: VelocityLimits,
}

/// A robot as a settings file writes it.
#[derive(Serialize, Deserialize)]
#[serde(untagged)]
enum PusherFile {
    Named(String),
    Fields {
        bumper_x: f64,
        bumper_width: f64,
        footprint: Vec<[f64; 2]>,
        limits: VelocityLimits,
    },
}

impl TryFrom<PusherFile> for PusherGeometry {
    type Error = String;
    fn try_from(f: PusherFile) -> Result<Self, String> {
        match f {
            PusherFile::Named(name) if name == "turtlebot3_burger" => {
                Ok(PusherGeometry::turtlebot3_burger())
            }
            PusherFile::Named(name) => Err(format!(
                "unknown robot \"{name}\" (turtlebot3_burger, or the fields bumper_x, bumper_width, footprint, limits)"
            )),
            PusherFile::Fields {
                bumper_x,
                bumper_width,
                footprint,
                limits,
            } => PusherGeometry::new(bumper_x, bumper_width, &footprint, limits)
                .map_err(|e| e.to_string()),
        }
    }
}

impl From<PusherGeometry> for PusherFile {
    fn from(p: PusherGeometry) -> Self {
        PusherFile::Fields {
            bumper_x: p.bumper_x,
            bumper_width: p.bumper_width,
            footprint: p.footprint.iter().map(|v| [v.x, v.y]).collect(),
            limits: p.limits,
        }
    }
}

impl PusherGeometry {
    /// A validated robot: positive bumper width and offset, a strictly convex footprint
    /// (robot frame) that does not reach past the bumper, positive limits.
    pub fn new(
        bumper_x: f64,
        bumper_width: f64,
        footprint: &[[f64; 2]],
        limits: VelocityLimits,
    ) -> Result<Self, Error> {
        positive("bumper x offset", bumper_x)?;
        positive("bumper width", bumper_width)?;
        let footprint = convex_ccw(footprint)?;
        let front = footprint.iter().map(|p| p.x).fold(f64::MIN, f64::max);
        if front > bumper_x + 1e-9 {
            return Err(Error::Degenerate("footprint reaches past the bumper"));
        }
        Ok(PusherGeometry {
            bumper_x,
            bumper_width,
            footprint,
            limits: limits.validated()?,
        })
    }

    /// Turtlebot3 Burger with the authors' bumper: footprint x ∈ [−0.105, 0.035],
    /// y ∈ [−0.089, 0.089] m, bumper 0.178 m wide at x = 0.035 m. The authors quote the
    /// footprint to x = 0.041; the bumper face that gives their b = 0.08 m for the 9 cm box
    /// is at 0.035 m, so the footprint is clipped there.
    pub fn turtlebot3_burger() -> Self {
        let (back, front, half) = (-0.105, 0.035, 0.089);
        PusherGeometry {
            bumper_x: front,
            bumper_width: 2.0 * half,
            footprint: vec![
                Vector2::new(back, -half),
                Vector2::new(front, -half),
                Vector2::new(front, half),
                Vector2::new(back, half),
            ],
            limits: VelocityLimits::TURTLEBOT3_BURGER,
        }
    }

    /// Replaces the velocity limits.
    pub fn with_limits(mut self, limits: VelocityLimits) -> Result<Self, Error> {
        self.limits = limits.validated()?;
        Ok(self)
    }

    /// Axle centre to bumper face along x (m).
    pub fn bumper_x(&self) -> f64 {
        self.bumper_x
    }
    /// Bumper width along y (m).
    pub fn bumper_width(&self) -> f64 {
        self.bumper_width
    }
    /// Footprint polygon, counter-clockwise, robot frame.
    pub fn footprint(&self) -> &[Vector2<f64>] {
        &self.footprint
    }
    /// Velocity limits.
    pub fn limits(&self) -> VelocityLimits {
        self.limits
    }
    /// The contact distance b: axle centre to object centre when the side lies flat on the
    /// bumper (m).
    pub fn contact_distance(&self, side: &crate::Side) -> f64 {
        self.bumper_x + side.offset
    }
}

impl Validate for VelocityLimits {
    type Error = Error;
    /// Checks every limit is positive and finite.
    fn validate(&self) -> Result<(), Error> {
        positive("v_max", self.v_max)?;
        positive("omega_max", self.omega_max)?;
        positive("accel_max", self.accel_max)?;
        positive("alpha_max", self.alpha_max)?;
        Ok(())
    }
}

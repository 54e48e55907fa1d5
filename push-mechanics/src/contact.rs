//! Contact geometry: the ideal full-side contact pose and the paper's proper-contact test (Fig. 5).

use crate::error::{non_negative, Error};
use crate::settings::Validate;
use crate::{normalize_angle, ObjectShape, Pose2, PusherGeometry};
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};
use smart_default::SmartDefault;

/// The object's pose in the robot frame when `side` lies flat and centred on the bumper.
///
/// The robot then faces the side's inward normal, and the side's midpoint is at the
/// bumper's centre, `(bumper_x, 0)`.
pub fn contact_offset(
    shape: &ObjectShape,
    side: usize,
    pusher: &PusherGeometry,
) -> Result<Pose2, Error> {
    let s = shape.side(side)?;
    if s.length > pusher.bumper_width() + 1e-12 {
        return Err(Error::SideWiderThanBumper {
            side,
            length: s.length,
            bumper: pusher.bumper_width(),
        });
    }
    // The robot's x axis, in the object frame, is the inward normal −n.
    let theta_rel = normalize_angle(-(-s.normal.y).atan2(-s.normal.x));
    let (sn, cs) = theta_rel.sin_cos();
    let m = s.midpoint;
    Ok(Pose2 {
        x: pusher.bumper_x() - (cs * m.x - sn * m.y),
        y: -(sn * m.x + cs * m.y),
        theta: theta_rel,
    })
}

/// The robot pose (world frame) in ideal full-side contact with `side` of an object at
/// `object` (world frame).
///
/// ```
/// use push_mechanics::{ideal_robot_pose, ObjectShape, Pose2, PusherGeometry};
/// let robot = PusherGeometry::turtlebot3_burger();
/// let box9 = ObjectShape::square(0.09).unwrap();
/// // Pushing side 2 (the −x face) drives the box along +x from 8 cm behind it.
/// let r = ideal_robot_pose(Pose2::new(1.0, 0.0, 0.0).unwrap(), &box9, 2, &robot).unwrap();
/// assert!((r.x - 0.92).abs() < 1e-12 && r.y.abs() < 1e-12 && r.theta.abs() < 1e-12);
/// ```
pub fn ideal_robot_pose(
    object: Pose2,
    shape: &ObjectShape,
    side: usize,
    pusher: &PusherGeometry,
) -> Result<Pose2, Error> {
    let object = object.validated()?;
    Ok(object.compose(contact_offset(shape, side, pusher)?.inverse()))
}

/// The object pose (world frame) that a robot at `robot` (world frame) holds in ideal
/// contact with `side`: the inverse of [`ideal_robot_pose`].
pub fn object_pose_in_contact(
    robot: Pose2,
    shape: &ObjectShape,
    side: usize,
    pusher: &PusherGeometry,
) -> Result<Pose2, Error> {
    let robot = robot.validated()?;
    Ok(robot.compose(contact_offset(shape, side, pusher)?))
}

/// How far off a contact may be and still count as proper: the one type for every
/// contact tolerance (ProperContact?'s rectangle, its hold while a push is underway, the
/// break that stops a push).
///
/// The default is the authors' test: 0.025 m, 0.1 rad, no overhang.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, JsonSchema, SmartDefault)]
#[serde(deny_unknown_fields)]
pub struct ContactTolerance {
    /// Allowed distance error along the robot's x axis, for measurement noise.
    #[default(0.025)]
    #[schemars(range(min = 0.0), extend("unit" = "m"))]
    pub along: f64,
    /// Allowed heading error.
    #[default(0.1)]
    #[schemars(range(min = 0.0), extend("unit" = "rad"))]
    pub heading: f64,
    /// How far the side may overhang a bumper's end: none in the authors' test.
    #[serde(default)]
    #[schemars(range(min = 0.0), extend("unit" = "m"))]
    pub overhang: f64,
}

impl Validate for ContactTolerance {
    type Error = Error;
    /// Every tolerance finite and not negative.
    fn validate(&self) -> Result<(), Error> {
        non_negative("contact tolerance along x", self.along)?;
        non_negative("contact heading tolerance", self.heading)?;
        non_negative("contact overhang tolerance", self.overhang)?;
        Ok(())
    }
}

impl ContactTolerance {
    /// Whether every tolerance is at least `other`'s: a looser test.
    pub fn contains(&self, other: &ContactTolerance) -> bool {
        self.along >= other.along
            && self.heading >= other.heading
            && self.overhang >= other.overhang
    }
}

/// Why a contact is not proper.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum ContactFault {
    /// The side is turned away from the bumper by more than the heading tolerance (rad,
    /// positive counter-clockwise).
    HeadingOff(f64),
    /// The object is farther ahead than the ideal contact by more than the tolerance (m).
    TooFar(f64),
    /// The object is closer than the ideal contact by more than the tolerance (m):
    /// a measurement that would put it inside the bumper.
    TooClose(f64),
    /// The side overhangs the bumper's left end (robot +y) by this much (m).
    OverhangLeft(f64),
    /// The side overhangs the bumper's right end (robot −y) by this much (m).
    OverhangRight(f64),
}

/// The verdict of [`proper_contact`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum ProperContact {
    /// The object's pose relative to the robot is inside the rectangle of Fig. 5.
    Yes,
    /// It is not, and this is the first reason found (heading, then distance, then overhang).
    No(ContactFault),
}

impl ProperContact {
    /// `true` for [`ProperContact::Yes`].
    pub fn is_proper(self) -> bool {
        self == ProperContact::Yes
    }
}

/// The paper's proper-contact test (Fig. 5): with the object's pose expressed in the robot
/// frame, the robot must be in full-side contact with `side` — along the robot's x axis
/// within `tol.along` of the ideal contact distance (measurement noise), the relative heading
/// within `tol.heading`, and sideways anywhere as long as the whole side stays on the bumper
/// (or overhangs a bumper's end by at most `tol.overhang`, 0 in the authors' test).
///
/// `robot` and `object` are world-frame poses.
///
/// ```
/// use push_mechanics::*;
/// let robot = PusherGeometry::turtlebot3_burger();
/// let box9 = ObjectShape::square(0.09).unwrap();
/// let object = Pose2::new(1.0, 0.0, 0.0).unwrap();
/// let tol = ContactTolerance::default();
/// let ideal = ideal_robot_pose(object, &box9, 2, &robot).unwrap();
/// assert!(proper_contact(ideal, object, &box9, 2, &robot, tol).unwrap().is_proper());
/// // Slid 4 cm to the robot's left: the side still lies on the 17.8 cm bumper.
/// let slid = Pose2::new(1.0, 0.04, 0.0).unwrap();
/// assert!(proper_contact(ideal, slid, &box9, 2, &robot, tol).unwrap().is_proper());
/// let off = Pose2::new(1.0, 0.05, 0.0).unwrap();
/// assert!(matches!(proper_contact(ideal, off, &box9, 2, &robot, tol).unwrap(),
///     ProperContact::No(ContactFault::OverhangLeft(_))));
/// // 6 mm past the bumper's end: proper again with 1 cm of overhang allowed.
/// let hold = ContactTolerance { overhang: 0.01, ..tol };
/// assert!(proper_contact(ideal, off, &box9, 2, &robot, hold).unwrap().is_proper());
/// ```
pub fn proper_contact(
    robot: Pose2,
    object: Pose2,
    shape: &ObjectShape,
    side: usize,
    pusher: &PusherGeometry,
    tol: ContactTolerance,
) -> Result<ProperContact, Error> {
    let (robot, object, tol) = (robot.validated()?, object.validated()?, tol.validated()?);
    let ideal = contact_offset(shape, side, pusher)?;
    let rel = robot.relative(object);
    let heading = normalize_angle(rel.theta - ideal.theta);
    if heading.abs() > tol.heading {
        return Ok(ProperContact::No(ContactFault::HeadingOff(heading)));
    }
    let s = shape.side(side)?;
    let (sn, cs) = rel.theta.sin_cos();
    let to_robot =
        |p: nalgebra::Vector2<f64>| (rel.x + cs * p.x - sn * p.y, rel.y + sn * p.x + cs * p.y);
    let (a, b) = (to_robot(s.start), to_robot(s.end));
    // Distance of the side from the bumper, at its nearest point.
    let gap = a.0.min(b.0) - pusher.bumper_x();
    if gap > tol.along {
        return Ok(ProperContact::No(ContactFault::TooFar(gap)));
    }
    if gap < -tol.along {
        return Ok(ProperContact::No(ContactFault::TooClose(-gap)));
    }
    let half = 0.5 * pusher.bumper_width();
    let left = a.1.max(b.1) - half;
    if left > tol.overhang {
        return Ok(ProperContact::No(ContactFault::OverhangLeft(left)));
    }
    let right = -half - a.1.min(b.1);
    if right > tol.overhang {
        return Ok(ProperContact::No(ContactFault::OverhangRight(right)));
    }
    Ok(ProperContact::Yes)
}

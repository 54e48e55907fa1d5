//! The paper's primitive: one side flat on the bumper (centred, or placed off centre), the
//! robot driving Dubins paths at the pushing radius.

use super::Primitive;
use crate::{DubinsPath, Error, Footprint, PushMotion};
use push_mechanics::{normalize_angle, Pose2, SideContact};

/// A full-side push: the side lies flat on the bumper at the contact's lateral placement
/// and sticks, so the object moves rigidly with the robot; the robot turns no tighter than
/// the pushing radius, which is at least the motion cone's R_min (no slip).
///
/// Its steps are a straight push and a turn either way at the radius, each `step` long;
/// its join is the shortest Dubins path at the radius.
#[derive(Debug, Clone)]
pub struct SidePush {
    contact: SideContact,
    footprint: Footprint,
    radius: f64,
    step: f64,
}

impl SidePush {
    /// The push of `contact` at turning radius `radius` (m, at least the contact's R_min),
    /// with lattice steps `step` long (m).
    pub fn new(contact: SideContact, radius: f64, step: f64) -> Result<Self, Error> {
        if !(radius.is_finite() && radius > 0.0) {
            return Err(Error::BadRadius(radius));
        }
        if radius < contact.min_radius() {
            return Err(Error::RadiusBelowMotionCone {
                radius,
                min_radius: contact.min_radius(),
            });
        }
        if !(step.is_finite() && step > 0.0) {
            return Err(Error::Config {
                field: "lattice_step",
                problem: "must be positive and finite",
            });
        }
        Ok(SidePush {
            footprint: Footprint::in_contact(&contact)?,
            contact,
            radius,
            step,
        })
    }
}

/// The robot pose `length` along an arc of radius `radius` from `from`, turning left
/// (`turn` 1), right (−1) or not at all (0).
pub(crate) fn along_arc(from: Pose2, radius: f64, turn: f64, length: f64) -> Pose2 {
    let phi = turn * length / radius;
    let (ahead, aside) = if turn == 0.0 {
        (length, 0.0)
    } else {
        (radius * phi.abs().sin(), turn * radius * (1.0 - phi.cos()))
    };
    let (sin, cos) = from.theta.sin_cos();
    Pose2 {
        x: from.x + cos * ahead - sin * aside,
        y: from.y + sin * ahead + cos * aside,
        theta: normalize_angle(from.theta + phi),
    }
}

impl Primitive for SidePush {
    fn name(&self) -> &'static str {
        if self.contact.lateral() == 0.0 {
            "side push"
        } else {
            "off-centre side push"
        }
    }
    fn contact(&self) -> &SideContact {
        &self.contact
    }
    fn footprint(&self) -> &Footprint {
        &self.footprint
    }
    fn turning_radius(&self) -> f64 {
        self.radius
    }
    fn motion(&self) -> PushMotion {
        PushMotion::Sticking
    }
    fn pushing_state(&self, path: &DubinsPath, s: f64) -> Pose2 {
        self.contact.model().object_state(path.sample(s))
    }
    fn steps(&self, from: Pose2) -> Vec<DubinsPath> {
        [0.0, 1.0, -1.0]
            .into_iter()
            .filter_map(|turn| {
                let to = along_arc(from, self.radius, turn, self.step);
                DubinsPath::shortest(from, to, self.radius).ok()
            })
            .collect()
    }
    fn join(&self, from: Pose2, to: Pose2) -> Option<DubinsPath> {
        DubinsPath::shortest(from, to, self.radius).ok()
    }
}

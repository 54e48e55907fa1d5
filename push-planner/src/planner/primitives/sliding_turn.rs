//! A turn tighter than the motion cone: the side slides along the bumper from one end to
//! its centre while the object turns with the robot.

use super::Primitive;
use crate::{DubinsPath, Error, Footprint, PushMotion};
use push_mechanics::{Pose2, SideContact, SlidingTurn, TurnDirection};

/// The sliding turn ([`push_mechanics::SlidingTurn`]) as a primitive: from a side placed
/// off centre, the robot turns towards it at an axle radius tighter than the motion cone
/// allows, and the side slides along the bumper to its centre; the object turns by the
/// robot's turn exactly (the side stays flat). From the bumper's 4 cm placement, at
/// 0.15 m, the box turns 42.5° over a 0.11 m chord, where a sticking push at the
/// authors' 0.47 m needs 0.35 m of arc: it turns a box where a sticking push has no room.
///
/// Its model assumes what the sliding turn's does (quasi-static, Coulomb friction μ_c at
/// the bumper). The slide's length depends on μ_c, so the turn ends at the centre, where
/// the side has room to slide on either way (MuJoCo slides it 11–42 % farther than the
/// model: `examples/mujoco/sliding_turn.py`); the executor turns the planned angle and the
/// tree judges the contact after. It has one step (the whole turn) and no join (it does
/// not connect arbitrary poses).
///
/// ```
/// use push_planner::{Primitive, PushMotion, SlidingTurnPush};
/// use push_mechanics::*;
/// let placed = SideContact::with_lateral(&ObjectShape::square(0.09).unwrap(), 2,
///     &PusherGeometry::turtlebot3_burger(), 0.2, 0.04).unwrap();
/// let turn = SlidingTurnPush::new(placed, 7, 0.15).unwrap();
/// let from = Pose2::new(0.0, 0.0, 0.0).unwrap();
/// let steps = turn.steps(from);
/// assert_eq!(steps.len(), 1);
/// // A left turn of 42.5°, ending in mode 7 (the side centred).
/// assert!((steps[0].end().theta.to_degrees() - 42.5).abs() < 0.1);
/// assert!(matches!(turn.motion(), PushMotion::SlidingTurn { ends_in: 7, .. }));
/// // The object ends centred ahead of the robot.
/// let end = turn.pushing_state(&steps[0], steps[0].length());
/// let ahead = steps[0].end().inverse().compose(Pose2 { theta: end.theta, ..end });
/// assert!(ahead.y.abs() < 1e-9 && (ahead.x - 0.08).abs() < 1e-9);
/// assert!(turn.join(from, Pose2::new(1.0, 0.0, 0.0).unwrap()).is_none());
/// // Aimed: the turn that ends where this one did starts where it started.
/// let aimed = turn.ending_at(steps[0].end()).unwrap();
/// assert!(aimed.start().distance(from) < 1e-12);
/// ```
#[derive(Debug, Clone)]
pub struct SlidingTurnPush {
    contact: SideContact,
    turn: SlidingTurn,
    angle: f64,
    ends_in: usize,
    footprint: Footprint,
}

impl SlidingTurnPush {
    /// The turn from `contact` (its side placed off centre) to the side centred, contact
    /// mode `ends_in`, at axle radius `radius` (m). Fails for a centred contact, a radius
    /// the contact sticks at ([`SlidingTurn::new`]), or one so tight that the side would
    /// pivot off the bumper instead of sliding.
    pub fn new(contact: SideContact, ends_in: usize, radius: f64) -> Result<Self, Error> {
        let from = contact.lateral();
        let direction = if from > 0.0 {
            TurnDirection::Left
        } else if from < 0.0 {
            TurnDirection::Right
        } else {
            return Err(Error::Config {
                field: "sliding turn",
                problem: "starts from a side placed off centre",
            });
        };
        let turn = SlidingTurn::new(&contact, radius, direction)?;
        let angle = turn.angle_between(from, 0.0).ok_or(Error::Config {
            field: "sliding_turn_radius",
            problem: "so tight that the side pivots off the bumper instead of sliding",
        })?;
        Ok(SlidingTurnPush {
            footprint: Footprint::sliding_contact(&contact, from, 0.0)?,
            contact,
            turn,
            angle,
            ends_in,
        })
    }

    /// How far it turns (rad, positive).
    pub fn angle(&self) -> f64 {
        self.angle
    }
}

impl Primitive for SlidingTurnPush {
    fn name(&self) -> &'static str {
        "sliding turn"
    }
    fn contact(&self) -> &SideContact {
        &self.contact
    }
    fn footprint(&self) -> &Footprint {
        &self.footprint
    }
    fn turning_radius(&self) -> f64 {
        self.turn.radius()
    }
    fn motion(&self) -> PushMotion {
        PushMotion::SlidingTurn {
            direction: self.turn.direction(),
            radius: self.turn.radius(),
            angle: self.angle,
            ends_in: self.ends_in,
        }
    }
    fn pushing_state(&self, path: &DubinsPath, s: f64) -> Pose2 {
        let robot = path.sample(s);
        let turned = s.clamp(0.0, path.length()) / self.turn.radius();
        let lateral = self.turn.lateral_after(self.contact.lateral(), turned);
        Pose2 {
            theta: robot.theta,
            ..self.turn.object_at(robot, lateral)
        }
    }
    fn steps(&self, from: Pose2) -> Vec<DubinsPath> {
        DubinsPath::arc(from, self.turn.radius(), self.turn.direction(), self.angle)
            .into_iter()
            .collect()
    }
    fn join(&self, _from: Pose2, _to: Pose2) -> Option<DubinsPath> {
        None
    }
    fn ending_at(&self, end: Pose2) -> Option<DubinsPath> {
        // The turn as seen from its start, undone from its end.
        let origin = Pose2 {
            x: 0.0,
            y: 0.0,
            theta: 0.0,
        };
        let turn = self.turn.robot_after(origin, self.angle);
        let start = end.compose(turn.inverse());
        DubinsPath::arc(start, self.turn.radius(), self.turn.direction(), self.angle).ok()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use push_mechanics::{ObjectShape, PusherGeometry};

    fn placed(lateral: f64) -> SideContact {
        SideContact::with_lateral(
            &ObjectShape::square(0.09).unwrap(),
            2,
            &PusherGeometry::turtlebot3_burger(),
            0.2,
            lateral,
        )
        .unwrap()
    }

    #[test]
    fn a_side_placed_right_turns_right() {
        let turn = SlidingTurnPush::new(placed(-0.04), 3, 0.15).unwrap();
        let path = turn.steps(Pose2::new(0.0, 0.0, 0.0).unwrap())[0];
        assert!(path.end().theta < -0.7 && path.end().y < 0.0);
        // Mid-turn the side is between its placement and the centre.
        let mid = turn.pushing_state(&path, 0.5 * path.length());
        let robot = path.sample(0.5 * path.length());
        let lateral = robot.inverse().compose(mid).y;
        assert!(-0.04 < lateral && lateral < 0.0, "{lateral}");
    }

    #[test]
    fn centred_sides_and_sticking_radii_make_no_sliding_turn() {
        assert!(SlidingTurnPush::new(placed(0.0), 0, 0.15).is_err());
        assert!(SlidingTurnPush::new(placed(0.04), 0, 0.47).is_err());
        // At 3 cm the side would pivot on the bumper's end.
        assert!(SlidingTurnPush::new(placed(0.04), 0, 0.03).is_err());
    }
}

//! Pushing one side: the per-side contact model, derived once and shared by every consumer.

use crate::error::{positive, Error};
use crate::{
    contact_offset, normalize_angle, MotionCone, ObjectShape, Pose2, PusherGeometry, StickingModel,
};

/// Everything that follows from pushing `side` of `shape` with `pusher`'s bumper at
/// pusher–object friction μ_c, in ideal full-side contact: the object's pose in the robot
/// frame, the sticking model (object centre at `(b, y0)` in the robot frame, the lateral
/// offset kept for sides whose midpoint is off the centroid's normal), the motion cone and
/// its R_min. The planner, Alg. 1, the MPC and the tree all take this one value, so they
/// cannot disagree about the contact.
///
/// The side lies flat on the bumper, centred ([`SideContact::new`]) or anywhere along it
/// ([`SideContact::with_lateral`]): a 9 cm side on the 17.8 cm bumper may sit up to 4.4 cm
/// either way and still be in full-side contact (Fig. 5), which lets the robot push along
/// a wall without sticking out towards it. Off centre, the cone is lopsided: turning away
/// from the side's end of the bumper is the tighter bound.
///
/// Frames: "robot frame" is the robot's axle centre, x forward; poses given to and returned
/// by the methods are in the world frame.
///
/// ```
/// use push_mechanics::{ObjectShape, Pose2, PusherGeometry, SideContact};
/// let contact = SideContact::new(&ObjectShape::square(0.09).unwrap(), 2,
///     &PusherGeometry::turtlebot3_burger(), 0.2).unwrap();
/// assert!((contact.min_radius() - 0.40).abs() < 1e-9); // b / μ_c
/// let object = Pose2::new(1.0, 0.0, 0.0).unwrap();
/// let robot = contact.robot_pose(object);
/// assert!((robot.x - 0.92).abs() < 1e-12);
/// assert_eq!(contact.pushing_state(robot, object), Pose2 { x: 1.0, y: 0.0, theta: 0.0 });
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct SideContact {
    side: usize,
    shape: ObjectShape,
    pusher: PusherGeometry,
    mu_contact: f64,
    lateral: f64,
    offset: Pose2,
    model: StickingModel,
    cone: MotionCone,
}

impl SideContact {
    /// The contact model of `side`. Fails if the side is wider than the bumper
    /// ([`Error::SideWiderThanBumper`]), on a bad side index, or if μ_c is not positive and
    /// finite.
    pub fn new(
        shape: &ObjectShape,
        side: usize,
        pusher: &PusherGeometry,
        mu_contact: f64,
    ) -> Result<Self, Error> {
        SideContact::with_lateral(shape, side, pusher, mu_contact, 0.0)
    }

    /// The contact model of `side` with its midpoint `lateral` (m, robot +y) off the
    /// bumper's centre. Fails as [`SideContact::new`] does, and with
    /// [`Error::LateralOffBumper`] where the side would overhang the bumper.
    ///
    /// ```
    /// use push_mechanics::{ObjectShape, PusherGeometry, SideContact};
    /// let (box9, robot) = (ObjectShape::square(0.09).unwrap(), PusherGeometry::turtlebot3_burger());
    /// let left = SideContact::with_lateral(&box9, 2, &robot, 0.2, 0.03).unwrap();
    /// assert!((left.contact_offset().y - 0.03).abs() < 1e-12);
    /// // R_min = b/μ + y0 turning left, b/μ − y0 turning right.
    /// assert!((left.cone().radius_left() - 0.43).abs() < 1e-9);
    /// assert!((left.cone().radius_right() - 0.37).abs() < 1e-9);
    /// assert!(SideContact::with_lateral(&box9, 2, &robot, 0.2, 0.05).is_err());
    /// ```
    pub fn with_lateral(
        shape: &ObjectShape,
        side: usize,
        pusher: &PusherGeometry,
        mu_contact: f64,
        lateral: f64,
    ) -> Result<Self, Error> {
        let mu_contact = positive("pusher-object friction mu_c", mu_contact)?;
        let lateral = crate::error::finite("lateral contact placement", lateral)?;
        let centred = contact_offset(shape, side, pusher)?;
        let room = lateral_room(shape, side, pusher)?;
        if lateral.abs() > room + 1e-12 {
            return Err(Error::LateralOffBumper {
                side,
                lateral,
                room,
            });
        }
        let offset = Pose2 {
            y: centred.y + lateral,
            ..centred
        };
        Ok(SideContact {
            side,
            shape: shape.clone(),
            pusher: pusher.clone(),
            mu_contact,
            lateral,
            offset,
            model: StickingModel::new(offset.x, offset.y)?,
            cone: MotionCone::for_side(shape, side, pusher, mu_contact, lateral)?,
        })
    }

    /// The contact model of every side that can be pushed stably: `None` for a side wider
    /// than the bumper, or whose contact segment does not have the object's centre in
    /// front of it (no motion cone: any push turns the object).
    pub fn all_sides(
        shape: &ObjectShape,
        pusher: &PusherGeometry,
        mu_contact: f64,
    ) -> Result<Vec<Option<SideContact>>, Error> {
        (0..shape.sides().len())
            .map(
                |side| match SideContact::new(shape, side, pusher, mu_contact) {
                    Ok(c) => Ok(Some(c)),
                    Err(Error::SideWiderThanBumper { .. } | Error::EmptyRange { .. }) => Ok(None),
                    Err(e) => Err(e),
                },
            )
            .collect()
    }

    /// The side pushed.
    pub fn side(&self) -> usize {
        self.side
    }
    /// The object.
    pub fn shape(&self) -> &ObjectShape {
        &self.shape
    }
    /// The robot.
    pub fn pusher(&self) -> &PusherGeometry {
        &self.pusher
    }
    /// Where the side's midpoint sits on the bumper (m, robot +y from its centre).
    pub fn lateral(&self) -> f64 {
        self.lateral
    }
    /// How far off the bumper's centre the side may sit either way and still lie wholly
    /// on it (m): half the bumper's width left by the side.
    pub fn lateral_room(&self) -> f64 {
        lateral_room(&self.shape, self.side, &self.pusher).unwrap_or(0.0)
    }
    /// The pusher–object friction μ_c the model assumes.
    pub fn mu_contact(&self) -> f64 {
        self.mu_contact
    }
    /// The object's pose in the robot frame in ideal contact.
    pub fn contact_offset(&self) -> Pose2 {
        self.offset
    }
    /// Robot heading minus object heading while pushing this side (rad).
    pub fn heading_offset(&self) -> f64 {
        normalize_angle(-self.offset.theta)
    }
    /// The sticking model (pushing state ↔ robot pose, dynamics, Jacobians).
    pub fn model(&self) -> &StickingModel {
        &self.model
    }
    /// The motion cone at the ideal contact.
    pub fn cone(&self) -> &MotionCone {
        &self.cone
    }
    /// The cone's R_min (m): the tightest turn that keeps the contact sticking both ways.
    pub fn min_radius(&self) -> f64 {
        self.cone.min_radius()
    }

    /// The robot pose in ideal contact with the object at `object`.
    pub fn robot_pose(&self, object: Pose2) -> Pose2 {
        object.compose(self.offset.inverse())
    }
    /// The object pose a robot at `robot` holds in ideal contact.
    pub fn object_pose(&self, robot: Pose2) -> Pose2 {
        robot.compose(self.offset)
    }
    /// The pushing state (object centre, robot heading) from measured poses.
    pub fn pushing_state(&self, robot: Pose2, object: Pose2) -> Pose2 {
        Pose2 {
            x: object.x,
            y: object.y,
            theta: robot.theta,
        }
    }
    /// The pushing state the object at `object` would have with the robot in ideal
    /// contact: its centre, and the heading its orientation implies.
    pub fn ideal_pushing_state(&self, object: Pose2) -> Pose2 {
        Pose2 {
            x: object.x,
            y: object.y,
            theta: normalize_angle(object.theta + self.heading_offset()),
        }
    }
}

/// Half the bumper's width that `side` leaves on it (m).
fn lateral_room(shape: &ObjectShape, side: usize, pusher: &PusherGeometry) -> Result<f64, Error> {
    Ok(0.5 * (pusher.bumper_width() - shape.side(side)?.length))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_off_centre_side_keeps_its_lateral_offset_everywhere() {
        // A trapezoid: the midpoint of its long base is not on the centroid's normal.
        let shape = ObjectShape::from_vertices(&[[0.0, 0.0], [0.1, 0.0], [0.1, 0.06], [0.0, 0.02]])
            .unwrap();
        let pusher = PusherGeometry::turtlebot3_burger();
        let c = SideContact::new(&shape, 1, &pusher, 0.2).unwrap();
        let o = c.contact_offset();
        assert!(o.y.abs() > 1e-3, "{o:?}");
        assert_eq!(c.model().offset().y, o.y);
        let object = Pose2::new(0.3, -0.2, 0.7).unwrap();
        let robot = c.robot_pose(object);
        // The model's robot pose and the contact geometry agree.
        let state = c.ideal_pushing_state(object);
        let r = c.model().robot_pose(state);
        assert!(r.distance(robot) < 1e-12 && (r.theta - robot.theta).abs() < 1e-12);
        assert!(c.object_pose(robot).distance(object) < 1e-12);
        assert_eq!(
            c.cone(),
            &MotionCone::for_side(&shape, 1, &pusher, 0.2, 0.0).unwrap()
        );
    }

    #[test]
    fn an_off_centre_contact_holds_the_object_where_its_cone_assumes() {
        let shape = ObjectShape::square(0.09).unwrap();
        let pusher = PusherGeometry::turtlebot3_burger();
        let centred = SideContact::new(&shape, 2, &pusher, 0.2).unwrap();
        for lateral in [-0.043, -0.03, 0.02, 0.043] {
            let c = SideContact::with_lateral(&shape, 2, &pusher, 0.2, lateral).unwrap();
            assert_eq!(c.lateral(), lateral);
            let object = Pose2::new(0.3, -0.2, 0.7).unwrap();
            let robot = c.robot_pose(object);
            // The robot shifted along its own −y: the object sits `lateral` to its left.
            let rel = robot.relative(object);
            let ideal = centred.robot_pose(object).relative(object);
            assert!((rel.y - ideal.y - lateral).abs() < 1e-12 && (rel.x - ideal.x).abs() < 1e-12);
            let r = c.model().robot_pose(c.ideal_pushing_state(object));
            assert!(r.distance(robot) < 1e-12);
            // Still full-side contact (Fig. 5), and the cone of that placement.
            assert!(
                crate::proper_contact(robot, object, &shape, 2, &pusher, Default::default())
                    .unwrap()
                    .is_proper()
            );
            assert_eq!(
                c.cone(),
                &MotionCone::for_side(&shape, 2, &pusher, 0.2, lateral).unwrap()
            );
            assert!((c.min_radius() - (0.4 + lateral.abs())).abs() < 1e-9);
        }
        for bad in [0.045, -0.1, f64::NAN, f64::INFINITY] {
            assert!(
                SideContact::with_lateral(&shape, 2, &pusher, 0.2, bad).is_err(),
                "{bad}"
            );
        }
    }

    #[test]
    fn sides_wider_than_the_bumper_are_left_out() {
        let shape = ObjectShape::rectangle(0.09, 0.3).unwrap();
        let all =
            SideContact::all_sides(&shape, &PusherGeometry::turtlebot3_burger(), 0.2).unwrap();
        assert_eq!(
            all.iter().map(Option::is_some).collect::<Vec<_>>(),
            [false, true, false, true]
        );
        assert!(
            SideContact::new(&shape, 0, &PusherGeometry::turtlebot3_burger(), f64::NAN).is_err()
        );
    }
}

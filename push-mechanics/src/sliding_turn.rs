//! Turning tighter than the motion cone allows: the side stays flat on the bumper and slides
//! along it.

use crate::error::{positive, Error};
use crate::{Pose2, SideContact};

/// Which way the robot turns.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum TurnDirection {
    /// Counter-clockwise (ω > 0).
    Left,
    /// Clockwise (ω < 0).
    Right,
}

impl TurnDirection {
    /// +1 for a left turn, −1 for a right one.
    pub fn sign(self) -> f64 {
        match self {
            TurnDirection::Left => 1.0,
            TurnDirection::Right => -1.0,
        }
    }
}

/// The robot's axle centre on an arc of radius `r`, tighter than the contact's motion cone
/// allows, with the side held flat on the bumper: the contact slides, and the side moves
/// along the bumper towards the outside of the turn while the object turns with the robot.
///
/// The model is the motion cone's ([`MotionCone`](crate::MotionCone)): quasi-static,
/// Coulomb friction μ_c at the bumper, an ellipsoidal limit surface of constant c for the
/// floor. Turning left with the object's centre at `(b, y)` in the robot frame, the force
/// lies on the friction cone's edge, the side stays flat (the object turns exactly as the
/// robot does) and `y` moves at `dy/dφ = μ (r − y) − b` per radian turned, so
///
/// `y(φ) = y* + (y(0) − y*) e^(−μ φ)`, with `y* = r − b / μ`;
///
/// mirrored turning right. The side stays flat while the pressure point `hμ + c² κ / (1 − κ y)`
/// behind the centre (κ = 1/r, h the face offset) stays on the side; the slide is planned
/// only while the side lies wholly on the bumper. What the model leaves out: the slide's
/// rate depends on μ_c, so a real turn slides farther with less friction (the caller checks
/// the contact at the end).
///
/// ```
/// use push_mechanics::{ObjectShape, PusherGeometry, SideContact, SlidingTurn, TurnDirection};
/// let contact = SideContact::new(&ObjectShape::square(0.09).unwrap(), 2,
///     &PusherGeometry::turtlebot3_burger(), 0.2).unwrap();
/// let turn = SlidingTurn::new(&contact, 0.15, TurnDirection::Left).unwrap();
/// // Sliding from the bumper's left end (4.4 cm) to its centre takes about 46° of turn…
/// let angle = turn.angle_between(0.044, 0.0).unwrap();
/// assert!((angle.to_degrees() - 46.4).abs() < 0.1);
/// assert!(turn.lateral_after(0.044, angle).abs() < 1e-12);
/// // …and a left turn slides the side rightwards only.
/// assert!(turn.angle_between(0.0, 0.044).is_none());
/// // A turn the cone allows sticks: it is no sliding turn.
/// assert!(SlidingTurn::new(&contact, 0.5, TurnDirection::Left).is_err());
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct SlidingTurn {
    direction: TurnDirection,
    radius: f64,
    mu: f64,
    /// Axle centre to object centre along the robot's x (m).
    b: f64,
    /// The face offset h (m).
    h: f64,
    /// c² (m²).
    c2: f64,
    /// The object's centre minus the side's midpoint along the robot's y (m).
    centre_y: f64,
    /// Half the side's length (m).
    half_side: f64,
    /// The largest lateral placement either way with the side wholly on the bumper (m).
    room: f64,
    /// The object's pose in the robot frame with the side centred on the bumper.
    centred: Pose2,
}

impl SlidingTurn {
    /// The sliding turn of `contact`'s side at axle radius `radius` (m) in `direction`.
    ///
    /// Fails unless the radius is positive, finite and tighter than the cone allows at
    /// every placement of the side on the bumper (so the contact slides throughout, the
    /// model's premise): `radius < b/μ_c − room`.
    pub fn new(
        contact: &SideContact,
        radius: f64,
        direction: TurnDirection,
    ) -> Result<Self, Error> {
        let radius = positive("sliding turn radius", radius)?;
        let side = contact.shape().side(contact.side())?;
        let b = contact.pusher().contact_distance(side);
        let mu = contact.mu_contact();
        let room = contact.lateral_room();
        let offset = contact.contact_offset();
        let sticks_from = b / mu - room;
        if radius >= sticks_from {
            return Err(Error::TooLarge {
                what: "sliding turn radius (below it the contact slides at every placement)",
                value: radius,
                max: sticks_from,
            });
        }
        let c = contact.shape().limit_surface_c();
        Ok(SlidingTurn {
            direction,
            radius,
            mu,
            b,
            h: side.offset,
            c2: c * c,
            centre_y: offset.y - contact.lateral(),
            half_side: 0.5 * side.length,
            room,
            centred: Pose2 {
                y: offset.y - contact.lateral(),
                ..offset
            },
        })
    }

    /// The turn's direction.
    pub fn direction(&self) -> TurnDirection {
        self.direction
    }
    /// The axle's turning radius (m).
    pub fn radius(&self) -> f64 {
        self.radius
    }
    /// How far the side may sit off the bumper's centre either way (m).
    pub fn room(&self) -> f64 {
        self.room
    }

    /// The object centre's y in the robot frame, mirrored so that the turn is a left one.
    fn mirrored(&self, lateral: f64) -> f64 {
        self.direction.sign() * (lateral + self.centre_y)
    }

    /// Where the side's midpoint sits on the bumper (m, robot +y) after turning `angle`
    /// (rad, its magnitude) from `lateral`: the closed form above.
    pub fn lateral_after(&self, lateral: f64, angle: f64) -> f64 {
        let fixed = self.radius - self.b / self.mu;
        let y = fixed + (self.mirrored(lateral) - fixed) * (-self.mu * angle.abs()).exp();
        self.direction.sign() * y - self.centre_y
    }

    /// `true` if the side stays flat on the bumper (no pivoting about its end) at placement
    /// `lateral`: the pressure point lies on the side and the normal force pushes.
    pub fn stays_flat(&self, lateral: f64) -> bool {
        let kappa = 1.0 / self.radius;
        let y = self.mirrored(lateral);
        let push = 1.0 - kappa * y;
        // The pressure point sits hμ + c²κ/(1 − κy) behind the centre (towards the turn's
        // outside); the side reaches half its length plus the centre's mirrored offset.
        let reach = self.half_side + self.direction.sign() * self.centre_y;
        push > 0.0 && self.h * self.mu + self.c2 * kappa / push <= reach
    }

    /// The turn (rad, positive) that slides the side from `from` to `to` (m, robot +y), if
    /// one does: `to` lies the way this turn slides, both placements keep the side wholly on
    /// the bumper, and the side stays flat on the way (checked where it is hardest, at the
    /// start: the pressure point moves inwards as the side slides out).
    pub fn angle_between(&self, from: f64, to: f64) -> Option<f64> {
        let on = |l: f64| l.is_finite() && l.abs() <= self.room + 1e-12;
        if !(on(from) && on(to) && self.stays_flat(from)) {
            return None;
        }
        let fixed = self.radius - self.b / self.mu;
        let (y0, y1) = (self.mirrored(from) - fixed, self.mirrored(to) - fixed);
        // y − y* keeps its sign and shrinks: the slide goes towards y* only.
        if !(y0 > 0.0 && y1 > 0.0 && y1 < y0) {
            return None;
        }
        Some((y0 / y1).ln() / self.mu)
    }

    /// The robot after turning `angle` (rad, its magnitude) from `robot` (world frame).
    pub fn robot_after(&self, robot: Pose2, angle: f64) -> Pose2 {
        // One radian a second at `radius` metres a second, for `angle` seconds.
        let u = crate::Unicycle::new(self.radius, self.direction.sign());
        crate::integrate_arc(robot, u, angle.abs())
    }

    /// The object (world frame) held flat at placement `lateral` by the robot at `robot`.
    pub fn object_at(&self, robot: Pose2, lateral: f64) -> Pose2 {
        robot.compose(Pose2 {
            y: self.centred.y + lateral,
            ..self.centred
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{ObjectShape, PlantParams, PusherGeometry, QuasiStaticPlant, Unicycle};

    fn contact(lateral: f64) -> SideContact {
        SideContact::with_lateral(
            &ObjectShape::square(0.09).unwrap(),
            2,
            &PusherGeometry::turtlebot3_burger(),
            0.2,
            lateral,
        )
        .unwrap()
    }

    /// The closed form against the quasi-static plant, which solves the contact's modes on
    /// the limit surface itself: the same slide, the same turn.
    #[test]
    fn the_plant_slides_the_side_as_the_closed_form_says() {
        for (direction, from, to) in [
            (TurnDirection::Left, 0.044, 0.0),
            (TurnDirection::Right, -0.044, 0.0),
            (TurnDirection::Left, 0.03, -0.04),
        ] {
            let held = contact(from);
            let turn = SlidingTurn::new(&held, 0.15, direction).unwrap();
            let angle = turn.angle_between(from, to).unwrap();
            let robot = Pose2::new(0.0, 0.0, 0.3).unwrap();
            // A hair's gap, so the plant starts in contact without overlap.
            let object = held.object_pose(robot).compose(Pose2 {
                x: 1e-5,
                y: 0.0,
                theta: 0.0,
            });
            let mut plant = QuasiStaticPlant::new(
                held.shape().clone(),
                held.pusher().clone(),
                PlantParams::default(),
                robot,
                object,
            )
            .unwrap();
            let v = 0.03;
            let u = Unicycle::new(v, direction.sign() * v / turn.radius());
            // The plant limits acceleration: the model is compared at the angle turned.
            let duration = angle * turn.radius() / v;
            let steps = (duration / 0.01).round() as usize;
            for _ in 0..steps {
                plant.step(0.01, u).unwrap();
            }
            let robot = plant.robot();
            let turned = crate::normalize_angle(robot.theta - 0.3).abs();
            let object_in_robot = robot.inverse().compose(plant.object());
            let lateral = object_in_robot.y - turn.centre_y;
            assert!(
                (lateral - turn.lateral_after(from, turned)).abs() < 2e-4,
                "{direction:?}: plant {lateral}, model {}",
                turn.lateral_after(from, turned)
            );
            assert!(
                (lateral - to).abs() < 1e-3,
                "{direction:?}: {lateral} vs {to}"
            );
            // The side stayed flat: the object turned with the robot.
            assert!((object_in_robot.theta - held.contact_offset().theta).abs() < 1e-6);
            assert!(plant.contact().pushing());
        }
    }

    #[test]
    fn a_left_turn_slides_right_and_a_right_turn_left() {
        let left = SlidingTurn::new(&contact(0.0), 0.15, TurnDirection::Left).unwrap();
        let right = SlidingTurn::new(&contact(0.0), 0.15, TurnDirection::Right).unwrap();
        assert!(left.lateral_after(0.0, 0.3) < 0.0);
        assert!(right.lateral_after(0.0, 0.3) > 0.0);
        // Mirror images.
        assert!((left.lateral_after(0.02, 0.4) + right.lateral_after(-0.02, 0.4)).abs() < 1e-12);
        assert_eq!(left.angle_between(0.0, 0.01), None);
        assert!(left.angle_between(0.0, -0.01).unwrap() > 0.0);
    }

    #[test]
    fn a_turn_too_tight_pivots_the_side_and_is_refused() {
        // At a 4 cm radius with the side 2 cm left, the pressure point leaves the side: the
        // object would pivot on its corner.
        let tight = SlidingTurn::new(&contact(0.0), 0.04, TurnDirection::Left).unwrap();
        assert!(tight.stays_flat(0.0));
        assert!(!tight.stays_flat(0.02));
        assert_eq!(tight.angle_between(0.02, 0.0), None);
        // With the centre on the turn's axis the bumper no longer pushes.
        assert!(!tight.stays_flat(0.04));
        assert!(SlidingTurn::new(&contact(0.0), 0.15, TurnDirection::Left)
            .unwrap()
            .stays_flat(0.044));
    }

    #[test]
    fn bad_radii_and_placements_are_refused() {
        for r in [0.0, -0.1, f64::NAN, f64::INFINITY, 0.36, 1.0] {
            assert!(
                SlidingTurn::new(&contact(0.0), r, TurnDirection::Left).is_err(),
                "{r}"
            );
        }
        let turn = SlidingTurn::new(&contact(0.0), 0.15, TurnDirection::Left).unwrap();
        for (from, to) in [
            (0.05, 0.0),
            (0.0, -0.05),
            (f64::NAN, 0.0),
            (0.0, f64::INFINITY),
        ] {
            assert_eq!(turn.angle_between(from, to), None);
        }
    }

    proptest::proptest! {
        /// The turn found between two placements slides the side from one to the other,
        /// and a longer turn slides it further (towards the turn's outside, never past y*).
        #[test]
        fn the_turn_between_two_placements_slides_from_one_to_the_other(
            from in -0.044f64..0.044,
            to in -0.044f64..0.044,
            radius in 0.06f64..0.35,
            left in proptest::bool::ANY,
        ) {
            let direction = if left { TurnDirection::Left } else { TurnDirection::Right };
            let turn = SlidingTurn::new(&contact(0.0), radius, direction).unwrap();
            if let Some(angle) = turn.angle_between(from, to) {
                proptest::prop_assert!(angle > 0.0);
                proptest::prop_assert!((turn.lateral_after(from, angle) - to).abs() < 1e-9);
                let further = turn.lateral_after(from, angle * 1.5);
                proptest::prop_assert!(direction.sign() * (further - to) < 0.0);
            } else {
                // Refused only where the slide goes the other way or the side would pivot.
                let outwards = direction.sign() * (to - from) < 0.0;
                proptest::prop_assert!(!outwards || !turn.stays_flat(from));
            }
        }
    }

    #[test]
    fn the_robot_follows_its_arc_and_holds_the_object_ahead() {
        let turn = SlidingTurn::new(&contact(0.0), 0.15, TurnDirection::Right).unwrap();
        let start = Pose2::new(1.0, 2.0, 0.0).unwrap();
        let quarter = turn.robot_after(start, std::f64::consts::FRAC_PI_2);
        assert!((quarter.x - 1.15).abs() < 1e-12 && (quarter.y - 1.85).abs() < 1e-12);
        assert!((quarter.theta + std::f64::consts::FRAC_PI_2).abs() < 1e-12);
        let object = turn.object_at(start, 0.01);
        assert!((object.x - 1.08).abs() < 1e-9 && (object.y - 2.01).abs() < 1e-12);
    }
}

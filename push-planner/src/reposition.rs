//! Repositioning: the robot alone moves away from the object, goes round it and approaches
//! a side (the paper's RepositionRobot sequence). One model serves the planner's promise
//! that a side change is possible and the tree's moves that carry it out.

use crate::{CollisionWorld, Error, Footprint, RobotMotionConfig};
use push_mechanics::{Pose2, SideContact, Validate};
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};
use smart_default::SmartDefault;

/// How the robot repositions (SI units).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, JsonSchema, SmartDefault)]
#[serde(default, deny_unknown_fields)]
pub struct RepositionConfig {
    /// Distance behind the contact pose the robot backs off to and approaches from (the
    /// authors'). FarFromObject? holds at this distance from the object.
    #[default(0.25)]
    #[schemars(range(max = 1e3), extend("exclusiveMinimum" = 0.0, "unit" = "m"))]
    pub standoff: f64,
    /// Where obstacles leave no room at the full standoff, these shares of it are tried in
    /// turn (the last 8 cm at the authors' standoff).
    #[default([1.0, 0.8, 0.6, 0.45, 0.32])]
    #[schemars(inner(range(max = 1.0)), extend("exclusiveMinimum" = 0.0))]
    pub approach_shares: [f64; 5],
    /// At the approach pose the robot should turn in place: its footprint radius plus this
    /// clear of obstacles.
    #[default(0.01)]
    #[schemars(range(min = 0.0, max = 1e3), extend("unit" = "m"))]
    pub turn_margin: f64,
    /// MoveAway! backs off until this much beyond the standoff.
    #[default(0.05)]
    #[schemars(range(min = 0.0, max = 1e3), extend("unit" = "m"))]
    pub back_off_margin: f64,
    /// The robot-alone paths of MoveAway! and AlignWithSide! ([`crate::robot_path`]).
    pub motion: RobotMotionConfig,
}

/// How near an obstacle a moving robot, or the object it pushes, may come while getting
/// nearer (m): the coordinator's guard stops it there. A straight approach to contact keeps
/// at least this much all along, or the guard would stall the robot on it.
pub const GUARD_CLEARANCE: f64 = 0.005;

/// `pose` moved `d` metres straight back along its heading.
fn backed_off(pose: Pose2, d: f64) -> Pose2 {
    Pose2 {
        x: pose.x - d * pose.theta.cos(),
        y: pose.y - d * pose.theta.sin(),
        theta: pose.theta,
    }
}

impl Validate for RepositionConfig {
    type Error = Error;
    fn validate(&self) -> Result<(), Error> {
        let positive = |v: f64| v.is_finite() && v > 0.0 && v <= 1e3;
        let bad = |field, problem| Err(Error::Config { field, problem });
        if !positive(self.standoff) {
            return bad("reposition.standoff", "must be in (0, 1000] m");
        }
        if !self
            .approach_shares
            .iter()
            .all(|&s| s.is_finite() && s > 0.0 && s <= 1.0)
        {
            return bad("reposition.approach_shares", "must be in (0, 1]");
        }
        if !(self.turn_margin.is_finite() && (0.0..=1e3).contains(&self.turn_margin)) {
            return bad("reposition.turn_margin", "must be in [0, 1000] m");
        }
        if !(self.back_off_margin.is_finite() && (0.0..=1e3).contains(&self.back_off_margin)) {
            return bad("reposition.back_off_margin", "must be in [0, 1000] m");
        }
        self.motion.validate()
    }
}

impl RepositionConfig {
    /// FarFromObject?: the robot is at least the standoff from the object.
    pub fn far_from_object(&self, robot: Pose2, object: Pose2) -> bool {
        robot.distance(object) >= self.standoff
    }

    /// MoveAway!'s goal: straight back along the robot's heading until past the standoff.
    pub fn move_away_goal(&self, robot: Pose2, object: Pose2) -> Pose2 {
        backed_off(
            robot,
            self.standoff - robot.distance(object) + self.back_off_margin,
        )
    }

    /// Whether a robot (footprint `robot`) in full contact on `contact`'s side of the object
    /// at `object` can back straight off to MoveAway!'s goal, keeping
    /// [`GUARD_CLEARANCE`] all along (checked every `motion.check_step`): the planner's
    /// promise that a side change can begin, as [`RepositionConfig::approach_pose`] is
    /// its promise that it can end. (MoveAway! may find other ways out; this one it always
    /// has.)
    pub fn can_back_off(
        &self,
        contact: &SideContact,
        object: Pose2,
        world: &CollisionWorld,
        robot: &Footprint,
    ) -> bool {
        let at_contact = contact.robot_pose(object);
        let d = at_contact.distance(self.move_away_goal(at_contact, object));
        let n = (d / self.motion.check_step).ceil().clamp(1.0, 1e5) as usize;
        (0..=n).all(|k| {
            let pose = backed_off(at_contact, d * k as f64 / n as f64);
            world.separation(robot, pose, GUARD_CLEARANCE) >= GUARD_CLEARANCE
        })
    }

    /// The aligned pose behind `contact`'s side of the object at `object` from which the
    /// robot (footprint `robot`) drives straight into contact: the first share of the
    /// standoff whose straight approach is free and that leaves room to turn in place,
    /// else the first whose approach is free; `None` if no approach is free.
    pub fn approach_pose(
        &self,
        contact: &SideContact,
        object: Pose2,
        world: &CollisionWorld,
        robot: &Footprint,
    ) -> Option<Pose2> {
        self.approach_poses(contact, object, world, robot)
            .into_iter()
            .next()
    }

    /// Every approach pose of [`RepositionConfig::approach_pose`], best first: the shares
    /// of the standoff with room to turn in place, then the other free ones (a robot that
    /// cannot reach the first, beside a wall, may reach another).
    pub fn approach_poses(
        &self,
        contact: &SideContact,
        object: Pose2,
        world: &CollisionWorld,
        robot: &Footprint,
    ) -> Vec<Pose2> {
        let at_contact = contact.robot_pose(object);
        let back = |d: f64| backed_off(at_contact, d);
        // Checked all along the approach, every `motion.check_step`.
        let free = |d: f64| {
            let n = (d / self.motion.check_step).ceil().max(1.0) as usize;
            (0..=n).all(|k| {
                let pose = back(d * k as f64 / n as f64);
                world.separation(robot, pose, GUARD_CLEARANCE) >= GUARD_CLEARANCE
            })
        };
        let turn = robot.radius() + self.turn_margin;
        let distances = self.approach_shares.map(|share| share * self.standoff);
        let roomy = |d: f64| world.point_clearance_within(back(d).position(), turn) >= turn;
        let free: Vec<f64> = distances.into_iter().filter(|&d| free(d)).collect();
        let (mut first, rest): (Vec<f64>, Vec<f64>) = free.into_iter().partition(|&d| roomy(d));
        first.extend(rest);
        first.into_iter().map(back).collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use push_mechanics::{ObjectShape, PusherGeometry};

    fn contact() -> SideContact {
        SideContact::new(
            &ObjectShape::square(0.09).unwrap(),
            2,
            &PusherGeometry::turtlebot3_burger(),
            0.2,
        )
        .unwrap()
    }

    fn robot() -> Footprint {
        Footprint::robot(&PusherGeometry::turtlebot3_burger()).unwrap()
    }

    #[test]
    fn in_the_open_the_approach_is_the_full_standoff_behind_contact() {
        let world = CollisionWorld::new(-5.0, -5.0, 5.0, 5.0).unwrap();
        let config = RepositionConfig::default();
        let object = Pose2::new(0.0, 0.0, 0.0).unwrap();
        let p = config
            .approach_pose(&contact(), object, &world, &robot())
            .unwrap();
        let at = contact().robot_pose(object);
        assert!((at.distance(p) - 0.25).abs() < 1e-12);
        assert_eq!(p.theta, at.theta);
    }

    #[test]
    fn near_a_wall_the_approach_shortens_and_with_no_room_there_is_none() {
        let config = RepositionConfig::default();
        let object = Pose2::new(0.0, 0.0, 0.0).unwrap();
        // Contact pose at x = −0.08 facing +x; the footprint reaches 0.105 m behind the
        // axle, its radius is 0.138 m. A wall up to x = −0.42: 0.25 and 0.20 m back do not
        // fit or leave no room to turn, 0.15 m does. A wall up to −0.25: not even 8 cm fit.
        let at = contact().robot_pose(object);
        for (wall, expected) in [(-0.42, Some(0.6 * 0.25)), (-0.25, None)] {
            let mut world = CollisionWorld::new(-5.0, -5.0, 5.0, 5.0).unwrap();
            world
                .add_obstacle(
                    push_mechanics::ConvexPolygon::rectangle(-1.0, -1.0, wall, 1.0).unwrap(),
                )
                .unwrap();
            let p = config.approach_pose(&contact(), object, &world, &robot());
            match expected {
                Some(d) => assert!((at.distance(p.unwrap()) - d).abs() < 1e-12, "{p:?}"),
                None => assert!(p.is_none(), "{p:?}"),
            }
        }
    }

    #[test]
    fn a_robot_backs_off_only_where_the_way_back_is_free() {
        let config = RepositionConfig::default();
        let object = Pose2::new(0.0, 0.0, 0.0).unwrap();
        // In contact at x = −0.08, the footprint reaching 0.105 m behind the axle: backing
        // 0.22 m to MoveAway!'s goal (0.30 m from the object) needs the floor clear to
        // x = −0.405, and 5 mm more.
        for (wall, free) in [(-0.42, true), (-0.40, false)] {
            let mut world = CollisionWorld::new(-5.0, -5.0, 5.0, 5.0).unwrap();
            world
                .add_obstacle(
                    push_mechanics::ConvexPolygon::rectangle(-1.0, -1.0, wall, 1.0).unwrap(),
                )
                .unwrap();
            assert_eq!(
                config.can_back_off(&contact(), object, &world, &robot()),
                free,
                "wall at {wall}"
            );
        }
    }

    #[test]
    fn move_away_backs_off_past_the_standoff() {
        let config = RepositionConfig::default();
        let object = Pose2::new(0.0, 0.0, 0.0).unwrap();
        let robot = Pose2::new(-0.08, 0.0, 0.0).unwrap();
        assert!(!config.far_from_object(robot, object));
        let g = config.move_away_goal(robot, object);
        assert!(config.far_from_object(g, object));
        assert!((g.x + 0.30).abs() < 1e-12 && g.y == 0.0);
    }

    #[test]
    fn settings_are_validated() {
        assert!(RepositionConfig::default().validate().is_ok());
        for bad in [
            RepositionConfig {
                standoff: f64::NAN,
                ..Default::default()
            },
            RepositionConfig {
                approach_shares: [1.0, 0.0, 0.5, 0.5, 0.5],
                ..Default::default()
            },
            RepositionConfig {
                motion: RobotMotionConfig {
                    resolution: 0.0,
                    ..Default::default()
                },
                ..Default::default()
            },
        ] {
            assert!(bad.validate().is_err());
        }
    }
}

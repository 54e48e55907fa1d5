//! Whether a side can be taken up: by the robot driving there, or from a free approach.

use super::Planner;
use push_mechanics::{normalize_angle, Pose2, Vector2};

impl Planner {
    pub(super) fn robot_at(&self, object_position: Vector2<f64>, heading: f64, m: usize) -> Pose2 {
        self.contact(m).model().robot_pose(Pose2 {
            x: object_position.x,
            y: object_position.y,
            theta: normalize_angle(heading),
        })
    }

    /// Can the robot alone reach full contact in mode `to` with the object at `object`?
    /// The tree's AlignWithSide! drives to the same approach pose.
    pub(super) fn can_reposition(&self, object: Pose2, to: usize) -> bool {
        self.config
            .reposition
            .approach_pose(self.contact(to), object, &self.world, &self.robot)
            .is_some()
    }

    /// Can the robot, pushing in mode `from` with the object at `object`, leave it (back
    /// straight off) and reach full contact in mode `to`?
    pub(super) fn can_change_contact(&self, object: Pose2, from: usize, to: usize) -> bool {
        let r = &self.config.reposition;
        r.can_back_off(self.contact(from), object, &self.world, &self.robot)
            && self.can_reposition(object, to)
    }

    /// Whether mode `to` can be taken up: by a robot at `robot` driving there, or, with no
    /// robot given, from a free approach pose (a robot's path to one implies it is free).
    pub(super) fn reaches_side(&self, object: Pose2, to: usize, robot: Option<Pose2>) -> bool {
        match robot {
            Some(r) => self.robot_reaches(object, to, r),
            None => self.can_reposition(object, to),
        }
    }

    /// Whether a robot at `robot` can drive alone to the approach pose of mode `to`.
    pub(super) fn robot_reaches(&self, object: Pose2, to: usize, robot: Pose2) -> bool {
        let r = &self.config.reposition;
        let Ok(outline) = self.contact(to).shape().outline_at(object) else {
            return false;
        };
        r.approach_poses(self.contact(to), object, &self.world, &self.robot)
            .into_iter()
            .any(|approach| {
                crate::robot_path(
                    &self.world,
                    &self.robot,
                    Some(&outline),
                    robot,
                    crate::RobotGoal::Pose(approach),
                    &r.motion,
                )
                .is_ok()
            })
    }
}

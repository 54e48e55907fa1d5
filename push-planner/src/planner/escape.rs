//! Escape pushes: a short push out of a pose no plan leaves.

use super::primitives::along_arc;
use super::{ManipulationPlan, Planner, Target};
use crate::{DubinsPath, Error, NoPlan};
use push_mechanics::{normalize_angle, Pose2, ReferenceTrajectory};

/// Most plans [`Planner::escape_push`] tries from the ends of escape pushes.
pub const MAX_ESCAPE_PLANS: usize = 20;

impl Planner {
    /// A plan that starts with an escape push, for a pose no plan leaves (a box shoved
    /// against a wall, or turned across a corridor, with no room to turn it at the pushing
    /// radius along the path): for each contact with a free approach, pushes of 50, 40, 30, 20
    /// and 10 cm, straight or turning either way at the pushing radius, whose robot and
    /// object stay free, taken in order of the room (clearance) they leave the object's
    /// centre; the first from whose end [`Planner::plan_for_robot`] succeeds, for the robot
    /// where the push leaves it (so that it can drive to the next push's side), is that push
    /// followed by the plan (at most [`MAX_ESCAPE_PLANS`] plans are tried).
    /// [`NoPlan::Cornered`] if no such push leaves the object more room than it has (none
    /// could lead out), else [`NoPlan::NoEscapePush`] if none leads on.
    pub fn escape_push(&self, object: Pose2, target: Target) -> Result<ManipulationPlan, Error> {
        self.escape_push_with(object, target, None)
    }

    /// [`Planner::escape_push`] for a robot at `robot` (world frame): only pushes of a side
    /// it can drive to from there.
    pub fn escape_push_for_robot(
        &self,
        object: Pose2,
        target: Target,
        robot: Pose2,
    ) -> Result<ManipulationPlan, Error> {
        self.escape_push_with(object, target, Some(robot.validated()?))
    }

    pub(super) fn escape_push_with(
        &self,
        object: Pose2,
        target: Target,
        robot: Option<Pose2>,
    ) -> Result<ManipulationPlan, Error> {
        let object = object.validated()?;
        let mut candidates: Vec<(f64, usize, DubinsPath, ReferenceTrajectory, Pose2, Pose2)> =
            Vec::new();
        let mut reachable = 0;
        for s in 0..self.modes.len() {
            if !self.reaches_side(object, s, robot) {
                continue;
            }
            reachable += 1;
            let offset = self.contact(s).heading_offset();
            let heading = object.theta + offset;
            let start = self.robot_at(object.position(), heading, s);
            for turn in [0.0, 1.0, -1.0] {
                for length in [0.5, 0.4, 0.3, 0.2, 0.1] {
                    let end = along_arc(start, self.radius, turn, length);
                    let Ok(path) = DubinsPath::shortest(start, end, self.radius) else {
                        continue;
                    };
                    if self.push_collides(s, &path, false) {
                        continue;
                    }
                    let Ok(trajectory) = self.timed(&[path], s, 0) else {
                        continue;
                    };
                    let last = trajectory.last().state;
                    let to = Pose2 {
                        theta: normalize_angle(last.theta - offset),
                        ..last
                    };
                    let room = self.world.point_clearance_within(to.position(), 1.0);
                    let robot = self.robot_at(last.position(), last.theta, s);
                    candidates.push((room, s, path, trajectory, to, robot));
                }
            }
        }
        // Most room first (a stable sort: ties keep the side, turn and length order).
        candidates.sort_by(|a, b| b.0.total_cmp(&a.0));
        let clearance = self.world.point_clearance_within(object.position(), 1.0);
        let best = candidates.first().map_or(0.0, |c| c.0);
        if best <= clearance {
            return Err(NoPlan::Cornered {
                clearance,
                modes: reachable,
                best,
            }
            .into());
        }
        for (_, mode, path, trajectory, to, robot) in candidates.into_iter().take(MAX_ESCAPE_PLANS)
        {
            // The rest starts with a side the robot can reach from where the push leaves it.
            let Ok(mut rest) = self.plan_or_place(to, target, Some(robot)) else {
                continue;
            };
            rest.actions.insert(0, self.action(mode, 0, trajectory));
            rest.object_path.insert(0, object.position());
            rest.length += path.length();
            rest.side_changes = rest.actions.len() - 1;
            return Ok(rest);
        }
        Err(NoPlan::NoEscapePush { clearance }.into())
    }
}

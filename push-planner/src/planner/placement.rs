//! The final placement push: a box to be put down near a wall or in a corner, where the
//! guide's pushes cannot arrive (turning in at the pushing radius needs room the wall
//! takes), is first brought to a pose in the open short of the target and then pushed
//! straight in, by whichever side fits, as close to the wall as the robot's and the box's
//! footprints allow.

use super::{ManipulationPlan, Planner, Target};
use crate::{DubinsPath, Error, NoPlan};
use push_mechanics::{normalize_angle, Pose2, Vector2};
use std::f64::consts::FRAC_PI_4;

/// Lengths of the final straight push tried (m), shortest first: room enough to square the
/// box on the bumper, little enough to fit between obstacles.
pub const PLACEMENT_LENGTHS: [f64; 3] = [0.25, 0.4, 0.6];

/// Most plans to a pre-placement pose one placement tries.
pub const MAX_PLACEMENT_PLANS: usize = 12;

impl Planner {
    /// [`Planner::plan_layers`], and where its pushes cannot reach a tight target (one
    /// nearer obstacles than the path's clearance), a plan that ends with a final
    /// placement push, and failing that the lattice's pushes into it; the first error if
    /// none reaches it. (The placement comes first at a tight target: a box squared on the
    /// bumper by a straight push is put down more surely than by a turn into the gap.)
    pub(super) fn plan_or_place(
        &self,
        object: Pose2,
        target: Target,
        robot: Option<Pose2>,
    ) -> Result<ManipulationPlan, Error> {
        if !self.is_tight(target.position()) {
            return self.plan_layers(object, target, robot, true);
        }
        match self.plan_layers(object, target, robot, false) {
            Err(Error::NoPlan(
                why @ (NoPlan::NoSideSequence { .. }
                | NoPlan::SearchBudget { .. }
                | NoPlan::NoGuidePath { .. }),
            )) => self
                .placement(object, target, robot)
                .map(Ok)
                .unwrap_or_else(|| match why {
                    NoPlan::NoSideSequence { .. } => self.plan_layers(object, target, robot, true),
                    why => Err(Error::NoPlan(why)),
                }),
            result => result,
        }
    }

    fn is_tight(&self, p: Vector2<f64>) -> bool {
        let full = self.config.clearance;
        self.world.point_clearance_within(p, full) < full
    }

    /// A plan to a pre-placement pose, then a straight push from it to the target: for
    /// every contact and every heading the target allows (a position target: every eighth
    /// of a turn and square to the wall beside it; a pose target: its own), each of
    /// [`PLACEMENT_LENGTHS`], a push whose robot and box stay free, from a pose whose side
    /// the robot can take up; tried in order of the room around the pre-placement pose, at
    /// most [`MAX_PLACEMENT_PLANS`] plans.
    fn placement(
        &self,
        object: Pose2,
        target: Target,
        robot: Option<Pose2>,
    ) -> Option<ManipulationPlan> {
        let goal = target.position();
        let mut candidates: Vec<(f64, usize, DubinsPath, Pose2)> = Vec::new();
        for m in 0..self.modes.len() {
            let offset = self.contact(m).heading_offset();
            let headings: Vec<f64> = match target {
                Target::Pose(p) => vec![p.theta + offset],
                Target::Position(_) => (0..8)
                    .map(|k| k as f64 * FRAC_PI_4)
                    .chain(self.square_to_obstacles(goal))
                    .collect(),
            };
            for heading in headings {
                let end = self.robot_at(goal, heading, m);
                for length in PLACEMENT_LENGTHS {
                    let (sin, cos) = end.theta.sin_cos();
                    let start = Pose2 {
                        x: end.x - cos * length,
                        y: end.y - sin * length,
                        ..end
                    };
                    let Ok(path) = DubinsPath::shortest(start, end, self.radius) else {
                        continue;
                    };
                    if self.push_collides(m, &path, true) {
                        continue;
                    }
                    let direction = Vector2::new(cos, sin);
                    let pre = Pose2 {
                        x: goal.x - direction.x * length,
                        y: goal.y - direction.y * length,
                        theta: normalize_angle(heading - offset),
                    };
                    if !self.can_reposition(pre, m) {
                        continue;
                    }
                    let room = self.world.point_clearance_within(pre.position(), 1.0);
                    candidates.push((room, m, path, pre));
                    break; // the shortest push that fits, for this contact and heading
                }
            }
        }
        // Most room first (a stable sort: ties keep the contact and heading order); one
        // plan per pre-placement pose (contacts of one side share it).
        candidates.sort_by(|a, b| b.0.total_cmp(&a.0));
        let key = |p: Pose2| [p.x, p.y, p.theta].map(|v| (v * 1e4).round() as i64);
        let mut tried = Vec::new();
        candidates.retain(|c| {
            let k = key(c.3);
            let new = !tried.contains(&k);
            tried.push(k);
            new
        });
        for (_, m, path, pre) in candidates.into_iter().take(MAX_PLACEMENT_PLANS) {
            let Ok(mut plan) = self.plan_layers(object, Target::Pose(pre), robot, true) else {
                continue;
            };
            let Ok(trajectory) = self.timed(&[path], m, 0) else {
                continue;
            };
            if plan.actions.last().map(|a| a.contact) != Some(m) {
                plan.side_changes += 1;
            }
            plan.actions.push(self.action(m, 0, trajectory));
            plan.object_path.push(goal);
            plan.length += path.length();
            return Some(plan);
        }
        None
    }

    /// Headings square to the obstacle beside `p` (rad), where there is one: into it,
    /// along it both ways, and away from it.
    pub(super) fn square_to_obstacles(&self, p: Vector2<f64>) -> Vec<f64> {
        self.away_from_obstacles(p)
            .into_iter()
            .flat_map(|away| (0..4).map(move |k| away + k as f64 * std::f64::consts::FRAC_PI_2))
            .map(normalize_angle)
            .collect()
    }
}

//! The two layers in turn for one plan: the start and target checked, the guide's path,
//! then the A* layer's passes (centred contacts, off centre, the lattice, sliding turns).

use super::{Deadline, ManipulationPlan, Planner, Target, MAX_WAYPOINTS};
use crate::{Blocker, Error, NoPlan, Placement};
use push_mechanics::{Pose2, Vector2};
#[cfg(feature = "tracing")]
use std::time::Instant;

impl Planner {
    /// The guide, then the A* layer; with `lattice`, its pushes off the guide where the
    /// joins are stuck.
    pub(super) fn plan_layers(
        &self,
        object: Pose2,
        target: Target,
        robot: Option<Pose2>,
        lattice: bool,
    ) -> Result<ManipulationPlan, Error> {
        let began = Deadline::start(self.config.deadline);
        let object = object.validated()?;
        let b = self.world.bounds();
        let inside = |p: Vector2<f64>| p.x > b[0] && p.x < b[2] && p.y > b[1] && p.y < b[3];
        let position = [object.x, object.y];
        if !inside(object.position()) {
            return Err(Error::StartInvalid(Placement::OutsideMap {
                position,
                bounds: b,
            }));
        }
        if self.world.collides(&self.object, object) {
            let blocker = self
                .world
                .what_collides(&self.object, object)
                .unwrap_or(Blocker::MapEdge);
            return Err(Error::StartInvalid(Placement::InCollision {
                position,
                blocker,
            }));
        }
        self.check_target(target)?;
        let goal = target.position();
        // For the log only: never decides anything.
        #[cfg(feature = "tracing")]
        let timer = Instant::now();
        // The straight line bounds the path from below: refuse a push too long to plan
        // before searching for it.
        let reach = (goal - object.position()).norm() / self.config.waypoint_spacing;
        if reach > MAX_WAYPOINTS as f64 {
            return Err(Error::TooLarge {
                what: "pushing path (waypoints)",
                size: reach,
                limit: MAX_WAYPOINTS,
            });
        }
        let asked = self.asked_between(object.position(), goal)?;
        let guide = self.guide_path(object.position(), goal, &asked, began)?;
        let (tree, iterations) = (guide.tree, guide.iterations);
        let waypoints = self.shortcut(&guide.path, &asked)?;
        #[cfg(feature = "tracing")]
        tracing::debug!(
            iterations,
            nodes = tree.len() + 1,
            waypoints = waypoints.len(),
            elapsed_us = timer.elapsed().as_micros() as u64,
            "guide path (layer 1)"
        );
        #[cfg(feature = "tracing")]
        let timer = Instant::now();
        // Centred contacts first; off-centre ones too where the centred search has no plan
        // (not where it ran out of budget or time: a larger search would too); then, still
        // without a plan, the lattice's free end poses from where the joins are stuck, and
        // last the sliding turns among them.
        let centred: Vec<usize> = (0..self.modes.len())
            .filter(|&m| self.modes[m].lateral() == 0.0)
            .collect();
        let all: Vec<usize> = (0..self.modes.len()).collect();
        let search = |modes: &[usize], lattice: bool, turns: bool| {
            self.search(
                object, target, &waypoints, robot, began, modes, lattice, turns,
            )
        };
        let mut result = search(&centred, false, false);
        if matches!(
            result,
            Err(Error::NoPlan(
                NoPlan::NoSideSequence { .. } | NoPlan::NoStartingSide
            ))
        ) && all.len() > centred.len()
        {
            result = search(&all, false, false);
        }
        if matches!(result, Err(Error::NoPlan(NoPlan::NoSideSequence { .. })))
            && lattice
            && self.config.lattice_reach > 0.0
        {
            result = search(&all, true, false);
            // Still none: sliding turns too, where a sticking push has no room to turn.
            if matches!(result, Err(Error::NoPlan(NoPlan::NoSideSequence { .. })))
                && self.config.sliding_turn_radius.is_some()
            {
                result = search(&all, true, true);
            }
        }
        let (actions, length, side_changes) = result?;
        #[cfg(feature = "tracing")]
        tracing::debug!(
            actions = actions.len(),
            sides = ?actions.iter().map(|a| a.side).collect::<Vec<_>>(),
            side_changes,
            elapsed_us = timer.elapsed().as_micros() as u64,
            "A* pushes (layer 2)"
        );
        Ok(ManipulationPlan {
            actions,
            object_path: waypoints,
            tree,
            length,
            side_changes,
            iterations,
        })
    }
}

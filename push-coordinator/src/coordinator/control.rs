//! The control period's work: the obstacles followed, the MPC solved, the command chosen
//! behind the guard.

use super::Coordinator;
use crate::blackboard::Mode;
use crate::config::{CoordinatorConfig, FeasibilityCondition};
use crate::events::CoordinatorEvent;
use crate::latency;
use crate::safety::SafetyCause;
use crate::{Error, Obstacles, Stamped};
use push_mechanics::{proper_contact, ConvexPolygon, Pose2, Unicycle};
use push_mpc::{LtvMpc, MpcConfig};
use push_planner::{CollisionWorld, FeasibilityChecker, Planner};
use std::time::Duration;

impl Coordinator {
    /// Records a command sent now (as the base receives it), for the latency compensation.
    pub(super) fn sent(&mut self, u: Unicycle) {
        let c = &self.bb.config;
        let keep = c.max_pose_age.saturating_add(c.control_period);
        self.commands
            .record(self.step_now, self.robot.limited(u), keep);
    }

    /// The measured poses, predicted to `now` with `latency_compensation` (the object
    /// carried only while the robot pushes it in proper contact on the action's side).
    pub(super) fn at_control_instant(
        &self,
        robot: Stamped<Pose2>,
        object: Stamped<Pose2>,
        now: Duration,
    ) -> (Pose2, Pose2) {
        if !self.bb.config.latency_compensation {
            return (robot.value, object.value);
        }
        let bb = &self.bb;
        let pushed = |r: Pose2, o: Pose2| {
            bb.mode == Mode::Push
                && bb.contact().is_some_and(|c| {
                    proper_contact(r, o, c.shape(), c.side(), c.pusher(), bb.config.contact)
                        .is_ok_and(|p| p.is_proper())
                })
        };
        latency::predict(&self.commands, robot, object, now, pushed)
    }

    /// Rereads the obstacles when their version changed: a new world for the planner,
    /// Alg. 1 and the MPC. If the change blocks the object, the robot, the rest of the plan
    /// or the robot's current move, the robot stops and the tree replans. A set that cannot
    /// be used (a bad polygon) is a safety stop until a usable version comes.
    pub(super) fn follow_obstacles(&mut self) -> Result<(), SafetyCause> {
        let version = self.obstacles.version();
        if version == self.obstacles_version {
            return Ok(());
        }
        let unusable = |e: push_planner::Error| SafetyCause::ObstaclesUnusable {
            reason: e.to_string(),
        };
        let world = world_of(&*self.obstacles).map_err(unusable)?;
        let planner = Planner::new(&self.bb.contacts, world.clone(), self.bb.config.planner)
            .map_err(unusable)?;
        self.obstacles_version = version;
        self.bb.world = world;
        self.bb.planner = planner;
        let blocked = self.bb.blocked_by_obstacles();
        if blocked {
            self.bb.way_blocked = true;
            self.bb.mode = Mode::Idle;
        }
        self.bb.events.push(CoordinatorEvent::ObstaclesChanged {
            version,
            blocks_plan: blocked,
        });
        Ok(())
    }

    /// The command for this control period; `Ok(None)` means an ordinary stop.
    pub(super) fn control(&mut self) -> Result<Option<Unicycle>, SafetyCause> {
        let bb = &mut self.bb;
        // The MPC runs while pushing, and whenever a plan exists if its prediction decides
        // feasibility.
        // (Not for a sliding turn: its model is not the MPC's.)
        let wanted = (bb.mode == Mode::Push
            || bb.config.feasibility != FeasibilityCondition::Dubins)
            && bb.sliding_turn().is_none();
        let start = match bb.push {
            Some(_) => bb.tracked_index(),
            None => bb
                .reference()
                .zip(bb.pushing_state())
                .map(|(r, s)| r.nearest_index(s)),
        };
        // Field access (not `bb.reference()`) keeps the plan's borrow apart from the MPC's.
        let action = bb.plan.as_ref().and_then(|p| p.actions.get(bb.action));
        if let (true, Some(start), Some(action), Some(state)) =
            (wanted, start, action, bb.pushing_state())
        {
            let reference = &action.trajectory;
            if let Some(mpc) = bb.mode().and_then(|m| bb.mpc.get_mut(m)) {
                let window = mpc.window_bounds(state, reference, start);
                let obstacles: Vec<ConvexPolygon> = bb
                    .world
                    .obstacles_near(window, mpc.obstacle_reach())
                    .into_iter()
                    .cloned()
                    .collect();
                match mpc.solve(state, reference, start, &obstacles) {
                    Ok(sol) => bb.solution = Some((bb.now, sol)),
                    Err(e) => {
                        bb.solution = None;
                        if bb.mode == Mode::Push {
                            return Err(SafetyCause::ControllerFailed {
                                reason: e.to_string(),
                            });
                        }
                    }
                }
            }
        }
        let (robot, tolerance) = (bb.robot, bb.config.waypoints);
        let u = match &mut bb.mode {
            Mode::Idle => return Ok(None),
            Mode::Push => {
                // The object knocked off the bumper: stop now rather than chase it.
                if bb.contact_broken() {
                    return Ok(None);
                }
                // A sliding turn drives its arc at the reference's speed; a push, the MPC's.
                let u = match bb.sliding_turn() {
                    Some((direction, radius, _)) => bb.reference().map(|r| {
                        let v = r.samples()[0].u.v;
                        Unicycle::new(v, direction.sign() * v / radius)
                    }),
                    None => bb.solution.as_ref().map(|(_, s)| s.command),
                };
                if u.is_some_and(|u| bb.drives_into_obstacle(u) || bb.pushes_into_obstacle(u)) {
                    bb.push_blocked();
                    return Ok(None);
                }
                return Ok(u);
            }
            Mode::Drive { goals, next, .. } => {
                self.pose_controller.follow(robot, goals, next, tolerance)
            }
        };
        // A command that would take the robot into an obstacle is not sent; the move ends
        // here and its leaf plans a new path from where the robot is.
        if u.is_some_and(|u| bb.drives_into_obstacle(u)) {
            if let Mode::Drive { goals, next, .. } = &mut bb.mode {
                *next = goals.len();
            }
            return Ok(None);
        }
        Ok(u)
    }
}

/// The collision world of `obstacles`' bounds and polygons.
pub(super) fn world_of(obstacles: &dyn Obstacles) -> Result<CollisionWorld, push_planner::Error> {
    let b = obstacles.bounds();
    let mut world = CollisionWorld::new(b[0], b[1], b[2], b[3])?;
    for o in obstacles.obstacles() {
        world.add_obstacle(o)?;
    }
    Ok(world)
}

/// Alg. 1 and the MPC for each contact the planner may push with.
pub(super) fn models(
    planner: &Planner,
    config: &CoordinatorConfig,
) -> Result<(Vec<FeasibilityChecker>, Vec<LtvMpc>), Error> {
    let checkers = planner
        .contact_modes()
        .iter()
        .map(|c| FeasibilityChecker::new(c, planner.radius(), config.dubins))
        .collect::<Result<_, _>>()?;
    let mpc = planner
        .contact_modes()
        .iter()
        .map(|c| {
            MpcConfig::builder()
                .settings(config.mpc.clone())
                .pushing(c)
                .build()
                .and_then(LtvMpc::new)
        })
        .collect::<Result<_, _>>()?;
    Ok((checkers, mpc))
}

//! The paper's action leaves as small adapters: each reads the blackboard, calls a domain
//! function (the planner, the repositioning model, the contact model) and sets the mode the
//! control loop carries out.

use crate::blackboard::{Blackboard, Mode, PushProgress};
use crate::config::PlanningMode;
use crate::events::CoordinatorEvent;
use bt_core::{Action, Status};
use push_mechanics::{normalize_angle, Pose2};
use push_planner::{robot_path, ManipulationPlan, RobotGoal, GUARD_CLEARANCE};
use std::sync::mpsc;
use std::time::Duration;

/// The leaves' names, as in the paper's Fig. 6.
pub mod names {
    /// ObjectAtTarget?
    pub const OBJECT_AT_TARGET: &str = "ObjectAtTarget?";
    /// ReferenceFeasible?
    pub const REFERENCE_FEASIBLE: &str = "ReferenceFeasible?";
    /// ComputePlan!
    pub const COMPUTE_PLAN: &str = "ComputePlan!";
    /// ProperContact?
    pub const PROPER_CONTACT: &str = "ProperContact?";
    /// FarFromObject?
    pub const FAR_FROM_OBJECT: &str = "FarFromObject?";
    /// MoveAway!
    pub const MOVE_AWAY: &str = "MoveAway!";
    /// AlignWithSide!
    pub const ALIGN_WITH_SIDE: &str = "AlignWithSide!";
    /// MoveInContact!
    pub const MOVE_IN_CONTACT: &str = "MoveInContact!";
    /// PushAlongTrajectory!
    pub const PUSH: &str = "PushAlongTrajectory!";
    /// EscapePush! (not in the paper: the recovery tree's last resort when planning fails).
    pub const ESCAPE_PUSH: &str = "EscapePush!";
    /// Every leaf, in the tree's order.
    pub const ALL: [&str; 10] = [
        OBJECT_AT_TARGET,
        REFERENCE_FEASIBLE,
        COMPUTE_PLAN,
        ESCAPE_PUSH,
        PROPER_CONTACT,
        FAR_FROM_OBJECT,
        MOVE_AWAY,
        ALIGN_WITH_SIDE,
        MOVE_IN_CONTACT,
        PUSH,
    ];
}

/// ComputePlan! (and, with `escape`, EscapePush!): the planner from the object's current
/// pose once it has come to rest, inline or on a thread; one attempt per start. Planning
/// again after a failure is the tree's business (a `RetryUntilSuccessful` above it, see
/// [`recovery_tree`](crate::recovery_tree)): an attempt after a failure reseeds the
/// RRT* guide, when chosen (`planner.seed + failures`). EscapePush! seeks a plan that starts with an escape push
/// (`Planner::escape_push`), at most `escape_pushes` in a row before an ordinary plan
/// succeeds.
#[derive(Default)]
pub(crate) struct ComputePlan {
    /// Whether this is EscapePush!.
    pub escape: bool,
    pub pending: Option<mpsc::Receiver<Result<ManipulationPlan, push_planner::Error>>>,
    /// Since when it waits for the object to come to rest (`None`: not waiting).
    pub waiting: Option<Duration>,
}

impl ComputePlan {
    /// EscapePush!.
    pub(crate) fn escape() -> Self {
        ComputePlan {
            escape: true,
            ..ComputePlan::default()
        }
    }

    fn name(&self) -> &'static str {
        if self.escape {
            names::ESCAPE_PUSH
        } else {
            names::COMPUTE_PLAN
        }
    }

    /// Starts planning from the object's current pose.
    fn launch(&mut self, bb: &mut Blackboard) {
        let (tx, rx) = mpsc::channel();
        let failures = bb.recovery.failed_plans;
        let planner = if failures == 0 {
            bb.planner.clone()
        } else {
            let seed = bb.planner.config().seed.wrapping_add(u64::from(failures));
            bb.planner.reseeded(seed)
        };
        let (object, target, robot, escape) =
            (bb.resting_object(), bb.target, bb.robot, self.escape);
        let work = move || match escape {
            true => planner.escape_push_for_robot(object, target, robot),
            false => planner.plan_for_robot(object, target, robot),
        };
        match bb.config.planning {
            PlanningMode::Deterministic => {
                let _ = tx.send(work());
            }
            PlanningMode::Background => {
                std::thread::spawn(move || {
                    let _ = tx.send(work());
                });
            }
        }
        self.pending = Some(rx);
    }
}

impl Action<Blackboard> for ComputePlan {
    fn on_start(&mut self, bb: &mut Blackboard) -> Status {
        bb.mode = Mode::Idle;
        self.pending = None;
        let r = &bb.recovery;
        if self.escape {
            // A way out is sought only where no plan was found (a start the planner refuses,
            // or a target it cannot reach, has none), and not for ever.
            let why = if !r.last_was_no_plan {
                Some(String::new())
            } else if r.escapes >= bb.config.escape_pushes {
                Some(format!(
                    "; no more escape pushes ({} in a row)",
                    bb.config.escape_pushes
                ))
            } else {
                None
            };
            if let Some(why) = why {
                let reason = format!("{}{why}", r.last_failure);
                return bb.fail(names::ESCAPE_PUSH, reason);
            }
        } else if r.failed_plans == 0 {
            bb.events.push(CoordinatorEvent::Replan {
                previous: bb.plan_version,
                reason: bb
                    .infeasibility()
                    .unwrap_or(crate::events::ReplanReason::PlanExhausted),
            });
        }
        // A box still sliding (after a shove, in a hand) is planned from once it stops.
        self.waiting = Some(bb.now);
        self.on_running(bb)
    }

    fn on_running(&mut self, bb: &mut Blackboard) -> Status {
        if let Some(since) = self.waiting {
            if !bb.object_at_rest() && bb.now.saturating_sub(since) < bb.config.rest_wait {
                return Status::Running;
            }
            self.waiting = None;
            self.launch(bb);
            // Planning inline delivers on the next tick, as planning on a thread would.
            return Status::Running;
        }
        let Some(rx) = &self.pending else {
            return bb.fail(self.name(), "no planning under way");
        };
        match rx.try_recv() {
            Ok(Ok(plan)) => {
                self.pending = None;
                bb.plan_version += 1;
                bb.events.push(CoordinatorEvent::PlanReady {
                    version: bb.plan_version,
                    actions: plan.actions.len(),
                });
                let r = &mut bb.recovery;
                r.failed_plans = 0;
                if self.escape {
                    r.escapes += 1;
                    bb.events.push(CoordinatorEvent::EscapePush {
                        side: plan.actions[0].side,
                        length: escape_length(&plan),
                    });
                } else {
                    r.escapes = 0;
                }
                bb.plan = Some(plan);
                bb.plan_exhausted = false;
                bb.way_blocked = false;
                bb.side_unreachable = false;
                bb.realign = false;
                bb.recovery.blocked_pushes = 0;
                bb.recovery.push_blocked = false;
                bb.action = 0;
                bb.push = None;
                bb.solution = None;
                Status::Success
            }
            Ok(Err(e)) => {
                self.pending = None;
                let reason = e.to_string();
                let r = &mut bb.recovery;
                r.failed_plans += 1;
                let attempt = r.failed_plans;
                let reason = if self.escape {
                    format!("{}; {reason} (after {attempt} attempts)", r.last_failure)
                } else {
                    r.last_failure = reason.clone();
                    r.last_was_no_plan = matches!(e, push_planner::Error::NoPlan(_));
                    format!("{reason} (after {attempt} attempts)")
                };
                bb.events.push(CoordinatorEvent::PlanFailed {
                    attempt,
                    reason: reason.clone(),
                    error: e,
                });
                bb.fail(self.name(), reason)
            }
            Err(mpsc::TryRecvError::Empty) => Status::Running,
            Err(mpsc::TryRecvError::Disconnected) => {
                bb.fail(self.name(), "the planning thread ended without a result")
            }
        }
    }

    fn on_halted(&mut self, bb: &mut Blackboard) {
        // The planner cannot be interrupted; its thread ends within its iteration budget and
        // the result, arriving on a dropped channel, is discarded.
        self.pending = None;
        // Replanning was abandoned (the plan became feasible again): the next starts afresh.
        bb.recovery.failed_plans = 0;
    }
}

/// How far the first (straight, escape) push of `plan` moves the object (m).
fn escape_length(plan: &ManipulationPlan) -> f64 {
    let samples = plan.actions[0].trajectory.samples();
    match (samples.first(), samples.last()) {
        (Some(a), Some(b)) => (b.state.position() - a.state.position()).norm(),
        _ => 0.0,
    }
}

/// Where a repositioning move goes, from the blackboard (an error: why it cannot go).
pub(crate) type Goals = fn(&Blackboard) -> Result<Vec<Pose2>, String>;
/// Whether a move is done, given the goals it drove to.
pub(crate) type Done = fn(&Blackboard, &[Pose2]) -> bool;

/// A repositioning move: drive through goals computed when it starts, aiming again if it
/// arrives without its condition holding (noise, a nudged object).
pub(crate) struct Move {
    pub name: &'static str,
    pub started: Duration,
    pub goals: Goals,
    pub done: Done,
    pub planned: Vec<Pose2>,
}

impl Move {
    pub(crate) fn new(name: &'static str, goals: Goals, done: Done) -> Self {
        Move {
            name,
            started: Duration::ZERO,
            goals,
            done,
            planned: Vec::new(),
        }
    }

    fn drive(&mut self, bb: &mut Blackboard) -> Result<(), String> {
        let goals = (self.goals)(bb)?;
        if goals.is_empty() {
            return Err("no goal to drive to".into());
        }
        self.planned = goals.clone();
        bb.mode = Mode::Drive {
            owner: self.name,
            goals,
            next: 0,
        };
        Ok(())
    }
}

impl Move {
    /// A move that cannot start, go on or arrive. The robot cannot reach the plan's side (no
    /// way out from beside the object, no free approach pose or no path to it, or not there
    /// within `move_timeout`, its approach blocked by the guard: typically after a shove
    /// left the box by a wall):
    /// the plan is judged infeasible, so that ComputePlan! takes over at the next tick
    /// (a new plan may push another side), up to `side_replans` times before a push
    /// starts again (with `recovery` off, as in the paper, at once); any other reason fails
    /// the leaf.
    fn cannot_move(&mut self, bb: &mut Blackboard, why: String) -> Status {
        let reachable_side_missing = bb.contact().is_some();
        let r = &mut bb.recovery;
        if bb.config.recovery
            && reachable_side_missing
            && r.unreachable_sides < bb.config.side_replans
        {
            r.unreachable_sides += 1;
            bb.side_unreachable = true;
            bb.mode = Mode::Idle;
            return Status::Running;
        }
        bb.fail(self.name, why)
    }
}

impl Action<Blackboard> for Move {
    fn on_start(&mut self, bb: &mut Blackboard) -> Status {
        self.started = bb.now;
        if self.name == names::ALIGN_WITH_SIDE {
            // A blocked push's realignment is under way: contact counts again once made.
            bb.realign = false;
        }
        match self.drive(bb) {
            Ok(()) => Status::Running,
            Err(why) => self.cannot_move(bb, why),
        }
    }
    fn on_running(&mut self, bb: &mut Blackboard) -> Status {
        if (self.done)(bb, &self.planned) {
            bb.mode = Mode::Idle;
            return Status::Success;
        }
        if bb.now.saturating_sub(self.started) > bb.config.move_timeout {
            bb.mode = Mode::Idle;
            let limit = bb.config.move_timeout.as_secs_f64();
            return self.cannot_move(
                bb,
                format!("did not arrive within move_timeout ({limit} s)"),
            );
        }
        let exhausted = match &bb.mode {
            Mode::Drive { goals, next, owner } => *owner != self.name || *next >= goals.len(),
            _ => true,
        };
        if exhausted && !bb.side_unreachable {
            if let Err(why) = self.drive(bb) {
                return self.cannot_move(bb, why);
            }
        }
        Status::Running
    }
    fn on_halted(&mut self, bb: &mut Blackboard) {
        // Halts come after the branch that took over has started: clear only our own mode.
        if matches!(&bb.mode, Mode::Drive { owner, .. } if *owner == self.name) {
            bb.mode = Mode::Idle;
        }
    }
}

/// A collision-free path for the robot alone to `goal`, the object an obstacle.
fn robot_alone(bb: &Blackboard, goal: RobotGoal) -> Result<Vec<Pose2>, String> {
    let object = bb.object_outline();
    let motion = &bb.config.planner.reposition.motion;
    robot_path(
        &bb.world,
        &bb.robot_footprint,
        object.as_ref(),
        bb.robot,
        goal,
        motion,
    )
    .map_err(|e| e.to_string())
}

/// MoveAway!: back off (or, where that is blocked, any free way) past the standoff. Where
/// the lattice finds no way out (a robot parked closer to a wall than its cells), it backs
/// straight off, as the paper's robot does, if that keeps the guard's clearance (or, nearer
/// than that already, gets no closer; checked every 1 cm); else the lattice's reason.
pub(crate) fn move_away_goals(bb: &Blackboard) -> Result<Vec<Pose2>, String> {
    let r = &bb.config.planner.reposition;
    let away = RobotGoal::AwayFrom {
        point: bb.object.position(),
        distance: r.standoff + r.back_off_margin,
    };
    robot_alone(bb, away).or_else(|why| {
        let goal = r.move_away_goal(bb.robot, bb.object);
        // At most standoff + margin away (MoveAway! runs only nearer than the standoff);
        // capped all the same, so that no pose can make this loop long.
        let steps = (bb.robot.distance(goal) / 0.01).ceil().clamp(1.0, 1000.0) as usize;
        // Never within the guard's clearance of an obstacle, nor closer than the robot
        // already is (regression: near-wall seed 180, a robot turned 0.13 rad towards a
        // wall 3 mm off, backed into it).
        let room = |p: Pose2| bb.world.separation(&bb.robot_footprint, p, GUARD_CLEARANCE);
        let keep = room(bb.robot).min(GUARD_CLEARANCE);
        let free = (0..=steps).all(|k| {
            let f = k as f64 / steps as f64;
            let p = Pose2 {
                x: bb.robot.x + (goal.x - bb.robot.x) * f,
                y: bb.robot.y + (goal.y - bb.robot.y) * f,
                theta: bb.robot.theta,
            };
            room(p) >= keep
        });
        if free {
            Ok(vec![goal])
        } else {
            Err(why)
        }
    })
}

/// AlignWithSide!: round the object to an approach pose behind the current side (the
/// planner promised one exists where it planned the side change): the best the robot has
/// a path to.
pub(crate) fn align_goals(bb: &Blackboard) -> Result<Vec<Pose2>, String> {
    let r = &bb.config.planner.reposition;
    let contact = bb.contact().ok_or("no side to align with")?;
    let mut why = String::from("no free approach to the side");
    for goal in r.approach_poses(contact, bb.resting_object(), &bb.world, &bb.robot_footprint) {
        match robot_alone(bb, RobotGoal::Pose(goal)) {
            Ok(path) => return Ok(path),
            Err(e) => why = e,
        }
    }
    Err(why)
}

pub(crate) fn align_done(bb: &Blackboard, planned: &[Pose2]) -> bool {
    let (distance, heading) = bb.config.align_tolerance;
    planned.last().is_some_and(|g| {
        bb.robot.distance(*g) <= distance
            && normalize_angle(bb.robot.theta - g.theta).abs() <= heading
    })
}

/// MoveInContact!: straight on to the ideal contact pose (the approach was checked free).
pub(crate) fn contact_goals(bb: &Blackboard) -> Result<Vec<Pose2>, String> {
    let contact = bb.contact().ok_or("no side to move into contact with")?;
    Ok(vec![contact.robot_pose(bb.resting_object())])
}

pub(crate) fn contact_done(bb: &Blackboard, _: &[Pose2]) -> bool {
    bb.proper_contact()
}

/// PushAlongTrajectory!: the MPC tracks the current action's reference from the sample
/// nearest the object, by time; the action is done near its last pose, or once the
/// reference's time is overrun by `push_overrun`.
pub(crate) struct Push;

impl Action<Blackboard> for Push {
    fn on_start(&mut self, bb: &mut Blackboard) -> Status {
        let (Some(reference), Some(state)) = (bb.reference(), bb.pushing_state()) else {
            return bb.fail(names::PUSH, "no reference or pushing state");
        };
        bb.push = Some(PushProgress {
            start: reference.nearest_index(state),
            since: bb.now,
        });
        bb.mode = Mode::Push;
        bb.was_pushing_in_contact = true;
        bb.recovery.unreachable_sides = 0;
        self.on_running(bb)
    }

    fn on_running(&mut self, bb: &mut Blackboard) -> Status {
        if bb.push.is_none() {
            // The action just done is followed by one on the same side, still in proper
            // contact: the leaf goes on with it.
            return self.on_start(bb);
        }
        let (Some(reference), Some(p), Some(state)) = (bb.reference(), bb.push, bb.pushing_state())
        else {
            return bb.fail(names::PUSH, "no reference, push or pushing state");
        };
        let end = reference.last();
        let elapsed = bb.now.saturating_sub(p.since).as_secs_f64();
        let remaining = end.t - reference.samples()[p.start].t - elapsed;
        let (distance, heading) = bb.config.push_done;
        let near_end = state.distance(end.state) <= distance
            && normalize_angle(state.theta - end.state.theta).abs() <= heading;
        let at_end = bb.tracked_index().is_some_and(|k| k + 1 >= reference.len());
        let overdue = -remaining > bb.config.push_overrun.as_secs_f64();
        if (at_end && near_end) || overdue {
            bb.events
                .push(CoordinatorEvent::ActionDone { action: bb.action });
            bb.mode = Mode::Idle;
            bb.push = None;
            let actions = bb.plan.as_ref().map_or(0, |p| p.actions.len());
            if bb.action + 1 < actions {
                bb.action += 1;
            } else {
                bb.plan_exhausted = true;
            }
            bb.was_pushing_in_contact = false;
        }
        Status::Running
    }

    fn on_halted(&mut self, bb: &mut Blackboard) {
        if bb.mode == Mode::Push {
            bb.mode = Mode::Idle;
        }
        bb.push = None;
        // (A blocked push is reported as such, not as lost contact.)
        if bb.was_pushing_in_contact && !bb.realign && !bb.proper_contact() && !bb.plan_exhausted {
            bb.events.push(CoordinatorEvent::ContactLost);
        }
        bb.was_pushing_in_contact = false;
    }
}

#[cfg(test)]
mod tests;

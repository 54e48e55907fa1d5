//! MoveAway!, AlignWithSide!, MoveInContact!: the repositioning moves.

use super::names;
use crate::blackboard::{Blackboard, Mode};
use bt_core::{Action, PortMap, Status};
use push_mechanics::Pose2;
use push_planner::{robot_path, RobotGoal, GUARD_CLEARANCE};
use std::time::Duration;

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
    /// The plan it repositions for (`plan`, taken up when it starts); `None` for a move
    /// that needs none (MoveAway!).
    pub ports: Option<PortMap>,
}

impl Move {
    pub(crate) fn new(
        name: &'static str,
        goals: Goals,
        done: Done,
        ports: Option<PortMap>,
    ) -> Self {
        Move {
            name,
            started: Duration::ZERO,
            goals,
            done,
            planned: Vec::new(),
            ports,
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
        if let Some(ports) = &self.ports {
            if let Err(why) = bb.take_up(ports) {
                return bb.fail(self.name, why);
            }
        }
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
    planned
        .last()
        .is_some_and(|g| bb.config.align_tolerance.holds(bb.robot, *g))
}

/// MoveInContact!: straight on to the ideal contact pose (the approach was checked free).
pub(crate) fn contact_goals(bb: &Blackboard) -> Result<Vec<Pose2>, String> {
    let contact = bb.contact().ok_or("no side to move into contact with")?;
    Ok(vec![contact.robot_pose(bb.resting_object())])
}

pub(crate) fn contact_done(bb: &Blackboard, _: &[Pose2]) -> bool {
    bb.in_proper_contact()
}

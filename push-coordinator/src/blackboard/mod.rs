//! The tree's context: the measured poses, the plan and the modes the leaves read and
//! write, and the paper's conditions as one-line calls into the domain crates.

use crate::config::{CoordinatorConfig, FeasibilityCondition};
use crate::events::{CoordinatorEvent, ReplanReason};
use bt_core::PortMap;
use push_mechanics::{
    integrate_arc, normalize_angle, proper_contact, ConvexPolygon, Pose2, PoseTolerance,
    ProperContact, ReferenceTrajectory, SideContact, TurnDirection, Unicycle, Vector2,
};
use push_mpc::{prediction_converges, LtvMpc, MpcSolution};
use push_planner::{
    CollisionWorld, FeasibilityChecker, Footprint, ManipulationPlan, Planner, PushMotion, Target,
};
use std::sync::Arc;
use std::time::Duration;

mod conditions;
mod guard;

/// What the robot is doing between ticks; the control loop turns it into commands.
#[derive(Debug, Clone, PartialEq)]
pub(crate) enum Mode {
    Idle,
    /// A repositioning move owned by the leaf `owner`, through `goals` from `next`.
    Drive {
        owner: &'static str,
        goals: Vec<Pose2>,
        next: usize,
    },
    Push,
}

/// Where the current push is along its reference: the sample it started from and when.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct PushProgress {
    pub start: usize,
    pub since: Duration,
    /// The robot's heading when it started (rad): how far a sliding turn has turned.
    pub heading: f64,
}

/// The tree's context: everything the leaves read and write. All poses in the world frame.
pub struct Blackboard {
    pub(crate) now: Duration,
    pub(crate) robot: Pose2,
    pub(crate) object: Pose2,
    /// The last `target_window` object measurements, for ObjectAtTarget?.
    pub(crate) recent_objects: std::collections::VecDeque<Pose2>,
    /// The last `condition_window` measurements of the object in the robot's frame, for
    /// ProperContact?.
    pub(crate) recent_contacts: std::collections::VecDeque<Pose2>,
    /// The object's measured positions of the last second, with their task times, for its
    /// speed.
    pub(crate) object_track: std::collections::VecDeque<(Duration, Vector2<f64>)>,
    pub(crate) target: Target,
    pub(crate) config: CoordinatorConfig,
    pub(crate) world: CollisionWorld,
    pub(crate) planner: Planner,
    /// Per side: the contact model, centred (`None`: side not pushable).
    pub(crate) contacts: Vec<Option<SideContact>>,
    /// Per contact mode (`Planner::contact_modes`): Alg. 1 and the MPC.
    pub(crate) checkers: Vec<FeasibilityChecker>,
    pub(crate) mpc: Vec<LtvMpc>,
    pub(crate) robot_footprint: Footprint,
    pub(crate) object_footprint: Footprint,
    /// The plan under way: the one an action leaf last took from its `plan` port.
    pub(crate) plan: Option<Arc<ManipulationPlan>>,
    pub(crate) plan_exhausted: bool,
    pub(crate) plan_version: u32,
    pub(crate) action: usize,
    pub(crate) push: Option<PushProgress>,
    pub(crate) mode: Mode,
    pub(crate) solution: Option<(Duration, MpcSolution)>,
    pub(crate) was_pushing_in_contact: bool,
    pub(crate) events: Vec<CoordinatorEvent>,
    /// The last action leaf that failed and why, for the task's end.
    pub(crate) failure: Option<(&'static str, String)>,
    /// Changed obstacles block the plan: ReferenceFeasible? fails until the next plan.
    pub(crate) way_blocked: bool,
    /// AlignWithSide! cannot reach the plan's side: ReferenceFeasible? fails until the next
    /// plan.
    pub(crate) side_unreachable: bool,
    /// A push was blocked: ProperContact? fails until AlignWithSide! starts, so that the
    /// robot realigns (centring the side on the bumper again).
    pub(crate) realign: bool,
    /// Where the recovery from failed plans stands.
    pub(crate) recovery: Recovery,
    /// The entries the tree's ports read and write (`{plan}`), and its scripts' variables.
    pub(crate) entries: bt_core::Blackboard,
}

impl bt_core::HasBlackboard for Blackboard {
    fn blackboard(&self) -> &bt_core::Blackboard {
        &self.entries
    }
    fn blackboard_mut(&mut self) -> &mut bt_core::Blackboard {
        &mut self.entries
    }
}

/// Where the recovery from failed plans stands (the recovery tree's counters).
#[derive(Debug, Clone, Default)]
pub(crate) struct Recovery {
    /// Plans failed since the last plan was delivered (reseeds the RRT* guide).
    pub failed_plans: u32,
    /// Escape pushes delivered since the last ordinary plan.
    pub escapes: u32,
    /// Why the last ordinary plan failed, and whether no plan was found (the only failure
    /// an escape push can help with).
    pub last_failure: String,
    pub last_was_no_plan: bool,
    /// Plans given up since the last push started because their side was unreachable.
    pub unreachable_sides: u32,
    /// Pushes blocked since the current plan was delivered.
    pub blocked_pushes: u32,
    /// The second blocked push of a plan: ReferenceFeasible? fails until the next plan.
    pub push_blocked: bool,
}

impl Blackboard {
    /// The plan on a leaf's `plan` port (`None`: the entry is unset or holds no plan).
    pub(crate) fn plan_on<'a>(&'a self, ports: &PortMap) -> Option<&'a Arc<ManipulationPlan>> {
        ports.get_any(&self.entries, crate::leaves::ports::PLAN)
    }

    /// Whether the plan on a leaf's `plan` port is the one under way: the conditions judge
    /// only that one (an unset or replaced entry fails them, and the tree replans or an
    /// action takes the new plan up).
    pub(crate) fn executes(&self, ports: &PortMap) -> bool {
        match (self.plan_on(ports), &self.plan) {
            (Some(on_port), Some(under_way)) => Arc::ptr_eq(on_port, under_way),
            _ => false,
        }
    }

    /// Takes up `plan` (a new version) from its first action: every verdict on the last
    /// plan is dropped.
    pub(crate) fn adopt(&mut self, plan: Arc<ManipulationPlan>) {
        self.plan_version += 1;
        self.plan = Some(plan);
        self.plan_exhausted = false;
        self.way_blocked = false;
        self.side_unreachable = false;
        self.realign = false;
        self.recovery.blocked_pushes = 0;
        self.recovery.push_blocked = false;
        self.action = 0;
        self.push = None;
        self.solution = None;
    }

    /// An action leaf's start on the plan of its `plan` port: a plan other than the one
    /// under way is taken up; `Err` (the leaf's failure) if the port holds none.
    pub(crate) fn take_up(&mut self, ports: &PortMap) -> Result<(), String> {
        if self.executes(ports) {
            return Ok(());
        }
        match self.plan_on(ports) {
            Some(plan) => {
                let plan = plan.clone();
                self.adopt(plan);
                Ok(())
            }
            None => Err("no plan on its 'plan' port".into()),
        }
    }

    /// Records why `leaf` fails (reported if the failure ends the task) and returns Failure.
    pub(crate) fn fail(
        &mut self,
        leaf: &'static str,
        reason: impl Into<String>,
    ) -> bt_core::Status {
        self.failure = Some((leaf, reason.into()));
        bt_core::Status::Failure
    }

    /// The contact mode (`Planner::contact_modes`) the current action pushes with.
    pub(crate) fn mode(&self) -> Option<usize> {
        let action = self.plan.as_ref()?.actions.get(self.action)?;
        (action.contact < self.planner.contact_modes().len()).then_some(action.contact)
    }

    /// The current action's contact model.
    pub(crate) fn contact(&self) -> Option<&SideContact> {
        self.planner.contact_modes().get(self.mode()?)
    }

    /// The current action's motion, if it is a sliding turn: `(direction, radius, angle)`.
    pub(crate) fn sliding_turn(&self) -> Option<(TurnDirection, f64, f64)> {
        match self.plan.as_ref()?.actions.get(self.action)?.motion {
            PushMotion::SlidingTurn {
                direction,
                radius,
                angle,
                ..
            } => Some((direction, radius, angle)),
            PushMotion::Sticking => None,
        }
    }

    /// How far the robot has turned since the push under way started (rad, magnitude).
    pub(crate) fn turned(&self) -> f64 {
        self.push
            .map_or(0.0, |p| normalize_angle(self.robot.theta - p.heading).abs())
    }

    /// The current action's reference.
    pub(crate) fn reference(&self) -> Option<&ReferenceTrajectory> {
        Some(&self.plan.as_ref()?.actions.get(self.action)?.trajectory)
    }

    /// The reference sample the MPC tracks now: by time since the push started, so the
    /// reference keeps its timing.
    pub(crate) fn tracked_index(&self) -> Option<usize> {
        let (reference, p) = (self.reference()?, self.push?);
        let t0 = reference.samples().get(p.start)?.t;
        Some(reference.index_at(t0 + self.now.saturating_sub(p.since).as_secs_f64()))
    }

    /// Records a measurement of the robot and the object, for ObjectAtTarget?'s and
    /// ProperContact?'s windows and the object's speed.
    pub(crate) fn measured(&mut self, robot: Pose2, object: Pose2) {
        self.robot = robot;
        self.object = object;
        if self.recent_contacts.len() >= self.config.condition_window {
            self.recent_contacts.pop_front();
        }
        self.recent_contacts.push_back(robot.relative(object));
        if self.recent_objects.len() == self.config.target_window {
            self.recent_objects.pop_front();
        }
        self.recent_objects.push_back(object);
        while self
            .object_track
            .front()
            .is_some_and(|(t, _)| self.now.saturating_sub(*t) > Duration::from_secs(1))
        {
            self.object_track.pop_front();
        }
        self.object_track.push_back((self.now, object.position()));
    }

    /// The object's speed (m/s) over the last second of measurements: the mean of the
    /// newest third against the mean of the oldest, over the time between them. `None`
    /// until the measurements span 0.3 s.
    pub(crate) fn object_speed(&self) -> Option<f64> {
        let n = self.object_track.len();
        let k = n / 3;
        if k == 0 {
            return None;
        }
        let mean = |part: &mut dyn Iterator<Item = &(Duration, Vector2<f64>)>| {
            let (mut t, mut p) = (0.0, Vector2::zeros());
            for (ti, pi) in part {
                t += ti.as_secs_f64();
                p += pi;
            }
            (t / k as f64, p / k as f64)
        };
        let (t0, p0) = mean(&mut self.object_track.iter().take(k));
        let (t1, p1) = mean(&mut self.object_track.iter().skip(n - k));
        (t1 - t0 >= 0.3).then(|| (p1 - p0).norm() / (t1 - t0))
    }

    /// Whether the object is at rest: slower than `rest_speed`, or not yet measured long
    /// enough to tell.
    pub(crate) fn object_at_rest(&self) -> bool {
        self.object_speed()
            .is_none_or(|v| v <= self.config.rest_speed)
    }

    /// The mean of the last `n` object measurements (the latest alone before there are
    /// any): what ObjectAtTarget? (`target_window`) and Alg. 1 (`condition_window`) judge,
    /// so that one noisy sample neither ends the task nor starts a replan.
    pub(crate) fn filtered_object(&self, n: usize) -> Pose2 {
        mean_pose(self.recent_objects.iter().rev().take(n)).unwrap_or(self.object)
    }

    /// The object's pose to plan and reposition from: at rest, the mean of the last
    /// `target_window` measurements (a side's approach pose 0.25 m behind it moves 5 mm
    /// with each 0.02 rad of heading noise, which beside a wall decides whether it is
    /// free); while it moves, the latest measurement, which the mean would trail.
    pub(crate) fn resting_object(&self) -> Pose2 {
        if self.object_at_rest() {
            self.filtered_object(self.config.target_window)
        } else {
            self.object
        }
    }

    /// The pushing state (object centre, robot heading) from the measured poses.
    pub(crate) fn pushing_state(&self) -> Option<Pose2> {
        Some(self.contact()?.pushing_state(self.robot, self.object))
    }
}

/// The mean of `poses` (headings averaged on the circle); `None` if there are none.
fn mean_pose<'a>(poses: impl Iterator<Item = &'a Pose2>) -> Option<Pose2> {
    let (mut n, mut x, mut y, mut s, mut c) = (0.0, 0.0, 0.0, 0.0, 0.0);
    for p in poses {
        n += 1.0;
        x += p.x;
        y += p.y;
        s += p.theta.sin();
        c += p.theta.cos();
    }
    (n > 0.0).then(|| Pose2 {
        x: x / n,
        y: y / n,
        theta: s.atan2(c),
    })
}

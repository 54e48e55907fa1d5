//! The coordinator: the paper's tree and the controller on one clock, behind the safety
//! wrappers, against any robot stack.

use crate::blackboard::{Blackboard, Mode};
use crate::config::{CoordinatorConfig, PushingTask};
use crate::events::CoordinatorEvent;
use crate::latency::CommandHistory;
use crate::leaves::names;
use crate::progress::ProgressWatch;
use crate::safety::{PoseGuard, SafeRobot, SafetyCause};
use crate::task_clock::TaskClock;
use crate::{Error, Localization, Obstacles, Robot};
use bt_core::{Status, Tree};
use push_mechanics::Validate;
use push_mechanics::{Pose2, SideContact, Unicycle};
use push_mpc::PoseController;
use push_planner::{Footprint, Planner};
use std::time::Duration;

mod control;
mod inspect;

use control::world_of;

/// What one [`Coordinator::step`] did.
#[derive(Debug, Clone, PartialEq)]
pub struct StepReport {
    /// The root's status after this step's tick (`None`: no tick was due).
    pub status: Option<Status>,
    /// The command sent (`None`: no control update was due).
    pub command: Option<Unicycle>,
    /// The leaf that last ran.
    pub active: &'static str,
    /// Events since the last step.
    pub events: Vec<CoordinatorEvent>,
    /// The robot was stopped for safety: stale or missing poses, a controller error, or the
    /// task is over.
    pub stopped: bool,
}

/// Runs the paper's tree and the controller against a robot stack.
///
/// [`Coordinator::step`] does whatever is due at `now`: a tree tick every `tick_period`
/// (5 Hz) and a control update every `control_period` (10 Hz). Drive it from a simulator's
/// virtual time or a monotonic clock on hardware.
///
/// ```
/// use push_coordinator::*;
/// use push_mechanics::{ConvexPolygon, ModelMismatch, ObjectShape, PlantParams, Pose2, PusherGeometry, Vector2};
/// use push_planner::{Target, AUTHORS_ARENA_RECTANGLES};
/// use std::time::Duration;
///
/// let obstacles = AUTHORS_ARENA_RECTANGLES.iter()
///     .map(|r| ConvexPolygon::rectangle(r[0], r[1], r[2], r[3]).unwrap()).collect();
/// let mut world = SimWorld::new(SimConfig {
///     shape: ObjectShape::square(0.09).unwrap(),
///     pusher: PusherGeometry::turtlebot3_burger(),
///     plant: PlantParams::default(),
///     bounds: [-0.75, -1.0, 2.25, 1.5],
///     obstacles,
///     robot: Pose2::new(-0.5, -0.7, 0.0).unwrap(),
///     object: Pose2::new(-0.35, -0.5, 0.0).unwrap(),
///     disturbances: vec![],
///     dropouts: vec![],
///     mismatch: ModelMismatch::ideal(),
/// }).unwrap();
/// let h = world.handles();
/// let config = CoordinatorConfig { planning: PlanningMode::Deterministic, ..CoordinatorConfig::default() };
/// let task = PushingTask { shape: ObjectShape::square(0.09).unwrap(), target: Target::Position(Vector2::new(1.9, 1.0)) };
/// let mut coordinator = Coordinator::new(task, config, h.robot, h.localization, h.obstacles).unwrap();
/// for k in 0..30 {
///     coordinator.step(Duration::from_millis(100 * k)).unwrap();
///     world.advance(0.1).unwrap();
/// }
/// assert_eq!(coordinator.plan_version(), 1);
/// assert!(coordinator.finished().is_none()); // still on its way
/// ```
pub struct Coordinator {
    tree: Tree<Blackboard>,
    bb: Blackboard,
    robot: SafeRobot<Box<dyn Robot>>,
    localization: PoseGuard<Box<dyn Localization>>,
    obstacles: Box<dyn Obstacles>,
    /// The version of the obstacles the world was built from.
    obstacles_version: u64,
    pose_controller: PoseController,
    /// The leaf that last ran (from the tree's running leaves).
    active: &'static str,
    clock: TaskClock,
    /// The tree's clock: task time, so that a tree file's timing nodes (`Sleep`,
    /// `Timeout`, Nav2's `RateController`, ...) run on the task's time, never the wall's.
    tree_clock: bt_core::VirtualClock,
    /// The cause of the safety stop in force, if any.
    fault: Option<SafetyCause>,
    finished: Option<Status>,
    /// The task's bound: progress along the plans, the recoveries, the time limit.
    progress: ProgressWatch,
    /// The commands sent, for predicting late poses to the control instant.
    commands: CommandHistory,
    /// This step's `now` (the caller's clock, the stamps' clock).
    step_now: Duration,
}

impl Coordinator {
    /// Prepares the task. Fails, before any motion, if the target lies in an obstacle or
    /// outside the map (`Error::Planner(TargetInvalid(..))`, naming the obstacle), or on
    /// invalid settings. One contact model per side is built here
    /// and shared by the planner, Alg. 1, the MPC and the tree. `robot` is wrapped in a
    /// [`SafeRobot`] and `localization` in a [`PoseGuard`]; `obstacles` is read here and
    /// again whenever its version changes.
    pub fn new(
        task: PushingTask,
        config: CoordinatorConfig,
        robot: Box<dyn Robot>,
        localization: Box<dyn Localization>,
        obstacles: Box<dyn Obstacles>,
    ) -> Result<Self, Error> {
        config.validate()?;
        let pusher = robot.geometry();
        let obstacles_version = obstacles.version();
        let world = world_of(&*obstacles)?;
        let contacts = SideContact::all_sides(&task.shape, &pusher, config.mu_contact)?;
        let planner = Planner::new(&contacts, world.clone(), config.planner)?;
        planner.check_target(task.target)?;
        let (checkers, mpc) = control::models(&planner, &config)?;
        let pose_controller = PoseController::new(pusher.limits())?;
        let localization = PoseGuard::new(localization, config.max_pose_age, config.max_pose_lead);
        let clock = TaskClock::new(
            config.tick_period,
            config.control_period,
            config.max_clock_jump,
        );
        let bb = Blackboard {
            now: Duration::ZERO,
            robot: Pose2::default(),
            object: Pose2::default(),
            recent_objects: std::collections::VecDeque::new(),
            recent_contacts: std::collections::VecDeque::new(),
            object_track: std::collections::VecDeque::new(),
            robot_footprint: Footprint::robot(&pusher)?,
            object_footprint: Footprint::object(&task.shape)?,
            target: task.target,
            config,
            world,
            planner,
            contacts,
            checkers,
            plan: None,
            plan_exhausted: false,
            plan_version: 0,
            action: 0,
            push: None,
            mode: Mode::Idle,
            mpc,
            solution: None,
            was_pushing_in_contact: false,
            events: Vec::new(),
            failure: None,
            way_blocked: false,
            side_unreachable: false,
            realign: false,
            recovery: Default::default(),
            entries: bt_core::Blackboard::new(),
        };
        let progress = bb.config.progress;
        let tree_clock = bt_core::VirtualClock::new();
        Ok(Coordinator {
            tree: Tree::new(crate::tree::for_config(&bb.config)?)?.with_clock(tree_clock.clone()),
            tree_clock,
            bb,
            robot: SafeRobot::new(robot),
            localization,
            obstacles,
            obstacles_version,
            pose_controller,
            active: "",
            clock,
            fault: None,
            finished: None,
            progress: ProgressWatch::new(progress),
            commands: CommandHistory::default(),
            step_now: Duration::ZERO,
        })
    }

    /// The running leaf's name, as the paper's constant.
    fn running_leaf(&self) -> Option<&'static str> {
        let id = self.tree.running_leaves().next()?;
        let name = self.tree.name(id)?;
        names::ALL.into_iter().find(|n| *n == name)
    }

    /// Stops the robot for `cause`; reports it when it is of a new kind (a stale pose
    /// growing older is one fault, not one per step).
    fn safety_stop(&mut self, cause: SafetyCause, report: &mut StepReport) {
        report.stopped = true;
        let kind = std::mem::discriminant(&cause);
        if self.fault.as_ref().map(std::mem::discriminant) != Some(kind) {
            report.events.push(CoordinatorEvent::SafetyStop {
                cause: cause.clone(),
            });
        }
        self.fault = Some(cause);
        self.bb.mode = match &self.bb.mode {
            Mode::Push => Mode::Push,
            _ => Mode::Idle,
        };
        // A stop that fails is retried at every step until the fault clears.
        let _ = self.robot.stop();
        self.sent(Unicycle::STOP);
    }

    /// Does what is due at `now` (the caller's clock, the clock of the pose stamps): read
    /// poses, tick the tree, run the controller, command the robot.
    ///
    /// The tree and the controller run on a **task time** that follows `now` step by step.
    /// Every fault stops the robot in this step, is reported once as
    /// [`CoordinatorEvent::SafetyStop`] naming its [`SafetyCause`], and clears (with
    /// [`CoordinatorEvent::Resumed`]) at the first step without it:
    ///
    /// * poses missing, not finite, older than `max_pose_age` or stamped more than
    ///   `max_pose_lead` in the future: the tree pauses until they are fit again;
    /// * `now` earlier than the newest one seen: the task time stands still, until `now`
    ///   passes it (by more than `max_clock_jump`: a reset, the next step goes on from the
    ///   new `now`);
    /// * `now` more than `max_clock_jump` after the last step's (a suspended process, an
    ///   epoch clock after a zero one): the gap counts as one control period of pause;
    /// * `send_velocity` failing (a stop is attempted at once), or the MPC out of misses;
    /// * a new obstacle version that cannot be used (until a usable one comes).
    ///
    /// Any `now` is answered in constant time. Errors are reserved for the coordinator's own
    /// invariants; hardware faults are safety stops.
    pub fn step(&mut self, now: Duration) -> Result<StepReport, Error> {
        #[cfg(feature = "tracing")]
        let before = self.active;
        let report = self.step_at(now, None);
        #[cfg(feature = "tracing")]
        if let Ok(r) = &report {
            crate::trace::trace_step(now, before, r);
        }
        report
    }

    /// [`Coordinator::step`] with the tree ticked by `tick` instead of the coordinator's
    /// own: when a tick is due, `tick` gets the blackboard and returns the root's status.
    /// This is the seam for a tree that lives outside bt-core, e.g. a py_trees tree whose
    /// behaviours tick the paper's leaves, each a one-leaf tree from
    /// [`tree_registry`](crate::tree_registry). Everything else (poses, safety stops, the
    /// MPC, the task's bound) is as in `step`; the report's `active` leaf is the
    /// coordinator's own tree's, so it stays empty.
    ///
    /// ```
    /// use push_coordinator::{tree_registry, Scenario, Status};
    /// let scenario = Scenario::from_yaml("object: {x: -0.35, y: -0.5, theta: 0}\ntarget: {x: 1.9, y: 1.0}").unwrap();
    /// let (_sim, mut coordinator) = scenario.build().unwrap();
    /// // ObjectAtTarget? alone, as a tree of one leaf ticked from outside.
    /// let mut at_target = bt_core::Tree::new(tree_registry().load(
    ///     r#"<root BTCPP_format="4"><BehaviorTree ID="T"><ObjectAtTarget/></BehaviorTree></root>"#,
    /// ).unwrap()).unwrap();
    /// let report = coordinator.step_with_tree(std::time::Duration::ZERO, &mut |bb| at_target.tick(bb)).unwrap();
    /// assert_eq!(report.status, Some(Status::Failure)); // the box starts far from the target
    /// ```
    pub fn step_with_tree(
        &mut self,
        now: Duration,
        tick: &mut dyn FnMut(&mut Blackboard) -> Status,
    ) -> Result<StepReport, Error> {
        self.step_at(now, Some(tick))
    }

    fn step_at(
        &mut self,
        now: Duration,
        tick: Option<&mut dyn FnMut(&mut Blackboard) -> Status>,
    ) -> Result<StepReport, Error> {
        let mut report = StepReport {
            status: None,
            command: None,
            active: self.active,
            events: Vec::new(),
            stopped: false,
        };
        if let Some(done) = self.finished {
            report.status = Some(done);
            report.stopped = true;
            let _ = self.robot.stop();
            return Ok(report);
        }
        self.step_now = now;
        let advanced = self.clock.advance(now);
        self.bb.now = self.clock.now();
        if let Err(cause) = advanced {
            self.safety_stop(cause, &mut report);
            return Ok(report);
        }
        match self.localization.read(now) {
            Err(cause) => {
                self.safety_stop(cause, &mut report);
                return Ok(report);
            }
            Ok((robot, object)) => {
                let (robot, object) = self.at_control_instant(robot, object, now);
                self.bb.measured(robot, object);
            }
        }
        // At every step, so that an unusable obstacle set holds the stop until it is fixed.
        if let Err(cause) = self.follow_obstacles() {
            self.safety_stop(cause, &mut report);
            return Ok(report);
        }
        if self.clock.tick_due() {
            report.status = Some(self.tick_tree(tick));
        }
        let fault = self.command(&mut report);
        if let Some(leaf) = self.running_leaf() {
            self.active = leaf;
        }
        report.active = self.active;
        report.events.append(&mut self.bb.events);
        self.progress.count(&report.events);
        if report.status == Some(Status::Running) {
            let to_go = crate::progress::distance_to_go(&self.bb);
            if let Some(verdict) =
                self.progress
                    .judge(self.clock.now(), self.bb.plan_version, to_go)
            {
                self.end_by_bound(verdict, &mut report);
            }
        }
        match fault {
            Some(cause) => self.safety_stop(cause, &mut report),
            None => {
                if self.fault.take().is_some() {
                    report.events.push(CoordinatorEvent::Resumed);
                }
            }
        }
        Ok(report)
    }

    /// One tick of the tree on task time; a finished task stops, a failed one says why.
    fn tick_tree(&mut self, tick: Option<&mut dyn FnMut(&mut Blackboard) -> Status>) -> Status {
        self.tree_clock.advance_to(self.bb.now);
        let status = match tick {
            Some(tick) => tick(&mut self.bb),
            None => self.tree.tick(&mut self.bb),
        };
        if status != Status::Running {
            self.finished = Some(status);
            self.bb.mode = Mode::Idle;
            // A task never ends in failure without saying why.
            if status == Status::Failure {
                let (leaf, reason) = self
                    .bb
                    .failure
                    .take()
                    .unwrap_or(("", "the tree failed without a failing action".to_string()));
                self.bb
                    .events
                    .push(CoordinatorEvent::TaskFailed { leaf, reason });
            }
        }
        status
    }

    /// The control update, when one is due: the command sent (into `report`), or the
    /// fault that stops the robot. A command or controller fault holds until an update
    /// succeeds.
    fn command(&mut self, report: &mut StepReport) -> Option<SafetyCause> {
        if !self.clock.control_due() {
            return self.fault.clone().filter(|f| {
                matches!(
                    f,
                    SafetyCause::CommandFailed { .. } | SafetyCause::ControllerFailed { .. }
                )
            });
        }
        let failed = |e: crate::HardwareError| SafetyCause::CommandFailed {
            reason: e.to_string(),
        };
        let sent = match self.control() {
            Ok(Some(u)) => self.robot.send_velocity(u).map(|()| u).map_err(failed),
            // An ordinary stop (idle, arrived): not a safety stop.
            Ok(None) => self.robot.stop().map(|()| Unicycle::STOP).map_err(failed),
            Err(cause) => Err(cause),
        };
        match sent {
            Ok(u) => {
                self.sent(u);
                report.command = Some(u);
                None
            }
            Err(cause) => Some(cause),
        }
    }

    /// Ends the task with the bound's verdict: the robot stops now, the report says why.
    fn end_by_bound(&mut self, verdict: CoordinatorEvent, report: &mut StepReport) {
        let reason = crate::progress::reason(&verdict);
        self.finished = Some(Status::Failure);
        self.bb.mode = Mode::Idle;
        report.status = Some(Status::Failure);
        report.stopped = true;
        if self.robot.stop().is_ok() {
            report.command = Some(Unicycle::STOP);
        }
        report.events.push(verdict);
        report
            .events
            .push(CoordinatorEvent::TaskFailed { leaf: "", reason });
    }
}

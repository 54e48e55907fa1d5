//! The paper's tree (Fig. 6) over a blackboard of poses, plan and modes; the 5 Hz / 10 Hz loop.

use crate::config::{
    target_pose, CoordinatorConfig, FeasibilityCondition, PlanningMode, PushingTask,
};
use crate::safety::{PoseGuard, SafeRobot, SafetyCause};
use crate::{Error, Localization, Obstacles, Robot};
use bt_core::{Action, Node, Status, Tree};
use push_mechanics::{
    ideal_robot_pose, normalize_angle, proper_contact, ConvexPolygon, ObjectShape, Pose2,
    PusherGeometry, Unicycle,
};
use push_mpc::{prediction_converges, LtvMpc, MpcConfig, MpcSolution, PoseController};
use push_planner::{
    CollisionWorld, FeasibilityChecker, Footprint, ManipulationPlan, Planner, Target,
};
use serde::Serialize;
use std::sync::mpsc;
use std::time::Duration;

/// Something the coordinator noticed, for logs and pictures.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(tag = "event", rename_all = "snake_case")]
pub enum CoordinatorEvent {
    /// A plan is ready.
    PlanReady {
        /// Its version (1 for the first).
        version: u32,
        /// Pushing actions.
        actions: usize,
    },
    /// Planning started because there was no feasible plan.
    Replan {
        /// Version of the plan judged infeasible (0: none yet).
        previous: u32,
    },
    /// Planning failed.
    PlanFailed {
        /// Why.
        reason: String,
    },
    /// Proper contact was lost while pushing.
    ContactLost,
    /// A pushing action finished; the next one starts.
    ActionDone {
        /// Index of the finished action.
        action: usize,
    },
    /// The robot was stopped for safety (emitted when the cause appears or changes).
    SafetyStop {
        /// Why.
        #[serde(flatten)]
        cause: SafetyCause,
    },
    /// The cause of the last safety stop cleared: the coordinator acts again.
    Resumed,
}

/// What the robot is doing between ticks; the control loop turns it into commands.
#[derive(Debug, Clone, PartialEq)]
enum Mode {
    Idle,
    Drive {
        owner: &'static str,
        goals: Vec<Pose2>,
        next: usize,
    },
    Push,
}

/// The tree's context: everything the leaves read and write.
pub struct Blackboard {
    now: Duration,
    robot: Pose2,
    object: Pose2,
    shape: ObjectShape,
    pusher: PusherGeometry,
    target: Target,
    config: CoordinatorConfig,
    world: CollisionWorld,
    /// The world's obstacles as the MPC takes them, copied once, not every control step.
    obstacles: Vec<ConvexPolygon>,
    planner: Planner,
    checkers: Vec<Option<FeasibilityChecker>>,
    plan: Option<ManipulationPlan>,
    plan_exhausted: bool,
    plan_version: u32,
    action: usize,
    push_start: Option<(usize, Duration)>,
    mode: Mode,
    mpc: Vec<Option<LtvMpc>>,
    solution: Option<(Duration, MpcSolution)>,
    robot_footprint: Footprint,
    was_pushing_in_contact: bool,
    events: Vec<CoordinatorEvent>,
    active: &'static str,
}

impl Blackboard {
    fn side(&self) -> Option<usize> {
        let plan = self.plan.as_ref()?;
        plan.actions.get(self.action).map(|a| a.side)
    }

    fn at_target(&self) -> bool {
        let t = target_pose(&self.target);
        let close = self.object.distance(t) <= self.config.target_tolerance;
        match self.target {
            Target::Pose(p) => {
                close
                    && normalize_angle(self.object.theta - p.theta).abs()
                        <= self.config.target_heading_tolerance
            }
            Target::Position(_) => close,
        }
    }

    /// The pushing state the object would have with the robot in ideal contact on `side`.
    fn ideal_pushing_state(&self, side: usize) -> Pose2 {
        let heading = push_mechanics::contact_offset(&self.shape, side, &self.pusher)
            .map_or(self.robot.theta, |o| {
                normalize_angle(self.object.theta - o.theta)
            });
        Pose2 {
            x: self.object.x,
            y: self.object.y,
            theta: heading,
        }
    }

    /// The reference sample tracked `elapsed` after a push started at sample `start`: by
    /// time, so the reference keeps its timing.
    fn tracked_index(&self, start: usize, t0: Duration) -> usize {
        let steps = self.now.saturating_sub(t0).as_secs_f64() / self.config.planner.sample_time;
        start.saturating_add(steps as usize)
    }

    fn pushing_state(&self) -> Pose2 {
        Pose2 {
            x: self.object.x,
            y: self.object.y,
            theta: self.robot.theta,
        }
    }

    /// Alg. 1 on the current action (after the on-reference test below).
    fn dubins_feasible(&self) -> bool {
        let (Some(plan), Some(side)) = (&self.plan, self.side()) else {
            return false;
        };
        let Some(Some(checker)) = self.checkers.get(side) else {
            return false;
        };
        let reference = &plan.actions[self.action].trajectory;
        // An object already on the reference (within 2 cm and 0.1 rad of a sample: the
        // measurement noise) is on it, not off it. Pure Alg. 1 needs a full Dubins loop to
        // rejoin a pose a millimetre to the side, which near walls collides: the paper's
        // false negatives.
        let state = self.ideal_pushing_state(side);
        let on_reference = reference.samples().iter().any(|s| {
            s.state.distance(state) <= 0.02
                && normalize_angle(s.state.theta - state.theta).abs() <= 0.1
        });
        if on_reference {
            return true;
        }
        checker
            .check(reference, self.object, &self.world)
            .map(|f| f.is_feasible())
            .unwrap_or(false)
    }

    /// The MPC-prediction condition on the latest prediction (fresh within 0.5 s). Out of
    /// contact, or with no prediction yet, it holds (the tree repositions first).
    fn mpc_feasible(&self) -> bool {
        // The prediction means something only for the robot pushing in contact.
        if !self.proper_contact() {
            return true;
        }
        match &self.solution {
            // A shifted (not fresh) solution is no verdict, as in the Table I study.
            Some((t, s))
                if s.status.is_fresh()
                    && self.now.saturating_sub(*t) <= Duration::from_millis(500) =>
            {
                prediction_converges(&s.prediction, &s.reference, self.config.convergence)
            }
            _ => true,
        }
    }

    fn reference_feasible(&self) -> bool {
        if self.plan.is_none() || self.plan_exhausted || self.side().is_none() {
            return false;
        }
        match self.config.feasibility {
            FeasibilityCondition::Dubins => self.dubins_feasible(),
            FeasibilityCondition::MpcPrediction => self.mpc_feasible(),
            FeasibilityCondition::Both => self.dubins_feasible() && self.mpc_feasible(),
        }
    }

    fn proper_contact(&self) -> bool {
        let Some(side) = self.side() else {
            return false;
        };
        proper_contact(
            self.robot,
            self.object,
            &self.shape,
            side,
            &self.pusher,
            self.config.contact,
        )
        .map(|c| c.is_proper())
        .unwrap_or(false)
    }

    /// FarFromObject?: the robot is free to move, at the standoff from the object.
    fn far_from_object(&self) -> bool {
        self.robot.distance(self.object) >= self.config.standoff
    }

    fn contact_pose(&self) -> Option<Pose2> {
        ideal_robot_pose(self.object, &self.shape, self.side()?, &self.pusher).ok()
    }

    /// The aligned pose behind the side: `standoff` back from contact, or less where
    /// obstacles leave no room for the robot to turn in place there.
    fn standoff_pose(&self) -> Option<Pose2> {
        let c = self.contact_pose()?;
        let turn = self.robot_footprint.radius() + 0.01;
        let at = |d: f64| Pose2 {
            x: c.x - d * c.theta.cos(),
            y: c.y - d * c.theta.sin(),
            theta: c.theta,
        };
        let full = self.config.standoff;
        [1.0, 0.8, 0.6, 0.45]
            .iter()
            .map(|f| at(f * full))
            .find(|p| self.world.point_clearance(p.position()) >= turn)
            .or(Some(at(0.45 * full)))
    }
}

// ------------------------------------------------------------------------ leaves

struct ComputePlan {
    pending: Option<mpsc::Receiver<Result<ManipulationPlan, push_planner::Error>>>,
}

impl Action<Blackboard> for ComputePlan {
    fn on_start(&mut self, bb: &mut Blackboard) -> Status {
        bb.active = "ComputePlan!";
        bb.mode = Mode::Idle;
        bb.events.push(CoordinatorEvent::Replan {
            previous: bb.plan_version,
        });
        let (tx, rx) = mpsc::channel();
        let (planner, object, target) = (bb.planner.clone(), bb.object, bb.target);
        match bb.config.planning {
            PlanningMode::Deterministic => {
                let _ = tx.send(planner.plan(object, target));
            }
            PlanningMode::Background => {
                std::thread::spawn(move || {
                    let _ = tx.send(planner.plan(object, target));
                });
            }
        }
        self.pending = Some(rx);
        Status::Running
    }

    fn on_running(&mut self, bb: &mut Blackboard) -> Status {
        bb.active = "ComputePlan!";
        let Some(rx) = &self.pending else {
            return Status::Failure;
        };
        match rx.try_recv() {
            Ok(Ok(plan)) => {
                self.pending = None;
                bb.plan_version += 1;
                bb.events.push(CoordinatorEvent::PlanReady {
                    version: bb.plan_version,
                    actions: plan.actions.len(),
                });
                bb.plan = Some(plan);
                bb.plan_exhausted = false;
                bb.action = 0;
                bb.push_start = None;
                bb.solution = None;
                Status::Success
            }
            Ok(Err(e)) => {
                self.pending = None;
                bb.events.push(CoordinatorEvent::PlanFailed {
                    reason: e.to_string(),
                });
                Status::Failure
            }
            Err(mpsc::TryRecvError::Empty) => Status::Running,
            Err(mpsc::TryRecvError::Disconnected) => Status::Failure,
        }
    }

    fn on_halted(&mut self, _: &mut Blackboard) {
        // The planner cannot be interrupted; its thread ends within its iteration budget and
        // the result, arriving on a dropped channel, is discarded.
        self.pending = None;
    }
}

/// A repositioning move: drive through goals computed when it starts.
struct Move {
    name: &'static str,
    started: Duration,
    goals: fn(&Blackboard) -> Option<Vec<Pose2>>,
    done: fn(&Blackboard, &[Pose2]) -> bool,
    planned: Vec<Pose2>,
}

impl Move {
    fn drive(&mut self, bb: &mut Blackboard) -> bool {
        match (self.goals)(bb) {
            Some(goals) if !goals.is_empty() => {
                self.planned = goals.clone();
                bb.mode = Mode::Drive {
                    owner: self.name,
                    goals,
                    next: 0,
                };
                true
            }
            _ => false,
        }
    }
}

impl Action<Blackboard> for Move {
    fn on_start(&mut self, bb: &mut Blackboard) -> Status {
        bb.active = self.name;
        self.started = bb.now;
        if self.drive(bb) {
            Status::Running
        } else {
            Status::Failure
        }
    }
    fn on_running(&mut self, bb: &mut Blackboard) -> Status {
        bb.active = self.name;
        if (self.done)(bb, &self.planned) {
            bb.mode = Mode::Idle;
            return Status::Success;
        }
        if bb.now.saturating_sub(self.started) > bb.config.move_timeout {
            bb.mode = Mode::Idle;
            return Status::Failure;
        }
        let exhausted = match &bb.mode {
            Mode::Drive { goals, next, owner } => *owner != self.name || *next >= goals.len(),
            _ => true,
        };
        // Arrived without the condition holding (noise, a nudged object): aim again.
        if exhausted && !self.drive(bb) {
            return Status::Failure;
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

fn move_away_goals(bb: &Blackboard) -> Option<Vec<Pose2>> {
    let r = bb.robot;
    let back = bb.config.standoff - r.distance(bb.object) + 0.05;
    Some(vec![Pose2 {
        x: r.x - back * r.theta.cos(),
        y: r.y - back * r.theta.sin(),
        theta: r.theta,
    }])
}

/// Around the object at the standoff radius to the side's standoff pose, the way whose
/// waypoints are clear of obstacles.
fn align_goals(bb: &Blackboard) -> Option<Vec<Pose2>> {
    let goal = bb.standoff_pose()?;
    let o = bb.object.position();
    let radius = (goal.position() - o).norm();
    let from = (bb.robot.y - o.y).atan2(bb.robot.x - o.x);
    let to = (goal.y - o.y).atan2(goal.x - o.x);
    let sweep = normalize_angle(to - from);
    let mut best: Option<(usize, Vec<Pose2>)> = None;
    for total in [sweep, sweep - sweep.signum() * 2.0 * std::f64::consts::PI] {
        let steps = (total.abs() / 0.6).ceil() as usize;
        let mut goals = Vec::new();
        for k in 1..steps {
            let a = from + total * k as f64 / steps as f64;
            let p = Pose2 {
                x: o.x + radius * a.cos(),
                y: o.y + radius * a.sin(),
                theta: normalize_angle(a + total.signum() * std::f64::consts::FRAC_PI_2),
            };
            goals.push(p);
        }
        goals.push(goal);
        let blocked = goals
            .iter()
            .filter(|g| bb.world.collides(&bb.robot_footprint, **g))
            .count();
        if best.as_ref().is_none_or(|(b, _)| blocked < *b) {
            best = Some((blocked, goals));
        }
    }
    best.map(|b| b.1)
}

fn align_done(bb: &Blackboard, planned: &[Pose2]) -> bool {
    planned.last().is_some_and(|g| {
        bb.robot.distance(*g) <= 0.02 && normalize_angle(bb.robot.theta - g.theta).abs() <= 0.06
    })
}

fn contact_goals(bb: &Blackboard) -> Option<Vec<Pose2>> {
    Some(vec![bb.contact_pose()?])
}

fn contact_done(bb: &Blackboard, _: &[Pose2]) -> bool {
    bb.proper_contact()
}

struct Push;

impl Action<Blackboard> for Push {
    fn on_start(&mut self, bb: &mut Blackboard) -> Status {
        bb.active = "PushAlongTrajectory!";
        let Some(plan) = &bb.plan else {
            return Status::Failure;
        };
        let reference = &plan.actions[bb.action].trajectory;
        bb.push_start = Some((reference.nearest_index(bb.pushing_state()), bb.now));
        bb.mode = Mode::Push;
        bb.was_pushing_in_contact = true;
        self.on_running(bb)
    }

    fn on_running(&mut self, bb: &mut Blackboard) -> Status {
        bb.active = "PushAlongTrajectory!";
        let (Some(plan), Some((start, t0))) = (&bb.plan, bb.push_start) else {
            return Status::Failure;
        };
        let reference = &plan.actions[bb.action].trajectory;
        let progress = bb.tracked_index(start, t0);
        let end = reference.last().state;
        let state = bb.pushing_state();
        let near_end = state.distance(end) <= bb.config.push_done.0
            && normalize_angle(state.theta - end.theta).abs() <= bb.config.push_done.1;
        // Past the reference's end the MPC holds its final pose; give it 10 s to get there.
        let overdue = progress > reference.len().saturating_add(100);
        if (progress.saturating_add(1) >= reference.len() && near_end) || overdue {
            bb.events
                .push(CoordinatorEvent::ActionDone { action: bb.action });
            bb.mode = Mode::Idle;
            bb.push_start = None;
            if bb.action + 1 < plan.actions.len() {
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
        bb.push_start = None;
        if bb.was_pushing_in_contact && !bb.proper_contact() && !bb.plan_exhausted {
            bb.events.push(CoordinatorEvent::ContactLost);
        }
        bb.was_pushing_in_contact = false;
    }
}

/// The tree of the paper's Fig. 6.
pub fn paper_tree() -> Node<Blackboard> {
    let mv = |name: &'static str,
              goals: fn(&Blackboard) -> Option<Vec<Pose2>>,
              done: fn(&Blackboard, &[Pose2]) -> bool| {
        let planned = Vec::new();
        Node::action(
            name,
            Move {
                name,
                started: Duration::ZERO,
                goals,
                done,
                planned,
            },
        )
    };
    Node::reactive_fallback(
        "ManipulationTask",
        vec![
            Node::condition("ObjectAtTarget?", |bb: &Blackboard| bb.at_target()),
            Node::reactive_sequence(
                "Manipulate",
                vec![
                    Node::reactive_fallback(
                        "PlanIsFeasible",
                        vec![
                            Node::condition("ReferenceFeasible?", |bb: &Blackboard| {
                                bb.reference_feasible()
                            }),
                            Node::action("ComputePlan!", ComputePlan { pending: None }),
                        ],
                    ),
                    Node::reactive_fallback(
                        "RobotInContact",
                        vec![
                            Node::condition("ProperContact?", |bb: &Blackboard| {
                                bb.proper_contact()
                            }),
                            Node::sequence_with_memory(
                                "RepositionRobot",
                                vec![
                                    Node::reactive_fallback(
                                        "RobotIsFree",
                                        vec![
                                            Node::condition("FarFromObject?", |bb: &Blackboard| {
                                                bb.far_from_object()
                                            }),
                                            mv("MoveAway!", move_away_goals, |bb, _| {
                                                bb.far_from_object()
                                            }),
                                        ],
                                    ),
                                    mv("AlignWithSide!", align_goals, align_done),
                                    mv("MoveInContact!", contact_goals, contact_done),
                                ],
                            ),
                        ],
                    ),
                    Node::action("PushAlongTrajectory!", Push),
                ],
            ),
        ],
    )
}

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
/// use push_mechanics::{ConvexPolygon, ObjectShape, PlantParams, Pose2, PusherGeometry, Vector2};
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
    pose_controller: PoseController,
    /// The caller's clock at the last step.
    last_now: Option<Duration>,
    /// Task time of the next tick and control update (see [`Coordinator::step`]).
    next_tick: Duration,
    next_control: Duration,
    /// The cause of the safety stop in force, if any.
    fault: Option<SafetyCause>,
    finished: Option<Status>,
}

/// The first multiple of `period` past `next` that is later than `now`, or `next` if that
/// is still ahead: catching up is arithmetic, whatever the gap.
fn next_due(next: Duration, now: Duration, period: Duration) -> Duration {
    if now < next {
        return next;
    }
    let periods = (now - next).as_nanos() / period.as_nanos() + 1;
    let nanos = next.as_nanos() + periods * period.as_nanos();
    let secs = u64::try_from(nanos / 1_000_000_000).unwrap_or(u64::MAX);
    Duration::new(secs, (nanos % 1_000_000_000) as u32)
}

impl Coordinator {
    /// Prepares the task. Fails, before any motion, if the target lies in an obstacle or
    /// outside the map, or on invalid settings. `robot` is wrapped in a [`SafeRobot`] and
    /// `localization` in a [`PoseGuard`]; `obstacles` is read once, here.
    pub fn new(
        task: PushingTask,
        config: CoordinatorConfig,
        robot: Box<dyn Robot>,
        localization: Box<dyn Localization>,
        obstacles: Box<dyn Obstacles>,
    ) -> Result<Self, Error> {
        config.validate()?;
        let pusher = robot.geometry().clone();
        let b = obstacles.bounds();
        let mut world = CollisionWorld::new(b[0], b[1], b[2], b[3])?;
        for o in obstacles.obstacles() {
            world.add_obstacle(o)?;
        }
        let t = target_pose(&task.target);
        if !t.is_finite() {
            return Err(Error::InvalidTask("the target is not finite".into()));
        }
        if !(t.x > b[0] && t.x < b[2] && t.y > b[1] && t.y < b[3]) {
            return Err(Error::InvalidTask(format!(
                "the target ({:.3}, {:.3}) is outside the map",
                t.x, t.y
            )));
        }
        if world.point_clearance(t.position()) <= 0.0 {
            return Err(Error::InvalidTask(format!(
                "the target ({:.3}, {:.3}) lies inside an obstacle",
                t.x, t.y
            )));
        }
        let object_fp = Footprint::object(&task.shape)?;
        if world.collides(&object_fp, t) && matches!(task.target, Target::Pose(_)) {
            return Err(Error::InvalidTask(
                "the object at the target pose overlaps an obstacle".into(),
            ));
        }
        let planner = Planner::new(
            task.shape.clone(),
            pusher.clone(),
            world.clone(),
            config.planner,
        )?;
        let sides = task.shape.sides().len();
        // Sides wider than the bumper cannot be pushed: no checker, no MPC for them. Any
        // other error is a bad setting and is reported.
        let pushable = |s: usize| push_mechanics::contact_offset(&task.shape, s, &pusher).is_ok();
        let checkers = (0..sides)
            .map(|s| {
                pushable(s)
                    .then(|| FeasibilityChecker::new(&task.shape, &pusher, s, config.dubins))
                    .transpose()
            })
            .collect::<Result<_, _>>()?;
        let mpc = (0..sides)
            .map(|s| {
                pushable(s)
                    .then(|| {
                        MpcConfig::builder()
                            .pushing(&task.shape, s, &pusher, config.mu_contact)
                            .horizon(config.mpc_horizon)
                            .sample_time(config.planner.sample_time)
                            .build()
                            .and_then(LtvMpc::new)
                    })
                    .transpose()
            })
            .collect::<Result<_, _>>()?;
        let pose_controller = PoseController::new(pusher.limits())?;
        let bb = Blackboard {
            now: Duration::ZERO,
            robot: Pose2::default(),
            object: Pose2::default(),
            robot_footprint: Footprint::robot(&pusher)?,
            shape: task.shape,
            pusher,
            target: task.target,
            config,
            obstacles: world.obstacles().cloned().collect(),
            world,
            planner,
            checkers,
            plan: None,
            plan_exhausted: false,
            plan_version: 0,
            action: 0,
            push_start: None,
            mode: Mode::Idle,
            mpc,
            solution: None,
            was_pushing_in_contact: false,
            events: Vec::new(),
            active: "",
        };
        let localization = PoseGuard::new(
            localization,
            bb.config.max_pose_age,
            bb.config.max_pose_lead,
        );
        Ok(Coordinator {
            tree: Tree::new(paper_tree())?,
            bb,
            robot: SafeRobot::new(robot),
            localization,
            obstacles,
            pose_controller,
            last_now: None,
            next_tick: Duration::ZERO,
            next_control: Duration::ZERO,
            fault: None,
            finished: None,
        })
    }

    /// The tree (for rendering and inspection).
    pub fn tree(&self) -> &Tree<Blackboard> {
        &self.tree
    }
    /// The current plan.
    pub fn plan(&self) -> Option<&ManipulationPlan> {
        self.bb.plan.as_ref()
    }
    /// Its version (0: none yet).
    pub fn plan_version(&self) -> u32 {
        self.bb.plan_version
    }
    /// The collision world built from the obstacles.
    pub fn world(&self) -> &CollisionWorld {
        &self.bb.world
    }
    /// The latest MPC solution, if any.
    pub fn mpc_solution(&self) -> Option<&MpcSolution> {
        self.bb.solution.as_ref().map(|s| &s.1)
    }
    /// The last poses read (world frame): robot, object.
    pub fn poses(&self) -> (Pose2, Pose2) {
        (self.bb.robot, self.bb.object)
    }
    /// `Some` once the task succeeded or failed.
    pub fn finished(&self) -> Option<Status> {
        self.finished
    }
    /// Whether the current contact is proper (for logs).
    pub fn in_proper_contact(&self) -> bool {
        self.bb.proper_contact()
    }
    /// The current plan's action index.
    pub fn action(&self) -> usize {
        self.bb.action
    }
    /// While pushing: the current action's reference and the sample the MPC tracks now.
    pub fn pushing_progress(&self) -> Option<(&push_mechanics::ReferenceTrajectory, usize)> {
        let plan = self.bb.plan.as_ref()?;
        let (start, t0) = self.bb.push_start?;
        if self.bb.mode != Mode::Push {
            return None;
        }
        let reference = &plan.actions.get(self.bb.action)?.trajectory;
        let k = self.bb.tracked_index(start, t0);
        Some((reference, k.min(reference.len() - 1)))
    }
    /// The obstacle source's current obstacles (the world was built from them once).
    pub fn obstacles(&self) -> Vec<ConvexPolygon> {
        self.obstacles.obstacles()
    }
    /// The leaf that last ran.
    pub fn active(&self) -> &'static str {
        self.bb.active
    }
    /// The cause of the safety stop in force, if any.
    pub fn safety_fault(&self) -> Option<&SafetyCause> {
        self.fault.as_ref()
    }
    /// The task time (see [`Coordinator::step`]).
    pub fn task_time(&self) -> Duration {
        self.bb.now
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
    }

    /// Advances the task time for the caller's `now`; a backwards or jumping clock is a
    /// safety stop for this step (see [`Coordinator::step`]).
    fn advance_clock(&mut self, now: Duration) -> Result<(), SafetyCause> {
        let Some(last) = self.last_now.replace(now) else {
            self.bb.now = now;
            self.next_tick = now;
            self.next_control = now;
            return Ok(());
        };
        if now < last {
            return Err(SafetyCause::ClockWentBackwards {
                by: (last - now).as_secs_f64(),
            });
        }
        let gap = now - last;
        if gap > self.bb.config.max_clock_jump {
            // The gap counts as one control period of pause: moves and pushes resume
            // where they were, on fresh poses.
            let pause = self.bb.config.control_period;
            self.bb.now = self.bb.now.saturating_add(pause);
            self.next_tick = self.bb.now;
            self.next_control = self.bb.now;
            return Err(SafetyCause::ClockJumped {
                by: gap.as_secs_f64(),
            });
        }
        self.bb.now = self.bb.now.saturating_add(gap);
        Ok(())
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
    /// * `now` earlier than the last step's: the task time stands still and the next step
    ///   goes on from the new `now`;
    /// * `now` more than `max_clock_jump` after the last step's (a suspended process, an
    ///   epoch clock after a zero one): the gap counts as one control period of pause;
    /// * `send_velocity` failing (a stop is attempted at once), or the MPC out of misses.
    ///
    /// Any `now` is answered in constant time. Errors are reserved for the coordinator's own
    /// invariants; hardware faults are safety stops.
    pub fn step(&mut self, now: Duration) -> Result<StepReport, Error> {
        let mut report = StepReport {
            status: None,
            command: None,
            active: self.bb.active,
            events: Vec::new(),
            stopped: false,
        };
        if let Some(done) = self.finished {
            report.status = Some(done);
            report.stopped = true;
            let _ = self.robot.stop();
            return Ok(report);
        }
        if let Err(cause) = self.advance_clock(now) {
            self.safety_stop(cause, &mut report);
            return Ok(report);
        }
        match self.localization.read(now) {
            Err(cause) => {
                self.safety_stop(cause, &mut report);
                return Ok(report);
            }
            Ok((robot, object)) => {
                self.bb.robot = robot;
                self.bb.object = object;
            }
        }
        let now = self.bb.now;
        let mut fault = None;
        if now >= self.next_tick {
            let status = self.tree.tick(&mut self.bb);
            report.status = Some(status);
            self.next_tick = next_due(self.next_tick, now, self.bb.config.tick_period);
            if status != Status::Running {
                self.finished = Some(status);
                self.bb.mode = Mode::Idle;
            }
        }
        if now >= self.next_control {
            self.next_control = next_due(self.next_control, now, self.bb.config.control_period);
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
                Ok(u) => report.command = Some(u),
                Err(cause) => fault = Some(cause),
            }
        } else if matches!(
            self.fault,
            Some(SafetyCause::CommandFailed { .. } | SafetyCause::ControllerFailed { .. })
        ) {
            // Those clear only at a control update that succeeds.
            fault = self.fault.clone();
        }
        report.active = self.bb.active;
        report.events.append(&mut self.bb.events);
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

    /// The command for this control period; `Ok(None)` means an ordinary stop.
    fn control(&mut self) -> Result<Option<Unicycle>, SafetyCause> {
        let bb = &mut self.bb;
        // The MPC runs while pushing, and whenever a plan exists if its prediction decides
        // feasibility.
        let wanted = bb.mode == Mode::Push || bb.config.feasibility != FeasibilityCondition::Dubins;
        if let (true, Some(plan), Some(side)) = (wanted, &bb.plan, bb.side()) {
            let reference = &plan.actions[bb.action].trajectory;
            let state = Pose2 {
                x: bb.object.x,
                y: bb.object.y,
                theta: bb.robot.theta,
            };
            let start = match bb.push_start {
                Some((k, t0)) => bb.tracked_index(k, t0),
                None => reference.nearest_index(state),
            };
            if let Some(Some(mpc)) = bb.mpc.get_mut(side) {
                match mpc.solve(state, reference, start, &bb.obstacles) {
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
        Ok(match &mut bb.mode {
            Mode::Idle => None,
            Mode::Push => bb.solution.as_ref().map(|(_, s)| s.command),
            Mode::Drive { goals, next, .. } => {
                while *next < goals.len() {
                    let g = goals[*next];
                    let last = *next + 1 == goals.len();
                    let (pos_tol, head_tol) = if last {
                        (0.01, 0.04)
                    } else {
                        (0.04, f64::INFINITY)
                    };
                    if self.pose_controller.arrived(bb.robot, g, pos_tol, head_tol) {
                        *next += 1;
                    } else {
                        break;
                    }
                }
                let Some(&g) = goals.get(*next) else {
                    return Ok(None);
                };
                let last = *next + 1 == goals.len();
                let target = if last {
                    g
                } else {
                    Pose2 {
                        theta: (g.y - bb.robot.y).atan2(g.x - bb.robot.x),
                        ..g
                    }
                };
                Some(self.pose_controller.command(bb.robot, target))
            }
        })
    }
}

//! The coordinator's structure and safety behaviour, on the simulated world.

use push_coordinator::*;
use push_mechanics::ConvexPolygon;
use push_mechanics::{ObjectShape, PlantParams, Pose2, PusherGeometry, Unicycle, Vector2};
use push_planner::{Target, AUTHORS_ARENA_RECTANGLES};
use std::time::Duration;

fn arena() -> Vec<ConvexPolygon> {
    AUTHORS_ARENA_RECTANGLES
        .iter()
        .map(|r| ConvexPolygon::rectangle(r[0], r[1], r[2], r[3]).unwrap())
        .collect()
}

fn sim_config(dropouts: Vec<(f64, f64)>) -> SimConfig {
    SimConfig {
        shape: ObjectShape::square(0.09).unwrap(),
        pusher: PusherGeometry::turtlebot3_burger(),
        plant: PlantParams::default(),
        bounds: [-0.75, -1.0, 2.25, 1.5],
        obstacles: arena(),
        robot: Pose2::new(-0.55, -0.6, 0.0).unwrap(),
        object: Pose2::new(-0.35, -0.5, 0.0).unwrap(),
        disturbances: vec![],
        dropouts,
        mismatch: push_mechanics::ModelMismatch::ideal(),
    }
}

fn sim(dropouts: Vec<(f64, f64)>) -> SimWorld {
    SimWorld::new(sim_config(dropouts)).unwrap()
}

fn coordinator(world: &SimWorld, target: Target) -> Result<Coordinator, Error> {
    let h = world.handles();
    let config = CoordinatorConfig {
        planning: PlanningMode::Deterministic,
        ..CoordinatorConfig::default()
    };
    Coordinator::new(
        PushingTask {
            shape: ObjectShape::square(0.09).unwrap(),
            target,
        },
        config,
        h.robot,
        h.localization,
        h.obstacles,
    )
}

/// The tree's outline with its node counts: (conditions, actions).
fn outline(c: &Coordinator) -> (String, (usize, usize)) {
    let kinds: Vec<_> = c
        .tree()
        .ids()
        .map(|id| c.tree().node_type(id).cloned().unwrap())
        .collect();
    let count = |f: fn(&bt_core::NodeType) -> bool| kinds.iter().filter(|k| f(k)).count();
    (
        c.tree().render_structure(),
        (
            count(|k| matches!(k, bt_core::NodeType::Condition)),
            count(|k| matches!(k, bt_core::NodeType::Action)),
        ),
    )
}

const FIG_6_ABOVE_PLANNING: &str = "\
[o] ManipulationTask
    --> ObjectAtTarget?
    [-] Manipulate
        [o] PlanIsFeasible
            --> ReferenceFeasible?
";

const FIG_6_BELOW_PLANNING: &str = "        [o] RobotInContact
            --> ProperContact?
            {-} RepositionRobot
                [o] RobotIsFree
                    --> FarFromObject?
                    --> MoveAway!
                --> AlignWithSide!
                --> MoveInContact!
        --> PushAlongTrajectory!
";

#[test]
fn the_tree_is_fig_6_with_recovery_where_the_paper_plans_once() {
    let world = sim(vec![]);
    let target = Target::Position(Vector2::new(1.9, 1.0));
    let c = coordinator(&world, target).unwrap();
    let (text, counts) = outline(&c);
    let planning = "            {o} RecoverPlan
                -^- RetryPlan
                    --> ComputePlan!
                --> EscapePush!
";
    assert_eq!(
        text,
        format!("{FIG_6_ABOVE_PLANNING}{planning}{FIG_6_BELOW_PLANNING}")
    );
    assert_eq!(counts, (4, 6));
    // `recovery: false` is the paper's tree exactly.
    let h = world.handles();
    let paper = Coordinator::new(
        PushingTask {
            shape: ObjectShape::square(0.09).unwrap(),
            target,
        },
        CoordinatorConfig {
            recovery: false,
            ..CoordinatorConfig::default()
        },
        h.robot,
        h.localization,
        h.obstacles,
    )
    .unwrap();
    let (text, counts) = outline(&paper);
    let planning = "            --> ComputePlan!\n";
    assert_eq!(
        text,
        format!("{FIG_6_ABOVE_PLANNING}{planning}{FIG_6_BELOW_PLANNING}")
    );
    assert_eq!(counts, (4, 5));
}

#[test]
fn a_target_in_an_obstacle_is_refused_before_any_motion() {
    let world = sim(vec![]);
    use push_planner::{Blocker, Error as PlanError, Placement};
    for (x, y) in [(0.75, 0.0), (5.0, 0.0)] {
        match coordinator(&world, Target::Position(Vector2::new(x, y))) {
            Err(Error::Planner(PlanError::TargetInvalid(Placement::InCollision {
                blocker: Blocker::Obstacle { index: 4 },
                ..
            }))) => assert_eq!(x, 0.75),
            Err(Error::Planner(PlanError::TargetInvalid(Placement::OutsideMap { .. }))) => {
                assert_eq!(x, 5.0)
            }
            Err(e) => panic!("unexpected error {e}"),
            Ok(_) => panic!("accepted a target at ({x}, {y})"),
        }
    }
    assert_eq!(world.command(), Unicycle::STOP);
    assert_eq!(world.true_poses().0, Pose2::new(-0.55, -0.6, 0.0).unwrap());
}

#[test]
fn a_localization_dropout_stops_the_robot_within_one_tick_and_resumes() {
    let mut world = sim(vec![(15.0, 17.0)]);
    let mut c = coordinator(&world, Target::Position(Vector2::new(1.9, 1.0))).unwrap();
    let dt = 0.1;
    let mut lost_at = None;
    let mut restored = false;
    for step in 0..260 {
        let t = step as f64 * dt;
        let report = c.step(Duration::from_secs_f64(t)).unwrap();
        // The simulator's clock sums 0.1 s steps, so the dropout starts at t ≈ 15.0 or 15.1.
        if t > 15.05 && t < 16.95 {
            // Stopped at the first step of the dropout, and every step after.
            assert!(report.stopped, "t = {t}: not stopped");
            assert_eq!(world.command(), Unicycle::STOP);
            lost_at.get_or_insert(t);
        }
        if report
            .events
            .iter()
            .any(|e| matches!(e, CoordinatorEvent::Resumed))
        {
            restored = true;
        }
        world.advance(dt).unwrap();
    }
    assert!(lost_at.is_some_and(|t| t - 15.0 < 0.2));
    assert!(restored);
    // It moves again after the dropout.
    assert!(
        world
            .true_poses()
            .1
            .distance(Pose2::new(-0.35, -0.5, 0.0).unwrap())
            > 0.2
    );
}

#[test]
fn stale_poses_count_as_lost() {
    struct Frozen;
    impl Localization for Frozen {
        fn robot_pose(&mut self) -> Result<Stamped<Pose2>, HardwareError> {
            Ok(Stamped {
                stamp: Duration::ZERO,
                value: Pose2::new(-0.55, -0.6, 0.0).unwrap(),
            })
        }
        fn object_pose(&mut self) -> Result<Stamped<Pose2>, HardwareError> {
            Ok(Stamped {
                stamp: Duration::ZERO,
                value: Pose2::new(-0.35, -0.5, 0.0).unwrap(),
            })
        }
    }
    let world = sim(vec![]);
    let h = world.handles();
    let config = CoordinatorConfig {
        planning: PlanningMode::Deterministic,
        ..CoordinatorConfig::default()
    };
    let mut c = Coordinator::new(
        PushingTask {
            shape: ObjectShape::square(0.09).unwrap(),
            target: Target::Position(Vector2::new(1.9, 1.0)),
        },
        config,
        h.robot,
        Box::new(Frozen),
        h.obstacles,
    )
    .unwrap();
    assert!(!c.step(Duration::from_millis(100)).unwrap().stopped);
    let mut events = vec![];
    for k in 2..=20 {
        let r = c.step(Duration::from_millis(100 * k)).unwrap();
        assert_eq!(r.stopped, k > 5, "at {k}00 ms");
        events.extend(r.events);
    }
    // Reported once, naming the pose and its age.
    let stops: Vec<_> = events
        .iter()
        .filter(|e| matches!(e, CoordinatorEvent::SafetyStop { .. }))
        .collect();
    assert_eq!(stops.len(), 1, "{events:?}");
    assert!(matches!(
        stops[0],
        CoordinatorEvent::SafetyStop {
            cause: SafetyCause::PoseStale { what: "robot", .. }
        }
    ));
}

#[test]
fn the_coordinator_and_its_world_move_between_threads() {
    fn assert_send<T: Send>() {}
    assert_send::<Coordinator>();
    assert_send::<SimWorld>();
    let world = sim(vec![]);
    let c = coordinator(&world, Target::Position(Vector2::new(1.9, 1.0))).unwrap();
    // Both built here, stepped on another thread, handed back and stepped here again.
    let (mut c, mut world) = std::thread::spawn(move || {
        let (mut c, mut world) = (c, world);
        for k in 0..20 {
            c.step(Duration::from_millis(100 * k)).unwrap();
            world.advance(0.1).unwrap();
        }
        (c, world)
    })
    .join()
    .unwrap();
    let before = world.true_poses().0;
    for k in 20..40 {
        c.step(Duration::from_millis(100 * k)).unwrap();
        world.advance(0.1).unwrap();
    }
    assert_eq!(c.plan_version(), 1);
    assert!(c.finished().is_none());
    assert_ne!(
        world.true_poses().0,
        before,
        "the robot drives on after the move"
    );
}

#[test]
fn a_failed_task_says_which_leaf_failed_and_why() {
    let mut world = sim(vec![]);
    let h = world.handles();
    let config = CoordinatorConfig {
        planning: PlanningMode::Deterministic,
        planner: PlannerConfig {
            max_expansions: 3,
            ..PlannerConfig::default()
        },
        ..CoordinatorConfig::default()
    };
    let task = PushingTask {
        shape: ObjectShape::square(0.09).unwrap(),
        target: Target::Position(Vector2::new(1.9, 1.0)),
    };
    let mut c = Coordinator::new(task, config, h.robot, h.localization, h.obstacles).unwrap();
    let mut events = vec![];
    for k in 0..20 {
        events.extend(c.step(Duration::from_millis(100 * k)).unwrap().events);
        world.advance(0.1).unwrap();
    }
    assert_eq!(c.finished(), Some(Status::Failure));
    // Each of the tree's 3 attempts failed and said so, then the search for an escape push
    // (no plan from any push's end either), and that ended the task.
    let attempts: Vec<u32> = events
        .iter()
        .filter_map(|e| match e {
            CoordinatorEvent::PlanFailed { attempt, .. } => Some(*attempt),
            _ => None,
        })
        .collect();
    assert_eq!(attempts, [1, 2, 3, 4]);
    assert!(events.iter().any(|e| matches!(
        e,
        CoordinatorEvent::PlanFailed {
            attempt: 4,
            error: push_planner::Error::NoPlan(push_planner::NoPlan::NoEscapePush { .. }),
            ..
        }
    )));
    let failed: Vec<_> = events
        .iter()
        .filter_map(|e| match e {
            CoordinatorEvent::TaskFailed { leaf, reason } => Some((*leaf, reason.clone())),
            _ => None,
        })
        .collect();
    assert_eq!(failed.len(), 1, "{events:?}");
    assert_eq!(failed[0].0, leaf_names::ESCAPE_PUSH);
    assert!(
        failed[0].1.contains("A* used its 3 expansions")
            && failed[0].1.ends_with("(after 4 attempts)"),
        "{}",
        failed[0].1
    );
}

/// Poses restamped by an offset the test sets: the motion-capture clock jumps with `now`.
struct Offset(
    std::sync::Arc<std::sync::Mutex<Duration>>,
    Box<dyn Localization>,
);

impl Localization for Offset {
    fn robot_pose(&mut self) -> Result<Stamped<Pose2>, HardwareError> {
        let d = *self.0.lock().unwrap();
        self.1.robot_pose().map(|p| Stamped {
            stamp: p.stamp + d,
            ..p
        })
    }
    fn object_pose(&mut self) -> Result<Stamped<Pose2>, HardwareError> {
        let d = *self.0.lock().unwrap();
        self.1.object_pose().map(|p| Stamped {
            stamp: p.stamp + d,
            ..p
        })
    }
}

#[test]
fn regression_a_ten_hour_clock_jump_while_moving_away_is_a_pause_not_a_silent_failure() {
    // A 10 h jump during MoveAway! ended the task in failure with no event.
    let mut world = SimWorld::new(SimConfig {
        disturbances: vec![Disturbance::Displace {
            at: 15.0,
            pose: Pose2::new(-0.16, -0.14, -0.2).unwrap(),
        }],
        ..sim_config(vec![])
    })
    .unwrap();
    let h = world.handles();
    let offset = std::sync::Arc::new(std::sync::Mutex::new(Duration::ZERO));
    let config = CoordinatorConfig {
        planning: PlanningMode::Deterministic,
        ..CoordinatorConfig::default()
    };
    let task = PushingTask {
        shape: ObjectShape::square(0.09).unwrap(),
        target: Target::Position(Vector2::new(1.9, 1.0)),
    };
    let localization = Box::new(Offset(offset.clone(), h.localization));
    let mut c = Coordinator::new(task, config, h.robot, localization, h.obstacles).unwrap();
    let (mut jumped, mut events) = (false, vec![]);
    for k in 0..3000u64 {
        let now = Duration::from_millis(100 * k) + *offset.lock().unwrap();
        let r = c.step(now).unwrap();
        if !jumped && r.active == leaf_names::MOVE_AWAY {
            *offset.lock().unwrap() = Duration::from_secs(10 * 3600);
            jumped = true;
        }
        events.extend(r.events);
        if c.finished().is_some() {
            break;
        }
        world.advance(0.1).unwrap();
    }
    assert!(jumped, "MoveAway! never ran");
    assert!(events.iter().any(|e| matches!(
        e,
        CoordinatorEvent::SafetyStop {
            cause: SafetyCause::ClockJumped { .. }
        }
    )));
    match c.finished() {
        Some(Status::Success) => {}
        other => {
            let why = events
                .iter()
                .find(|e| matches!(e, CoordinatorEvent::TaskFailed { .. }));
            panic!("ended {other:?}; {why:?}");
        }
    }
}

/// Runs the corridor task with the object put down at `displaced` (robot frame, relative to
/// where the robot is at 15 s) at 15.05 s, between two ticks; returns the command of the
/// step that first measures it, and the object's true pose then and 2 s later.
fn knocked_off_the_bumper(
    displaced: Pose2,
    contact_break: push_mechanics::ContactTolerance,
) -> (Option<Unicycle>, Pose2, Pose2) {
    let config = CoordinatorConfig {
        planning: PlanningMode::Deterministic,
        contact_break,
        ..CoordinatorConfig::default()
    };
    let task = || PushingTask {
        shape: ObjectShape::square(0.09).unwrap(),
        target: Target::Position(Vector2::new(1.9, 1.0)),
    };
    let run = |disturbances: Vec<Disturbance>, steps: u64| {
        let mut world = SimWorld::new(SimConfig {
            disturbances,
            ..sim_config(vec![])
        })
        .unwrap();
        let h = world.handles();
        let mut c =
            Coordinator::new(task(), config.clone(), h.robot, h.localization, h.obstacles).unwrap();
        let mut trace = vec![];
        for k in 0..steps {
            let r = c.step(Duration::from_millis(100 * k)).unwrap();
            trace.push((r.active, r.command, world.true_poses()));
            world.advance(0.1).unwrap();
        }
        trace
    };
    // Where the robot is at 15 s, undisturbed (runs are deterministic).
    let before = run(vec![], 151);
    let (active, _, (robot, _)) = before[150];
    assert_eq!(active, leaf_names::PUSH, "pushing at 15 s");
    let pose = robot.compose(displaced);
    let after = run(vec![Disturbance::Displace { at: 15.05, pose }], 172);
    (after[151].1, after[151].2 .1, after[171].2 .1)
}

#[test]
fn a_box_knocked_off_the_bumper_stops_the_push_at_the_next_control_step() {
    // Wall-shove seeds 25, 50, 90: a box set down beside the bumper's corner was chased by
    // the MPC until the next tick ended the push, and knocked 0.2–0.5 rad round, from where
    // no plan existed. Here: 10 cm to the robot's left (overhanging the bumper's end by
    // 5.6 cm), its near side 5 cm ahead of the bumper, about 3 cm when first measured (the
    // robot drives on at 0.18 m/s), more than the 1.6 cm it needs to stop.
    let displaced = Pose2::new(0.035 + 0.05 + 0.045, 0.10, 0.0).unwrap();
    let (command, at, later) =
        knocked_off_the_bumper(displaced, CoordinatorConfig::default().contact_break);
    assert_eq!(command, Some(Unicycle::STOP));
    assert!(
        at.distance(later) < 0.005 && (at.theta - later.theta).abs() < 0.02,
        "the box was not touched: {at:?} → {later:?}"
    );
    // With no break (only ProperContact? at the tick ends the push), the same box is hit.
    let never = push_mechanics::ContactTolerance {
        along: 100.0,
        heading: 100.0,
        overhang: 100.0,
    };
    let (command, at, later) = knocked_off_the_bumper(displaced, never);
    assert_ne!(command, Some(Unicycle::STOP));
    assert!(at.distance(later) > 0.005 || (at.theta - later.theta).abs() > 0.02);
}

#[test]
fn a_task_that_makes_no_progress_ends_with_a_verdict_within_its_bound() {
    // A hand puts the box back at its start every 15 s: the robot replans and pushes again
    // and again, never beyond what its first 15 s achieved.
    let start = Scenario::default().object;
    let scenario = Scenario {
        disturbances: (1..40)
            .map(|k| Disturbance::Displace {
                at: 15.0 * k as f64,
                pose: start,
            })
            .collect(),
        ..Scenario::default()
    };
    let episode = scenario.run(|_, _, _| {}).unwrap();
    assert!(!episode.success);
    let stall = CoordinatorConfig::default()
        .progress
        .stall
        .unwrap()
        .as_secs_f64();
    let events = episode.log.events();
    let (t, bound) = events
        .iter()
        .find(|(_, e)| matches!(e, CoordinatorEvent::BoundReached { .. }))
        .expect("the bound ended it");
    let CoordinatorEvent::BoundReached {
        cause: BoundCause::Stalled { since },
        best_to_go: Some(best),
        recoveries,
    } = bound
    else {
        panic!("{bound:?}");
    };
    // The best was reached within the first cycles (the first push starts only after the
    // robot has aligned), and the verdict came one stall later, naming what was tried.
    assert!(
        *since < 45.0 && (t - since - stall).abs() < 0.2 + 1e-9,
        "{since} {t}"
    );
    assert!(*best > 1.0, "{best}");
    assert!(recoveries.contact_losses >= 4, "{recoveries:?}");
    assert!(
        episode.reason.starts_with("no progress since"),
        "{}",
        episode.reason
    );
    assert!((episode.time - t).abs() < 0.2 + 1e-9);
}

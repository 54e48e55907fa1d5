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

fn sim(dropouts: Vec<(f64, f64)>) -> SimWorld {
    SimWorld::new(SimConfig {
        shape: ObjectShape::square(0.09).unwrap(),
        pusher: PusherGeometry::turtlebot3_burger(),
        plant: PlantParams::default(),
        bounds: [-0.75, -1.0, 2.25, 1.5],
        obstacles: arena(),
        robot: Pose2::new(-0.55, -0.6, 0.0).unwrap(),
        object: Pose2::new(-0.35, -0.5, 0.0).unwrap(),
        disturbances: vec![],
        dropouts,
    })
    .unwrap()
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

#[test]
fn the_tree_is_fig_6() {
    let world = sim(vec![]);
    let c = coordinator(&world, Target::Position(Vector2::new(1.9, 1.0))).unwrap();
    let expected = "\
[o] ManipulationTask
    --> ObjectAtTarget?
    [-] Manipulate
        [o] PlanIsFeasible
            --> ReferenceFeasible?
            --> ComputePlan!
        [o] RobotInContact
            --> ProperContact?
            {-} RepositionRobot
                [o] RobotIsFree
                    --> FarFromObject?
                    --> MoveAway!
                --> AlignWithSide!
                --> MoveInContact!
        --> PushAlongTrajectory!
";
    assert_eq!(c.tree().render_structure(), expected);
    let kinds: Vec<_> = c
        .tree()
        .ids()
        .map(|id| c.tree().node_type(id).cloned().unwrap())
        .collect();
    let conditions = kinds
        .iter()
        .filter(|k| matches!(k, bt_core::NodeType::Condition))
        .count();
    let actions = kinds
        .iter()
        .filter(|k| matches!(k, bt_core::NodeType::Action))
        .count();
    assert_eq!((conditions, actions), (4, 5));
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

//! The robot-alone planner's tests.

use super::*;
use push_mechanics::PusherGeometry;

fn robot() -> Footprint {
    Footprint::robot(&PusherGeometry::turtlebot3_burger()).unwrap()
}

/// Every leg of `path` from `start`, driven as a follower would (turn in place to the
/// waypoint's heading, then straight to it), keeps `clear` from `world` and `object`.
fn swept_clear(
    world: &CollisionWorld,
    object: Option<&ConvexPolygon>,
    start: Pose2,
    path: &[Pose2],
    clear: f64,
) -> bool {
    let mut w = world.clone();
    if let Some(o) = object {
        w.add_obstacle(o.clone()).unwrap();
    }
    let fp = robot();
    let mut at = start;
    for g in path {
        for i in 0..=50 {
            let f = i as f64 / 50.0;
            let turning = Pose2 {
                theta: at.theta + normalize_angle(g.theta - at.theta) * f,
                ..at
            };
            let p = at.position() + (g.position() - at.position()) * f;
            let driving = Pose2 {
                x: p.x,
                y: p.y,
                theta: g.theta,
            };
            if w.separation(&fp, turning, clear) < clear
                || w.separation(&fp, driving, clear) < clear
            {
                return false;
            }
        }
        at = *g;
    }
    true
}

#[test]
fn in_the_open_the_path_is_a_turn_a_leg_and_a_turn() {
    let world = CollisionWorld::new(-2.0, -2.0, 2.0, 2.0).unwrap();
    let start = Pose2::new(0.0, 0.0, 0.3).unwrap();
    let goal = Pose2::new(1.0, 0.5, -1.0).unwrap();
    let c = RobotMotionConfig::default();
    let path = robot_path(&world, &robot(), None, start, RobotGoal::Pose(goal), &c).unwrap();
    assert_eq!(*path.last().unwrap(), goal);
    assert!(path.len() <= 6, "{path:?}");
    let length: f64 = std::iter::once(start)
        .chain(path.iter().copied())
        .collect::<Vec<_>>()
        .windows(2)
        .map(|w| w[0].distance(w[1]))
        .sum();
    assert!(length < 1.0_f64.hypot(0.5) * 1.1, "{length}");
    assert!(swept_clear(&world, None, start, &path, 0.019));
}

#[test]
fn regression_the_goal_join_is_waypoints_a_follower_drives_as_checked() {
    // The join from the last lattice node to an off-lattice goal used to be one waypoint,
    // the goal, left to the pose law: it swerved off the checked turn-leg-turn (in
    // MuJoCo, far enough to dither beside the goal). Now each waypoint is reached by a
    // turn in place or a straight leg along its own heading.
    let world = CollisionWorld::new(-2.0, -2.0, 2.0, 2.0).unwrap();
    let start = Pose2::new(0.0, 0.0, 0.3).unwrap();
    let c = RobotMotionConfig::default();
    for goal in [
        Pose2::new(1.0, 0.5, -1.0).unwrap(),
        Pose2::new(-0.43, 0.21, 2.5).unwrap(),
        Pose2::new(0.07, -0.61, 0.0).unwrap(),
    ] {
        let path = robot_path(&world, &robot(), None, start, RobotGoal::Pose(goal), &c).unwrap();
        assert_eq!(*path.last().unwrap(), goal);
        let mut at = start;
        for p in &path {
            let d = p.position() - at.position();
            let across = d.y * p.theta.cos() - d.x * p.theta.sin();
            assert!(
                across.abs() < 1e-9,
                "{at:?} → {p:?} is no leg along its heading"
            );
            at = *p;
        }
    }
}

#[test]
fn regression_a_straight_run_is_one_leg_not_a_waypoint_per_cell() {
    // The merge of straight moves compared each move's direction with a zero-length
    // one (the sign of ±0): runs split at every 5 cm cell, and the follower, aiming at
    // the next waypoint, crawled at 4 cm/s.
    let world = CollisionWorld::new(-2.0, -2.0, 2.0, 2.0).unwrap();
    let c = RobotMotionConfig::default();
    for (start, goal) in [
        ((0.234, 0.445, 0.63), (-0.75, -0.6, 3.0)),
        ((0.0, 0.0, 0.0), (1.2, 0.0, 0.0)),
        ((0.0, 0.0, 0.3), (-1.0, 0.4, -1.0)),
    ] {
        let start = Pose2::new(start.0, start.1, start.2).unwrap();
        let goal = Pose2::new(goal.0, goal.1, goal.2).unwrap();
        let path = robot_path(&world, &robot(), None, start, RobotGoal::Pose(goal), &c).unwrap();
        let mut at = start;
        let mut previous_leg: Option<f64> = None;
        for p in &path {
            let moved = p.distance(at) > 1e-9;
            if moved {
                assert!(previous_leg != Some(p.theta), "split leg: {path:?}");
            }
            previous_leg = moved.then_some(p.theta);
            at = *p;
        }
        assert!(path.len() <= 8, "{path:?}");
    }
}

#[test]
fn round_the_object_never_through_it() {
    // The robot faces the object's side and must reach the opposite side.
    let world = CollisionWorld::new(-2.0, -2.0, 2.0, 2.0).unwrap();
    let object = ConvexPolygon::rectangle(-0.045, -0.045, 0.045, 0.045).unwrap();
    let start = Pose2::new(-0.35, 0.0, 0.0).unwrap();
    let goal = Pose2::new(0.35, 0.0, std::f64::consts::PI).unwrap();
    let c = RobotMotionConfig::default();
    let path = robot_path(
        &world,
        &robot(),
        Some(&object),
        start,
        RobotGoal::Pose(goal),
        &c,
    )
    .unwrap();
    assert!(
        swept_clear(&world, Some(&object), start, &path, 0.019),
        "{path:?}"
    );
    // Straight through would be 0.7 m; round it is longer.
    assert!(path.iter().any(|p| p.y.abs() > 0.15), "{path:?}");
}

#[test]
fn from_contact_it_backs_straight_off_clear_of_the_wall_behind() {
    // In contact with the object (bumper touching it), a wall 0.25 m behind the axle:
    // it backs straight off, keeping clear of the wall.
    let mut world = CollisionWorld::new(-2.0, -2.0, 2.0, 2.0).unwrap();
    world
        .add_obstacle(ConvexPolygon::rectangle(-1.0, -1.0, -0.40, 1.0).unwrap())
        .unwrap();
    let object = ConvexPolygon::rectangle(0.0, -0.045, 0.09, 0.045).unwrap();
    let bumper = PusherGeometry::turtlebot3_burger().bumper_x();
    let start = Pose2::new(-bumper, 0.0, 0.0).unwrap();
    let c = RobotMotionConfig::default();
    let away = RobotGoal::AwayFrom {
        point: Vector2::new(0.045, 0.0),
        distance: 0.30,
    };
    let path = robot_path(&world, &robot(), Some(&object), start, away, &c).unwrap();
    let end = path.last().unwrap();
    assert!((end.position() - Vector2::new(0.045, 0.0)).norm() >= 0.30);
    // The first leg backs straight off (no turn while touching the object).
    assert_eq!(path[0].theta, start.theta, "{path:?}");
    assert!(path[0].x < start.x && path[0].y.abs() < 1e-9);
    assert!(swept_clear(&world, None, start, &path, 0.0), "{path:?}");
}

#[test]
fn regression_a_robot_parked_parallel_in_a_slot_drives_out_along_it() {
    // Near-wall seed 27: AlignWithSide! left the robot 9 mm from a block's face, parallel
    // to it, where any turn in place swings its rear corners nearer. The clearance asked
    // grew as soon as it moved, so no first move was free and no side was reachable.
    // Here its rear half lies in a slot 9 mm wider than it on each side; driving 4.5 cm
    // forwards, at 9 mm, leaves the slot.
    let mut world = CollisionWorld::new(-2.0, -2.0, 2.0, 2.0).unwrap();
    for (y0, y1) in [(-1.0, -0.098), (0.098, 1.0)] {
        world
            .add_obstacle(ConvexPolygon::rectangle(-1.0, y0, -0.06, y1).unwrap())
            .unwrap();
    }
    let start = Pose2::new(0.0, 0.0, 0.0).unwrap();
    let goal = RobotGoal::Pose(Pose2::new(0.5, 0.4, 1.0).unwrap());
    let c = RobotMotionConfig::default();
    let path = robot_path(&world, &robot(), None, start, goal, &c).unwrap();
    assert!(path[0].theta == 0.0 && path[0].x > 0.04, "{path:?}");
    assert!(swept_clear(&world, None, start, &path, 0.008), "{path:?}");
    // Without the hold (the clearance asked grows from the first millimetre) it is stuck.
    let no_hold = RobotMotionConfig { hold: 0.0, ..c };
    assert!(robot_path(&world, &robot(), None, start, goal, &no_hold).is_err());
}

#[test]
fn a_walled_in_goal_is_a_typed_failure_within_the_budget() {
    let mut world = CollisionWorld::new(-2.0, -2.0, 2.0, 2.0).unwrap();
    // A closed box round the goal.
    for r in [
        [0.5, 0.5, 1.5, 0.55],
        [0.5, 1.45, 1.5, 1.5],
        [0.5, 0.5, 0.55, 1.5],
        [1.45, 0.5, 1.5, 1.5],
    ] {
        world
            .add_obstacle(ConvexPolygon::rectangle(r[0], r[1], r[2], r[3]).unwrap())
            .unwrap();
    }
    let c = RobotMotionConfig {
        max_expansions: 2000,
        ..RobotMotionConfig::default()
    };
    let start = Pose2::new(-1.0, -1.0, 0.0).unwrap();
    let goal = RobotGoal::Pose(Pose2::new(1.0, 1.0, 0.0).unwrap());
    let e = robot_path(&world, &robot(), None, start, goal, &c).unwrap_err();
    assert!(
        matches!(e, Error::NoPlan(NoPlan::RobotPath { expansions: 2000, closest }) if closest > 0.3),
        "{e}"
    );
}

#[test]
fn bad_settings_and_inputs_are_refused() {
    let world = CollisionWorld::new(-2.0, -2.0, 2.0, 2.0).unwrap();
    let start = Pose2::new(0.0, 0.0, 0.0).unwrap();
    let goal = RobotGoal::Pose(Pose2::new(1.0, 0.0, 0.0).unwrap());
    for bad in [
        RobotMotionConfig {
            resolution: 0.0,
            ..Default::default()
        },
        RobotMotionConfig {
            check_step: 1.0,
            ..Default::default()
        },
        RobotMotionConfig {
            margin: f64::NAN,
            ..Default::default()
        },
        RobotMotionConfig {
            max_expansions: 0,
            ..Default::default()
        },
        RobotMotionConfig {
            hold: -0.01,
            ..Default::default()
        },
    ] {
        assert!(robot_path(&world, &robot(), None, start, goal, &bad).is_err());
    }
    let away = RobotGoal::AwayFrom {
        point: Vector2::new(f64::NAN, 0.0),
        distance: 1.0,
    };
    let c = RobotMotionConfig::default();
    assert!(robot_path(&world, &robot(), None, start, away, &c).is_err());
    let nan = Pose2 {
        x: f64::NAN,
        ..start
    };
    assert!(robot_path(&world, &robot(), None, nan, goal, &c).is_err());
}

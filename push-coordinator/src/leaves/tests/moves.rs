//! The repositioning moves: MoveAway!, AlignWithSide!, MoveInContact! and their guard.

use super::*;

#[test]
fn move_away_drives_back_past_the_standoff_and_owns_its_mode() {
    let mut c = corridor();
    let bb = planned(&mut c);
    let mut away = Move::new(
        names::MOVE_AWAY,
        move_away_goals,
        |bb, _| bb.far_from_object(),
        None,
    );
    assert_eq!(away.on_start(bb), Status::Running);
    let Mode::Drive { owner, goals, .. } = bb.mode.clone() else {
        panic!("not driving: {:?}", bb.mode);
    };
    assert_eq!(owner, names::MOVE_AWAY);
    let reposition = bb.config.planner.reposition;
    assert!(reposition.far_from_object(*goals.last().unwrap(), bb.object));
    // Another move's mode is not cleared by this one's halt.
    bb.mode = Mode::Drive {
        owner: names::ALIGN_WITH_SIDE,
        goals: goals.clone(),
        next: 0,
    };
    away.on_halted(bb);
    assert!(matches!(
        bb.mode,
        Mode::Drive {
            owner: names::ALIGN_WITH_SIDE,
            ..
        }
    ));
    // Arrived: success, idle.
    bb.robot = *goals.last().unwrap();
    assert_eq!(away.on_running(bb), Status::Success);
    assert_eq!(bb.mode, Mode::Idle);
}

#[test]
fn a_move_that_takes_too_long_replans_its_side_then_fails() {
    let mut c = corridor();
    let bb = planned(&mut c);
    let mut away = Move::new(
        names::MOVE_AWAY,
        move_away_goals,
        |bb, _| bb.far_from_object(),
        None,
    );
    // With recovery, a robot that does not arrive is a side it cannot reach: replanned,
    // `side_replans` times before the leaf fails.
    for attempt in 0..bb.config.side_replans {
        bb.side_unreachable = false;
        away.on_start(bb);
        bb.now += bb.config.move_timeout + Duration::from_millis(1);
        assert_eq!(away.on_running(bb), Status::Running, "attempt {attempt}");
        assert!(bb.side_unreachable);
        assert_eq!(bb.mode, Mode::Idle);
    }
    bb.side_unreachable = false;
    away.on_start(bb);
    bb.now += bb.config.move_timeout + Duration::from_millis(1);
    assert_eq!(away.on_running(bb), Status::Failure);
    assert_eq!(bb.mode, Mode::Idle);
    // As in the paper, without recovery, at once.
    let mut c = corridor();
    let bb = planned(&mut c);
    bb.config.recovery = false;
    away.on_start(bb);
    bb.now += bb.config.move_timeout + Duration::from_millis(1);
    assert_eq!(away.on_running(bb), Status::Failure);
}

#[test]
fn align_goes_round_to_the_approach_pose_and_move_in_ends_in_proper_contact() {
    let mut c = corridor();
    let bb = planned(&mut c);
    let contact_pose = bb.contact().unwrap().robot_pose(bb.object);
    // The robot in front of the object, across from the side to push.
    bb.robot = Pose2::new(bb.object.x + 0.35, bb.object.y, std::f64::consts::PI).unwrap();
    let goals = align_goals(bb).unwrap();
    let last = *goals.last().unwrap();
    assert_eq!(last, approach(bb));
    // Round the object, not through it: no waypoint comes near it (its half-diagonal
    // 0.064 m plus the robot's reach behind the axle, 0.105 m).
    assert!(goals.len() > 2, "goes round: {goals:?}");
    let o = bb.object.position();
    assert!(
        goals.iter().all(|g| (g.position() - o).norm() > 0.16),
        "{goals:?}"
    );
    assert!(!align_done(bb, &goals));
    bb.robot = last;
    assert!(align_done(bb, &goals));
    assert_eq!(contact_goals(bb).unwrap(), vec![contact_pose]);
    bb.robot = contact_pose;
    assert!(contact_done(bb, &[]));
}

#[test]
fn an_unreachable_side_is_replanned_a_few_times_before_align_fails() {
    // Found by the MuJoCo host: a shove left the box where the plan's side had no free
    // approach, and AlignWithSide! ended the task although another plan could push it.
    let mut c = corridor();
    let bb = planned(&mut c);
    let approach = approach(bb);
    bb.robot = Pose2::new(bb.object.x + 0.35, bb.object.y, std::f64::consts::PI).unwrap();
    // A post where the approach pose is: the side cannot be reached.
    let post = ConvexPolygon::rectangle(
        approach.x - 0.02,
        approach.y - 0.02,
        approach.x + 0.02,
        approach.y + 0.02,
    )
    .unwrap();
    bb.world.add_obstacle(post).unwrap();
    assert!(bb.plan_infeasibility().is_none());
    for attempt in 1..=bb.config.side_replans {
        let mut align = Move::new(
            names::ALIGN_WITH_SIDE,
            align_goals,
            align_done,
            Some(wired()),
        );
        assert_eq!(align.on_start(bb), Status::Running, "attempt {attempt}");
        assert_eq!(bb.plan_infeasibility(), Some(ReplanReason::SideUnreachable));
        assert!(matches!(bb.mode, Mode::Idle));
        bb.side_unreachable = false; // as a new plan would
    }
    let mut align = Move::new(
        names::ALIGN_WITH_SIDE,
        align_goals,
        align_done,
        Some(wired()),
    );
    assert_eq!(align.on_start(bb), Status::Failure);
    assert_eq!(bb.failure.as_ref().unwrap().0, names::ALIGN_WITH_SIDE);
}

#[test]
fn the_move_guard_stops_a_command_into_a_wall_but_not_one_away_from_it() {
    let mut c = corridor();
    let bb = c.blackboard_mut();
    // Facing the left wall (x = −0.7), its bumper 2 cm or so from it.
    let front = push_mechanics::PusherGeometry::turtlebot3_burger()
        .footprint()
        .iter()
        .map(|v| v.x)
        .fold(f64::MIN, f64::max);
    bb.robot = Pose2::new(-0.7 + front + 0.02, -0.3, std::f64::consts::PI).unwrap();
    let fast = push_mechanics::Unicycle::new(0.22, 0.0);
    assert!(bb.drives_into_obstacle(fast), "2.2 cm on, into the wall");
    assert!(!bb.drives_into_obstacle(push_mechanics::Unicycle::new(-0.22, 0.0)));
    assert!(!bb.drives_into_obstacle(push_mechanics::Unicycle::new(0.05, 0.0)));
}

#[test]
fn repositioning_aims_at_the_mean_of_an_object_at_rest_and_at_the_latest_pose_of_a_moving_one() {
    let mut c = corridor();
    let bb = planned(&mut c);
    let robot = bb.robot;
    // At rest, the heading noise alternates ±0.02 rad: the mean of the last 5 is within
    // 0.005 rad of the truth, the latest sample 0.02 away.
    for k in 0..10 {
        bb.now += Duration::from_millis(100);
        let theta = if k % 2 == 0 { 0.02 } else { -0.02 };
        bb.measured(robot, Pose2 { theta, ..OBJECT });
    }
    assert!(bb.object_at_rest());
    let resting = bb.resting_object();
    assert!(resting.theta.abs() < 0.005 && bb.object.theta.abs() > 0.019);
    let contact = bb.contact().unwrap().clone();
    assert_eq!(
        contact_goals(bb).unwrap(),
        vec![contact.robot_pose(resting)]
    );
    // Sliding at 0.5 m/s: the mean would trail it, so the latest pose counts.
    for k in 1..=10 {
        bb.now += Duration::from_millis(100);
        let x = OBJECT.x + 0.05 * k as f64;
        bb.measured(robot, Pose2 { x, ..OBJECT });
    }
    assert!(!bb.object_at_rest());
    assert_eq!(bb.resting_object(), bb.object);
}

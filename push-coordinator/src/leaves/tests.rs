//! Unit tests of each leaf and condition, on a real blackboard.

use super::*;
use crate::blackboard::{Blackboard, Mode, PushProgress};
use crate::config::PlanningMode;
use crate::events::{CoordinatorEvent, ReplanReason};
use crate::sim::tests::world;
use crate::{Coordinator, CoordinatorConfig, PushingTask};
use bt_core::{Action, Status};
use push_mechanics::{normalize_angle, Pose2};
use push_mechanics::{ConvexPolygon, ObjectShape, Vector2};
use push_planner::Target;
use std::time::Duration;

/// A coordinator on the simulated arena (its blackboard is what the leaves see), with
/// the robot and the object where the test puts them.
fn coordinator(target: Target) -> Coordinator {
    let w = world();
    let h = w.handles();
    Coordinator::new(
        PushingTask {
            shape: ObjectShape::square(0.09).unwrap(),
            target,
        },
        CoordinatorConfig {
            planning: PlanningMode::Deterministic,
            ..CoordinatorConfig::default()
        },
        h.robot,
        h.localization,
        h.obstacles,
    )
    .unwrap()
}

fn corridor() -> Coordinator {
    coordinator(Target::Position(Vector2::new(1.9, 1.0)))
}

fn place(bb: &mut Blackboard, robot: Pose2, object: Pose2) {
    bb.robot = robot;
    bb.object = object;
}

const OBJECT: Pose2 = Pose2 {
    x: -0.35,
    y: -0.5,
    theta: 0.0,
};

/// The approach pose behind the current action's side.
fn approach(bb: &Blackboard) -> Pose2 {
    let r = bb.config.planner.reposition;
    r.approach_pose(
        bb.contact().unwrap(),
        bb.object,
        &bb.world,
        &bb.robot_footprint,
    )
    .unwrap()
}

/// A blackboard with a plan, the robot in ideal contact on the first action's side.
fn planned(c: &mut Coordinator) -> &mut Blackboard {
    let bb = c.blackboard_mut();
    place(bb, Pose2::new(-0.6, -0.7, 0.0).unwrap(), OBJECT);
    let mut plan = ComputePlan::default();
    assert_eq!(plan.on_start(bb), Status::Running);
    assert_eq!(plan.on_running(bb), Status::Success);
    let robot = bb.contact().unwrap().robot_pose(OBJECT);
    bb.robot = robot;
    bb
}

#[test]
fn compute_plan_delivers_a_versioned_plan_or_fails_with_a_reason() {
    let mut c = corridor();
    let bb = planned(&mut c);
    assert_eq!(bb.plan_version, 1);
    assert!(matches!(
        bb.events[..],
        [
            CoordinatorEvent::Replan {
                previous: 0,
                reason: crate::events::ReplanReason::NoPlan
            },
            CoordinatorEvent::PlanReady { version: 1, .. }
        ]
    ));
    // A start outside the map: each start of the leaf is one attempt, counted across the
    // restarts the recovery tree's Retry makes, with one Replan for them all.
    bb.events.clear();
    bb.object = Pose2::new(2.5, 0.0, 0.0).unwrap();
    for attempt in 1..=3u32 {
        let mut plan = ComputePlan::default();
        assert_eq!(plan.on_start(bb), Status::Running, "waits for the result");
        assert_eq!(plan.on_running(bb), Status::Failure);
        assert!(
            matches!(bb.events.last().unwrap(), CoordinatorEvent::PlanFailed {
                attempt: a,
                reason,
                error: push_planner::Error::StartInvalid(push_planner::Placement::OutsideMap { .. }),
            } if *a == attempt && reason.contains("outside"))
        );
        assert!(bb
            .failure
            .as_ref()
            .unwrap()
            .1
            .ends_with(&format!("(after {attempt} attempts)")));
    }
    let replans = bb
        .events
        .iter()
        .filter(|e| matches!(e, CoordinatorEvent::Replan { .. }));
    assert_eq!(replans.count(), 1);
    // A refused start has no way out: EscapePush! fails at once with the last reason.
    let mut escape = ComputePlan::escape();
    assert_eq!(escape.on_start(bb), Status::Failure);
    let (leaf, why) = bb.failure.clone().unwrap();
    assert_eq!(leaf, names::ESCAPE_PUSH);
    assert!(why.contains("outside"), "{why}");
    // A target no plan can reach fails its attempt with the target's error.
    bb.events.clear();
    bb.recovery = Default::default();
    bb.object = OBJECT;
    bb.target = push_planner::Target::Position(push_mechanics::Vector2::new(0.75, -0.5));
    let mut plan = ComputePlan::default();
    plan.on_start(bb);
    assert_eq!(plan.on_running(bb), Status::Failure);
    assert!(matches!(
        &bb.events[1..],
        [CoordinatorEvent::PlanFailed {
            attempt: 1,
            error: push_planner::Error::TargetInvalid(_),
            ..
        }]
    ));
    assert_eq!(bb.plan_version, 1, "the old plan stays");
}

#[test]
fn the_conditions_read_the_blackboard() {
    let mut c = corridor();
    let bb = planned(&mut c);
    assert!(bb.proper_contact() && !bb.far_from_object());
    assert!(bb.reference_feasible(), "on the reference at its start");
    assert!(!bb.at_target());
    bb.plan_exhausted = true;
    assert!(!bb.reference_feasible(), "an exhausted plan is no plan");
    // One measurement at the target is not success: the mean of the last five is judged.
    let at = Pose2::new(1.85, 0.95, 2.0).unwrap();
    bb.measured(bb.robot, at);
    assert!(!bb.at_target());
    for _ in 0..4 {
        bb.measured(bb.robot, at);
    }
    assert!(bb.at_target() && !bb.proper_contact());
    // 9.8 cm away is within the tolerance (10 cm) but not its margin (5 mm).
    let near = Pose2::new(1.9 - 0.098, 1.0, 0.0).unwrap();
    for _ in 0..5 {
        bb.measured(bb.robot, near);
    }
    assert!(!bb.at_target());
    bb.robot = Pose2::new(1.0, 0.0, 0.0).unwrap();
    assert!(bb.far_from_object());
}

#[test]
fn regression_one_noisy_heading_sample_does_not_end_a_push() {
    // Found by the MuJoCo host: with 0.02 rad of noise on each pose, a single sample's
    // relative heading beyond the 0.1 rad tolerance ended pushes in proper contact.
    let mut c = corridor();
    let bb = planned(&mut c);
    let (robot, object) = (bb.robot, bb.object);
    let turned = |by: f64| Pose2 {
        theta: object.theta + by,
        ..object
    };
    for _ in 0..3 {
        bb.measured(robot, object);
    }
    bb.measured(robot, turned(0.12));
    assert!(
        bb.proper_contact(),
        "one sample 0.12 rad off among good ones"
    );
    bb.measured(robot, turned(0.12));
    bb.measured(robot, turned(0.12));
    assert!(!bb.proper_contact(), "three in a row: the box has turned");
    for _ in 0..3 {
        bb.measured(robot, object);
    }
    assert!(bb.proper_contact());
}

#[test]
fn move_away_drives_back_past_the_standoff_and_owns_its_mode() {
    let mut c = corridor();
    let bb = planned(&mut c);
    let mut away = Move::new(names::MOVE_AWAY, move_away_goals, |bb, _| {
        bb.far_from_object()
    });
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
    let mut away = Move::new(names::MOVE_AWAY, move_away_goals, |bb, _| {
        bb.far_from_object()
    });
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
    assert!(bb.reference_feasible());
    for attempt in 1..=bb.config.side_replans {
        let mut align = Move::new(names::ALIGN_WITH_SIDE, align_goals, align_done);
        assert_eq!(align.on_start(bb), Status::Running, "attempt {attempt}");
        assert_eq!(bb.infeasibility(), Some(ReplanReason::SideUnreachable));
        assert!(matches!(bb.mode, Mode::Idle));
        bb.side_unreachable = false; // as a new plan would
    }
    let mut align = Move::new(names::ALIGN_WITH_SIDE, align_goals, align_done);
    assert_eq!(align.on_start(bb), Status::Failure);
    assert_eq!(bb.failure.as_ref().unwrap().0, names::ALIGN_WITH_SIDE);
}

#[test]
fn push_tracks_by_time_finishes_actions_and_reports_lost_contact() {
    let mut c = corridor();
    let bb = planned(&mut c);
    bb.now = Duration::from_secs(1000);
    let mut push = Push;
    assert_eq!(push.on_start(bb), Status::Running);
    assert_eq!(bb.mode, Mode::Push);
    let start = bb.push.unwrap().start;
    bb.now += Duration::from_secs(2);
    let steps = (2.0 / bb.config.planner.sample_time).round() as usize;
    assert_eq!(bb.tracked_index(), Some(start + steps));
    // At the last action's end: done, the plan exhausted.
    let actions = bb.plan.as_ref().unwrap().actions.len();
    bb.action = actions - 1;
    let end = bb.reference().unwrap().last().state;
    bb.robot = bb.contact().unwrap().model().robot_pose(end);
    bb.object = Pose2 {
        theta: normalize_angle(end.theta - bb.contact().unwrap().heading_offset()),
        ..end
    };
    bb.push = Some(PushProgress {
        start: 0,
        since: bb.now - Duration::from_secs_f64(bb.reference().unwrap().duration() + 0.1),
    });
    bb.events.clear();
    assert_eq!(push.on_running(bb), Status::Running);
    assert!(matches!(
        bb.events[..],
        [CoordinatorEvent::ActionDone { .. }]
    ));
    assert!(bb.plan_exhausted && bb.mode == Mode::Idle);
    // Halted while pushing with the object knocked away: contact lost.
    bb.plan_exhausted = false;
    bb.action = 0;
    let robot = bb.contact().unwrap().robot_pose(OBJECT);
    place(bb, robot, OBJECT);
    push.on_start(bb);
    assert!(bb.was_pushing_in_contact);
    bb.object.x += 0.2;
    bb.events.clear();
    push.on_halted(bb);
    assert!(matches!(bb.events[..], [CoordinatorEvent::ContactLost]));
    assert_eq!(bb.mode, Mode::Idle);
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
fn compute_plan_waits_for_a_sliding_box_to_come_to_rest_but_not_for_ever() {
    let mut c = corridor();
    let bb = c.blackboard_mut();
    place(bb, Pose2::new(-0.6, -0.7, 0.0).unwrap(), OBJECT);
    // The box slides at 0.1 m/s for a second, measured every 0.1 s.
    for k in 0..=10 {
        bb.now = Duration::from_millis(100 * k);
        bb.measured(
            bb.robot,
            Pose2 {
                x: OBJECT.x + 0.01 * k as f64,
                ..OBJECT
            },
        );
    }
    assert!((bb.object_speed().unwrap() - 0.1).abs() < 1e-9);
    let mut plan = ComputePlan::default();
    assert_eq!(plan.on_start(bb), Status::Running);
    assert!(plan.pending.is_none(), "no planning while it slides");
    // It stops: once the last second holds no motion, planning starts.
    let rest = bb.object;
    let mut started = None;
    for k in 11..=30 {
        bb.now = Duration::from_millis(100 * k);
        bb.measured(bb.robot, rest);
        plan.on_running(bb);
        if plan.pending.is_some() && started.is_none() {
            started = Some(k);
        }
    }
    let k = started.expect("planned once at rest");
    assert!((13..=20).contains(&k), "started at step {k}");
    assert!(bb.plan.is_some());
    // A box that never stops is planned from after `rest_wait`.
    let mut plan = ComputePlan::default();
    let t0 = bb.now;
    let mut started = None;
    for k in 1..=50 {
        bb.now = t0 + Duration::from_millis(100 * k);
        bb.measured(
            bb.robot,
            Pose2 {
                x: rest.x + 0.01 * k as f64,
                ..rest
            },
        );
        match k {
            ..=9 => continue,
            10 => plan.on_start(bb),
            _ => plan.on_running(bb),
        };
        if plan.pending.is_some() && started.is_none() {
            started = Some(k);
        }
    }
    assert_eq!(started, Some(30), "after rest_wait (2 s)");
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

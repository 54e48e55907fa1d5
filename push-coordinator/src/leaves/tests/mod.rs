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

/// A leaf's ports as the shipped tree binds them.
fn wired() -> bt_core::PortMap {
    bt_core::PortMap::in_root_scope([(ports::PLAN, ports::PLAN_ENTRY)])
}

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
    let mut plan = ComputePlan::new(false, wired());
    assert_eq!(plan.on_start(bb), Status::Running);
    assert_eq!(plan.on_running(bb), Status::Success);
    let robot = bb.contact().unwrap().robot_pose(OBJECT);
    bb.robot = robot;
    bb
}

mod moves;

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
        let mut plan = ComputePlan::new(false, wired());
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
    let mut escape = ComputePlan::new(true, wired());
    assert_eq!(escape.on_start(bb), Status::Failure);
    let (leaf, why) = bb.failure.clone().unwrap();
    assert_eq!(leaf, names::ESCAPE_PUSH);
    assert!(why.contains("outside"), "{why}");
    // A target no plan can reach fails its attempt with the target's error.
    bb.events.clear();
    bb.recovery = Default::default();
    bb.object = OBJECT;
    bb.target = push_planner::Target::Position(push_mechanics::Vector2::new(0.75, -0.5));
    let mut plan = ComputePlan::new(false, wired());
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
    assert!(bb.in_proper_contact() && !bb.far_from_object());
    assert!(
        bb.plan_infeasibility().is_none(),
        "on the reference at its start"
    );
    assert!(!bb.at_target());
    bb.plan_exhausted = true;
    assert!(
        bb.plan_infeasibility().is_some(),
        "an exhausted plan is no plan"
    );
    // One measurement at the target is not success: the mean of the last five is judged.
    let at = Pose2::new(1.85, 0.95, 2.0).unwrap();
    bb.measured(bb.robot, at);
    assert!(!bb.at_target());
    for _ in 0..4 {
        bb.measured(bb.robot, at);
    }
    assert!(bb.at_target() && !bb.in_proper_contact());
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
        bb.in_proper_contact(),
        "one sample 0.12 rad off among good ones"
    );
    bb.measured(robot, turned(0.12));
    bb.measured(robot, turned(0.12));
    assert!(
        !bb.in_proper_contact(),
        "three in a row: the box has turned"
    );
    for _ in 0..3 {
        bb.measured(robot, object);
    }
    assert!(bb.in_proper_contact());
}

#[test]
fn regression_a_millimetre_overhang_does_not_end_a_push_underway() {
    // Found with the MuJoCo host: off-centre pushes leave the side 4 mm from the bumper's
    // end, and most contact losses were overhangs of the mean pose of a few millimetres
    // (the median 2 mm) that noise and a little sliding make.
    let mut c = corridor();
    let bb = planned(&mut c);
    let contact = bb.contact().unwrap().clone();
    let ideal = contact.contact_offset();
    let overhanging = |by: f64| {
        let side = if ideal.y < 0.0 { -1.0 } else { 1.0 };
        let shift = contact.lateral_room() - ideal.y.abs() + by;
        Pose2 {
            y: ideal.y + side * shift,
            ..ideal
        }
    };
    let robot = bb.robot;
    let measure = |bb: &mut Blackboard, by: f64| {
        for _ in 0..bb.config.condition_window {
            bb.measured(robot, robot.compose(overhanging(by)));
        }
    };
    measure(bb, 0.005);
    assert!(
        !bb.in_proper_contact(),
        "a push starts only wholly on the bumper"
    );
    measure(bb, -0.001);
    let mut push = Push { ports: wired() };
    assert_eq!(push.on_start(bb), Status::Running);
    measure(bb, 0.005);
    assert!(
        bb.in_proper_contact(),
        "5 mm over, underway: the push goes on"
    );
    measure(bb, 0.012);
    assert!(!bb.in_proper_contact(), "past the 1 cm hold: contact lost");
    // The heading's hold: 0.12 rad keeps a push underway, 0.2 rad ends it.
    let turned = |by: f64| Pose2 {
        theta: ideal.theta + by,
        ..ideal
    };
    for (by, kept) in [(0.12, true), (0.2, false)] {
        for _ in 0..bb.config.condition_window {
            bb.measured(robot, robot.compose(turned(by)));
        }
        assert_eq!(bb.in_proper_contact(), kept, "turned by {by} rad");
    }
    bb.events.clear();
    push.on_halted(bb);
    assert!(matches!(bb.events[..], [CoordinatorEvent::ContactLost]));
    assert!(!bb.in_proper_contact());
}

#[test]
fn push_tracks_by_time_finishes_actions_and_reports_lost_contact() {
    let mut c = corridor();
    let bb = planned(&mut c);
    bb.now = Duration::from_secs(1000);
    let mut push = Push { ports: wired() };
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
        heading: bb.robot.theta,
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
    let mut plan = ComputePlan::new(false, wired());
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
    let mut plan = ComputePlan::new(false, wired());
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

/// The first action of a corridor plan turned into a sliding turn of 0.5 rad at 0.15 m:
/// the plan on the port and under way.
fn sliding(bb: &mut Blackboard) {
    let mut plan = (**bb.plan.as_ref().unwrap()).clone();
    let first = &mut plan.actions[0];
    first.motion = push_planner::PushMotion::SlidingTurn {
        direction: push_mechanics::TurnDirection::Left,
        radius: 0.15,
        angle: 0.5,
        ends_in: first.contact,
    };
    let plan = std::sync::Arc::new(plan);
    let ports = wired();
    ports
        .set(&mut bb.entries, ports::PLAN, plan.clone())
        .unwrap();
    bb.adopt(plan);
}

#[test]
fn a_sliding_turn_is_driven_to_its_angle_not_tracked() {
    let mut c = corridor();
    let bb = planned(&mut c);
    sliding(bb);
    bb.now = Duration::from_secs(1000);
    let mut push = Push { ports: wired() };
    assert_eq!(push.on_start(bb), Status::Running);
    assert_eq!(bb.push.unwrap().start, 0);
    // Turned less than its angle, though near the reference's end: still running.
    let end = bb.reference().unwrap().last().state;
    place(bb, bb.contact().unwrap().model().robot_pose(end), bb.object);
    bb.robot.theta = bb.push.unwrap().heading + 0.3;
    bb.now += Duration::from_secs(1);
    assert_eq!(push.on_running(bb), Status::Running);
    assert!(bb.push.is_some() && bb.action == 0);
    // Turned its angle: done, the next action under way.
    bb.robot.theta += 0.21;
    bb.events.clear();
    push.on_running(bb);
    assert!(matches!(
        bb.events[..],
        [CoordinatorEvent::ActionDone { action: 0 }]
    ));
    assert!(bb.push.is_none() && (bb.action == 1 || bb.plan_exhausted));
    // Never for ever: past the reference's time and `push_overrun`, done whatever it turned.
    (bb.action, bb.plan_exhausted) = (0, false);
    push.on_start(bb);
    bb.push = Some(PushProgress {
        start: 0,
        since: bb.now - Duration::from_secs_f64(bb.reference().unwrap().duration() + 10.1),
        heading: bb.robot.theta,
    });
    bb.events.clear();
    push.on_running(bb);
    assert!(matches!(
        bb.events[..],
        [CoordinatorEvent::ActionDone { action: 0 }]
    ));
}

#[test]
fn a_sliding_turn_waits_for_the_object_at_its_start_or_replans() {
    let mut c = corridor();
    let bb = planned(&mut c);
    sliding(bb);
    // Where it starts (the planned first state): no reason to replan, though Alg. 1
    // would judge the turn by a sticking model.
    let robot = bb.robot;
    for _ in 0..bb.config.condition_window {
        bb.measured(robot, OBJECT);
    }
    assert_eq!(bb.plan_infeasibility(), None);
    // The box 5 cm off it before the turn starts: the turn would end elsewhere.
    let off = Pose2 {
        y: OBJECT.y + 0.05,
        ..OBJECT
    };
    for _ in 0..bb.config.condition_window {
        bb.measured(robot, off);
    }
    assert_eq!(bb.plan_infeasibility(), Some(ReplanReason::TurnStartMissed));
    // Under way, the turn runs on: it is judged where it ends.
    bb.push = Some(PushProgress {
        start: 0,
        since: bb.now,
        heading: bb.robot.theta,
    });
    assert_eq!(bb.plan_infeasibility(), None);
}

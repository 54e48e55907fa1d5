//! Starts no ordinary plan leaves: a box close to a wall (the RRT* clearance relaxed near
//! the start, pushes that start within the guaranteed gap checked densely), and a box with
//! no room to turn away at the pushing radius (an escape push).

use push_mechanics::{Pose2, Vector2};
use push_planner::*;

mod common;
use common::{planner, TARGET};

#[test]
fn regression_a_box_7_cm_from_a_wall_is_planned_from_not_refused_by_rrt_star() {
    // Shoved to 2.5 cm from the left block's face (its centre 7 cm away): with the full
    // 12 cm clearance asked from the start no edge leaves it (a tree of one node).
    let start = Pose2::new(0.18, -0.3, 0.0).unwrap();
    let rrt = PlannerConfig {
        guide: PathGuide::RrtStar,
        ..PlannerConfig::default()
    };
    let paper = planner(PlannerConfig {
        tight_end_ramp: None,
        ..rrt
    });
    assert!(matches!(
        paper.plan(start, TARGET),
        Err(Error::NoPlan(NoPlan::PathBudget { nodes: 1, .. }))
    ));
    let relaxed = planner(rrt);
    match relaxed.plan(start, TARGET) {
        Ok(plan) => {
            // Away from the start the path keeps the full clearance.
            let world = CollisionWorld::authors_arena();
            for p in plan
                .object_path
                .iter()
                .filter(|p| (*p - start.position()).norm() > 0.2)
            {
                assert!(world.point_clearance(*p) >= 0.12 - 1e-9, "{p:?}");
            }
        }
        // RRT* now leaves the start; whatever fails, it is not RRT*'s budget.
        Err(e) => assert!(
            !matches!(e, Error::NoPlan(NoPlan::PathBudget { .. })),
            "{e}"
        ),
    }
}

#[test]
fn regression_a_box_whose_robot_starts_within_the_guaranteed_gap_of_a_wall_is_planned_from() {
    // 6.5 cm from the corridor's floor and 6.5 cm above the outer bottom wall: the robot,
    // 4.4 cm wider than the box on each side, starts 2 cm from the wall, inside the 3.6 cm
    // every pose checked at 5 cm had to keep, so every push from there was refused.
    let world = CollisionWorld::authors_arena();
    for start in [
        Pose2::new(0.72, 0.36, 0.0).unwrap(),
        Pose2::new(-0.28, -0.84, 0.0).unwrap(),
    ] {
        let p = planner(PlannerConfig::default());
        let plan = p.plan(start, TARGET).unwrap();
        let first = &plan.actions[0];
        assert_eq!(first.lateral, 0.0, "{start:?}: a centred plan exists");
        let contact = p.contacts()[first.side].as_ref().unwrap();
        let footprint = p.contact_footprint(first.side).unwrap();
        let robot = |s: &push_mechanics::ReferenceSample| contact.model().robot_pose(s.state);
        let at_start = world.clearance(footprint, robot(&first.trajectory.samples()[0]));
        assert!(at_start > 0.0 && at_start < 0.036, "{start:?}: {at_start}");
        assert_clear_to_target(&p, &plan, start);
    }
}

/// Every sample of every push clear of `p`'s obstacles by parry's exact distance, robot and
/// object in the action's own contact, and the plan ends at the target.
fn assert_clear_to_target(p: &Planner, plan: &ManipulationPlan, start: Pose2) {
    for a in &plan.actions {
        let m = p.contact_mode(a.side, a.lateral).unwrap();
        let c = &p.contact_modes()[m];
        let f = Footprint::in_contact(c).unwrap();
        for s in a.trajectory.samples() {
            let q = c.model().robot_pose(s.state);
            assert!(
                p.world().clearance(&f, q) > 0.0,
                "{start:?}: collides at {q:?}"
            );
        }
    }
    let end = plan.actions.last().unwrap().trajectory.last().state;
    assert!((end.position() - Vector2::new(1.9, 1.0)).norm() < 0.05);
}

#[test]
fn regression_a_box_5_cm_from_a_wall_is_pushed_along_it_off_the_bumpers_centre() {
    // 5 cm from the corridor's floor or ceiling, or from the left block's face: centred on
    // the bumper, the robot sticks out 4.4 cm towards the wall past the box, so no push
    // along the wall keeps the gap; 4 cm off centre it sticks out 4 mm.
    // (Without the lattice, whose pushes off the guide find other ways out.)
    let centred = planner(PlannerConfig {
        lateral_contact: 0.0,
        lattice_reach: 0.0,
        ..PlannerConfig::default()
    });
    let p = planner(PlannerConfig::default());
    for start in [
        Pose2::new(0.4, 0.345, 0.0).unwrap(),
        Pose2::new(1.0, 0.345, 0.0).unwrap(),
        Pose2::new(0.7, 0.655, 0.0).unwrap(),
        Pose2::new(0.15, -0.4, 0.0).unwrap(),
    ] {
        assert!(
            matches!(centred.plan(start, TARGET), Err(Error::NoPlan(_))),
            "{start:?}"
        );
        let plan = p.plan(start, TARGET).unwrap();
        let first = &plan.actions[0];
        assert!(
            first.lateral.abs() == 0.04,
            "{start:?}: {:?}",
            first.lateral
        );
        // The box sits at the wall's end of the bumper: the robot stands back from the wall.
        let c = &p.contact_modes()[p.contact_mode(first.side, first.lateral).unwrap()];
        let robot = c.model().robot_pose(first.trajectory.samples()[0].state);
        let centred_robot = p.contacts()[first.side].as_ref().unwrap().robot_pose(start);
        let alone = p.robot_footprint();
        assert!(
            p.world().clearance(alone, robot) > p.world().clearance(alone, centred_robot) + 0.03,
            "{start:?}"
        );
        assert_clear_to_target(&p, &plan, start);
    }
}

#[test]
fn an_escape_push_leads_to_a_plan_where_no_plan_leaves_the_start() {
    // Near-wall family seed 28: the box 16 cm above the bottom wall, turned 0.13 rad, where
    // three reseeded plans find no sequence of pushes.
    let start = Pose2::new(
        -0.29517533917228506,
        -0.7880157904787715,
        -0.12736555925519252,
    )
    .unwrap();
    let joins_only = PlannerConfig {
        lattice_reach: 0.0,
        ..PlannerConfig::default()
    };
    for seed in 1..=3 {
        let p = planner(PlannerConfig { seed, ..joins_only });
        assert!(
            matches!(p.plan(start, TARGET), Err(Error::NoPlan(_))),
            "seed {seed}"
        );
    }
    let p = planner(joins_only);
    let plan = p.escape_push(start, TARGET).unwrap();
    // The escape is one push of at most 50 cm, then an ordinary plan to the target.
    let escape = &plan.actions[0].trajectory;
    let (first, last) = (escape.samples()[0].state, escape.last().state);
    assert!((first.position() - start.position()).norm() < 1e-9);
    assert!((last.position() - first.position()).norm() <= 0.5 + 1e-9);
    assert!(plan.actions.len() >= 2);
    let end = plan.actions.last().unwrap().trajectory.last().state;
    assert!(
        (end.position() - Vector2::new(1.9, 1.0)).norm() < 0.05,
        "{end:?}"
    );
    assert_eq!(plan.object_path[0], start.position());
    // The next push's side is one the robot can drive to from where the escape leaves it
    // (the episode of that seed escaped to where the plan's next side was unreachable).
    let pushed = mode(&p, &plan.actions[0]);
    let object = Pose2 {
        theta: push_mechanics::normalize_angle(last.theta - pushed.heading_offset()),
        ..last
    };
    assert!(reaches(
        &p,
        pushed.robot_pose(object),
        object,
        &plan.actions[1]
    ));
}

#[test]
fn regression_near_wall_seed_28_the_lattice_leaves_a_start_no_join_leaves() {
    // The start of the escape test above: the joins along the guide leave it for no
    // contact, the lattice's pushes (along the wall, then away) do, in one plan.
    let start = Pose2::new(
        -0.29517533917228506,
        -0.7880157904787715,
        -0.12736555925519252,
    )
    .unwrap();
    let joins_only = planner(PlannerConfig {
        lattice_reach: 0.0,
        ..PlannerConfig::default()
    });
    assert!(matches!(
        joins_only.plan(start, TARGET),
        Err(Error::NoPlan(NoPlan::NoSideSequence {
            reached_waypoint: 0,
            ..
        }))
    ));
    let p = planner(PlannerConfig::default());
    let plan = p.plan(start, TARGET).unwrap();
    let first = plan.actions[0].trajectory.samples()[0].state;
    assert!((first.position() - start.position()).norm() < 1e-9);
    assert_clear_to_target(&p, &plan, start);
}

#[test]
fn regression_an_escape_push_for_the_robot_is_of_a_side_it_can_drive_to() {
    // Near-wall seed 34: the box 12 cm above the bottom wall, the robot up by the corridor's
    // mouth. The escape push found was of the box's left side, whose approach, 4 cm from
    // the left wall, the robot has no path to: twice AlignWithSide! could not start.
    let (start, robot) = (
        Pose2::new(-0.398, -0.782, 0.169).unwrap(),
        Pose2::new(-0.206, -0.173, 1.159).unwrap(),
    );
    let p = planner(PlannerConfig::default());
    let blind = p.escape_push(start, TARGET).unwrap();
    assert!(!reaches(&p, robot, start, &blind.actions[0]));
    match p.escape_push_for_robot(start, TARGET, robot) {
        Ok(plan) => assert!(reaches(&p, robot, start, &plan.actions[0])),
        Err(e) => assert!(
            matches!(e, Error::NoPlan(NoPlan::NoEscapePush { .. })),
            "{e}"
        ),
    }
}

/// The contact model of `action`.
fn mode<'a>(p: &'a Planner, action: &PushAction) -> &'a push_mechanics::SideContact {
    &p.contact_modes()[p.contact_mode(action.side, action.lateral).unwrap()]
}

/// Whether a robot at `robot` has a path of its own to an approach pose of `action`'s side
/// of the object at `object`.
fn reaches(p: &Planner, robot: Pose2, object: Pose2, action: &PushAction) -> bool {
    let contact = mode(p, action);
    let outline = contact.shape().outline_at(object).unwrap();
    let r = &p.config().reposition;
    let footprint = p.robot_footprint();
    r.approach_poses(contact, object, p.world(), footprint)
        .into_iter()
        .any(|goal| {
            let goal = RobotGoal::Pose(goal);
            robot_path(p.world(), footprint, Some(&outline), robot, goal, &r.motion).is_ok()
        })
}

#[test]
fn with_nowhere_to_go_there_is_no_escape_and_the_error_says_so() {
    // Boxed in: a box in a pocket just larger than it, no side has room for the robot.
    let mut world = CollisionWorld::new(-1.0, -1.0, 1.0, 1.0).unwrap();
    for r in [
        [-0.2, -0.2, 0.2, -0.06],
        [-0.2, 0.06, 0.2, 0.2],
        [-0.2, -0.06, -0.06, 0.06],
        [0.06, -0.06, 0.2, 0.06],
    ] {
        world
            .add_obstacle(push_mechanics::ConvexPolygon::rectangle(r[0], r[1], r[2], r[3]).unwrap())
            .unwrap();
    }
    let p = Planner::new(&common::contacts(), world, PlannerConfig::default()).unwrap();
    let e = p
        .escape_push(
            Pose2::new(0.0, 0.0, 0.0).unwrap(),
            Target::Position(Vector2::new(0.7, 0.7)),
        )
        .unwrap_err();
    assert!(
        matches!(
            e,
            Error::NoPlan(NoPlan::Cornered {
                modes: 0,
                best: 0.0,
                ..
            })
        ),
        "{e}"
    );
}

#[test]
fn regression_a_box_in_a_corner_pocket_is_reported_cornered_not_merely_without_escape() {
    // Near-wall seed 112: the box put down 15 cm above the bottom wall and 17 cm from the
    // left wall. The robot can reach only the sides facing out of the corner, and each
    // pushes the box deeper into it; the task ended "no escape push", which hid that no
    // pushing planner could have done better.
    let (start, robot) = (
        Pose2::new(-0.4406, -0.7543, 0.1594).unwrap(),
        Pose2::new(0.1814, 0.3558, 0.3725).unwrap(),
    );
    let p = planner(PlannerConfig::default());
    for e in [
        p.escape_push(start, TARGET).unwrap_err(),
        p.escape_push_for_robot(start, TARGET, robot).unwrap_err(),
    ] {
        let Error::NoPlan(NoPlan::Cornered {
            clearance,
            modes,
            best,
        }) = e
        else {
            panic!("{e}");
        };
        assert!(modes > 0 && best > 0.0 && best <= clearance, "{e}");
        assert!((clearance - 0.196).abs() < 2e-3, "{e}");
    }
    // A step out of the corner (the same box 20 cm further right) is not cornered.
    let freer = Pose2 {
        x: start.x + 0.2,
        ..start
    };
    assert!(!matches!(
        p.escape_push(freer, TARGET),
        Err(Error::NoPlan(NoPlan::Cornered { .. }))
    ));
}

#[test]
fn regression_mujoco_harsh_shove_a_box_pressed_against_a_block_is_cornered() {
    // The MuJoCo host with three shoves and floor friction ±50 % (seeds 3 and 8): shoved
    // against the lower block's corner (6 mm off it) and under the upper block (0.5 mm off
    // it), each turned about 0.5 rad to the block's face. The sides the robot can stand
    // behind all push the box nearer the block, and the others have the robot inside it:
    // without contact with the block (which the plant does not model) no push is free.
    let p = planner(PlannerConfig::default());
    for (object, robot) in [
        ((0.182, 0.264, -1.02), (0.051, 0.297, 0.58)),
        ((0.266, 0.689, -1.10), (0.219, 0.595, 0.45)),
    ] {
        let object = Pose2::new(object.0, object.1, object.2).unwrap();
        let robot = Pose2::new(robot.0, robot.1, robot.2).unwrap();
        assert!(p.plan_for_robot(object, TARGET, robot).is_err());
        let e = p.escape_push_for_robot(object, TARGET, robot).unwrap_err();
        let Error::NoPlan(NoPlan::Cornered { modes, best, .. }) = e else {
            panic!("{e}");
        };
        assert!(modes >= 5 && best == 0.0, "{e}");
    }
}

//! Starts no ordinary plan leaves: a box close to a wall (the RRT* clearance relaxed near
//! the start), and a box with no room to turn away at the pushing radius (an escape push).

use push_mechanics::{Pose2, Vector2};
use push_planner::*;

mod common;
use common::{planner, TARGET};

#[test]
fn regression_a_box_7_cm_from_a_wall_is_planned_from_not_refused_by_rrt_star() {
    // Shoved to 2.5 cm from the left block's face (its centre 7 cm away): with the full
    // 12 cm clearance asked from the start no edge leaves it (a tree of one node).
    let start = Pose2::new(0.18, -0.3, 0.0).unwrap();
    let paper = planner(PlannerConfig {
        start_clearance_ramp: None,
        ..PlannerConfig::default()
    });
    assert!(matches!(
        paper.plan(start, TARGET),
        Err(Error::NoPlan(NoPlan::PathBudget { nodes: 1, .. }))
    ));
    let relaxed = planner(PlannerConfig::default());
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
fn an_escape_push_leads_to_a_plan_where_no_plan_leaves_the_start() {
    // Near-wall family seed 28: the box 16 cm above the bottom wall, turned 0.13 rad, where
    // three reseeded plans find no sequence of pushes.
    let start = Pose2::new(
        -0.29517533917228506,
        -0.7880157904787715,
        -0.12736555925519252,
    )
    .unwrap();
    for seed in 1..=3 {
        let p = planner(PlannerConfig {
            seed,
            ..PlannerConfig::default()
        });
        assert!(
            matches!(p.plan(start, TARGET), Err(Error::NoPlan(_))),
            "seed {seed}"
        );
    }
    let p = planner(PlannerConfig::default());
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
        matches!(e, Error::NoPlan(NoPlan::NoEscapePush { .. })),
        "{e}"
    );
}

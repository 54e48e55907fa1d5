//! The sliding turn in plans: a box turned where a sticking push has no room to turn.

mod common;

use push_mechanics::{ConvexPolygon, Pose2, Vector2};
use push_planner::{
    CollisionWorld, DubinsPath, Footprint, ManipulationPlan, Planner, PlannerConfig, PushMotion,
    Target,
};

/// A straight corridor `width` wide along +x, from x = −0.5 to 2.5 m.
fn corridor(width: f64) -> CollisionWorld {
    let mut w = CollisionWorld::new(-0.5, -0.5, 2.5, 0.5).unwrap();
    let h = width / 2.0;
    let wall = |y0, y1| ConvexPolygon::rectangle(-0.5, y0, 2.5, y1).unwrap();
    w.add_obstacle(wall(-0.5, -h)).unwrap();
    w.add_obstacle(wall(h, 0.5)).unwrap();
    w
}

fn planner(width: f64, sliding_turn_radius: Option<f64>) -> Planner {
    let config = PlannerConfig {
        sliding_turn_radius,
        ..PlannerConfig::default()
    };
    Planner::new(&common::contacts(), corridor(width), config).unwrap()
}

const START: Pose2 = Pose2 {
    x: 0.3,
    y: 0.0,
    theta: 0.0,
};

/// The box set down in the middle of a 45 cm corridor, turned 42.5°.
const TURNED: Target = Target::Pose(Pose2 {
    x: 1.5,
    y: 0.0,
    theta: 0.742,
});

/// Every sample of every action clear by parry's exact distance: robot and object in the
/// action's contact for a sticking push; for a sliding turn the robot where its arc puts
/// it at the sample's time and the object at the sample.
fn assert_clear(p: &Planner, plan: &ManipulationPlan) {
    let world = p.world();
    for a in &plan.actions {
        let c = &p.contact_modes()[a.contact];
        let samples = a.trajectory.samples();
        match a.motion {
            PushMotion::Sticking => {
                let f = Footprint::in_contact(c).unwrap();
                for s in samples {
                    let q = c.model().robot_pose(s.state);
                    assert!(world.clearance(&f, q) > 0.0, "collides at {q:?}");
                }
            }
            PushMotion::SlidingTurn {
                direction, radius, ..
            } => {
                let robot = p.robot_footprint();
                let object = Footprint::object(c.shape()).unwrap();
                let start = c.model().robot_pose(samples[0].state);
                for s in samples {
                    let turned = (s.t - samples[0].t) * samples[0].u.omega.abs();
                    let q = DubinsPath::arc(start, radius, direction, turned)
                        .unwrap()
                        .end();
                    assert!((q.theta - s.state.theta).abs() < 1e-9);
                    let o = Pose2 {
                        theta: s.state.theta - c.heading_offset(),
                        ..s.state
                    };
                    assert!(world.clearance(robot, q) > 0.0, "robot collides at {q:?}");
                    assert!(
                        world.clearance(&object, o) > 0.0,
                        "object collides at {o:?}"
                    );
                }
            }
        }
    }
}

#[test]
fn a_box_is_turned_in_a_corridor_too_narrow_for_a_sticking_turn() {
    let sticking = planner(0.45, None);
    assert!(sticking.plan(START, TURNED).is_err());
    let p = planner(0.45, Some(0.15));
    let plan = p.plan(START, TURNED).unwrap();
    let turns: Vec<_> = plan
        .actions
        .iter()
        .filter_map(|a| match a.motion {
            PushMotion::SlidingTurn { angle, ends_in, .. } => Some((a, angle, ends_in)),
            PushMotion::Sticking => None,
        })
        .collect();
    assert_eq!(turns.len(), 1, "{plan:#?}");
    let (turn, angle, ends_in) = turns[0];
    // From the side placed 4 cm off centre to the same side centred, 42.5° left.
    assert!((turn.lateral - 0.04).abs() < 1e-12);
    assert_eq!(p.contact_modes()[ends_in].side(), turn.side);
    assert_eq!(p.contact_modes()[ends_in].lateral(), 0.0);
    assert!((angle.to_degrees() - 42.5).abs() < 0.1);
    // The turn is the last action and ends on the target pose; the one before ends
    // where it starts; no repositioning between them.
    assert!(std::ptr::eq(turn, plan.actions.last().unwrap()));
    let end = turn.trajectory.last().state;
    assert!((end.position() - Vector2::new(1.5, 0.0)).norm() < 1e-9);
    let before = &plan.actions[plan.actions.len() - 2];
    let joint = (before.trajectory.last().state.position()
        - turn.trajectory.samples()[0].state.position())
    .norm();
    assert!(joint < 1e-9, "{joint}");
    assert_eq!(plan.side_changes, plan.actions.len() - 2);
    // The commanded turn: the reference's curvature is the turn's.
    let u = turn.trajectory.samples()[1].u;
    assert!((u.omega / u.v - 1.0 / 0.15).abs() < 1e-9);
    assert_clear(&p, &plan);
}

#[test]
fn sliding_turns_change_no_plan_that_sticking_pushes_make() {
    // Where sticking pushes plan, the sliding turns' pass never runs: the same plan.
    for target in [
        Target::Pose(Pose2::new(1.5, 0.06, 0.742).unwrap()),
        Target::Pose(Pose2::new(1.5, 0.0, 0.6).unwrap()),
        Target::Position(Vector2::new(2.0, 0.0)),
    ] {
        let with = planner(0.45, Some(0.15)).plan(START, target).unwrap();
        let without = planner(0.45, None).plan(START, target).unwrap();
        assert_eq!(with, without);
    }
}

#[test]
fn a_sliding_turn_radius_the_contact_sticks_at_is_refused() {
    for r in [0.0, -0.1, f64::NAN, 0.4, 11.0] {
        let config = PlannerConfig {
            sliding_turn_radius: Some(r),
            ..PlannerConfig::default()
        };
        assert!(
            Planner::new(&common::contacts(), corridor(0.45), config).is_err(),
            "{r}"
        );
    }
}

/// Box poses set down in corridors 36–50 cm wide (heading 0.6, 0.742 or 0.9 rad, 0–9 cm
/// off the middle): the sliding turn plans some that sticking pushes cannot, and every task
/// sticking pushes plan gets the same plan. Prints the counts (BENCHMARKS.md, "The sliding
/// turn").
#[test]
fn in_corridors_sliding_turns_add_plans_and_change_none() {
    let (mut sticking, mut with_turns, mut using) = (0, 0, 0);
    let mut tasks = 0;
    for width in [0.36, 0.40, 0.45, 0.50] {
        let (without, with) = (planner(width, None), planner(width, Some(0.15)));
        for y in [0.0, 0.03, 0.06, 0.09] {
            for heading in [0.6, 0.742, 0.9] {
                tasks += 1;
                let target = Target::Pose(Pose2::new(1.5, y, heading).unwrap());
                let a = without.plan(START, target);
                let b = with.plan(START, target);
                if let Ok(a) = &a {
                    sticking += 1;
                    assert_eq!(Some(a), b.as_ref().ok(), "{width} {y} {heading}");
                }
                if let Ok(b) = &b {
                    with_turns += 1;
                    let turns = b
                        .actions
                        .iter()
                        .filter(|a| matches!(a.motion, PushMotion::SlidingTurn { .. }))
                        .count();
                    using += usize::from(turns > 0);
                    assert_clear(&with, b);
                }
            }
        }
    }
    eprintln!(
        "{tasks} corridor tasks: {sticking} planned by sticking pushes, {with_turns} with sliding \
         turns ({using} plans use one)"
    );
    assert!(with_turns > sticking && using == with_turns - sticking);
}

//! The planner and Alg. 1 in the authors' arena, each plan checked independently.

use proptest::prelude::*;
use push_mechanics::{
    normalize_angle, ObjectShape, Pose2, PusherGeometry, ReferenceTrajectory, StickingModel,
    Unicycle, Vector2,
};
use push_planner::*;

mod common;
use common::{contacts, planner};

const START: Pose2 = Pose2 {
    x: -0.35,
    y: -0.5,
    theta: 0.0,
};

fn target() -> Target {
    Target::Position(Vector2::new(1.9, 1.0))
}

/// An independent check of a plan: every sample collision-free by parry's exact distance,
/// curvature within R_min = 0.40 m, continuous, ending at the target.
fn check_plan(planner: &Planner, plan: &ManipulationPlan, goal: Vector2<f64>) {
    let model = StickingModel::centred(0.08).unwrap();
    let mut previous: Option<Pose2> = None;
    for action in &plan.actions {
        let footprint = planner.contact_footprint(action.side).unwrap();
        let samples = action.trajectory.samples();
        for w in samples.windows(2) {
            assert!(w[1].t > w[0].t);
            let d = w[0].state.distance(w[1].state);
            assert!(d <= 0.05 * (w[1].t - w[0].t) * 1.7 + 1e-9, "jump of {d} m");
        }
        for s in samples {
            let robot = model.robot_pose(s.state);
            assert!(
                planner.world().clearance(footprint, robot) > 0.0,
                "collision at {:?}",
                s.state
            );
            if s.u.v > 0.0 {
                assert!(
                    (s.u.omega / s.u.v).abs() <= 1.0 / 0.40 + 1e-9,
                    "curvature {}",
                    s.u.omega / s.u.v
                );
            }
        }
        if let Some(p) = previous {
            // Between actions the object does not move (the robot repositions).
            assert!(p.distance(samples[0].state) < 1e-6);
        }
        previous = Some(action.trajectory.last().state);
    }
    let end = previous.unwrap();
    assert!((end.position() - goal).norm() < 1e-6, "ends at {end:?}");
}

#[test]
fn plans_the_corridor_task_for_99_of_100_seeds() {
    let mut found = 0;
    for seed in 0..100 {
        let p = planner(PlannerConfig {
            seed,
            ..PlannerConfig::default()
        });
        if let Ok(plan) = p.plan(START, target()) {
            check_plan(&p, &plan, Vector2::new(1.9, 1.0));
            found += 1;
        }
    }
    assert!(found >= 99, "{found} of 100");
}

#[test]
fn plans_are_within_15_percent_of_a_20x_budget() {
    for seed in [3, 17, 42] {
        let quick = planner(PlannerConfig {
            seed,
            ..PlannerConfig::default()
        })
        .plan(START, target())
        .unwrap();
        let mut best = f64::INFINITY;
        for s in 0..3 {
            let long = PlannerConfig {
                seed: 1000 + s,
                iterations: 20 * PlannerConfig::default().iterations,
                ..PlannerConfig::default()
            };
            if let Ok(p) = planner(long).plan(START, target()) {
                best = best.min(p.length);
            }
        }
        assert!(
            quick.length <= 1.15 * best,
            "seed {seed}: {} vs {best}",
            quick.length
        );
    }
}

#[test]
fn replans_from_a_displaced_object_and_to_a_full_pose() {
    let p = planner(PlannerConfig::default());
    let displaced = Pose2::new(0.6, 0.45, 1.0).unwrap(); // in the corridor, turned
    let plan = p.plan(displaced, target()).unwrap();
    check_plan(&p, &plan, Vector2::new(1.9, 1.0));
    let goal = Pose2::new(1.9, 1.0, 0.5).unwrap();
    let plan = p.plan(START, Target::Pose(goal)).unwrap();
    check_plan(&p, &plan, goal.position());
    // The object ends with the asked orientation: robot heading minus the side's angle.
    let last = plan.actions.last().unwrap();
    let shape = ObjectShape::square(0.09).unwrap();
    let offset =
        push_mechanics::contact_offset(&shape, last.side, &PusherGeometry::turtlebot3_burger())
            .unwrap();
    let object_heading = last.trajectory.last().state.theta + offset.theta;
    assert!(
        normalize_angle(object_heading - 0.5).abs() < 1e-6,
        "{object_heading}"
    );
}

#[test]
fn bad_starts_and_targets_are_typed_errors() {
    let p = planner(PlannerConfig::default());
    let inside_block = Pose2::new(0.75, 0.0, 0.0).unwrap();
    assert!(matches!(
        p.plan(inside_block, target()),
        Err(Error::StartInvalid(_))
    ));
    assert!(matches!(
        p.plan(START, Target::Position(Vector2::new(0.75, 0.0))),
        Err(Error::TargetInvalid(_))
    ));
    assert!(matches!(
        p.plan(START, Target::Position(Vector2::new(5.0, 0.0))),
        Err(Error::TargetInvalid(_))
    ));
    assert!(matches!(
        p.plan(
            Pose2 {
                x: f64::NAN,
                y: 0.0,
                theta: 0.0
            },
            target()
        ),
        Err(Error::Mechanics(_))
    ));
    assert!(matches!(
        p.plan(START, Target::Position(Vector2::new(f64::NAN, 0.0))),
        Err(Error::TargetInvalid(_))
    ));
    // A target walled off in a box: no plan, an error, not a hang.
    let mut world = CollisionWorld::authors_arena();
    for r in [
        [1.6, 0.7, 2.15, 0.75],
        [1.6, 1.25, 2.15, 1.3],
        [1.6, 0.7, 1.65, 1.3],
        [2.1, 0.7, 2.15, 1.3],
    ] {
        world
            .add_obstacle(push_mechanics::ConvexPolygon::rectangle(r[0], r[1], r[2], r[3]).unwrap())
            .unwrap();
    }
    let boxed = Planner::new(&contacts(), world, PlannerConfig::default()).unwrap();
    assert!(matches!(boxed.plan(START, target()), Err(Error::NoPlan(_))));
    assert!(Planner::new(
        &contacts(),
        CollisionWorld::authors_arena(),
        PlannerConfig {
            radius: Some(-1.0),
            ..PlannerConfig::default()
        }
    )
    .is_err());
    // Below the motion cone's R_min (0.40 m): refused, naming both radii.
    match Planner::new(
        &contacts(),
        CollisionWorld::authors_arena(),
        PlannerConfig {
            radius: Some(0.3),
            ..PlannerConfig::default()
        },
    ) {
        Err(Error::RadiusBelowMotionCone { radius, min_radius }) => {
            assert_eq!(radius, 0.3);
            assert!((min_radius - 0.40).abs() < 1e-9);
        }
        other => panic!("expected a radius error, got {other:?}"),
    }
}

#[test]
fn occupancy_grid_matches_the_built_in_arena() {
    let from_grid = OccupancyGrid::authors_map().to_world().unwrap();
    let built_in = CollisionWorld::authors_arena();
    assert!(
        from_grid.obstacles().count() <= 8,
        "cells merged into few rectangles"
    );
    let mut rng = push_mechanics::SplitMix64::new(5);
    for _ in 0..5000 {
        let p = Vector2::new(-0.75 + 3.0 * rng.uniform(), -1.0 + 2.5 * rng.uniform());
        assert_eq!(from_grid.point_free(p), built_in.point_free(p), "{p:?}");
    }
    // The same map through a PGM file.
    let g = OccupancyGrid::authors_map();
    let (w, h) = g.size();
    let mut pgm = format!("P5\n# the authors' arena\n{w} {h}\n255\n").into_bytes();
    for row in (0..h).rev() {
        for x in 0..w {
            pgm.push(if g.is_occupied(x, row) { 0 } else { 254 });
        }
    }
    let loaded = OccupancyGrid::from_pgm(&pgm, 0.05, (-0.75, -1.0), 128).unwrap();
    assert_eq!(loaded, g);
    assert!(OccupancyGrid::from_pgm(b"P5\n2 2\n255\n\x00", 0.05, (0.0, 0.0), 128).is_err());
    assert!(OccupancyGrid::from_pgm(b"P6\n2 2\n255\n", 0.05, (0.0, 0.0), 128).is_err());
    assert!(OccupancyGrid::from_rows(&[vec![true], vec![true, false]], 0.05, (0.0, 0.0)).is_err());
}

fn reference_from(start: Pose2, omega: f64, n: usize) -> ReferenceTrajectory {
    let model = StickingModel::centred(0.08).unwrap();
    ReferenceTrajectory::from_commands(start, &vec![Unicycle::new(0.05, omega); n], 0.1, &model, 2)
        .unwrap()
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(60))]

    /// Alg. 1 agrees with examining every reference pose.
    #[test]
    fn alg1_agrees_with_brute_force(
        x in -0.6f64..0.1, y in 0.3f64..0.7, th in -0.4f64..0.4, omega in -0.05f64..0.05,
        dx in -0.2f64..0.2, dy in -0.2f64..0.2, dth in -0.6f64..0.6,
    ) {
        let shape = ObjectShape::square(0.09).unwrap();
        let robot = PusherGeometry::turtlebot3_burger();
        let world = CollisionWorld::authors_arena();
        let reference = reference_from(Pose2::new(x, y, th).unwrap(), omega, 200);
        let config = FeasibilityConfig { sampling: Sampling { step: 0.02, guaranteed_gap: false }, ..FeasibilityConfig::default() };
        let contact = push_mechanics::SideContact::new(&shape, 2, &robot, 0.2).unwrap();
        let checker = FeasibilityChecker::new(&contact, 0.47, config).unwrap();
        let object = Pose2::new(x + dx, y + dy, th + dth).unwrap();
        let verdict = checker.check(&reference, object, &world).unwrap();
        // Brute force: every pose, the same predicate.
        let start = push_mechanics::ideal_robot_pose(object, &shape, 2, &robot).unwrap();
        let model = StickingModel::centred(0.08).unwrap();
        let footprint = checker.footprint();
        let start_free = !world.collides(footprint, start);
        let reachable: Vec<bool> = reference.samples().iter().map(|s| {
            let path = DubinsPath::shortest(start, model.robot_pose(s.state), 0.47).unwrap();
            start_free && world.path_collision(footprint, &path, config.sampling).is_none()
        }).collect();
        prop_assert_eq!(verdict.is_feasible(), reachable.iter().any(|&r| r));
        if let Feasibility::Feasible { index, .. } = verdict {
            prop_assert!(reachable[index]);
        }
    }

    /// Alg. 1's clearance is a threshold: feasible at a clearance means feasible at any
    /// smaller one, and the reported path keeps that clearance at every checked pose.
    #[test]
    fn alg1_clearance_is_monotone_and_kept(
        x in -0.6f64..0.1, y in 0.3f64..0.7, th in -0.4f64..0.4,
        dx in -0.1f64..0.1, dy in -0.1f64..0.1, dth in -0.6f64..0.6,
    ) {
        let shape = ObjectShape::square(0.09).unwrap();
        let world = CollisionWorld::authors_arena();
        let reference = reference_from(Pose2::new(x, y, th).unwrap(), 0.0, 120);
        let contact = push_mechanics::SideContact::new(&shape, 2, &PusherGeometry::turtlebot3_burger(), 0.2).unwrap();
        let object = Pose2::new(x + dx, y + dy, th + dth).unwrap();
        let mut was_feasible = true;
        for clearance in [0.0, 0.01, 0.03, 0.1] {
            let config = FeasibilityConfig { clearance, ..FeasibilityConfig::default() };
            let checker = FeasibilityChecker::new(&contact, 0.47, config).unwrap();
            let verdict = checker.check(&reference, object, &world).unwrap();
            prop_assert!(was_feasible || !verdict.is_feasible(), "feasible at {} only", clearance);
            was_feasible = verdict.is_feasible();
            if let Feasibility::Feasible { path, .. } = &verdict {
                for bad in [f64::NAN, -0.01, f64::INFINITY] {
                    prop_assert_eq!(world.path_clearance_violation(checker.footprint(), path, Sampling::default(), bad), Some(0.0));
                }
            }
            if let Feasibility::Feasible { path, .. } = verdict {
                let steps = (path.length() / 0.1).ceil() as usize;
                for i in 0..=steps {
                    let pose = path.sample((i as f64 * 0.1).min(path.length()));
                    prop_assert!(world.clearance(checker.footprint(), pose) >= clearance - 1e-9);
                }
            }
        }
    }

    /// With the guaranteed gap, a path judged free is free at 1 mm sampling too.
    #[test]
    fn guaranteed_gap_misses_nothing(x in -0.6f64..2.1, y in -0.9f64..1.4, th in -3.1f64..3.1, gx in -0.6f64..2.1, gy in -0.9f64..1.4, gth in -3.1f64..3.1) {
        let world = CollisionWorld::authors_arena();
        let footprint = Footprint::in_contact(contacts()[2].as_ref().unwrap()).unwrap();
        let path = DubinsPath::shortest(Pose2::new(x, y, th).unwrap(), Pose2::new(gx, gy, gth).unwrap(), 0.47).unwrap();
        let coarse = world.path_collision(&footprint, &path, Sampling { step: 0.1, guaranteed_gap: true });
        if coarse.is_none() {
            let fine = Sampling { step: 0.001, guaranteed_gap: false };
            let dense = world.path_collision(&footprint, &path, fine);
            prop_assert!(dense.is_none(), "missed a collision at {:?}", dense);
        }
    }

    /// The fast separating-axis test agrees with parry's exact distance.
    #[test]
    fn sat_agrees_with_parry(x in -0.8f64..2.3, y in -1.05f64..1.55, th in -3.1f64..3.1) {
        let world = CollisionWorld::authors_arena();
        let footprint = Footprint::in_contact(contacts()[2].as_ref().unwrap()).unwrap();
        let pose = Pose2::new(x, y, th).unwrap();
        let exact = world.clearance(&footprint, pose);
        prop_assume!(exact > 1e-6 || world.separation(&footprint, pose, 0.0) < -1e-6);
        prop_assert_eq!(world.collides(&footprint, pose), exact <= 1e-6);
    }

    #[test]
    fn planner_inputs_never_panic(x in prop::num::f64::ANY, y in prop::num::f64::ANY, tx in -1.0f64..3.0, ty in -1.5f64..2.0) {
        let p = planner(PlannerConfig { iterations: 200, ..PlannerConfig::default() });
        let _ = p.plan(Pose2 { x, y, theta: 0.0 }, Target::Position(Vector2::new(tx, ty)));
    }
}

#[test]
fn each_side_is_pushed_centred_then_off_centre_where_its_cone_turns_within_the_radius() {
    let modes = |config: PlannerConfig| -> Vec<(usize, f64)> {
        planner(config)
            .contact_modes()
            .iter()
            .map(|m| (m.side(), m.lateral()))
            .collect()
    };
    let mut expected: Vec<(usize, f64)> = (0..4).map(|s| (s, 0.0)).collect();
    expected.extend((0..4).flat_map(|s| [(s, 0.04), (s, -0.04)]));
    assert_eq!(modes(PlannerConfig::default()), expected);
    // Capped where the 9 cm side reaches the 17.8 cm bumper's end.
    let capped = modes(PlannerConfig {
        lateral_contact: 1.0,
        ..PlannerConfig::default()
    });
    assert!(capped[4..]
        .iter()
        .all(|m| (m.1.abs() - 0.044).abs() < 1e-12));
    // 4 cm off centre the cone's R_min is 0.44 m: at a 0.42 m radius only centred.
    for config in [
        PlannerConfig {
            radius: Some(0.42),
            ..PlannerConfig::default()
        },
        PlannerConfig {
            lateral_contact: 0.0,
            ..PlannerConfig::default()
        },
    ] {
        assert_eq!(modes(config), expected[..4]);
    }
    let p = planner(PlannerConfig::default());
    assert_eq!(p.contact_mode(2, -0.04), Some(9));
    assert_eq!(p.contact_mode(2, 0.03), None);
}

/// Regression (the paper's Alg. 1 alone replanned the corridor's last turn over and over,
/// 138 times a trial in `table1 --mode driving`): the last push arrived at the position
/// target still turning at the pushing radius, so a box a few millimetres outside that turn
/// had no reference pose left that a Dubins path could rejoin without a loop into the
/// walls. The last push now turns and then goes straight in, and the box anywhere along
/// the last turn, 5 mm outside it and 0.03 rad behind it, is still feasible.
#[test]
fn regression_pure_alg1_replanned_the_last_turn_a_position_target_is_reached_straight_in() {
    let planner = planner(PlannerConfig::default());
    let plan = planner.plan(START, target()).unwrap();
    let action = plan.actions.last().unwrap();
    let contact = &planner.contact_modes()[action.contact];
    let samples = action.trajectory.samples();
    let straight = samples[..samples.len() - 1]
        .iter()
        .rev()
        .take_while(|s| s.u.omega == 0.0)
        .count();
    let length: f64 = samples[samples.len() - 1 - straight..]
        .windows(2)
        .map(|w| w[0].state.distance(w[1].state))
        .sum();
    assert!(
        length >= 0.15,
        "the last push ends with {length} m straight"
    );
    let turn_end = samples.len() - 1 - straight;
    let left = samples[turn_end - 1].u.omega > 0.0;
    let turn_start = samples[..turn_end]
        .iter()
        .rposition(|s| s.u.omega == 0.0 || (s.u.omega > 0.0) != left)
        .map_or(0, |k| k + 1);
    assert!(turn_end - turn_start >= 20, "a last turn to test");
    let checker = FeasibilityChecker::new(
        contact,
        planner.radius(),
        FeasibilityConfig {
            tube: None,
            ..FeasibilityConfig::default()
        },
    )
    .unwrap();
    for s in &samples[turn_start..turn_end] {
        let outside = if left { -0.005 } else { 0.005 };
        let (sin, cos) = s.state.theta.sin_cos();
        let behind = if left { -0.03 } else { 0.03 };
        let object = Pose2::new(
            s.state.x - outside * sin,
            s.state.y + outside * cos,
            normalize_angle(s.state.theta + behind - contact.heading_offset()),
        )
        .unwrap();
        let verdict = checker
            .check(&action.trajectory, object, planner.world())
            .unwrap();
        assert!(verdict.is_feasible(), "{verdict:?} at {:?}", s.state);
    }
}

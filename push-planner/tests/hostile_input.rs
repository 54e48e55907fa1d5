//! Hostile settings, maps and images: each gets a typed error or an answer in bounded time
//! and memory, and a seeded plan does not depend on the machine's load.

use proptest::prelude::*;
use push_mechanics::{ObjectShape, Pose2, PusherGeometry, SideContact, Vector2};
use push_planner::*;

fn contact() -> SideContact {
    SideContact::new(
        &ObjectShape::square(0.09).unwrap(),
        2,
        &PusherGeometry::turtlebot3_burger(),
        0.2,
    )
    .unwrap()
}

fn planner_in(world: CollisionWorld, config: PlannerConfig) -> Result<Planner, Error> {
    let contacts = SideContact::all_sides(
        &ObjectShape::square(0.09).unwrap(),
        &PusherGeometry::turtlebot3_burger(),
        0.2,
    )
    .unwrap();
    Planner::new(&contacts, world, config)
}

const START: Pose2 = Pose2 {
    x: -0.35,
    y: -0.5,
    theta: 0.0,
};

fn config_error(config: PlannerConfig) -> bool {
    matches!(
        planner_in(CollisionWorld::authors_arena(), config),
        Err(Error::Config { .. } | Error::BadRadius(_))
    )
}

#[test]
fn regression_rewire_radius_below_step_is_refused_not_a_panic_in_plan() {
    assert!(config_error(PlannerConfig {
        rewire_radius: 0.1,
        ..PlannerConfig::default()
    }));
}

#[test]
fn regression_tiny_push_speed_is_refused_not_a_3_gb_reference() {
    assert!(config_error(PlannerConfig {
        push_speed: 1e-300,
        ..PlannerConfig::default()
    }));
    assert!(config_error(PlannerConfig {
        sample_time: 1e-300,
        ..PlannerConfig::default()
    }));
}

#[test]
fn regression_huge_radius_is_refused_not_a_150_s_plan() {
    assert!(config_error(PlannerConfig {
        radius: Some(1e300),
        ..PlannerConfig::default()
    }));
    assert!(FeasibilityChecker::new(&contact(), 1e300, FeasibilityConfig::default()).is_err());
}

#[test]
fn regression_a_million_metre_arena_is_answered_with_a_typed_error() {
    // A map wider than MAX_MAP_EXTENT is refused when it is made (a ±1e300 arena was
    // accepted, then five control steps took 23–38 s)…
    for half in [1e6, 1e300] {
        match CollisionWorld::new(-half, -half, half, half) {
            Err(Error::TooLarge { .. } | Error::Config { .. }) => {}
            other => panic!("±{half}: expected a refusal, got {other:?}"),
        }
    }
    // …and one at the limit answers in bounded effort. (The nearest-node search does not
    // grow with the map's area: it scanned rings of grid cells, 398 MB and no answer.)
    let h = 0.5 * MAX_MAP_EXTENT;
    let world = CollisionWorld::new(-h, -h, h, h).unwrap();
    let (start, far, near) = (
        Pose2::new(0.0, 0.0, 0.0).unwrap(),
        Target::Position(Vector2::new(0.98 * h, -0.98 * h)),
        Target::Position(Vector2::new(600.0, -800.0)),
    );
    // A push of 6.9 km is refused before any search, by its length.
    let planner = planner_in(world.clone(), PlannerConfig::default()).unwrap();
    match planner.plan(start, far) {
        Err(Error::TooLarge { limit, .. }) => assert_eq!(limit, MAX_WAYPOINTS),
        other => panic!("expected too large, got {other:?}"),
    }
    // A 1 km push is planned on the grid's 4 m cells, in bounded effort…
    let plan = planner.plan(start, near).unwrap();
    assert!((plan.length - 1000.0).abs() < 1.0, "{}", plan.length);
    // …and RRT* answers it with its budget.
    let rrt = PlannerConfig {
        guide: PathGuide::RrtStar,
        ..PlannerConfig::default()
    };
    match planner_in(world, rrt).unwrap().plan(start, near) {
        Err(Error::NoPlan(NoPlan::PathBudget {
            iterations,
            nodes,
            best_distance,
        })) => {
            assert_eq!(iterations, PlannerConfig::default().iterations);
            assert!(nodes > 1 && best_distance > 0.0 && best_distance < 1000.0);
        }
        other => panic!("expected no plan, got {other:?}"),
    }
}

#[test]
fn an_empty_hundred_metre_arena_is_planned_across() {
    let world = CollisionWorld::new(-50.0, -50.0, 50.0, 50.0).unwrap();
    let config = PlannerConfig {
        iterations: 20_000,
        step: 1.0,
        rewire_radius: 3.0,
        ..PlannerConfig::default()
    };
    let plan = planner_in(world, config)
        .unwrap()
        .plan(
            Pose2::new(-40.0, -40.0, 0.0).unwrap(),
            Target::Position(Vector2::new(40.0, 40.0)),
        )
        .unwrap();
    let end = plan.actions.last().unwrap().trajectory.last().state;
    assert!((end.position() - Vector2::new(40.0, 40.0)).norm() < 0.05);
}

#[test]
fn the_expansion_budget_is_a_count() {
    let planner = planner_in(
        CollisionWorld::authors_arena(),
        PlannerConfig {
            max_expansions: 3,
            ..PlannerConfig::default()
        },
    )
    .unwrap();
    match planner.plan(START, Target::Position(Vector2::new(1.9, 1.0))) {
        Err(Error::NoPlan(reason @ NoPlan::SearchBudget { expansions: 3, .. })) => {
            assert!(reason.to_string().contains("3 expansions"), "{reason}")
        }
        other => panic!("expected the budget to end A*, got {other:?}"),
    }
}

#[test]
fn a_seeded_plan_is_the_same_under_load() {
    let plan = || {
        planner_in(CollisionWorld::authors_arena(), PlannerConfig::default())
            .unwrap()
            .plan(START, Target::Position(Vector2::new(1.9, 1.0)))
            .unwrap()
    };
    let quiet = plan();
    let stop = std::sync::atomic::AtomicBool::new(false);
    let busy = std::thread::scope(|scope| {
        for _ in 0..4 {
            scope.spawn(|| {
                let mut x = 1u64;
                while !stop.load(std::sync::atomic::Ordering::Relaxed) {
                    x = std::hint::black_box(x.wrapping_mul(6364136223846793005).wrapping_add(1));
                }
            });
        }
        let p = plan();
        stop.store(true, std::sync::atomic::Ordering::Relaxed);
        p
    });
    assert_eq!(quiet, busy);
}

#[test]
fn regression_pgm_pixel_above_maxval_is_refused_not_wrapped() {
    let mut p5 = b"P5 2 1 100\n".to_vec();
    p5.extend([50u8, 200u8]);
    assert!(matches!(
        OccupancyGrid::from_pgm(&p5, 0.05, (0.0, 0.0), 128),
        Err(Error::Map(MapError::Image { path: None, reason })) if reason.contains("above maxval")
    ));
    let p2 = b"P2 2 1 100\n50 101\n";
    assert!(OccupancyGrid::from_pgm(p2, 0.05, (0.0, 0.0), 128).is_err());
}

#[test]
fn regression_a_checkerboard_grid_is_refused_not_millions_of_obstacles() {
    let n = 400; // 80,000 occupied cells, none mergeable
    let rows: Vec<Vec<bool>> = (0..n)
        .map(|y| (0..n).map(|x| (x + y) % 2 == 0).collect())
        .collect();
    let grid = OccupancyGrid::from_rows(&rows, 0.05, (0.0, 0.0)).unwrap();
    assert!(matches!(
        grid.to_world(),
        Err(Error::TooLarge { limit, .. }) if limit == MAX_GRID_OBSTACLES
    ));
}

#[test]
fn a_path_needing_too_many_checks_is_refused_as_colliding() {
    let world = CollisionWorld::new(-1.0, -1.0, 1.0, 1.0).unwrap();
    let robot = Footprint::robot(&PusherGeometry::turtlebot3_burger()).unwrap();
    let path = DubinsPath::shortest(
        Pose2::new(0.0, 0.0, 0.0).unwrap(),
        Pose2::new(0.5, 0.0, 0.0).unwrap(),
        0.47,
    )
    .unwrap();
    let dense = Sampling {
        step: 1e-7,
        guaranteed_gap: false,
    };
    assert_eq!(world.path_collision(&robot, &path, dense), Some(0.0));
}

fn any_f64() -> impl Strategy<Value = f64> {
    prop_oneof![
        prop::num::f64::ANY,
        -1e3f64..1e3,
        Just(0.0),
        Just(f64::MIN_POSITIVE),
        Just(f64::INFINITY),
        Just(f64::NAN),
    ]
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(10_000))]

    /// Whatever the numbers, `PlannerConfig::validate` answers, and an accepted config
    /// bounds what a plan can allocate.
    #[test]
    fn planner_config_over_the_whole_f64_range(
        radius in any_f64(), push_speed in any_f64(), sample_time in any_f64(),
        step in any_f64(), rewire in any_f64(), clearance in any_f64(),
        standoff in any_f64(), sampling in any_f64(), bias in any_f64(),
        iterations in 0usize..2_000_000, expansions in 0usize..200_000_000,
        narrow_turn_weight in any_f64(), narrow_room in any_f64(), lateral in any_f64(),
    ) {
        let config = PlannerConfig {
            radius: Some(radius), push_speed, sample_time, step, rewire_radius: rewire, clearance,
            reposition: RepositionConfig { standoff, ..RepositionConfig::default() },
            sampling: Sampling { step: sampling, guaranteed_gap: true },
            goal_bias: bias, iterations, max_expansions: expansions,
            narrow_turn_weight, narrow_room, lateral_contact: lateral,
            ..PlannerConfig::default()
        };
        if config.validate().is_ok() {
            prop_assert!((0.0..=10.0).contains(&lateral));
            // Every contact the planner builds lies on the bumper and turns within its radius.
            let contacts = SideContact::all_sides(
                &ObjectShape::square(0.09).unwrap(), &PusherGeometry::turtlebot3_burger(), 0.2,
            ).unwrap();
            if let Ok(p) = Planner::new(&contacts, CollisionWorld::authors_arena(), config) {
                prop_assert!(p.contact_modes().len() >= 4);
                for m in p.contact_modes() {
                    prop_assert!(m.lateral().abs() <= 0.044 + 1e-12);
                    prop_assert!(m.min_radius() <= p.radius());
                }
            }
            prop_assert!(push_speed * sample_time >= 1e-4);
            prop_assert!((0.0..=100.0).contains(&narrow_turn_weight));
            prop_assert!(narrow_room > 0.0 && narrow_room <= 10.0);
            prop_assert!(rewire >= step && radius <= 1e3 && sampling >= 1e-4);
        }
    }

    /// Map bounds and grid settings over the whole f64 range: a world or a typed error.
    #[test]
    fn worlds_and_grids_over_the_whole_f64_range(
        x0 in any_f64(), y0 in any_f64(), x1 in any_f64(), y1 in any_f64(),
        resolution in any_f64(),
    ) {
        if let Ok(w) = CollisionWorld::new(x0, y0, x1, y1) {
            let b = w.bounds();
            prop_assert!(b.iter().all(|v| v.is_finite()) && b[0] < b[2] && b[1] < b[3]);
        }
        let rows = vec![vec![true, false], vec![false, true]];
        if let Ok(grid) = OccupancyGrid::from_rows(&rows, resolution, (x0, y0)) {
            // A finite origin and resolution can still overflow the extent: a typed error.
            let _ = grid.to_world();
        }
    }

    /// Alg. 1's settings over the whole f64 range.
    #[test]
    fn feasibility_config_over_the_whole_f64_range(
        radius in any_f64(), step in any_f64(), lookahead in any_f64(), clearance in any_f64(),
        resolution in any_f64(), distance in any_f64(),
    ) {
        let rule = CollisionRule::OccupiedCells(OccupiedCellRule { resolution, distance });
        let config = FeasibilityConfig {
            lookahead, sampling: Sampling { step, guaranteed_gap: true }, tube: None, clearance,
            rule,
        };
        if FeasibilityChecker::new(&contact(), radius, config).is_ok() {
            prop_assert!(radius.is_finite() && radius >= 0.40 && step >= 1e-4);
            prop_assert!((0.0..=1.0).contains(&clearance));
            prop_assert!((0.001..=10.0).contains(&resolution) && (0.0..=10.0).contains(&distance));
        }
    }
}

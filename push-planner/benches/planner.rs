//! Dubins paths, Alg. 1 (worst and typical case, by our footprint rule and by the authors'
//! occupied cells) and a full plan in the authors' arena.
//!
//! `cargo bench -p push-planner --bench planner`

use criterion::{criterion_group, criterion_main, Criterion};
use push_mechanics::{
    ObjectShape, Pose2, PusherGeometry, ReferenceTrajectory, SideContact, Unicycle, Vector2,
};
use push_planner::{
    CollisionRule, CollisionWorld, DubinsPath, Feasibility, FeasibilityChecker, FeasibilityConfig,
    OccupiedCellRule, PathGuide, Planner, PlannerConfig, Target,
};
use std::hint::black_box;

fn bench(c: &mut Criterion) {
    let a = Pose2::new(0.1, -0.3, 0.4).unwrap();
    let b = Pose2::new(1.3, 0.8, -2.0).unwrap();
    c.bench_function("dubins_shortest_path", |bench| {
        bench.iter(|| black_box(DubinsPath::shortest(black_box(a), black_box(b), 0.47)))
    });

    let shape = ObjectShape::square(0.09).unwrap();
    let robot = PusherGeometry::turtlebot3_burger();
    let world = CollisionWorld::authors_arena();
    let contacts = SideContact::all_sides(&shape, &robot, 0.2).unwrap();
    let contact = contacts[2].clone().unwrap();
    let model = *contact.model();
    let checker = FeasibilityChecker::new(&contact, 0.47, FeasibilityConfig::default()).unwrap();

    // Worst case: the reference lies beyond the lower block, every path runs into it.
    let beyond = ReferenceTrajectory::from_commands(
        Pose2::new(1.45, -0.6, 0.0).unwrap(),
        &[Unicycle::new(0.05, 0.0); 199],
        0.1,
        &model,
        2,
    )
    .unwrap();
    let object = Pose2::new(-0.35, -0.5, 0.0).unwrap();
    match checker.check(&beyond, object, &world).unwrap() {
        Feasibility::Infeasible { examined, .. } => assert_eq!(examined, 200),
        other => panic!("worst case must examine everything: {other:?}"),
    }
    c.bench_function("alg1_worst_case_200_poses", |bench| {
        bench.iter(|| black_box(checker.check(&beyond, black_box(object), &world)))
    });

    // Typical: pushing along the reference, slightly off it.
    let ahead = ReferenceTrajectory::from_commands(
        Pose2::new(-0.35, -0.5, 0.0).unwrap(),
        &[Unicycle::new(0.05, 0.01); 199],
        0.1,
        &model,
        2,
    )
    .unwrap();
    let near = Pose2::new(-0.3, -0.505, 0.02).unwrap();
    assert!(checker.check(&ahead, near, &world).unwrap().is_feasible());
    c.bench_function("alg1_typical_200_poses", |bench| {
        bench.iter(|| black_box(checker.check(&ahead, black_box(near), &world)))
    });

    // The authors' collision rule (their point kept 0.2 m from occupied 5 cm cells, so the
    // start is free), the same two cases, and the margin table1 takes at every check.
    let rule = OccupiedCellRule {
        distance: 0.2,
        ..OccupiedCellRule::default()
    };
    let cells = FeasibilityChecker::new(
        &contact,
        0.47,
        FeasibilityConfig {
            rule: CollisionRule::OccupiedCells(rule),
            ..FeasibilityConfig::default()
        },
    )
    .unwrap();
    match cells.check(&beyond, object, &world).unwrap() {
        Feasibility::Infeasible { examined, .. } => assert_eq!(examined, 200),
        other => panic!("worst case must examine everything: {other:?}"),
    }
    assert!(cells.check(&ahead, near, &world).unwrap().is_feasible());
    c.bench_function("alg1_occupied_cells_worst_case_200_poses", |bench| {
        bench.iter(|| black_box(cells.check(&beyond, black_box(object), &world)))
    });
    c.bench_function("alg1_occupied_cells_typical_200_poses", |bench| {
        bench.iter(|| black_box(cells.check(&ahead, black_box(near), &world)))
    });
    let authors = OccupiedCellRule::default();
    c.bench_function("alg1_occupied_cell_margin_worst_case_200_poses", |bench| {
        bench.iter(|| {
            black_box(checker.occupied_cell_margin(&beyond, black_box(object), &world, authors))
        })
    });

    let planner = Planner::new(&contacts, world, PlannerConfig::default()).unwrap();
    let mut group = c.benchmark_group("full_plan");
    group.sample_size(20);
    let mut seed = 0;
    // The default first layer, and the paper's RRT* in the same run.
    for (name, guide) in [
        ("authors_arena", PathGuide::default()),
        ("authors_arena_rrt_star", PathGuide::RrtStar),
    ] {
        group.bench_function(name, |bench| {
            bench.iter(|| {
                seed += 1;
                let p = Planner::new(
                    &contacts,
                    planner.world().clone(),
                    PlannerConfig {
                        seed,
                        guide,
                        ..*planner.config()
                    },
                )
                .unwrap();
                black_box(
                    p.plan(object, Target::Position(Vector2::new(1.9, 1.0)))
                        .map(|p| p.length),
                )
            })
        });
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);

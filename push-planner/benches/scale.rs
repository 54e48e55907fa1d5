//! How planning and Alg. 1 grow with the obstacle count (the obstacle grid's job).
//!
//! `cargo bench -p push-planner --bench scale`

#[path = "common/scenes.rs"]
mod scenes;

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use push_planner::{Feasibility, FeasibilityChecker, FeasibilityConfig, PlannerConfig};
use std::hint::black_box;

fn bench(c: &mut Criterion) {
    let contact = scenes::contacts()[2].clone().expect("side 2");
    let checker = FeasibilityChecker::new(&contact, 0.47, FeasibilityConfig::default()).unwrap();
    let (reference, object) = scenes::unreachable_reference();
    let mut group = c.benchmark_group("alg1_worst_case");
    for n in [0, 100, 1000, 3000, 10_000] {
        let world = scenes::cluttered_arena(n, 7);
        match checker.check(&reference, object, &world).unwrap() {
            Feasibility::Infeasible { examined, .. } => assert_eq!(examined, 200),
            other => panic!("the worst case must examine everything: {other:?}"),
        }
        group.bench_with_input(BenchmarkId::from_parameter(n), &world, |b, w| {
            b.iter(|| black_box(checker.check(&reference, black_box(object), w)))
        });
    }
    group.finish();

    let mut group = c.benchmark_group("full_plan_cluttered");
    group.sample_size(10);
    let (start, target) = scenes::corridor_task();
    for n in [100, 1000] {
        let world = scenes::cluttered_arena(n, 7);
        let mut seed = 0;
        group.bench_with_input(BenchmarkId::from_parameter(n), &world, |b, w| {
            b.iter(|| {
                seed += 1;
                let p = scenes::planner(
                    w.clone(),
                    PlannerConfig {
                        seed,
                        ..PlannerConfig::default()
                    },
                );
                black_box(p.plan(start, target).map(|p| p.length))
            })
        });
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);

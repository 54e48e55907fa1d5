//! MPC solve time (linearisation, data update and solve) at the horizons of Table I.
//!
//! `cargo bench -p push-mpc --bench mpc`

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use push_mechanics::{ConvexPolygon, Pose2, ReferenceTrajectory, StickingModel, Unicycle};
use push_mpc::{LtvMpc, MpcConfig};
use std::hint::black_box;

fn bench(c: &mut Criterion) {
    let model = StickingModel::centred(0.08).unwrap();
    // A curved reference through the authors' corridor blocks, so obstacle rows are live.
    let reference = ReferenceTrajectory::from_commands(
        Pose2::new(0.0, 0.5, 0.0).unwrap(),
        &vec![Unicycle::new(0.05, 0.01); 400],
        0.1,
        &model,
        2,
    )
    .unwrap();
    let obstacles = [
        ConvexPolygon::rectangle(0.25, -1.0, 1.25, 0.25).unwrap(),
        ConvexPolygon::rectangle(0.25, 0.75, 1.25, 1.5).unwrap(),
    ];
    let solve = |group: &mut criterion::BenchmarkGroup<'_, _>, id: String, config| {
        let mut mpc = LtvMpc::new(config).unwrap();
        let mut k = 0;
        group.bench_function(BenchmarkId::from_parameter(id), |b| {
            b.iter(|| {
                k = (k + 1) % 200;
                let s = reference.samples()[k].state;
                let state = Pose2 { y: s.y + 0.01, ..s };
                black_box(
                    mpc.solve(state, &reference, k, &obstacles)
                        .map(|s| s.command),
                )
            })
        });
    };
    let mut group = c.benchmark_group("ltv_mpc_solve");
    for n in [25usize, 50, 75] {
        let config = MpcConfig::builder().horizon(n).build().unwrap();
        solve(&mut group, n.to_string(), config);
    }
    group.finish();
    // Move blocking: N steps predicted, the inputs after Nc held.
    let mut group = c.benchmark_group("ltv_mpc_solve_control_horizon");
    for (n, nc) in [(25usize, 5usize), (50, 10), (75, 10)] {
        let config = MpcConfig::builder()
            .horizon(n)
            .control_horizon(nc)
            .build()
            .unwrap();
        solve(&mut group, format!("{n}_{nc}"), config);
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);

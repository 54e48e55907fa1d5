//! Plant step, motion-cone and contact queries.
//!
//! `cargo bench -p push-mechanics --bench mechanics`

use criterion::{criterion_group, criterion_main, Criterion};
use push_mechanics::*;
use std::hint::black_box;

fn bench(c: &mut Criterion) {
    let shape = ObjectShape::square(0.09).unwrap();
    let robot = PusherGeometry::turtlebot3_burger();
    let object = Pose2::new(0.0, 0.0, 0.0).unwrap();
    let start = ideal_robot_pose(object, &shape, 2, &robot).unwrap();
    let u = Unicycle::new(0.05, 0.05);

    let mut plant = QuasiStaticPlant::new(
        shape.clone(),
        robot.clone(),
        PlantParams::default(),
        start,
        object,
    )
    .unwrap();
    plant.set_velocity(u).unwrap();
    c.bench_function("plant_step_1ms_pushing", |b| {
        b.iter(|| black_box(plant.step(black_box(1e-3), u)))
    });

    // Sliding: a turn tighter than the cone, so mode search runs past sticking.
    let tight = Unicycle::new(0.05, 0.2);
    let mut sliding = QuasiStaticPlant::new(
        shape.clone(),
        robot.clone(),
        PlantParams::default(),
        start,
        object,
    )
    .unwrap();
    sliding.set_velocity(tight).unwrap();
    c.bench_function("plant_step_1ms_sliding", |b| {
        b.iter(|| {
            if sliding.time() > 0.5 {
                sliding = QuasiStaticPlant::new(
                    shape.clone(),
                    robot.clone(),
                    PlantParams::default(),
                    start,
                    object,
                )
                .unwrap();
                sliding.set_velocity(tight).unwrap();
            }
            black_box(sliding.step(black_box(1e-3), tight))
        })
    });

    let mut free = QuasiStaticPlant::new(
        shape.clone(),
        robot.clone(),
        PlantParams::default(),
        Pose2::new(-1.0, 0.0, 0.0).unwrap(),
        object,
    )
    .unwrap();
    free.add_obstacle(&[[2.0, -1.0], [3.0, -1.0], [3.0, 1.0], [2.0, 1.0]])
        .unwrap();
    c.bench_function("plant_step_1ms_free_with_obstacle", |b| {
        b.iter(|| black_box(free.step(black_box(1e-3), Unicycle::new(0.0, 0.5))))
    });

    let cone = MotionCone::for_side(&shape, 2, &robot, 0.2, 0.0).unwrap();
    c.bench_function("motion_cone_contains", |b| {
        b.iter(|| black_box(cone.contains(black_box(u))))
    });
    c.bench_function("motion_cone_for_side", |b| {
        b.iter(|| {
            black_box(MotionCone::for_side(
                &shape,
                2,
                &robot,
                black_box(0.2),
                0.01,
            ))
        })
    });
    let tol = ContactTolerance::default();
    c.bench_function("proper_contact", |b| {
        b.iter(|| {
            black_box(proper_contact(
                black_box(start),
                black_box(object),
                &shape,
                2,
                &robot,
                tol,
            ))
        })
    });
    c.bench_function("ideal_robot_pose", |b| {
        b.iter(|| black_box(ideal_robot_pose(black_box(object), &shape, 2, &robot)))
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);

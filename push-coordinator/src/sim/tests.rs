//! The simulated world's own tests, and the worlds other tests start from.

use super::*;

pub(crate) fn world_with_dropout(from: f64, to: f64) -> SimWorld {
    SimWorld::new(config(from, to)).unwrap()
}

pub(crate) fn config(from: f64, to: f64) -> SimConfig {
    SimConfig {
        shape: ObjectShape::square(0.09).unwrap(),
        pusher: PusherGeometry::turtlebot3_burger(),
        plant: PlantParams {
            noise: push_mechanics::PoseNoise {
                position: 0.002,
                heading: 0.02,
            },
            ..PlantParams::default()
        },
        bounds: [-0.75, -1.0, 2.25, 1.5],
        obstacles: push_planner::AUTHORS_ARENA_RECTANGLES
            .iter()
            .map(|r| ConvexPolygon::rectangle(r[0], r[1], r[2], r[3]).unwrap())
            .collect(),
        robot: Pose2::new(-0.5, -0.7, 0.0).unwrap(),
        object: Pose2::new(-0.35, -0.5, 0.0).unwrap(),
        disturbances: vec![],
        dropouts: vec![(from, to)],
        mismatch: push_mechanics::ModelMismatch::ideal(),
    }
}

pub(crate) fn world() -> SimWorld {
    world_with_dropout(100.0, 101.0)
}

#[test]
fn the_mismatch_delays_and_scales_what_the_wheels_do() {
    // The robot drives straight back, away from everything, for `time` seconds.
    let run = |mismatch: ModelMismatch, time: f64| {
        let mut config = config(100.0, 101.0);
        config.mismatch = mismatch;
        let mut w = SimWorld::new(config).unwrap();
        let mut robot = w.handles().robot;
        robot.send_velocity(Unicycle::new(-0.1, 0.0)).unwrap();
        w.advance(0.05).unwrap();
        let early = w.command();
        w.advance(time - 0.05).unwrap();
        (early, w.true_poses().0.x + 0.5)
    };
    let (early, moved) = run(ModelMismatch::ideal(), 0.85);
    assert_eq!(early, Unicycle::new(-0.1, 0.0));
    assert!(moved < -0.07, "{moved}");
    // 0.15 s late and at 90 %: after 1 s, what the ideal robot did in 0.85 s, × 0.9
    // (to the plant's acceleration ramp); nothing in the first 0.05 s.
    let m = ModelMismatch {
        delay: 0.15,
        v_gain: 0.9,
        ..ModelMismatch::ideal()
    };
    let (late, moved_late) = run(m, 1.0);
    assert_eq!(late, Unicycle::STOP);
    assert!(
        (moved_late - 0.9 * moved).abs() < 2e-3,
        "{moved_late} vs {moved}"
    );
    // The physics part reaches the plant.
    let mut config = config(100.0, 101.0);
    config.mismatch = ModelMismatch::paper();
    let w = SimWorld::new(config).unwrap();
    let params = *w.plant().params();
    assert!((params.mu_contact - 0.25).abs() < 1e-12);
    assert_eq!(params.noise.position, 0.0025);
}

#[test]
fn disturbances_fall_due_in_time_order() {
    let mut config = config(100.0, 101.0);
    config.disturbances = vec![
        Disturbance::Displace {
            at: 0.25,
            pose: Pose2::new(0.0, -0.5, 0.0).unwrap(),
        },
        Disturbance::Shove {
            at: 0.05,
            duration: 0.1,
            velocity: [0.1, 0.0],
            omega: 0.0,
        },
    ];
    let mut w = SimWorld::new(config).unwrap();
    assert_eq!(w.advance(0.1).unwrap().len(), 1);
    assert!(w.advance(0.1).unwrap().is_empty());
    let applied = w.advance(0.1).unwrap();
    assert!(matches!(applied[..], [Disturbance::Displace { .. }]));
    assert!(
        w.true_poses()
            .1
            .distance(Pose2::new(0.0, -0.5, 0.0).unwrap())
            < 1e-9
    );
}

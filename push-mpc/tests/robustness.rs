//! No state, reference or obstacle set makes the MPC panic.

use proptest::prelude::*;
use push_mechanics::{ConvexPolygon, Pose2, ReferenceSample, ReferenceTrajectory, Unicycle};
use push_mpc::{LtvMpc, MpcConfig};

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn solve_never_panics(
        x in prop::num::f64::ANY, y in -10.0f64..10.0, th in prop::num::f64::ANY,
        vs in prop::collection::vec((-1.0f64..1.0, -5.0f64..5.0), 1..40),
        start in 0usize..100,
        obstacle in (-1.0f64..1.0, -1.0f64..1.0, 0.01f64..1.0),
    ) {
        let samples: Vec<ReferenceSample> = vs.iter().enumerate().map(|(i, &(v, w))| ReferenceSample {
            t: i as f64 * 0.1,
            state: Pose2 { x: 0.05 * i as f64, y: 0.0, theta: 0.01 * i as f64 },
            u: Unicycle::new(v, w),
        }).collect();
        let reference = ReferenceTrajectory::new(samples, 2).unwrap();
        let o = ConvexPolygon::rectangle(obstacle.0, obstacle.1, obstacle.0 + obstacle.2, obstacle.1 + obstacle.2).unwrap();
        let mut mpc = LtvMpc::new(MpcConfig::builder().build().unwrap()).unwrap();
        let result = mpc.solve(Pose2 { x, y, theta: th }, &reference, start, &[o]);
        if let Ok(sol) = result {
            prop_assert!(sol.command.v >= 0.0 && sol.command.v <= 0.22);
            prop_assert!(sol.prediction.iter().all(|p| p.is_finite()));
        } else {
            prop_assert!(!x.is_finite() || !th.is_finite() || result.is_err());
        }
    }
}

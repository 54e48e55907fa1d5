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
        // What push-mechanics accepts as a pose: finite, coordinates within MAX_COORDINATE.
        let valid = x.is_finite() && x.abs() <= push_mechanics::MAX_COORDINATE && th.is_finite();
        match result {
            Ok(sol) => {
                prop_assert!(valid, "an invalid state was accepted");
                prop_assert!(sol.command.v >= 0.0 && sol.command.v <= 0.22);
                prop_assert!(sol.prediction.iter().all(|p| p.is_finite()));
            }
            // An invalid state is refused as bad input, before any solve; a valid one may
            // only fail in the solver (an infeasible window, an iteration limit).
            Err(push_mpc::Error::Mechanics(_)) => prop_assert!(!valid),
            Err(e) => prop_assert!(
                valid && matches!(e, push_mpc::Error::Solver { .. }),
                "{e}"
            ),
        }
    }
}

fn any_f64() -> impl Strategy<Value = f64> {
    prop_oneof![
        4 => prop::num::f64::ANY,
        4 => -10.0f64..10.0,
        1 => Just(0.0),
        1 => Just(f64::INFINITY),
        1 => Just(f64::NAN),
        1 => Just(f64::MAX),
        1 => Just(1e-300),
    ]
}

/// Plausible most of the time, so that accepted configs get exercised too.
fn mostly_plausible() -> impl Strategy<Value = f64> {
    prop_oneof![12 => 0.01f64..5.0, 1 => any_f64()]
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(10_000))]

    /// The builder over the whole f64 range: a config whose numbers are all usable, or a
    /// typed error naming the field (regression: `mu_c = NaN` was accepted as "no cone").
    #[test]
    fn mpc_config_over_the_whole_f64_range(
        horizon in prop_oneof![5 => 1usize..40, 1 => 0usize..3000], dt in mostly_plausible(),
        q in mostly_plausible(), r in mostly_plausible(), v in mostly_plausible(),
        w in mostly_plausible(), mu in mostly_plausible(), margin in mostly_plausible(),
        activation in mostly_plausible(), slack in mostly_plausible(),
        deadline in mostly_plausible(), iterations in prop_oneof![5 => 1u32..60, 1 => 0u32..20_000],
    ) {
        let shape = push_mechanics::ObjectShape::square(0.09).unwrap();
        let pusher = push_mechanics::PusherGeometry::turtlebot3_burger();
        // μ_c is validated where the contact model is built.
        let Ok(contact) = push_mechanics::SideContact::new(&shape, 2, &pusher, mu) else {
            prop_assert!(mu.is_nan() || mu <= 0.0 || mu.is_infinite());
            return Ok(());
        };
        let built = MpcConfig::builder()
            .pushing(&contact)
            .horizon(horizon)
            .sample_time(dt)
            .weights([q, q, q], [r, r])
            .input_bounds(v, w)
            .obstacles(margin, activation, slack)
            .max_iterations(iterations)
            .deadline(Some(deadline))
            .build();
        if let Ok(c) = built {
            prop_assert!(c.horizon() >= 1 && c.horizon() <= 1000);
            prop_assert!(c.sample_time().is_finite() && c.sample_time() > 0.0);
            prop_assert!(c.cone().is_some());
            prop_assert!(deadline.is_finite() && deadline > 0.0);
            let horizon = c.horizon();
            let mut mpc = LtvMpc::new(c).unwrap();
            let model = *mpc.config().model();
            let reference = ReferenceTrajectory::from_commands(
                Pose2::default(), &[Unicycle::new(0.05, 0.0); 10], 0.1, &model, 2).unwrap();
            if let Ok(sol) = mpc.solve(Pose2::default(), &reference, 0, &[]) {
                prop_assert_eq!(sol.prediction.len(), horizon + 1);
                prop_assert!(sol.command.v.is_finite() && sol.command.omega.is_finite());
            }
        }
    }
}

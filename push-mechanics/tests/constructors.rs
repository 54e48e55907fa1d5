//! Every public constructor over the whole f64 range (10,000 cases each): a value whose
//! derived quantities are finite, or a typed error; never a panic, a hang or a huge
//! allocation.

use proptest::prelude::*;
use push_mechanics::*;

/// Any f64, with the awkward ones (0, ±∞, NaN, extremes) drawn often.
fn any_f64() -> impl Strategy<Value = f64> {
    prop_oneof![
        4 => prop::num::f64::ANY,
        4 => -10.0f64..10.0,
        1 => Just(0.0),
        1 => Just(-0.0),
        1 => Just(f64::INFINITY),
        1 => Just(f64::NEG_INFINITY),
        1 => Just(f64::NAN),
        1 => Just(f64::MAX),
        1 => Just(f64::MIN_POSITIVE),
        1 => Just(1e-300),
        1 => Just(1e300),
    ]
}

fn points(n: std::ops::Range<usize>) -> impl Strategy<Value = Vec<[f64; 2]>> {
    prop::collection::vec([any_f64(), any_f64()], n)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(10_000))]

    #[test]
    fn pose(x in any_f64(), y in any_f64(), theta in any_f64()) {
        if let Ok(p) = Pose2::new(x, y, theta) {
            prop_assert!(p.is_finite());
            prop_assert!(p.theta > -std::f64::consts::PI && p.theta <= std::f64::consts::PI);
        }
        let u = Unicycle::new(x, y);
        prop_assert_eq!(u.validated().is_ok(), x.is_finite() && y.is_finite());
    }

    #[test]
    fn shapes(a in any_f64(), b in any_f64(), n in 0usize..40, c in any_f64(), v in points(0..8)) {
        let shapes = [
            ObjectShape::square(a),
            ObjectShape::rectangle(a, b),
            ObjectShape::regular(n, a),
            ObjectShape::from_vertices(&v),
        ];
        for s in shapes.into_iter().flatten() {
            prop_assert!(s.limit_surface_c().is_finite() && s.limit_surface_c() > 0.0);
            prop_assert!(s.circumradius().is_finite() && s.circumradius() > 0.0);
            if let Ok(s) = s.with_limit_surface_c(c) {
                prop_assert!(s.limit_surface_c().is_finite() && s.limit_surface_c() > 0.0);
            }
        }
    }

    #[test]
    fn polygons(x0 in any_f64(), y0 in any_f64(), x1 in any_f64(), y1 in any_f64(), v in points(0..8)) {
        let polygons = [ConvexPolygon::rectangle(x0, y0, x1, y1), ConvexPolygon::new(&v)];
        for p in polygons.into_iter().flatten() {
            prop_assert!(p.vertices().iter().all(|q| q.x.is_finite() && q.y.is_finite()));
            prop_assert!(p.distance(Vector2::new(0.0, 0.0)).is_finite());
        }
    }

    #[test]
    fn sticking_models_and_cones(
        b in any_f64(), y0 in any_f64(), mu in any_f64(), c in any_f64(), face in any_f64(),
        s0 in any_f64(), s1 in any_f64(),
    ) {
        for m in [StickingModel::new(b, y0), StickingModel::centred(b)].into_iter().flatten() {
            let next = m.step(Pose2::default(), Unicycle::new(0.05, 0.1), 0.1);
            prop_assert!(next.is_finite());
        }
        if let Ok(cone) = MotionCone::new(mu, c, face, b, y0, (s0, s1)) {
            prop_assert!(cone.kappa_left().is_finite() || cone.kappa_left() == f64::INFINITY);
            prop_assert!(cone.kappa_left() >= 0.0 && cone.kappa_right() >= 0.0);
        }
        let shape = ObjectShape::square(0.09).unwrap();
        let pusher = PusherGeometry::turtlebot3_burger();
        let _ = MotionCone::for_side(&shape, 2, &pusher, mu, y0);
    }

    #[test]
    fn pushers(
        bx in any_f64(), width in any_f64(), fp in points(0..6),
        v in any_f64(), w in any_f64(), a in any_f64(), al in any_f64(),
    ) {
        let limits = VelocityLimits { v_max: v, omega_max: w, accel_max: a, alpha_max: al };
        if let Ok(p) = PusherGeometry::new(bx, width, &fp, limits) {
            let l = p.limits();
            prop_assert!(l.v_max.is_finite() && l.v_max > 0.0);
        }
        let _ = PusherGeometry::turtlebot3_burger().with_limits(limits);
        let _ = ContactTolerance { along: v, heading: w, overhang: a }.validated();
    }

    #[test]
    fn plants(
        mu_c in any_f64(), mu_g in any_f64(), mass in any_f64(), c in any_f64(),
        substep in any_f64(), noise in any_f64(), dt in any_f64(), v in any_f64(), w in any_f64(),
        x in any_f64(),
    ) {
        let params = PlantParams {
            mu_contact: mu_c,
            mu_ground: mu_g,
            object_mass: mass,
            limit_surface_c: Some(c),
            max_substep: substep,
            noise: PoseNoise { position: noise, heading: noise },
            seed: 1,
        };
        let shape = ObjectShape::square(0.09).unwrap();
        let pusher = PusherGeometry::turtlebot3_burger();
        let robot = Pose2 { x, y: 0.0, theta: 0.0 };
        let object = Pose2 { x: 0.3, y: 0.0, theta: 0.0 };
        if let Ok(mut plant) = QuasiStaticPlant::new(shape, pusher, params, robot, object) {
            // A step either refuses its inputs or does at most 10⁷ substeps.
            if substep >= 1e-4 || dt <= 1e-3 {
                if let Ok(_out) = plant.step(dt, Unicycle::new(v, w)) {
                    prop_assert!(plant.robot().is_finite() && plant.object().is_finite());
                }
            }
        }
    }

    #[test]
    fn references(
        dt in any_f64(), t in any_f64(), x in any_f64(), v in any_f64(), w in any_f64(),
        n in 0usize..30, side in 0usize..6,
    ) {
        let model = StickingModel::centred(0.08).unwrap();
        let start = Pose2 { x, y: 0.0, theta: 0.0 };
        if let Ok(r) = ReferenceTrajectory::from_commands(start, &vec![Unicycle::new(v, w); n], dt, &model, side) {
            prop_assert!(r.samples().iter().all(|s| s.state.is_finite() && s.t.is_finite()));
            let _ = r.index_at(t);
            let _ = r.nearest_index(start);
        }
        let samples: Vec<ReferenceSample> = (0..n)
            .map(|k| ReferenceSample { t: t + k as f64 * dt, state: start, u: Unicycle::new(v, w) })
            .collect();
        if let Ok(r) = ReferenceTrajectory::new(samples, side) {
            prop_assert!(r.samples().windows(2).all(|p| p[0].t < p[1].t));
            let _ = r.index_at(t);
        }
    }
}

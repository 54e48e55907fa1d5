//! Shapes, contact geometry, the motion cone and the kinematics, with proptest.

use proptest::prelude::*;
use push_mechanics::*;
use std::f64::consts::PI;

fn convex_polygon() -> impl Strategy<Value = Vec<[f64; 2]>> {
    // Points on an ellipse at sorted, well-separated angles: strictly convex.
    (3usize..9, 0.02f64..0.3, 0.3f64..1.0, any::<u64>()).prop_map(|(n, r, squash, seed)| {
        let mut angles: Vec<f64> = (0..n)
            .map(|i| {
                let jitter = ((seed >> (i * 7)) & 0x7f) as f64 / 127.0 - 0.5;
                (i as f64 + 0.4 * jitter) * 2.0 * PI / n as f64
            })
            .collect();
        angles.sort_by(f64::total_cmp);
        angles
            .iter()
            .map(|a| [r * a.cos() + 0.1, r * squash * a.sin() - 0.2])
            .collect()
    })
}

/// Midpoint-rule integral of ‖r‖ over the polygon, for checking the exact formula.
fn brute_force_c(shape: &ObjectShape) -> f64 {
    let v = shape.vertices();
    let r = shape.circumradius();
    let n = 800;
    let h = 2.0 * r / n as f64;
    let (mut sum, mut area) = (0.0, 0.0);
    for i in 0..n {
        for j in 0..n {
            let p = Vector2::new(-r + (i as f64 + 0.5) * h, -r + (j as f64 + 0.5) * h);
            let inside =
                (0..v.len()).all(|k| (v[(k + 1) % v.len()] - v[k]).perp(&(p - v[k])) >= 0.0);
            if inside {
                sum += p.norm();
                area += 1.0;
            }
        }
    }
    sum / area
}

#[test]
fn square_limit_surface_constant() {
    for a in [0.05, 0.09, 1.0] {
        let c = ObjectShape::square(a).unwrap().limit_surface_c();
        // (1/A)∫‖r‖dA for a square: a (√2 + ln(1 + √2)) / 6.
        let exact = a * (2f64.sqrt() + (1.0 + 2f64.sqrt()).ln()) / 6.0;
        assert!((c - exact).abs() < 1e-14 * a.max(1.0), "{c} vs {exact}");
        assert!((c / a - 0.3826).abs() < 1e-4);
    }
    let disc_like = ObjectShape::regular(256, 1.0).unwrap().limit_surface_c();
    assert!(
        (disc_like - 2.0 / 3.0).abs() < 1e-3,
        "a disc's mean radius is 2R/3: {disc_like}"
    );
    assert_eq!(
        ObjectShape::square(0.09)
            .unwrap()
            .with_limit_surface_c(0.09 / 2f64.sqrt())
            .unwrap()
            .limit_surface_c(),
        0.09 / 2f64.sqrt()
    );
}

proptest! {
    #[test]
    fn sides_have_outward_unit_normals_and_c_matches_brute_force(vertices in convex_polygon()) {
        let shape = ObjectShape::from_vertices(&vertices).unwrap();
        prop_assert!(shape.area() > 0.0);
        for s in shape.sides() {
            prop_assert!((s.normal.norm() - 1.0).abs() < 1e-12);
            prop_assert!(s.normal.dot(&s.tangent()).abs() < 1e-12);
            // Outward: every vertex is behind the side's line, the centroid strictly.
            for v in shape.vertices() {
                prop_assert!(s.normal.dot(&(v - s.start)) <= 1e-12);
            }
            prop_assert!(s.offset > 0.0);
        }
        let c = shape.limit_surface_c();
        let brute = brute_force_c(&shape);
        prop_assert!((c - brute).abs() < 5e-3 * brute, "{} vs {}", c, brute);
    }

    #[test]
    fn contact_pose_round_trips(x in -5.0f64..5.0, y in -5.0f64..5.0, th in -PI..PI, side in 0usize..4) {
        let shape = ObjectShape::square(0.09).unwrap();
        let robot = PusherGeometry::turtlebot3_burger();
        let object = Pose2::new(x, y, th).unwrap();
        let r = ideal_robot_pose(object, &shape, side, &robot).unwrap();
        let back = object_pose_in_contact(r, &shape, side, &robot).unwrap();
        prop_assert!(back.distance(object) < 1e-12 && normalize_angle(back.theta - th).abs() < 1e-12);
        prop_assert!((r.distance(object) - 0.08).abs() < 1e-12);
        prop_assert!(proper_contact(r, object, &shape, side, &robot, ContactTolerance::default()).unwrap().is_proper());
        // The robot faces the pushed side: its heading is the side's inward normal.
        let n = shape.side(side).unwrap().normal;
        let inward = normalize_angle(th + (-n.y).atan2(-n.x));
        prop_assert!(normalize_angle(r.theta - inward).abs() < 1e-12);
    }

    #[test]
    fn proper_contact_is_symmetric_left_right(dx in -0.04f64..0.04, dy in -0.08f64..0.08, dth in -0.2f64..0.2) {
        let shape = ObjectShape::square(0.09).unwrap();
        let robot = PusherGeometry::turtlebot3_burger();
        let tol = ContactTolerance::default();
        let at = |dy: f64, dth: f64| {
            let object = Pose2::new(0.08 + dx, dy, dth).unwrap();
            proper_contact(Pose2::default(), object, &shape, 2, &robot, tol).unwrap()
        };
        let (a, b) = (at(dy, dth), at(-dy, -dth));
        match (a, b) {
            (ProperContact::Yes, ProperContact::Yes) => {}
            (ProperContact::No(ContactFault::OverhangLeft(p)), ProperContact::No(ContactFault::OverhangRight(q)))
            | (ProperContact::No(ContactFault::OverhangRight(p)), ProperContact::No(ContactFault::OverhangLeft(q))) => {
                prop_assert!((p - q).abs() < 1e-12)
            }
            (ProperContact::No(ContactFault::HeadingOff(p)), ProperContact::No(ContactFault::HeadingOff(q))) => {
                prop_assert!((p + q).abs() < 1e-12)
            }
            (ProperContact::No(ContactFault::TooFar(p)), ProperContact::No(ContactFault::TooFar(q)))
            | (ProperContact::No(ContactFault::TooClose(p)), ProperContact::No(ContactFault::TooClose(q))) => {
                prop_assert!((p - q).abs() < 1e-12)
            }
            _ => prop_assert!(false, "asymmetric: {:?} vs {:?}", a, b),
        }
        // The rectangle: inside it exactly when all three tolerances hold.
        let expected = dth.abs() <= tol.heading
            && {
                let (s, c) = dth.sin_cos();
                // Side 2 runs between (−a/2, ±a/2) in the object frame.
                let end = |py: f64| (0.08 + dx - 0.045 * c - py * s, dy - 0.045 * s + py * c);
                let (p, q) = (end(0.045), end(-0.045));
                let gap = p.0.min(q.0) - 0.035;
                let ys = [p.1, q.1];
                gap.abs() <= tol.along && ys[0].max(ys[1]) <= 0.089 && ys[0].min(ys[1]) >= -0.089
            };
        prop_assert_eq!(a.is_proper(), expected);
    }

    #[test]
    fn exact_jacobians_match_finite_differences(
        x in -1.0f64..1.0, y in -1.0f64..1.0, th in -PI..PI,
        v in -0.2f64..0.2, w in -3.0f64..3.0, dt in 0.01f64..0.5, y0 in -0.03f64..0.03,
    ) {
        let model = StickingModel::new(0.08, y0).unwrap();
        let s = Pose2::new(x, y, th).unwrap();
        let u = Unicycle::new(v, w);
        let (a, b) = model.discrete_jacobians(s, u, dt, Discretization::Exact);
        let f = |s: Pose2, u: Unicycle| {
            let p = model.step(s, u, dt);
            [p.x, p.y, s.theta + u.omega * dt]
        };
        let e = 1e-6;
        for j in 0..3 {
            let mut sp = s; let mut sm = s;
            match j { 0 => { sp.x += e; sm.x -= e } 1 => { sp.y += e; sm.y -= e } _ => { sp.theta += e; sm.theta -= e } }
            let (fp, fm) = (f(sp, u), f(sm, u));
            for i in 0..3 {
                prop_assert!((a[(i, j)] - (fp[i] - fm[i]) / (2.0 * e)).abs() < 1e-6, "A[{},{}]", i, j);
            }
        }
        for j in 0..2 {
            let (up, um) = if j == 0 { (Unicycle::new(v + e, w), Unicycle::new(v - e, w)) } else { (Unicycle::new(v, w + e), Unicycle::new(v, w - e)) };
            let (fp, fm) = (f(s, up), f(s, um));
            for i in 0..3 {
                prop_assert!((b[(i, j)] - (fp[i] - fm[i]) / (2.0 * e)).abs() < 1e-6, "B[{},{}]", i, j);
            }
        }
        // The continuous model integrates to the exact step.
        let mut p = s;
        let steps = 2000;
        for _ in 0..steps {
            let d = model.derivative(p, u);
            let h = dt / steps as f64;
            let mid = Pose2 { x: p.x + 0.5 * h * d.x, y: p.y + 0.5 * h * d.y, theta: p.theta + 0.5 * h * d.z };
            let dm = model.derivative(mid, u);
            p = Pose2 { x: p.x + h * dm.x, y: p.y + h * dm.y, theta: p.theta + h * dm.z };
        }
        let exact = model.step(s, u, dt);
        prop_assert!((p.x - exact.x).abs() < 1e-8 && (p.y - exact.y).abs() < 1e-8);
    }

    #[test]
    fn angles_normalise_into_the_half_open_interval(a in -1e6f64..1e6) {
        let n = normalize_angle(a);
        prop_assert!(n > -PI && n <= PI);
        prop_assert!(((a - n) / (2.0 * PI) - ((a - n) / (2.0 * PI)).round()).abs() < 1e-6);
    }

    #[test]
    fn constructors_never_panic(a in any::<f64>(), b in any::<f64>(), c in any::<f64>(), n in 0usize..12) {
        let _ = ObjectShape::square(a);
        let _ = ObjectShape::rectangle(a, b);
        let _ = ObjectShape::regular(n, a);
        let _ = ObjectShape::from_vertices(&[[a, b], [b, c], [c, a]]);
        let _ = Pose2::new(a, b, c);
        let _ = StickingModel::new(a, b);
        let _ = MotionCone::new(a, b, c, a, b, (c, a));
        let _ = PusherGeometry::new(a, b, &[[0.0, 0.0], [c, 0.0], [0.0, c]], VelocityLimits::TURTLEBOT3_BURGER);
        let sample = ReferenceSample { t: a, state: Pose2 { x: b, y: c, theta: a }, u: Unicycle::new(b, c) };
        let _ = ReferenceTrajectory::new(vec![sample, sample], 0);
    }

    /// The plant sticks just inside the cone and slides just outside it: the cone's bounds
    /// are the plant's, for the friction-limited and the pivot-limited case.
    #[test]
    fn cone_boundary_is_the_plants(mu in prop::sample::select(vec![0.2, 0.35, 2.0]), left in any::<bool>()) {
        let shape = ObjectShape::square(0.09).unwrap();
        let robot = PusherGeometry::turtlebot3_burger();
        let cone = MotionCone::for_side(&shape, 2, &robot, mu, 0.0).unwrap();
        let kappa = if left { cone.kappa_left() } else { -cone.kappa_right() };
        for (factor, sticks) in [(0.99, true), (1.02, false)] {
            let u = Unicycle::new(0.05, factor * kappa * 0.05);
            let object = Pose2::default();
            let start = ideal_robot_pose(object, &shape, 2, &robot).unwrap();
            let params = PlantParams { mu_contact: mu, ..PlantParams::default() };
            let mut plant = QuasiStaticPlant::new(shape.clone(), robot.clone(), params, start, object).unwrap();
            plant.set_velocity(u).unwrap();
            plant.step(0.05, u).unwrap();
            let rel = plant.robot().relative(plant.object());
            let ideal = contact_offset(&shape, 2, &robot).unwrap();
            let moved = (rel.y - ideal.y).abs() + normalize_angle(rel.theta - ideal.theta).abs();
            prop_assert_eq!(moved < 1e-9, sticks, "mu {} factor {} moved {}", mu, factor, moved);
        }
    }
}

#[test]
fn motion_cone_figures() {
    let shape = ObjectShape::square(0.09).unwrap();
    let robot = PusherGeometry::turtlebot3_burger();
    let cone = MotionCone::for_side(&shape, 2, &robot, 0.2, 0.0).unwrap();
    assert!((cone.min_radius() - 0.40).abs() < 1e-12);
    assert_eq!(cone.radius_left(), cone.radius_right());
    // High friction: the no-pivot bound, R = (2c² + ab) / w.
    let c = shape.limit_surface_c();
    let pivot = MotionCone::for_side(&shape, 2, &robot, 10.0, 0.0).unwrap();
    assert!((pivot.min_radius() - (2.0 * c * c + 0.09 * 0.08) / 0.09).abs() < 1e-12);
    // Off-centre to the left: turning left gets harder (friction bound) while the pivot
    // bound on the right loosens — the bounds differ.
    let off = MotionCone::for_side(&shape, 2, &robot, 0.2, 0.03).unwrap();
    assert!(off.radius_left() > off.radius_right());
    let rows = cone.constraint_rows();
    assert_eq!(rows.len(), 3);
    assert!(
        !cone.contains(Unicycle::new(-0.01, 0.0)),
        "a pusher cannot pull"
    );
}

#[test]
fn polygon_validation() {
    assert_eq!(
        ObjectShape::from_vertices(&[[0.0, 0.0], [1.0, 0.0]]),
        Err(Error::TooFewVertices(2))
    );
    assert!(matches!(
        ObjectShape::from_vertices(&[[0.0, 0.0], [1.0, 0.0], [2.0, 0.0]]),
        Err(Error::Degenerate(_))
    ));
    assert!(matches!(
        ObjectShape::from_vertices(&[[0.0, 0.0], [2.0, 0.0], [1.0, 0.5], [2.0, 2.0], [0.0, 2.0]]),
        Err(Error::NotConvex { .. })
    ));
    // A pentagram: every turn left, but it winds twice.
    let star: Vec<[f64; 2]> = (0..5)
        .map(|i| {
            let a = i as f64 * 4.0 * PI / 5.0;
            [a.cos(), a.sin()]
        })
        .collect();
    assert!(matches!(
        ObjectShape::from_vertices(&star),
        Err(Error::NotConvex { .. })
    ));
    assert!(matches!(
        ObjectShape::square(-1.0),
        Err(Error::NotPositive { .. })
    ));
    assert!(matches!(
        ObjectShape::square(f64::NAN),
        Err(Error::NotFinite { .. })
    ));
    // Clockwise input is accepted and reordered.
    let cw = ObjectShape::from_vertices(&[[0.0, 0.0], [0.0, 1.0], [1.0, 1.0], [1.0, 0.0]]).unwrap();
    assert!(cw.area() > 0.0 && cw.centroid() == Vector2::zeros());
    assert!(matches!(
        ObjectShape::square(0.2).unwrap().side(4),
        Err(Error::NoSuchSide { side: 4, sides: 4 })
    ));
    let wide = ObjectShape::rectangle(0.1, 0.3).unwrap();
    assert!(matches!(
        contact_offset(&wide, 0, &PusherGeometry::turtlebot3_burger()),
        Err(Error::SideWiderThanBumper { .. })
    ));
}

#[test]
fn reference_validation() {
    let s = |t: f64| ReferenceSample {
        t,
        state: Pose2::default(),
        u: Unicycle::STOP,
    };
    assert_eq!(
        ReferenceTrajectory::new(vec![], 0),
        Err(Error::EmptyReference)
    );
    assert_eq!(
        ReferenceTrajectory::new(vec![s(0.0), s(0.1), s(0.1)], 0),
        Err(Error::TimeNotIncreasing { index: 2 })
    );
    assert!(matches!(
        ReferenceTrajectory::new(vec![s(f64::NAN)], 0),
        Err(Error::NotFinite { .. })
    ));
    let r = ReferenceTrajectory::new(vec![s(0.0), s(0.1), s(0.2)], 1).unwrap();
    assert_eq!(
        (r.index_at(-1.0), r.index_at(0.15), r.index_at(5.0)),
        (0, 1, 2)
    );
    assert_eq!(r.side(), 1);
    let json = serde_json::to_string(&r).unwrap();
    let back: ReferenceTrajectory = serde_json::from_str(&json).unwrap();
    assert_eq!(back, r);
}

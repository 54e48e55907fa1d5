//! The obstacle grid behind a large world answers exactly as a scan of every obstacle.

use proptest::prelude::*;
use push_mechanics::{ConvexPolygon, ObjectShape, Pose2, PusherGeometry, SideContact, Vector2};
use push_planner::*;

fn world(rects: &[(f64, f64, f64, f64)]) -> (CollisionWorld, Vec<ConvexPolygon>) {
    let mut w = CollisionWorld::new(0.0, 0.0, 20.0, 10.0).unwrap();
    let mut polys = vec![];
    for &(x, y, a, b) in rects {
        let p = ConvexPolygon::rectangle(x, y, x + a, y + b).unwrap();
        w.add_obstacle(p.clone()).unwrap();
        polys.push(p);
    }
    (w, polys)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn grid_queries_equal_a_full_scan(
        rects in prop::collection::vec((0.0f64..19.0, 0.0f64..9.0, 0.02f64..1.5, 0.02f64..1.5), 40..300),
        probes in prop::collection::vec((0.0f64..20.0, 0.0f64..10.0, -3.1f64..3.1), 50),
    ) {
        let (w, polys) = world(&rects);
        prop_assert!(w.obstacle_count() > LINEAR_SCAN_LIMIT);
        let contact = SideContact::new(
            &ObjectShape::square(0.09).unwrap(), 2, &PusherGeometry::turtlebot3_burger(), 0.2,
        ).unwrap();
        let footprint = Footprint::in_contact(&contact).unwrap();
        for &(x, y, th) in &probes {
            let p = Vector2::new(x, y);
            let edge = x.min(20.0 - x).min(y).min(10.0 - y);
            let scan = polys.iter().map(|q| q.distance(p)).fold(edge, f64::min);
            prop_assert!((w.point_clearance(p) - scan).abs() < 1e-12);
            prop_assert!((w.point_clearance_within(p, 0.3) - scan.min(0.3)).abs() < 1e-12);
            prop_assert_eq!(w.point_free(p), scan > 0.0 || (edge > 0.0 && polys.iter().all(|q| q.distance(p) > 0.0)));
            // The first obstacle holding the point, by index, as a scan finds it.
            let first = polys.iter().position(|q| q.distance(p) <= 0.0);
            let expected = first.map(|index| Blocker::Obstacle { index });
            prop_assert_eq!(w.what_contains(p).filter(|b| *b != Blocker::MapEdge), expected);
            // Collision against parry's exact distance over every obstacle.
            let pose = Pose2::new(x, y, th).unwrap();
            let exact = w.clearance(&footprint, pose);
            prop_assume!(exact > 1e-6 || w.separation(&footprint, pose, 0.0) < -1e-6);
            prop_assert_eq!(w.collides(&footprint, pose), exact <= 1e-6);
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(32))]

    /// The clearance bound never exceeds the exact clearance, and is within a few
    /// centimetres of it.
    #[test]
    fn the_clearance_bound_is_a_tight_lower_bound(
        rects in prop::collection::vec((0.0f64..19.0, 0.0f64..9.0, 0.02f64..1.5, 0.02f64..1.5), 40..200),
        probes in prop::collection::vec((0.0f64..20.0, 0.0f64..10.0), 100),
    ) {
        let (w, _) = world(&rects);
        for &(x, y) in &probes {
            let p = Vector2::new(x, y);
            let exact = w.point_clearance_within(p, 1.0);
            let bound = w.point_clearance_bound(p, 1.0);
            prop_assert!(bound <= exact.max(0.0) + 1e-9, "{bound} > {exact}");
            if exact > 0.0 {
                prop_assert!(exact - bound <= 0.075, "{exact} vs {bound}");
            }
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(32))]

    /// Within its margin, `separation` is the exact clearance (parry's) over every
    /// obstacle, in a scanned and a gridded world, so that two poses' values compare truly
    /// (the coordinator's guard and the robot-alone planner compare them). It once returned
    /// the first obstacle found within the margin, not the nearest, and the separating-axis
    /// gap, a millimetre where turned corners were 6 cm apart: a robot 1.3 cm from a block's
    /// corner could not leave it.
    #[test]
    fn regression_separation_within_its_margin_is_the_nearest_obstacle_not_the_first_found(
        rects in prop::collection::vec((0.0f64..19.0, 0.0f64..9.0, 0.02f64..1.5, 0.02f64..1.5), 2..120),
        probes in prop::collection::vec((0.0f64..20.0, 0.0f64..10.0, -3.1f64..3.1), 60),
        margin in 0.0f64..0.5,
    ) {
        let (w, _) = world(&rects);
        let footprint = Footprint::robot(&PusherGeometry::turtlebot3_burger()).unwrap();
        for &(x, y, th) in &probes {
            let pose = Pose2::new(x, y, th).unwrap();
            let (exact, sep) = (w.clearance(&footprint, pose), w.separation(&footprint, pose, margin));
            if exact > 1e-9 && exact <= margin {
                prop_assert!((sep - exact).abs() < 1e-9, "{sep} vs the exact {exact} at {pose:?}");
            } else if exact > margin {
                prop_assert!(sep > margin, "{sep} ≤ {margin} < the exact {exact} at {pose:?}");
            } else {
                prop_assert!(sep <= 1e-9, "{sep} at the exact {exact}");
            }
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(32))]

    /// `within` (early exits, clearance-field and circle culls) answers exactly as
    /// `separation(…) <= margin`, in scanned and gridded worlds, before and after the
    /// clearance field is built, for the robot and for robot and box in contact.
    #[test]
    fn within_answers_as_separation_does(
        rects in prop::collection::vec((0.0f64..19.0, 0.0f64..9.0, 0.02f64..1.5, 0.02f64..1.5), 2..200),
        probes in prop::collection::vec((0.0f64..20.0, 0.0f64..10.0, -3.1f64..3.1), 60),
        margin in 0.0f64..0.4,
    ) {
        let (w, _) = world(&rects);
        let contact = SideContact::new(
            &ObjectShape::square(0.09).unwrap(), 1, &PusherGeometry::turtlebot3_burger(), 0.2,
        ).unwrap();
        let footprints = [
            Footprint::robot(&PusherGeometry::turtlebot3_burger()).unwrap(),
            Footprint::in_contact(&contact).unwrap(),
        ];
        for built in [false, true] {
            if built {
                let _ = w.point_clearance_bound(Vector2::new(1.0, 1.0), 1.0);
            }
            for f in &footprints {
                for &(x, y, th) in &probes {
                    let pose = Pose2::new(x, y, th).unwrap();
                    for m in [0.0, margin] {
                        prop_assert_eq!(
                            w.within(f, pose, m),
                            w.separation(f, pose, m) <= m,
                            "at {:?}, margin {}, field built {}", pose, m, built
                        );
                    }
                }
            }
        }
    }
}

//! The quasi-static plant against the rigid sticking model, Mason's voting theorem, and
//! its guarantees: no penetration, obstacles stop motion, determinism.

use proptest::prelude::*;
use push_mechanics::*;

fn setup(object: Pose2, side: usize, params: PlantParams) -> QuasiStaticPlant {
    let shape = ObjectShape::square(0.09).unwrap();
    let robot = PusherGeometry::turtlebot3_burger();
    let start = ideal_robot_pose(object, &shape, side, &robot).unwrap();
    QuasiStaticPlant::new(shape, robot, params, start, object).unwrap()
}

fn cone() -> MotionCone {
    MotionCone::for_side(
        &ObjectShape::square(0.09).unwrap(),
        2,
        &PusherGeometry::turtlebot3_burger(),
        0.2,
        0.0,
    )
    .unwrap()
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]

    /// Inside the motion cone the plant's object follows the rigid sticking kinematics.
    #[test]
    fn inside_the_cone_the_plant_is_the_rigid_model(
        v in 0.005f64..0.22,
        k in -0.98f64..0.98,
        x in -1.0f64..1.0, y in -1.0f64..1.0, th in -3.1f64..3.1,
        seconds in 0.1f64..2.0,
    ) {
        let cone = cone();
        let kappa = if k >= 0.0 { k * cone.kappa_left() } else { k * cone.kappa_right() };
        let u = Unicycle::new(v, kappa * v);
        prop_assume!(cone.contains(u));
        let object = Pose2::new(x, y, th).unwrap();
        let mut plant = setup(object, 2, PlantParams::default());
        plant.set_velocity(u).unwrap();
        let model = StickingModel::centred(0.08).unwrap();
        let state0 = model.object_state(plant.robot());
        plant.step(seconds, u).unwrap();
        let expected = model.step(state0, u, seconds);
        let got = model.object_state(plant.robot());
        let o = plant.object();
        prop_assert!((o.x - expected.x).abs() < 1e-9 && (o.y - expected.y).abs() < 1e-9,
            "object {:?} vs rigid {:?}", o, expected);
        prop_assert!((got.x - expected.x).abs() < 1e-9 && (got.y - expected.y).abs() < 1e-9);
        prop_assert!(normalize_angle(o.theta - (th + u.omega * seconds)).abs() < 1e-9);
        prop_assert!(plant.contact().sticking(), "{:?}", plant.contact());
    }

    /// Outside the cone the object slides: it lags towards the outside of the turn.
    #[test]
    fn outside_the_cone_the_object_slides_outward(v in 0.02f64..0.1, factor in 1.3f64..2.5, left in any::<bool>()) {
        let cone = cone();
        let omega = if left { factor * cone.kappa_left() * v } else { -factor * cone.kappa_right() * v };
        let u = Unicycle::new(v, omega);
        prop_assert!(!cone.contains(u));
        let mut plant = setup(Pose2::default(), 2, PlantParams::default());
        plant.set_velocity(u).unwrap();
        plant.step(0.5, u).unwrap();
        let rel = plant.robot().relative(plant.object());
        // Turning left, the box slips to the robot's right (−y), and vice versa.
        if left {
            prop_assert!(rel.y < -1e-4, "rel {:?}", rel);
        } else {
            prop_assert!(rel.y > 1e-4, "rel {:?}", rel);
        }
        prop_assert!(!plant.contact().sticking() || plant.contact().modes.iter().flatten().count() < 2);
    }

    /// Whatever the commands, the robot never sinks into the object or an obstacle.
    #[test]
    fn nothing_penetrates(cmds in prop::collection::vec((-0.22f64..0.22, -2.8f64..2.8), 1..30)) {
        let mut plant = setup(Pose2::new(0.0, 0.0, 0.3).unwrap(), 2, PlantParams::default());
        plant.add_obstacle(&[[0.15, -1.0], [0.3, -1.0], [0.3, 1.0], [0.15, 1.0]]).unwrap();
        for (v, w) in cmds {
            plant.step(0.1, Unicycle::new(v, w)).unwrap();
            let shape = plant.shape().clone();
            let robot = plant.pusher().clone();
            let rel = plant.robot().relative(plant.object());
            // The object's vertices, in the robot frame, stay outside the footprint.
            let (s, c) = rel.theta.sin_cos();
            for p in shape.vertices() {
                let q = (rel.x + c * p.x - s * p.y, rel.y + s * p.x + c * p.y);
                let inside = q.0 < robot.bumper_x() - 2e-3 && q.0 > -0.105 + 2e-3
                    && q.1.abs() < 0.089 - 2e-3;
                prop_assert!(!inside, "vertex {:?} inside the robot", q);
            }
            // The object and the robot stay left of the wall at x = 0.15.
            let o = plant.object();
            let (s, c) = o.theta.sin_cos();
            for p in shape.vertices() {
                prop_assert!(o.x + c * p.x - s * p.y <= 0.15 + 1e-9);
            }
        }
    }
}

#[test]
fn centred_straight_push_does_not_rotate() {
    let mut plant = setup(Pose2::default(), 2, PlantParams::default());
    for _ in 0..200 {
        plant.step(0.01, Unicycle::new(0.05, 0.0)).unwrap();
    }
    let o = plant.object();
    assert!(
        o.x > 0.09 && o.y.abs() < 1e-12 && o.theta.abs() < 1e-12,
        "{o:?}"
    );
}

#[test]
fn full_face_contact_off_centre_still_translates() {
    // The whole side lies on the bumper: the line contact can hold the moment, so a
    // straight push translates the box even 3 cm off the robot's axis.
    let object = Pose2::new(0.0, 0.03, 0.0).unwrap();
    let shape = ObjectShape::square(0.09).unwrap();
    let robot = Pose2::new(-0.08, 0.0, 0.0).unwrap();
    let mut plant = QuasiStaticPlant::new(
        shape,
        PusherGeometry::turtlebot3_burger(),
        PlantParams::default(),
        robot,
        object,
    )
    .unwrap();
    plant.step(1.0, Unicycle::new(0.05, 0.0)).unwrap();
    assert!(plant.object().theta.abs() < 1e-12 && plant.contact().sticking());
}

#[test]
fn overhanging_push_rotates_as_the_voting_theorem_says() {
    // The box's centre is past the bumper's end (y = ±0.1 > 0.089): the contact force acts
    // on the part of the face between the centre and the robot's axis, so its line passes
    // on that side of the centre and turns the box away from the robot's axis.
    for (offset, sign) in [(0.1, 1.0), (-0.1, -1.0)] {
        let object = Pose2::new(0.0, offset, 0.0).unwrap();
        let robot = Pose2::new(-0.08, 0.0, 0.0).unwrap();
        let mut plant = QuasiStaticPlant::new(
            ObjectShape::square(0.09).unwrap(),
            PusherGeometry::turtlebot3_burger(),
            PlantParams::default(),
            robot,
            object,
        )
        .unwrap();
        plant.step(0.5, Unicycle::new(0.05, 0.0)).unwrap();
        let o = plant.object();
        assert!(sign * o.theta > 1e-3, "offset {offset}: {o:?}");
        assert!(o.x > 0.005, "the box is pushed forward: {o:?}");
    }
}

#[test]
fn backing_away_separates_and_leaves_the_object() {
    let mut plant = setup(
        Pose2::new(1.0, 1.0, 0.5).unwrap(),
        2,
        PlantParams::default(),
    );
    let before = plant.object();
    plant.step(1.0, Unicycle::new(-0.1, 0.0)).unwrap();
    assert_eq!(plant.object(), before);
    assert!(!plant.contact().pushing());
    assert!(plant.robot().distance(before) > 0.1);
}

#[test]
fn pushing_into_a_wall_reports_a_collision_and_stops() {
    let mut plant = setup(Pose2::default(), 2, PlantParams::default());
    let wall = plant
        .add_obstacle(&[[0.1, -1.0], [0.2, -1.0], [0.2, 1.0], [0.1, 1.0]])
        .unwrap();
    let mut hit = None;
    for _ in 0..100 {
        let out = plant.step(0.05, Unicycle::new(0.05, 0.0)).unwrap();
        hit = hit.or(out.object_collision);
    }
    assert_eq!(hit, Some(wall));
    let front = plant.object().x + 0.045;
    assert!(
        front <= 0.1 + 1e-9 && front > 0.095,
        "front face at {front}"
    );
}

#[test]
fn friction_lower_than_the_model_slides_where_the_model_sticks() {
    let u = Unicycle::new(0.05, 0.05 / 0.45); // R = 0.45 m > R_min = 0.40 at mu = 0.2
    assert!(cone().contains(u));
    let low = PlantParams {
        mu_contact: 0.14,
        ..PlantParams::default()
    };
    let mut plant = setup(Pose2::default(), 2, low);
    plant.set_velocity(u).unwrap();
    plant.step(0.5, u).unwrap();
    assert!(plant.robot().relative(plant.object()).y < -1e-4);
}

#[test]
fn shoves_and_displacements() {
    let mut plant = setup(Pose2::default(), 2, PlantParams::default());
    plant
        .shove_object(0.0, 0.5, Vector2::new(0.0, 0.2), 0.0)
        .unwrap();
    plant.step(1.0, Unicycle::STOP).unwrap();
    assert!(
        (plant.object().y - 0.1).abs() < 1e-9,
        "{:?}",
        plant.object()
    );
    // Putting it on top of the robot is refused and changes nothing.
    let robot = plant.robot();
    assert_eq!(
        plant.displace_object(robot),
        Err(Error::Overlap("the robot"))
    );
    assert!((plant.object().y - 0.1).abs() < 1e-9);
    plant
        .displace_object(Pose2::new(2.0, 2.0, 1.0).unwrap())
        .unwrap();
    assert_eq!(plant.object(), Pose2::new(2.0, 2.0, 1.0).unwrap());
    assert!(plant
        .shove_object(0.0, -1.0, Vector2::zeros(), 0.0)
        .is_err());
}

#[test]
fn noise_is_deterministic_for_a_seed() {
    let params = PlantParams {
        noise: PoseNoise {
            position: 0.002,
            heading: 0.02,
        },
        seed: 7,
        ..PlantParams::default()
    };
    let mut a = setup(Pose2::default(), 2, params);
    let mut b = setup(Pose2::default(), 2, params);
    let (ra, oa) = a.measure();
    assert_eq!((ra, oa), b.measure());
    assert_ne!(oa, a.object());
    let mut c = setup(Pose2::default(), 2, PlantParams { seed: 8, ..params });
    assert_ne!(c.measure().1, oa);
    // Sample standard deviation close to the configured one.
    let xs: Vec<f64> = (0..4000).map(|_| a.measure().1.x - a.object().x).collect();
    let sd = (xs.iter().map(|x| x * x).sum::<f64>() / xs.len() as f64).sqrt();
    assert!((sd - 0.002).abs() < 0.0002, "sd {sd}");
}

#[test]
fn bad_input_is_a_typed_error() {
    let mut plant = setup(Pose2::default(), 2, PlantParams::default());
    assert!(matches!(
        plant.step(0.0, Unicycle::STOP),
        Err(Error::NotPositive { .. })
    ));
    assert!(matches!(
        plant.step(f64::NAN, Unicycle::STOP),
        Err(Error::NotFinite { .. })
    ));
    assert!(matches!(
        plant.step(0.1, Unicycle::new(f64::INFINITY, 0.0)),
        Err(Error::NotFinite { .. })
    ));
    assert!(plant.add_obstacle(&[[0.0, 0.0], [1.0, 1.0]]).is_err());
    assert!(matches!(
        plant.add_obstacle(&[[-1.0, -1.0], [1.0, -1.0], [1.0, 1.0], [-1.0, 1.0]]),
        Err(Error::Overlap(_))
    ));
    let bad = PlantParams {
        mu_contact: -0.1,
        ..PlantParams::default()
    };
    let shape = ObjectShape::square(0.09).unwrap();
    let robot = PusherGeometry::turtlebot3_burger();
    assert!(QuasiStaticPlant::new(
        shape.clone(),
        robot.clone(),
        bad,
        Pose2::default(),
        Pose2::new(1.0, 0.0, 0.0).unwrap()
    )
    .is_err());
    let nan = Pose2 {
        x: f64::NAN,
        y: 0.0,
        theta: 0.0,
    };
    assert!(QuasiStaticPlant::new(
        shape.clone(),
        robot.clone(),
        PlantParams::default(),
        nan,
        Pose2::default()
    )
    .is_err());
    assert_eq!(
        QuasiStaticPlant::new(
            shape,
            robot,
            PlantParams::default(),
            Pose2::default(),
            Pose2::default()
        )
        .err(),
        Some(Error::Overlap("the robot"))
    );
}

proptest! {
    /// No input to `step`, `shove_object` or `displace_object` panics; bad ones are errors.
    #[test]
    fn plant_api_never_panics(dt in any::<f64>(), v in any::<f64>(), w in any::<f64>(), x in any::<f64>(), y in any::<f64>()) {
        let mut plant = setup(Pose2::default(), 2, PlantParams::default());
        let valid = dt.is_finite() && dt > 0.0 && v.is_finite() && w.is_finite();
        // Long valid steps are shortened only to keep the test fast.
        let r = plant.step(if valid { dt.min(0.05) } else { dt }, Unicycle::new(v, w));
        prop_assert_eq!(r.is_ok(), valid);
        let _ = plant.shove_object(x, y, Vector2::new(v, w), dt);
        let _ = plant.displace_object(Pose2 { x, y, theta: w });
        let _ = plant.step(0.01, Unicycle::new(0.05, 0.0));
        prop_assert!(plant.object().is_finite() && plant.robot().is_finite());
    }
}

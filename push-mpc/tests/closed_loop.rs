//! The MPC in closed loop with push-mechanics' quasi-static plant.

use push_mechanics::{
    normalize_angle, object_pose_in_contact, proper_contact, ContactTolerance, ConvexPolygon,
    ObjectShape, PlantParams, Pose2, PusherGeometry, QuasiStaticPlant, ReferenceTrajectory,
    StickingModel, Unicycle,
};
use push_mpc::{prediction_converges, ConvergenceMetric, Error, LtvMpc, MpcConfig};

struct Run {
    max_late_position_error: f64,
    max_late_heading_error: f64,
    commands: Vec<Unicycle>,
    always_pushing: bool,
    min_obstacle_clearance: f64,
    collisions: usize,
    final_contact: bool,
}

/// Tracks `reference` for its duration from an initial offset, the plant with `params`.
fn run(
    reference: &ReferenceTrajectory,
    offset: (f64, f64, f64),
    params: PlantParams,
    obstacles: &[ConvexPolygon],
    config: MpcConfig,
    mpc_sees_obstacles: bool,
) -> Run {
    let shape = ObjectShape::square(0.09).unwrap();
    let pusher = PusherGeometry::turtlebot3_burger();
    let model = *config.model();
    let r0 = reference.first().state;
    let start_state = Pose2::new(r0.x + offset.0, r0.y + offset.1, r0.theta + offset.2).unwrap();
    let robot = model.robot_pose(start_state);
    let object = object_pose_in_contact(robot, &shape, 2, &pusher).unwrap();
    let mut plant =
        QuasiStaticPlant::new(shape.clone(), pusher.clone(), params, robot, object).unwrap();
    for o in obstacles {
        let v: Vec<[f64; 2]> = o.vertices().iter().map(|p| [p.x, p.y]).collect();
        plant.add_obstacle(&v).unwrap();
    }
    let mut mpc = LtvMpc::new(config).unwrap();
    let mut out = Run {
        max_late_position_error: 0.0,
        max_late_heading_error: 0.0,
        commands: vec![],
        always_pushing: true,
        min_obstacle_clearance: f64::INFINITY,
        collisions: 0,
        final_contact: false,
    };
    let steps = reference.len() - 1;
    for k in 0..steps {
        let state = Pose2 {
            theta: plant.robot().theta,
            ..plant.object()
        };
        let seen = if mpc_sees_obstacles { obstacles } else { &[] };
        let sol = mpc.solve(state, reference, k, seen).unwrap();
        out.commands.push(sol.command);
        let step = plant.step(0.1, sol.command).unwrap();
        out.collisions +=
            step.robot_collision.is_some() as usize + step.object_collision.is_some() as usize;
        out.always_pushing &= plant.contact().pushing();
        let p = plant.object().position();
        for o in obstacles {
            out.min_obstacle_clearance = out.min_obstacle_clearance.min(o.distance(p));
        }
        let r = reference.samples()[k + 1].state;
        if k + 1 >= steps / 2 {
            out.max_late_position_error =
                out.max_late_position_error.max(plant.object().distance(r));
            out.max_late_heading_error = out
                .max_late_heading_error
                .max(normalize_angle(plant.robot().theta - r.theta).abs());
        }
    }
    out.final_contact = proper_contact(
        plant.robot(),
        plant.object(),
        &shape,
        2,
        &pusher,
        ContactTolerance::default(),
    )
    .unwrap()
    .is_proper();
    out
}

/// [`run`] from 2 cm / 2 cm / 0.05 rad off `reference`, the default plant, no obstacles.
fn run_on_arc(reference: &ReferenceTrajectory, config: MpcConfig) -> Run {
    run(
        reference,
        (0.02, 0.02, 0.05),
        PlantParams::default(),
        &[],
        config,
        true,
    )
}

/// The tracking goal of the issue: within 5 mm and 0.02 rad over the second half.
fn assert_converged(r: &Run) {
    assert!(
        r.max_late_position_error < 0.005,
        "position error {}",
        r.max_late_position_error
    );
    assert!(
        r.max_late_heading_error < 0.02,
        "heading error {}",
        r.max_late_heading_error
    );
}

fn arc_reference(radius: f64, seconds: f64) -> ReferenceTrajectory {
    let model = StickingModel::centred(0.08).unwrap();
    let n = (seconds / 0.1).round() as usize;
    ReferenceTrajectory::from_commands(
        Pose2::default(),
        &vec![Unicycle::new(0.05, 0.05 / radius); n],
        0.1,
        &model,
        2,
    )
    .unwrap()
}

#[test]
fn converges_onto_a_curved_reference_within_the_cone() {
    let config = MpcConfig::builder().build().unwrap();
    let cone = *config.cone().unwrap();
    let reference = arc_reference(1.0, 20.0);
    let r = run_on_arc(&reference, config);
    assert_converged(&r);
    for u in &r.commands {
        assert!(u.v >= 0.0 && u.v <= 0.22 && u.omega.abs() <= 2.84, "{u:?}");
        assert!(cone.contains(*u), "{u:?} outside the motion cone");
    }
    assert!(r.always_pushing && r.final_contact);
}

#[test]
fn converges_with_plant_friction_30_percent_lower() {
    let config = MpcConfig::builder().build().unwrap();
    let reference = arc_reference(1.0, 20.0);
    let low = PlantParams {
        mu_contact: 0.14,
        ..PlantParams::default()
    };
    let r = run(&reference, (0.02, 0.02, 0.05), low, &[], config, true);
    assert_converged(&r);
    assert!(r.always_pushing && r.final_contact, "contact lost");
}

#[test]
fn keeps_footprints_clear_of_an_obstacle_the_reference_grazes() {
    // A straight reference along y = 0; the obstacle's edge at y = 0.065 leaves the box's
    // side 2 cm but its circumcircle (0.064 m) plus the 1 cm margin would need 0.074.
    let obstacle = ConvexPolygon::rectangle(0.25, 0.065, 0.45, 0.3).unwrap();
    let reference = arc_reference(f64::INFINITY, 12.0);
    let required = 0.09 / 2f64.sqrt() + 0.01;
    let config = || MpcConfig::builder().horizon(50).build().unwrap();
    let obstacles = std::slice::from_ref(&obstacle);
    let with = run(
        &reference,
        (0.0, 0.0, 0.0),
        PlantParams::default(),
        obstacles,
        config(),
        true,
    );
    assert_eq!(with.collisions, 0);
    assert!(
        with.min_obstacle_clearance > required - 0.003,
        "clearance {}",
        with.min_obstacle_clearance
    );
    // Not told of the obstacle, the MPC keeps the box on the reference, 6.5 cm from the
    // obstacle (clear in the plant, inside the circle model): the constraint did the work.
    let blind = run(
        &reference,
        (0.0, 0.0, 0.0),
        PlantParams::default(),
        obstacles,
        config(),
        false,
    );
    assert!(
        blind.min_obstacle_clearance < required - 0.005,
        "blind clearance {}",
        blind.min_obstacle_clearance
    );
}

#[test]
fn horizons_of_table_one_and_prediction_convergence() {
    let reference = arc_reference(1.0, 20.0);
    for n in [25, 50, 75] {
        let mut mpc = LtvMpc::new(MpcConfig::builder().horizon(n).build().unwrap()).unwrap();
        let off = Pose2::new(0.0, 0.02, 0.0).unwrap();
        let sol = mpc.solve(off, &reference, 0, &[]).unwrap();
        assert_eq!(sol.prediction.len(), n + 1);
        assert_eq!(sol.robot_prediction.len(), n + 1);
        assert!(
            prediction_converges(
                &sol.prediction,
                &sol.reference,
                ConvergenceMetric::default()
            ),
            "N = {n}"
        );
    }
}

#[test]
fn a_control_horizon_holds_the_inputs_after_it_and_still_converges() {
    let reference = arc_reference(1.0, 20.0);
    for (n, nc) in [(25, 5), (50, 10), (75, 10), (25, 1)] {
        let config = MpcConfig::builder()
            .horizon(n)
            .control_horizon(nc)
            .build()
            .unwrap();
        let mut mpc = LtvMpc::new(config).unwrap();
        let off = Pose2::new(0.0, 0.02, 0.05).unwrap();
        let sol = mpc.solve(off, &reference, 0, &[]).unwrap();
        let held = sol.inputs[nc - 1];
        for (k, u) in sol.inputs.iter().enumerate().skip(nc) {
            assert!(
                (u.v - held.v).abs() < 1e-9 && (u.omega - held.omega).abs() < 1e-9,
                "N = {n}, Nc = {nc}: input {k} {u:?} is not the held {held:?}"
            );
        }
        // With every input free the later ones differ (the reference turns, the offset
        // decays): blocking is what makes them equal.
        let mut free = LtvMpc::new(MpcConfig::builder().horizon(n).build().unwrap()).unwrap();
        let sol = free.solve(off, &reference, 0, &[]).unwrap();
        assert!(sol.inputs[nc..]
            .iter()
            .any(|u| (u.omega - sol.inputs[nc - 1].omega).abs() > 1e-4));
    }
    // In closed loop, Nc = 5 of N = 25 tracks as well as all 25 free.
    let config = MpcConfig::builder()
        .horizon(25)
        .control_horizon(5)
        .build()
        .unwrap();
    let r = run_on_arc(&reference, config);
    assert_converged(&r);
}

#[test]
fn bad_input_and_solver_failure_are_typed_errors() {
    let reference = arc_reference(1.0, 5.0);
    let mut mpc = LtvMpc::new(MpcConfig::builder().build().unwrap()).unwrap();
    let nan = Pose2 {
        x: f64::NAN,
        y: 0.0,
        theta: 0.0,
    };
    assert!(matches!(
        mpc.solve(nan, &reference, 0, &[]),
        Err(Error::Mechanics(_))
    ));
    assert!(mpc
        .solve_at_time(Pose2::default(), &reference, f64::NAN, &[])
        .is_err());
    // A window past the end is padded with the final pose: the MPC brings the object there.
    let end = mpc
        .solve(reference.last().state, &reference, 10_000, &[])
        .unwrap();
    assert!(end.command.v.abs() < 1e-3);
    let mut starved = LtvMpc::new(
        MpcConfig::builder()
            .max_iterations(1)
            .max_consecutive_misses(0)
            .build()
            .unwrap(),
    )
    .unwrap();
    match starved.solve(Pose2::new(0.0, 0.05, 0.3).unwrap(), &reference, 0, &[]) {
        Err(Error::Solver { status, .. }) => assert!(status.contains("Max"), "{status}"),
        other => panic!("expected a solver error, got {other:?}"),
    }
    assert!(MpcConfig::builder().sample_time(0.0).build().is_err());
    assert!(MpcConfig::builder()
        .input_bounds(-1.0, 1.0)
        .build()
        .is_err());
    assert!(MpcConfig::builder().rate_bounds(0.0, 1.0).build().is_err());
    assert!(mpc.set_weights([1.0; 3], [0.0, 1.0], [1.0; 3]).is_err());
}

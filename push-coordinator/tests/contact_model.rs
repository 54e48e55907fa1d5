//! One contact model, one standoff, one radius: every consumer (planner, Alg. 1, MPC, the
//! tree's moves) sees the same, for an off-centre contact and for a wide-bumper base.

mod common;

use push_coordinator::*;
use push_planner::{Error as PlanError, NoPlan};
use std::time::Duration;

fn build(shape: ObjectShape, pusher: PusherGeometry, robot: Pose2, object: Pose2) -> Coordinator {
    let world = SimWorld::new(SimConfig {
        shape: shape.clone(),
        pusher,
        robot,
        object,
        ..common::arena()
    })
    .unwrap();
    let h = world.handles();
    Coordinator::new(
        PushingTask {
            shape,
            target: Target::Position(Vector2::new(1.9, 1.0)),
        },
        CoordinatorConfig {
            planning: PlanningMode::Deterministic,
            ..CoordinatorConfig::default()
        },
        h.robot,
        h.localization,
        h.obstacles,
    )
    .unwrap()
}

/// Every consumer's view of each contact (each side, centred and off centre) equals the
/// planner's one contact model.
fn assert_one_model(c: &Coordinator) {
    let radius = c.planner().radius();
    let modes = c.planner().contact_modes();
    assert_eq!(
        (c.checkers().len(), c.controllers().len()),
        (modes.len(), modes.len())
    );
    let pushable = c.contacts().iter().flatten().count();
    assert!(pushable > 0);
    for (s, contact) in c.contacts().iter().enumerate() {
        assert_eq!(c.planner().contacts()[s].as_ref(), contact.as_ref());
        // Each pushable side is a mode, centred.
        assert_eq!(
            c.planner().contact_mode(s, 0.0).map(|m| &modes[m]),
            contact.as_ref()
        );
    }
    for (m, contact) in modes.iter().enumerate() {
        assert_eq!(
            c.planner().contact_mode(contact.side(), contact.lateral()),
            Some(m)
        );
        let checker = &c.checkers()[m];
        assert_eq!(checker.radius(), radius);
        assert!(radius >= contact.min_radius());
        let mpc = c.controllers()[m].config();
        assert_eq!(mpc.model(), contact.model());
        assert_eq!(mpc.cone(), Some(contact.cone()));
        // The MPC keeps the object's circle where the contact model puts the object.
        assert_eq!(mpc.circles()[0].y, contact.model().offset().y);
    }
    // Off-centre placements besides the centred ones (the default `lateral_contact`).
    assert!(modes.len() > pushable);
}

#[test]
fn an_off_centre_contact_is_the_same_model_everywhere() {
    // A trapezoid whose sides' midpoints are off the centroid's normals.
    let shape =
        ObjectShape::from_vertices(&[[0.0, 0.0], [0.1, 0.0], [0.1, 0.06], [0.0, 0.02]]).unwrap();
    let c = build(
        shape,
        PusherGeometry::turtlebot3_burger(),
        Pose2::new(-0.5, -0.7, 0.0).unwrap(),
        Pose2::new(-0.35, -0.5, 0.0).unwrap(),
    );
    assert!(c
        .contacts()
        .iter()
        .flatten()
        .any(|k| k.model().offset().y.abs() > 1e-3));
    assert_one_model(&c);
}

#[test]
fn the_default_radius_is_the_authors_for_their_box_and_robot() {
    let c = build(
        ObjectShape::square(0.09).unwrap(),
        PusherGeometry::turtlebot3_burger(),
        Pose2::new(-0.5, -0.7, 0.0).unwrap(),
        Pose2::new(-0.35, -0.5, 0.0).unwrap(),
    );
    assert!((c.planner().radius() - 0.47).abs() < 1e-9);
    assert_one_model(&c);
}

#[test]
fn a_30_cm_bumper_gets_its_own_radius_and_a_plan_or_an_error_naming_it() {
    let (back, front, half) = (-0.2, 0.15, 0.15);
    let wide = PusherGeometry::new(
        front,
        2.0 * half,
        &[[back, -half], [front, -half], [front, half], [back, half]],
        VelocityLimits::TURTLEBOT3_BURGER,
    )
    .unwrap();
    let mut c = build(
        ObjectShape::square(0.09).unwrap(),
        wide,
        Pose2::new(-0.3, -0.5, 0.0).unwrap(),
        Pose2::new(0.0, -0.5, 0.0).unwrap(),
    );
    assert_one_model(&c);
    let min_radius = c.contacts()[2].as_ref().unwrap().min_radius();
    // b = 0.15 + 0.045 m, μ_c = 0.2: R_min = b / μ_c ≈ 0.98 m, far above the authors' 0.47.
    assert!((min_radius - 0.975).abs() < 1e-9, "{min_radius}");
    assert!((c.planner().radius() - 1.175 * min_radius).abs() < 1e-9);
    match c.planner().plan(
        Pose2::new(0.0, -0.5, 0.0).unwrap(),
        Target::Position(Vector2::new(1.9, 1.0)),
    ) {
        Ok(plan) => assert!(!plan.actions.is_empty()),
        Err(PlanError::NoPlan(NoPlan::NoSideSequence {
            radius, min_radius, ..
        })) => {
            assert_eq!(radius, c.planner().radius());
            assert!((min_radius - 0.975).abs() < 1e-9, "{min_radius}");
        }
        Err(e) => panic!("unexpected error: {e}"),
    }
    // It still steps.
    c.step(Duration::ZERO).unwrap();
}

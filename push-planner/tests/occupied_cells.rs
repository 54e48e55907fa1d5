//! The authors' collision rule for Alg. 1 (`CollisionRule::OccupiedCells`): a point kept
//! from occupied cell centres, and its margin, which gives the verdict at every distance.

use proptest::prelude::*;
use push_mechanics::*;
use push_planner::*;

fn contact() -> SideContact {
    SideContact::new(
        &ObjectShape::square(0.09).unwrap(),
        2,
        &PusherGeometry::turtlebot3_burger(),
        0.2,
    )
    .unwrap()
}

/// A push along the arena corridor's centre line, from its mouth out of the far end.
fn corridor_reference() -> ReferenceTrajectory {
    let start = Pose2::new(-0.3, 0.5, 0.0).unwrap();
    ReferenceTrajectory::from_commands(
        start,
        &[Unicycle::new(0.05, 0.0); 400],
        0.1,
        contact().model(),
        2,
    )
    .unwrap()
}

fn checker(rule: CollisionRule) -> FeasibilityChecker {
    let config = FeasibilityConfig {
        rule,
        ..FeasibilityConfig::default()
    };
    FeasibilityChecker::new(&contact(), 0.47, config).unwrap()
}

fn cells(distance: f64) -> CollisionRule {
    CollisionRule::OccupiedCells(OccupiedCellRule {
        distance,
        ..OccupiedCellRule::default()
    })
}

#[test]
fn the_authors_distance_closes_the_corridor_and_a_smaller_one_opens_it() {
    let world = CollisionWorld::authors_arena();
    let reference = corridor_reference();
    let object = Pose2::new(0.5, 0.51, 0.02).unwrap(); // in the corridor, a little off
                                                       // Our footprint rule: rejoinable.
    let ours = checker(CollisionRule::Footprint);
    assert!(ours
        .check(&reference, object, &world)
        .unwrap()
        .is_feasible());
    // 0.4 m: the centre line is 0.275 m from the walls' cells, so nothing is free.
    let authors = checker(cells(0.4))
        .check(&reference, object, &world)
        .unwrap();
    assert_eq!(
        authors,
        Feasibility::Infeasible {
            reason: Infeasibility::StartInCollision,
            examined: 0
        }
    );
    // 0.2 m: free.
    assert!(checker(cells(0.2))
        .check(&reference, object, &world)
        .unwrap()
        .is_feasible());
}

#[test]
fn the_rule_judges_the_object_centre_not_the_footprint() {
    // The box pushed away from the left wall with the robot's back 2 cm from it: the
    // footprint keeps 2 cm, the box's centre 0.23 m from the wall's cells.
    let world = CollisionWorld::authors_arena();
    let start = Pose2::new(-0.75 + 0.05 + 0.185 + 0.02, -0.4, 0.0).unwrap();
    let reference = ReferenceTrajectory::from_commands(
        start,
        &[Unicycle::new(0.05, 0.0); 20],
        0.1,
        contact().model(),
        2,
    )
    .unwrap();
    let footprint_3cm = FeasibilityChecker::new(
        &contact(),
        0.47,
        FeasibilityConfig {
            clearance: 0.03,
            ..FeasibilityConfig::default()
        },
    )
    .unwrap();
    assert!(!footprint_3cm
        .check(&reference, start, &world)
        .unwrap()
        .is_feasible());
    assert!(checker(cells(0.2))
        .check(&reference, start, &world)
        .unwrap()
        .is_feasible());
    let margin = checker(CollisionRule::Footprint)
        .occupied_cell_margin(&reference, start, &world, OccupiedCellRule::default())
        .unwrap();
    // The start's own distance bounds the margin: 0.23 m across and 2.5 cm along to the
    // nearest wall cell's centre (y = −0.4 lies on a cell boundary).
    assert!((margin - 0.23f64.hypot(0.025)).abs() < 1e-9, "{margin}");
}

#[test]
fn bad_rules_and_huge_grids_are_typed_errors() {
    for (resolution, distance) in [
        (f64::NAN, 0.4),
        (0.0, 0.4),
        (0.05, -1.0),
        (0.05, f64::INFINITY),
    ] {
        let config = FeasibilityConfig {
            rule: CollisionRule::OccupiedCells(OccupiedCellRule {
                resolution,
                distance,
            }),
            ..FeasibilityConfig::default()
        };
        assert!(FeasibilityChecker::new(&contact(), 0.47, config).is_err());
    }
    // A 10 km map at 1 mm would be 1e14 cells: refused, not allocated.
    let world = CollisionWorld::new(0.0, 0.0, 10_000.0, 10_000.0).unwrap();
    let start = Pose2::new(5.0, 5.0, 0.0).unwrap();
    let reference = ReferenceTrajectory::from_commands(
        start,
        &[Unicycle::new(0.05, 0.0); 10],
        0.1,
        contact().model(),
        2,
    )
    .unwrap();
    let fine = CollisionRule::OccupiedCells(OccupiedCellRule {
        resolution: 0.001,
        distance: 0.4,
    });
    assert!(matches!(
        checker(fine).check(&reference, start, &world),
        Err(push_planner::Error::TooLarge { .. })
    ));
    // Serde: the rule is tagged, unknown fields refused.
    let rule: CollisionRule =
        serde_json::from_str(r#"{"kind": "occupied_cells", "distance": 0.3}"#).unwrap();
    assert_eq!(rule, cells(0.3));
    assert!(
        serde_json::from_str::<CollisionRule>(r#"{"kind": "occupied_cells", "distnce": 0.3}"#)
            .is_err()
    );
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    /// Feasible at distance d ⇔ the margin reaches d, wherever the object is put near the
    /// corridor's push and whatever d: one margin is the verdict at every distance.
    #[test]
    fn the_margin_is_the_verdict_at_every_distance(
        x in -0.4f64..1.6,
        y in 0.3f64..0.7,
        theta in -0.6f64..0.6,
        d in 0.0f64..0.4,
    ) {
        let world = CollisionWorld::authors_arena();
        let reference = corridor_reference();
        let object = Pose2::new(x, y, theta).unwrap();
        let margin = checker(CollisionRule::Footprint)
            .occupied_cell_margin(&reference, object, &world, OccupiedCellRule::default())
            .unwrap();
        prop_assert!((0.0..=0.4).contains(&margin));
        let feasible = checker(cells(d)).check(&reference, object, &world).unwrap().is_feasible();
        prop_assert_eq!(feasible, margin >= d, "margin {} at d {}", margin, d);
    }
}

//! A failed plan names the layer that failed and what it ran into: the start or target
//! with the obstacle it hits, RRT*'s budget with how close it came, A*'s last reachable
//! waypoint, the radius with R_min; map errors name the file, the line and the field.

use push_mechanics::{Pose2, Vector2};
use push_planner::*;

mod common;
use common::{planner, TARGET};

#[test]
fn a_start_in_a_block_names_the_block() {
    // Obstacle 4 is the lower block [0.25, -0.95, 1.25, 0.25].
    let err = planner(PlannerConfig::default())
        .plan(Pose2::new(0.27, -0.2, 0.0).unwrap(), TARGET)
        .unwrap_err();
    assert_eq!(
        err,
        Error::StartInvalid(Placement::InCollision {
            position: [0.27, -0.2],
            blocker: Blocker::Obstacle { index: 4 },
        })
    );
    assert_eq!(
        err.to_string(),
        "start (0.270, -0.200) collides with obstacle 4"
    );
}

#[test]
fn a_target_in_the_upper_block_or_off_the_map_says_which() {
    let p = planner(PlannerConfig::default());
    let inside = Target::Position(Vector2::new(0.8, 1.0));
    assert!(matches!(
        p.check_target(inside),
        Err(Error::TargetInvalid(Placement::InCollision {
            blocker: Blocker::Obstacle { index: 5 },
            ..
        }))
    ));
    assert!(matches!(
        p.check_target(Target::Position(Vector2::new(3.0, 0.0))),
        Err(Error::TargetInvalid(Placement::OutsideMap {
            bounds: [-0.75, -1.0, 2.25, 1.5],
            ..
        }))
    ));
}

#[test]
fn with_the_papers_rule_a_target_hugging_a_wall_reports_its_clearance() {
    // By default such a target is planned to (tests/maps.rs).
    let err = planner(PlannerConfig {
        tight_end_ramp: None,
        ..PlannerConfig::default()
    })
    .plan(
        Pose2::new(-0.35, -0.5, 0.0).unwrap(),
        Target::Position(Vector2::new(2.1, 1.0)),
    )
    .unwrap_err();
    match err {
        Error::TargetInvalid(Placement::TooLittleClearance {
            clearance,
            required,
            ..
        }) => {
            assert!((clearance - 0.1).abs() < 1e-9, "{clearance}"); // 0.1 m from the right wall
            assert_eq!(required, PlannerConfig::default().clearance);
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn with_the_papers_planner_a_start_too_close_to_a_wall_grows_no_tree() {
    // 6 cm from the lower wall (clearance 0.12 m from the start on): no edge can leave it.
    // (By default the clearance ramps up from the start's: tests/recovery.rs.)
    let err = planner(PlannerConfig {
        tight_end_ramp: None,
        guide: PathGuide::RrtStar,
        ..PlannerConfig::default()
    })
    .plan(Pose2::new(-0.2, -0.89, 0.0).unwrap(), TARGET)
    .unwrap_err();
    match err {
        Error::NoPlan(NoPlan::PathBudget {
            iterations,
            nodes,
            best_distance,
        }) => {
            assert_eq!(iterations, PlannerConfig::default().iterations);
            assert_eq!(nodes, 1, "only the start");
            let d: f64 = (Vector2::new(-0.2, -0.89) - Vector2::new(1.9, 1.0)).norm();
            assert!((best_distance - d).abs() < 1e-9);
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn with_the_papers_rule_the_clearance_grid_leaves_no_start_too_close_to_a_wall() {
    // The same start, the default guide: no cell around it is reached, and the error says
    // the grid's size and that the search got no nearer than the start.
    let err = planner(PlannerConfig {
        tight_end_ramp: None,
        ..PlannerConfig::default()
    })
    .plan(Pose2::new(-0.2, -0.89, 0.0).unwrap(), TARGET)
    .unwrap_err();
    match err {
        Error::NoPlan(NoPlan::NoGuidePath {
            cells,
            resolution,
            best_distance,
        }) => {
            assert!(cells <= 250_000 && (resolution - FINEST_GUIDE_CELL).abs() < 0.01);
            let d: f64 = (Vector2::new(-0.2, -0.89) - Vector2::new(1.9, 1.0)).norm();
            assert!((best_distance - d).abs() < 1e-9, "{best_distance} vs {d}");
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn an_a_star_budget_reports_the_furthest_waypoint() {
    let Err(err) = planner(PlannerConfig {
        max_expansions: 8,
        ..PlannerConfig::default()
    })
    .plan(Pose2::new(-0.35, -0.5, 0.0).unwrap(), TARGET) else {
        panic!("planned within the budget")
    };
    match err {
        Error::NoPlan(NoPlan::SearchBudget {
            expansions,
            reached_waypoint,
            waypoints,
            reached,
        }) => {
            assert_eq!(expansions, 8);
            assert!(reached_waypoint > 0 && reached_waypoint < waypoints - 1);
            assert!(
                reached[0] > -0.35,
                "{reached:?}: progress along the corridor"
            );
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn errors_serialise_with_their_layer_and_detail() {
    let err = Error::NoPlan(NoPlan::PathBudget {
        iterations: 1500,
        nodes: 1,
        best_distance: 2.5,
    });
    let json = serde_json::to_value(&err).unwrap();
    assert_eq!(json["kind"], "no_plan");
    assert_eq!(json["detail"]["layer"], "path_budget");
    assert_eq!(json["detail"]["nodes"], 1);
    assert!(json["message"]
        .as_str()
        .unwrap()
        .starts_with("no plan: RRT*"));
    let err = Error::StartInvalid(Placement::InCollision {
        position: [0.0, 0.0],
        blocker: Blocker::Obstacle { index: 3 },
    });
    let json = serde_json::to_value(&err).unwrap();
    assert_eq!(json["detail"]["problem"], "in_collision");
    assert_eq!(json["detail"]["blocker"]["index"], 3);
}

#[test]
fn map_errors_name_the_file_line_and_field() {
    let yaml = "image: depot.pgm\nresolution: 0.05\norigin: [1.0, 2.0, 0.5]\n";
    let err = RosMapMeta::parse(yaml, std::path::Path::new("maps/depot.yaml")).unwrap_err();
    match &err {
        Error::Map(MapError::Metadata { path, line, reason }) => {
            assert_eq!(path, "maps/depot.yaml");
            assert_eq!(*line, Some(3));
            assert!(reason.contains("rotated"), "{reason}");
        }
        other => panic!("{other:?}"),
    }
    assert!(err
        .to_string()
        .starts_with("map: maps/depot.yaml line 3: field `origin`"));
    let err = OccupancyGrid::from_ros_yaml("/nonexistent/map.yaml", MapOptions::default());
    assert!(
        matches!(err, Err(Error::Map(MapError::Io { path, .. })) if path == "/nonexistent/map.yaml")
    );
}

#[test]
fn a_robot_pose_that_is_not_a_pose_is_refused_by_every_robot_aware_query() {
    let p = planner(PlannerConfig::default());
    let object = Pose2::new(-0.35, -0.5, 0.0).unwrap();
    for robot in [
        Pose2 {
            x: f64::NAN,
            y: 0.0,
            theta: 0.0,
        },
        Pose2 {
            x: 0.0,
            y: f64::INFINITY,
            theta: 0.0,
        },
    ] {
        assert!(matches!(
            p.plan_for_robot(object, TARGET, robot),
            Err(Error::Mechanics(_))
        ));
        assert!(matches!(
            p.escape_push_for_robot(object, TARGET, robot),
            Err(Error::Mechanics(_))
        ));
    }
}

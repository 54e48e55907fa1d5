//! Scenario files written by hand, in YAML or JSON: the robot, the box and the target
//! named field by field, durations in seconds or with a unit; settings the scenario sets
//! itself, impossible maps and special files refused with a typed error.

use push_coordinator::*;
use std::time::Duration;

/// The corridor task, every part named by hand: the TurtleBot3 Burger's bumper and
/// footprint, the 9 cm box, the target, two durations.
const HAND_WRITTEN_YAML: &str = "
# The robot in its own frame (axle centre, x forward), SI units.
pusher:
  bumper_x: 0.035
  bumper_width: 0.178
  footprint: [[-0.105, -0.089], [0.035, -0.089], [0.035, 0.089], [-0.105, 0.089]]
  limits: {v_max: 0.22, omega_max: 2.84, accel_max: 1.0, alpha_max: 5.0}
shape:
  square: 0.09
object: {x: -0.35, y: -0.5, theta: 0.0}
robot: {x: -0.5, y: -0.7, theta: 0.0}
target: {x: 1.9, y: 1.0}
coordinator:
  tick_period: 200 ms
  move_timeout: 30
time_limit: 200
";

const HAND_WRITTEN_JSON: &str = r#"{
  "pusher": {"bumper_x": 0.035, "bumper_width": 0.178,
             "footprint": [[-0.105, -0.089], [0.035, -0.089], [0.035, 0.089], [-0.105, 0.089]],
             "limits": {"v_max": 0.22, "omega_max": 2.84, "accel_max": 1.0, "alpha_max": 5.0}},
  "shape": {"square": 0.09},
  "object": {"x": -0.35, "y": -0.5, "theta": 0.0},
  "robot": {"x": -0.5, "y": -0.7, "theta": 0.0},
  "target": {"x": 1.9, "y": 1.0},
  "coordinator": {"tick_period": 0.2, "move_timeout": "30 s"},
  "time_limit": 200
}"#;

fn log_bytes(s: &Scenario) -> (bool, Vec<u8>) {
    let e = s.run(|_, _, _| {}).unwrap();
    let mut bytes = Vec::new();
    e.log.write_jsonl(&mut bytes).unwrap();
    (e.success, bytes)
}

#[test]
fn a_hand_written_yaml_scenario_runs_as_its_json_twin_and_the_built_in_task() {
    let yaml = Scenario::from_yaml(HAND_WRITTEN_YAML).unwrap();
    let json = Scenario::from_json(HAND_WRITTEN_JSON).unwrap();
    assert_eq!(yaml.pusher_geometry(), PusherGeometry::turtlebot3_burger());
    assert_eq!(yaml.coordinator.tick_period, Duration::from_millis(200));
    assert_eq!(json.coordinator.move_timeout, Duration::from_secs(30));
    let (ok, from_yaml) = log_bytes(&yaml);
    assert!(ok, "the hand-written task succeeds");
    assert!(from_yaml == log_bytes(&json).1, "YAML and JSON runs differ");
    let built_in = Scenario {
        time_limit: 200.0,
        ..Scenario::default()
    };
    assert!(
        from_yaml == log_bytes(&built_in).1,
        "differs from the built-in task"
    );
}

#[test]
fn a_scenario_file_is_read_by_its_extension_and_special_files_are_refused() {
    let dir = std::env::temp_dir().join(format!("push-scenario-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("task.yaml"), HAND_WRITTEN_YAML).unwrap();
    std::fs::write(dir.join("task.json"), HAND_WRITTEN_JSON).unwrap();
    for f in ["task.yaml", "task.json"] {
        let s = Scenario::from_file(dir.join(f)).unwrap();
        assert_eq!(s.base_dir.as_deref(), Some(dir.as_path()));
    }
    // YAML given a .json name is refused, not guessed at.
    std::fs::write(dir.join("yaml.json"), HAND_WRITTEN_YAML).unwrap();
    assert!(Scenario::from_file(dir.join("yaml.json")).is_err());
    #[cfg(unix)]
    for special in ["/dev/zero", "/dev/urandom", "/dev/null"] {
        match Scenario::from_file(special) {
            Err(Error::Mechanics(push_mechanics::Error::File {
                problem: FileProblem::NotRegular(_),
                ..
            })) => {}
            other => panic!("{special}: {other:?}"),
        }
    }
    std::fs::write(
        dir.join("huge.json"),
        vec![b' '; MAX_SETTINGS_BYTES as usize + 1],
    )
    .unwrap();
    assert!(matches!(
        Scenario::from_file(dir.join("huge.json")),
        Err(Error::Mechanics(push_mechanics::Error::File {
            problem: FileProblem::TooLarge { .. },
            ..
        }))
    ));
    std::fs::remove_dir_all(&dir).unwrap();
}

/// Regression: `coordinator.mu_contact` was accepted and silently overwritten by
/// `model_mu_contact`; every setting the scenario sets itself is now refused there.
#[test]
fn settings_the_scenario_sets_itself_are_refused_in_its_coordinator_section() {
    for bad in [
        r#"{"coordinator": {"mu_contact": 0.5}}"#,
        r#"{"coordinator": {"feasibility": "both"}}"#,
        r#"{"coordinator": {"planning": "background"}}"#,
        r#"{"coordinator": {"planner": {"seed": 7}}}"#,
    ] {
        let e = Scenario::from_json(bad).unwrap_err().to_string();
        assert!(e.contains("is set by the scenario"), "{bad}: {e}");
    }
    assert!(Scenario::from_yaml("coordinator:\n  planner:\n    seed: 7\n").is_err());
    // Settings that would be read by nothing are refused too: RRT*'s with the grid guide,
    // bounds and obstacles beside a map or grid.
    for ignored in [
        r#"{"coordinator": {"planner": {"iterations": 4000}}}"#,
        r#"{"coordinator": {"planner": {"step": 0.4, "goal_bias": 0.1}}}"#,
        r#"{"grid": {"rows": ["..", ".."], "resolution": 1, "origin": [0, 0]}, "bounds": [0, 0, 2, 2]}"#,
        r#"{"map": "m.yaml", "obstacles": []}"#,
        r#"{"map": "m.yaml", "grid": {"rows": [".."], "resolution": 1, "origin": [0, 0]}}"#,
    ] {
        assert!(Scenario::from_json(ignored).is_err(), "{ignored}");
    }
    let rrt = Scenario::from_json(
        r#"{"coordinator": {"planner": {"guide": "rrt_star", "iterations": 4000}}}"#,
    )
    .unwrap();
    assert_eq!(rrt.coordinator_config().unwrap().planner.iterations, 4000);
    // What it does not set is taken.
    let s = Scenario::from_json(r#"{"coordinator": {"planner": {"clearance": 0.1}}}"#).unwrap();
    assert_eq!(s.coordinator_config().unwrap().planner.clearance, 0.1);
}

#[test]
fn impossible_worlds_and_objects_are_refused_when_read() {
    for bad in [
        // ±1e300: accepted, then five control steps took 23–38 s.
        r#"{"bounds": [-1e300, -1e300, 1e300, 1e300]}"#,
        r#"{"bounds": [0, 0, 20000, 1]}"#,
        r#"{"bounds": [1, 0, 0, 1]}"#,
        r#"{"object_side": 0.09, "shape": {"square": 0.1}}"#,
        r#"{"shape": {"square": -1}}"#,
        r#"{"object": {"x": 1e300, "y": 0, "theta": 0}}"#,
        r#"{"target": {"x": 1, "y": 2, "z": 3}}"#,
        r#"{"pusher": "roomba"}"#,
        r#"{"coordinator": {"tick_period": -0.2}}"#,
        r#"{"coordinator": {"tick_period": "1 fortnight"}}"#,
    ] {
        assert!(Scenario::from_json(bad).is_err(), "{bad}");
    }
    let long = format!("{{\"seed\": 1{}}}", " ".repeat(MAX_SETTINGS_BYTES as usize));
    assert!(Scenario::from_json(&long).is_err());
}

//! The bridge as a subprocess, with push-mechanics' plant on the other side; and its line
//! parser fuzzed.

use proptest::prelude::*;
use push_examples::{bridge::Bridge, Scenario};
use push_mechanics::{ObjectShape, PlantParams, Pose2, PusherGeometry, QuasiStaticPlant, Unicycle};
use push_planner::AUTHORS_ARENA_RECTANGLES;
use std::io::{BufRead, BufReader, Write};
use std::process::{Command, Stdio};

#[test]
fn a_host_simulator_pushes_the_box_through_the_bridge() {
    let mut child = Command::new(env!("CARGO_BIN_EXE_bridge"))
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .spawn()
        .expect("bridge starts");
    let mut to = child.stdin.take().unwrap();
    let mut from = BufReader::new(child.stdout.take().unwrap());
    let s = Scenario::default();
    let mut plant = QuasiStaticPlant::new(
        ObjectShape::square(0.09).unwrap(),
        PusherGeometry::turtlebot3_burger(),
        PlantParams {
            noise: s.noise,
            seed: 3,
            ..PlantParams::default()
        },
        s.robot,
        s.object,
    )
    .unwrap();
    for r in AUTHORS_ARENA_RECTANGLES {
        plant
            .add_obstacle(&[[r[0], r[1]], [r[2], r[1]], [r[2], r[3]], [r[0], r[3]]])
            .unwrap();
    }
    let mut status = String::new();
    let mut line = String::new();
    for step in 0..3000 {
        let t = step as f64 * 0.1;
        let (robot, object) = plant.measure();
        writeln!(
            to,
            "{}",
            serde_json::json!({"t": t, "robot": robot, "object": object})
        )
        .unwrap();
        line.clear();
        from.read_line(&mut line).unwrap();
        let answer: serde_json::Value = serde_json::from_str(&line).unwrap();
        assert!(answer.get("error").is_none(), "{answer}");
        status = answer["status"].as_str().unwrap().to_string();
        if status != "running" {
            break;
        }
        let u = Unicycle::new(
            answer["v"].as_f64().unwrap(),
            answer["omega"].as_f64().unwrap(),
        );
        plant.step(0.1, u).unwrap();
    }
    // Errors are answered, not fatal; end of input ends it cleanly.
    writeln!(to, "not json").unwrap();
    line.clear();
    from.read_line(&mut line).unwrap();
    assert!(line.contains("\"error\"") && line.contains("\"v\":0.0"));
    drop(to);
    assert!(child.wait().unwrap().success());
    assert_eq!(status, "success");
    let goal = Pose2::new(1.9, 1.0, 0.0).unwrap();
    assert!(plant.object().distance(goal) <= 0.1 + 0.01);
}

#[test]
fn bad_lines_get_an_error_and_a_stop() {
    let mut b = Bridge::new(&Scenario::default()).unwrap();
    let ok = b.handle_line(r#"{"t": 1.0, "robot": {"x": -0.5, "y": -0.7, "theta": 0.0}, "object": {"x": -0.35, "y": -0.5, "theta": 0.0}}"#);
    assert!(ok.contains("\"status\":\"running\""), "{ok}");
    let back = b.handle_line(r#"{"t": 0.5, "robot": {"x": -0.5, "y": -0.7, "theta": 0.0}, "object": {"x": -0.35, "y": -0.5, "theta": 0.0}}"#);
    assert!(back.contains("backwards"), "{back}");
    for bad in [
        "",
        "{",
        "[]",
        r#"{"t": "x"}"#,
        r#"{"t": 2.0, "robot": {"x": 1e999, "y": 0, "theta": 0}, "object": {"x": 0, "y": 0, "theta": 0}}"#,
        r#"{"t": -1, "robot": {"x": 0, "y": 0, "theta": 0}, "object": {"x": 0, "y": 0, "theta": 0}}"#,
    ] {
        let a = b.handle_line(bad);
        assert!(
            a.contains("\"error\"") && a.contains("\"omega\":0.0"),
            "{bad} -> {a}"
        );
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]
    #[test]
    fn nothing_a_host_sends_crashes_the_bridge(lines in prop::collection::vec(".{0,120}", 1..6), t in 0.0f64..100.0, x in any::<f64>()) {
        let mut b = Bridge::new(&Scenario::default()).unwrap();
        for l in &lines {
            let answer = b.handle_line(l);
            prop_assert!(serde_json::from_str::<serde_json::Value>(&answer).is_ok());
        }
        let line = format!(r#"{{"t": {t}, "robot": {{"x": {x}, "y": 0, "theta": 0}}, "object": {{"x": 0, "y": 0, "theta": 0}}}}"#);
        let answer = b.handle_line(&line);
        prop_assert!(serde_json::from_str::<serde_json::Value>(&answer).is_ok());
    }
}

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
        assert!(answer["error"].is_null(), "{answer}");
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
    assert!(line.contains("\"error\":\"") && line.contains("\"v\":0.0"));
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

#[test]
fn the_bridge_honours_the_scenarios_time_limit_with_a_verdict_in_its_reply() {
    // A host whose box never moves (the robot's commands go nowhere): at the scenario's
    // time limit the reply says failure, stops the robot and names the bound.
    let s = Scenario {
        time_limit: 5.0,
        ..Scenario::default()
    };
    let mut b = Bridge::new(&s).unwrap();
    let mut last = serde_json::Value::Null;
    let mut events = Vec::new();
    for step in 0..100 {
        let t = step as f64 * 0.1;
        let line = format!(
            r#"{{"t": {t}, "robot": {{"x": -0.5, "y": -0.7, "theta": 0.0}}, "object": {{"x": -0.35, "y": -0.5, "theta": 0.0}}}}"#
        );
        last = serde_json::from_str(&b.handle_line(&line)).unwrap();
        events.extend(last["events"].as_array().unwrap().iter().cloned());
        if last["status"] != "running" {
            assert!((t - 5.0).abs() < 0.2 + 1e-9, "ended at {t}");
            break;
        }
    }
    assert_eq!(last["status"], "failure", "{last}");
    assert_eq!(last["stopped"], true);
    assert_eq!(
        (last["v"].as_f64(), last["omega"].as_f64()),
        (Some(0.0), Some(0.0))
    );
    let bound = events
        .iter()
        .find(|e| e["event"] == "bound_reached")
        .expect("a bound_reached event");
    assert_eq!(bound["cause"], "time_limit");
    assert_eq!(bound["limit"], 5.0);
    assert!(events
        .iter()
        .any(|e| e["event"] == "task_failed" && e["reason"] == "time limit of 5 s reached"));
}

/// The reply's keys, to compare shapes.
fn keys(reply: &str) -> Vec<String> {
    let v: serde_json::Value = serde_json::from_str(reply).unwrap();
    let mut k: Vec<String> = v.as_object().unwrap().keys().cloned().collect();
    k.sort();
    k
}

const GOOD: &str = r#"{"t": 1.0, "robot": {"x": -0.5, "y": -0.7, "theta": 0.0}, "object": {"x": -0.35, "y": -0.5, "theta": 0.0}}"#;

fn serve(input: &[u8]) -> Vec<serde_json::Value> {
    let mut b = Bridge::new(&Scenario::default()).unwrap();
    let mut out = Vec::new();
    b.serve(input, &mut out).unwrap();
    String::from_utf8(out)
        .unwrap()
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect()
}

#[test]
fn error_replies_have_the_shape_of_normal_ones() {
    let mut b = Bridge::new(&Scenario::default()).unwrap();
    let ok = b.handle_line(GOOD);
    let bad = b.handle_line(r#"{"t": 1.1, "robot": {"x": "a"}}"#);
    assert_eq!(keys(&ok), keys(&bad));
    let bad: serde_json::Value = serde_json::from_str(&bad).unwrap();
    assert_eq!(bad["t"], 1.1);
    assert_eq!(bad["stopped"], true);
    assert_eq!(bad["v"], 0.0);
}

#[test]
fn hostile_lines_are_answered_and_the_bridge_keeps_serving() {
    let mut input = Vec::new();
    input.extend_from_slice(b"\xff\xfe not utf-8\n");
    // 10 MB on one line: refused without being held whole.
    input.extend(std::iter::repeat_n(b'x', 10 << 20));
    input.push(b'\n');
    input.extend_from_slice(b"{\"t\": 1.0, \"robot\": null\0}\n");
    // 100k-deep nesting is over the cap; 60k-deep is under it and too deep for the parser.
    for depth in [100_000, 60_000] {
        input.extend(std::iter::repeat_n(b'[', depth));
        input.push(b'\n');
    }
    input.extend_from_slice(GOOD.as_bytes());
    input.push(b'\n');
    let replies = serve(&input);
    assert_eq!(replies.len(), 6, "{replies:?}");
    for (r, why) in replies[..5].iter().zip([
        "UTF-8",
        "longer than",
        "malformed",
        "longer than",
        "malformed",
    ]) {
        assert!(r["error"].as_str().unwrap().contains(why), "{r}");
        assert_eq!(r["v"], 0.0);
        assert_eq!(r["omega"], 0.0);
    }
    assert!(replies[5]["error"].is_null(), "{}", replies[5]);
    assert_eq!(replies[5]["status"], "running");
}

#[test]
fn regression_a_huge_t_is_refused_not_a_panic() {
    let mut b = Bridge::new(&Scenario::default()).unwrap();
    for t in ["1e308", "1.9e19", "-0.5"] {
        let line = GOOD.replace("\"t\": 1.0", &format!("\"t\": {t}"));
        let r: serde_json::Value = serde_json::from_str(&b.handle_line(&line)).unwrap();
        assert!(r["error"].as_str().unwrap().contains("below 1.8e19"), "{r}");
    }
    // An epoch time after a small one: answered at once, as a clock jump.
    b.handle_line(GOOD);
    let line = GOOD.replace("\"t\": 1.0", "\"t\": 1.7e9");
    let r = b.handle_line(&line);
    assert!(r.contains("clock_jumped"), "{r}");
}

#[test]
fn unknown_fields_are_refused_at_every_level() {
    let mut b = Bridge::new(&Scenario::default()).unwrap();
    for line in [
        GOOD.replace("\"t\": 1.0", "\"t\": 1.0, \"tt\": 2"),
        GOOD.replace("\"theta\": 0.0}", "\"theta\": 0.0, \"stmp\": 1.0}"),
    ] {
        let r: serde_json::Value = serde_json::from_str(&b.handle_line(&line)).unwrap();
        assert!(
            r["error"].as_str().unwrap().contains("unknown field"),
            "{r}"
        );
    }
}

#[test]
fn stamps_and_null_poses_drive_stale_pose_detection() {
    let mut b = Bridge::new(&Scenario::default()).unwrap();
    let at = |t: f64, robot: &str| {
        format!(
            r#"{{"t": {t}, "robot": {robot}, "object": {{"x": -0.35, "y": -0.5, "theta": 0.0}}}}"#
        )
    };
    let fresh = r#"{"x": -0.5, "y": -0.7, "theta": 0.0}"#;
    let r: serde_json::Value = serde_json::from_str(&b.handle_line(&at(1.0, fresh))).unwrap();
    assert_eq!(r["stopped"], false, "{r}");
    // No measurement for a while: the last one ages and goes stale after 0.5 s.
    let mut stopped_at = None;
    for k in 1..10 {
        let t = 1.0 + 0.1 * k as f64;
        let r: serde_json::Value = serde_json::from_str(&b.handle_line(&at(t, "null"))).unwrap();
        if r["stopped"] == true && stopped_at.is_none() {
            stopped_at = Some(k);
            assert!(r.to_string().contains("pose_stale"), "{r}");
        }
    }
    assert_eq!(stopped_at, Some(6));
    // An old stamp on a new line is just as stale.
    let old = r#"{"x": -0.5, "y": -0.7, "theta": 0.0, "stamp": 0.2}"#;
    let r: serde_json::Value = serde_json::from_str(&b.handle_line(&at(2.1, old))).unwrap();
    assert_eq!(r["stopped"], true);
    let r: serde_json::Value = serde_json::from_str(&b.handle_line(&at(2.2, fresh))).unwrap();
    assert_eq!(r["stopped"], false, "{r}");
}

fn any_number() -> impl Strategy<Value = f64> {
    prop_oneof![
        any::<f64>(),
        -1e3f64..1e3,
        Just(0.0),
        Just(-0.0),
        Just(f64::MAX)
    ]
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(300))]

    /// Every number over the whole f64 range, `t` included: a reply of the one shape.
    #[test]
    fn any_numbers_get_a_reply_of_the_one_shape(
        t in any_number(), numbers in prop::collection::vec(any_number(), 7),
    ) {
        let mut b = Bridge::new(&Scenario::default()).unwrap();
        let reference = keys(&b.handle_line(GOOD));
        // serde_json writes non-finite numbers as null: the line is then malformed.
        let n = |v: f64| serde_json::to_string(&v).unwrap();
        let line = format!(
            r#"{{"t": {}, "robot": {{"x": {}, "y": {}, "theta": {}, "stamp": {}}}, "object": {{"x": {}, "y": {}, "theta": {}}}}}"#,
            n(t), n(numbers[0]), n(numbers[1]), n(numbers[2]), n(numbers[3]), n(numbers[4]), n(numbers[5]), n(numbers[6]),
        );
        let reply = b.handle_line(&line);
        prop_assert_eq!(keys(&reply), reference);
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]
    #[test]
    fn nothing_a_host_sends_crashes_the_bridge(lines in prop::collection::vec(".{0,120}", 1..6), t in any::<f64>(), x in any::<f64>()) {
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

#[test]
fn the_bridge_command_line_has_help_and_refuses_unknown_flags() {
    let run = |args: &[&str]| {
        Command::new(env!("CARGO_BIN_EXE_bridge"))
            .args(args)
            .stdin(Stdio::null())
            .output()
            .unwrap()
    };
    let help = run(&["--help"]);
    assert!(help.status.success());
    let text = String::from_utf8_lossy(&help.stdout);
    assert!(
        text.contains("--scenario <FILE>") && text.contains("--seed <N>"),
        "{text}"
    );
    let bad = run(&["--senario", "x.json"]);
    assert_eq!(bad.status.code(), Some(2));
    assert!(
        String::from_utf8_lossy(&bad.stderr).contains("--scenario"),
        "a suggestion"
    );
    let missing = run(&["--scenario", "/nonexistent.json"]);
    assert_eq!(missing.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&missing.stderr).contains("/nonexistent.json"));
}

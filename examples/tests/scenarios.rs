//! Whole scenarios: the corridor task over seeds with noise and wrong friction, the
//! adversary experiment's event order, and the scenario files.

use push_coordinator::CoordinatorEvent;
use push_examples::Scenario;
use push_mechanics::SplitMix64;

#[test]
fn corridor_succeeds_for_95_percent_of_50_seeds_with_noise_and_friction_error() {
    let mut successes = 0;
    let mut failures = Vec::new();
    for seed in 0..50u64 {
        let mut rng = SplitMix64::new(1000 + seed);
        // Plant friction within ±30 % of the model's; σ 2 mm / 0.02 rad motion capture.
        let plant_mu_contact = 0.2 * (0.7 + 0.6 * rng.uniform());
        let plant_mu_ground = 0.35 * (0.7 + 0.6 * rng.uniform());
        let s = Scenario {
            seed,
            plant_mu_contact,
            plant_mu_ground,
            ..Scenario::default()
        };
        let e = s.run(|_, _, _| {}).expect("episode runs");
        assert_eq!(
            e.collisions, 0,
            "seed {seed}: the plant refused {} obstacle moves",
            e.collisions
        );
        if e.success {
            // Success holds on the true pose, not just on a noisy measurement.
            let goal = s.target.position();
            let error = (e.final_object.position() - goal).norm();
            assert!(error <= 0.10, "seed {seed}: true error {error:.4} m");
            successes += 1;
        } else {
            failures.push((seed, e.reason));
        }
    }
    eprintln!("corridor: {successes} of 50 seeds succeeded; failures: {failures:?}");
    assert!(
        successes >= 48,
        "{successes} of 50 succeeded; failures: {failures:?}"
    );
}

/// Fig. 8 with `feasibility` driving the tree: contact lost after the first displacement
/// (move away, align, move in, push on), a replan after the second.
fn adversary(feasibility: &str) {
    let text = include_str!("../scenarios/adversary.json");
    let mut s = Scenario::from_json(text).unwrap();
    s.feasibility = feasibility.into();
    let e = s.run(|_, _, _| {}).unwrap();
    assert!(e.success, "{feasibility}: {}", e.reason);
    let events: Vec<(f64, &CoordinatorEvent)> = e.log.events();
    let contact_lost = events
        .iter()
        .position(|(_, e)| matches!(e, CoordinatorEvent::ContactLost))
        .expect("contact lost");
    let replan = events
        .iter()
        .position(|(_, e)| matches!(e, CoordinatorEvent::Replan { previous, .. } if *previous >= 1))
        .expect("replanned");
    assert!(contact_lost < replan);
    // The second displacement made the plan infeasible, and the condition says why (out of
    // contact the MPC conditions defer to Alg. 1).
    use push_coordinator::ReplanReason::{DubinsInfeasible, PredictionDiverges};
    let CoordinatorEvent::Replan { reason, .. } = events[replan].1 else {
        unreachable!()
    };
    match feasibility {
        "dubins" => assert_eq!(*reason, DubinsInfeasible),
        _ => assert!(
            matches!(reason, DubinsInfeasible | PredictionDiverges),
            "{reason:?}"
        ),
    }
    // It replanned soon after the second displacement, not after a move timeout.
    let second = e.log.disturbances[1].0;
    assert!(
        events[replan].0 >= second - 1e-6 && events[replan].0 < second + 5.0,
        "{feasibility}: replan at {} s, displacement at {second} s",
        events[replan].0
    );
    // Between the first displacement and the replan: (move away, if the robot is nearer
    // than the standoff: FarFromObject? decides), align, move in, push.
    let (t_lost, t_replan) = (events[contact_lost].0, events[replan].0);
    let actives: Vec<&str> = e
        .log
        .records
        .iter()
        .filter(|r| r.t > t_lost && r.t < t_replan)
        .map(|r| r.active.as_str())
        .collect();
    let actives: Vec<&str> = actives
        .into_iter()
        .skip_while(|a| *a == "MoveAway!" || *a == "PushAlongTrajectory!")
        .collect();
    let order = ["AlignWithSide!", "MoveInContact!", "PushAlongTrajectory!"];
    let mut at = 0;
    for a in actives {
        if at < order.len() && a == order[at] {
            at += 1;
        }
    }
    assert_eq!(
        at,
        order.len(),
        "the reposition sequence ran in order, then pushing resumed"
    );
    assert_eq!(e.log.plans.len(), 2);
    assert!(e.log.disturbances.len() == 2);
}

#[test]
fn adversary_with_alg_1_follows_fig_8() {
    adversary("dubins");
}

#[test]
fn adversary_with_the_mpc_prediction_follows_fig_8() {
    adversary("mpc");
}

#[test]
fn adversary_with_both_conditions_follows_fig_8() {
    adversary("both");
}

/// Seeds of the wall family in the test (the measured 200 are in BENCHMARKS.md).
const WALL_SEEDS: u64 = 20;

#[test]
fn a_wall_across_the_plan_mid_push_stops_the_robot_and_the_tree_replans_around_it() {
    // A wall put down between the start and the corridor's left block, across the way
    // every plan takes, at a different time for each seed while the box is being pushed.
    let wall = push_examples::families::Family::WALL.to_vec();
    let mut failures = Vec::new();
    for seed in 0..WALL_SEEDS {
        let s = push_examples::families::Family::Wall.scenario(seed);
        let at = s.disturbances[0].time();
        let e = s.run(|_, _, _| {}).unwrap();
        assert_eq!(e.collisions, 0, "seed {seed}: {:?}", e.collision_log);
        let events = e.log.events();
        let changed = events
            .iter()
            .position(|(_, e)| matches!(e, CoordinatorEvent::ObstaclesChanged { .. }))
            .unwrap_or_else(|| panic!("seed {seed}: the wall went unnoticed"));
        assert!(events[changed].0 >= at && events[changed].0 < at + 0.25);
        let CoordinatorEvent::ObstaclesChanged { blocks_plan, .. } = events[changed].1 else {
            unreachable!()
        };
        assert!(blocks_plan, "seed {seed}: the wall is across every plan");
        // The same tick replans, for that reason.
        assert!(
            events[changed..]
                .iter()
                .any(|(t, e)| *t == events[changed].0
                    && matches!(
                        e,
                        CoordinatorEvent::Replan {
                            reason: push_coordinator::ReplanReason::ObstaclesChanged,
                            ..
                        }
                    )),
            "seed {seed}: no replan"
        );
        let goal = s.target.position();
        if !e.success || (e.final_object.position() - goal).norm() > 0.10 {
            failures.push((seed, e.reason));
            continue;
        }
        // The plan followed to the end was made after the wall and keeps clear of it.
        let wall = push_mechanics::ConvexPolygon::new(&wall).unwrap();
        assert!(e.log.plans.len() >= 2, "seed {seed}");
        for a in &e.log.plans.last().unwrap().1.actions {
            for p in a.trajectory.samples() {
                assert!(wall.distance(p.state.position()) > 0.05, "seed {seed}");
            }
        }
    }
    eprintln!(
        "wall: {} of {WALL_SEEDS} failed: {failures:?}",
        failures.len()
    );
    // 200 of 200 seeds succeed (BENCHMARKS.md).
    assert!(failures.len() <= 1, "failures: {failures:?}");
}

#[test]
fn scenario_files_parse_and_match_the_built_in_task() {
    let mut file = Scenario::from_json(include_str!("../scenarios/corridor.json")).unwrap();
    let built_in = Scenario::default();
    // The file names the 9 cm box; the built-in task takes it by default.
    assert_eq!(file.shape().unwrap(), built_in.shape().unwrap());
    file.object_side = None;
    assert_eq!(
        serde_json::to_value(&file).unwrap(),
        serde_json::to_value(&built_in).unwrap()
    );
    assert!(Scenario::from_json("{\"bogus\": 1}").is_err());
    // Model mismatch: a profile's name or its fields; anything else refused on reading.
    for ok in [
        r#"{"mismatch": "paper"}"#,
        r#"{"mismatch": {"delay": 0.1, "omega_gain": 0.8}}"#,
    ] {
        assert!(Scenario::from_json(ok).is_ok(), "{ok}");
    }
    for bad in [
        r#"{"mismatch": "real"}"#,
        r#"{"mismatch": {"delay": -1}}"#,
        r#"{"mismatch": {"dleay": 0.1}}"#,
        r#"{"mismatch": {"v_gain": 0}}"#,
    ] {
        assert!(Scenario::from_json(bad).is_err(), "{bad}");
    }
    // A setting that cannot run is refused when the file is read.
    assert!(Scenario::from_json("{\"feasibility\": \"psychic\"}").is_err());
}

#[test]
fn mpc_feasibility_condition_also_completes_the_task() {
    let s = Scenario {
        feasibility: "mpc".into(),
        ..Scenario::default()
    };
    let e = s.run(|_, _, _| {}).unwrap();
    assert!(e.success, "{}", e.reason);
}

/// Runs `f` while other threads keep every core busy.
fn under_load<T: Send>(f: impl FnOnce() -> T + Send) -> T {
    let stop = std::sync::atomic::AtomicBool::new(false);
    let cores = std::thread::available_parallelism().map_or(2, |n| n.get());
    std::thread::scope(|scope| {
        for _ in 0..cores {
            scope.spawn(|| {
                let mut x = 1u64;
                while !stop.load(std::sync::atomic::Ordering::Relaxed) {
                    x = std::hint::black_box(x.wrapping_mul(6364136223846793005).wrapping_add(1));
                }
            });
        }
        let r = f();
        stop.store(true, std::sync::atomic::Ordering::Relaxed);
        r
    })
}

#[test]
fn same_seed_same_run_log_bytes_even_while_every_core_is_busy() {
    for text in [
        include_str!("../scenarios/corridor.json"),
        include_str!("../scenarios/adversary.json"),
    ] {
        let s = Scenario::from_json(text).unwrap();
        let log = |s: &Scenario| {
            let e = s.run(|_, _, _| {}).unwrap();
            let mut bytes = Vec::new();
            e.log.write_jsonl(&mut bytes).unwrap();
            bytes
        };
        let quiet = log(&s);
        let busy = under_load(|| log(&s));
        assert!(quiet.len() > 1000);
        assert!(quiet == busy, "run logs differ under load");
    }
}

#[test]
fn a_scenario_file_describes_another_robot_box_and_settings_for_every_consumer() {
    let text = r#"{
        "object_vertices": [[-0.04, -0.05], [0.04, -0.05], [0.04, 0.05], [-0.04, 0.05]],
        "pusher": {
            "bumper_x": 0.05, "bumper_width": 0.2,
            "footprint": [[-0.1, -0.1], [0.05, -0.1], [0.05, 0.1], [-0.1, 0.1]],
            "limits": {"v_max": 0.2, "omega_max": 2.0, "accel_max": 1.0, "alpha_max": 5.0}
        },
        "coordinator": {"target_tolerance": {"distance": 0.12, "heading": 0.2}, "planner": {"reposition": {"standoff": 0.3}}},
        "time_limit": 150
    }"#;
    let s = Scenario::from_json(text).unwrap();
    let mut seen = None;
    let e = s
        .run_with(
            |_, _, _| {},
            |_, c, _, _| {
                seen.get_or_insert_with(|| {
                    let contact = c.contacts().iter().flatten().next().unwrap();
                    (
                        contact.pusher().bumper_width(),
                        contact.shape().vertices().len(),
                        c.planner().config().reposition.standoff,
                    )
                });
            },
        )
        .unwrap();
    assert_eq!(seen, Some((0.2, 4, 0.3)));
    assert_eq!(e.collisions, 0);
    // The bridge takes the same robot, object and settings.
    let bridge = push_examples::bridge::Bridge::new(&s).unwrap();
    let c = bridge.coordinator();
    let contact = c.contacts().iter().flatten().next().unwrap();
    assert_eq!(contact.pusher().bumper_width(), 0.2);
    assert_eq!(c.planner().config().reposition.standoff, 0.3);
    assert!(Scenario::from_json(r#"{"pusher": {"bumper_x": 0.05}}"#).is_err());
}

/// FNV-1a, 64 bits: enough to tell two run logs apart, with no dependency.
fn fnv1a(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325, |h, &b| {
        (h ^ u64::from(b)).wrapping_mul(0x0000_0100_0000_01b3)
    })
}

/// Regression pin of the switch to the tree as data: the coordinator's tree loaded from
/// `push-coordinator/trees/pushing.xml` runs the corridor and adversary scenarios to the
/// very bytes of the run logs the Rust-built tree wrote (`ed0f91d`, the commit before).
/// A change that alters these runs on purpose updates the digests and says why: the
/// repositioning moves steered along their legs' lines (`PoseController::follow`, session
/// 15) changed both; the last push to a position target going straight in
/// (`regression_pure_alg1_replanned_the_last_turn_…` in push-planner) changed the corridor's.
#[test]
fn the_tree_file_runs_the_scenarios_to_the_rust_built_trees_bytes() {
    for (name, text, digest, len) in [
        (
            "corridor",
            include_str!("../scenarios/corridor.json"),
            0xd787_5db7_5d20_946a_u64,
            117_409,
        ),
        (
            "adversary",
            include_str!("../scenarios/adversary.json"),
            0x5310_7265_1d5f_418c,
            132_610,
        ),
    ] {
        let e = Scenario::from_json(text)
            .unwrap()
            .run(|_, _, _| {})
            .unwrap();
        let mut bytes = Vec::new();
        e.log.write_jsonl(&mut bytes).unwrap();
        assert_eq!((fnv1a(&bytes), bytes.len()), (digest, len), "{name}");
    }
}

/// `narrow_turn.json`: the box set down turned 42.5° in a 45 cm corridor, where a sticking
/// push has no room to turn it. A sliding turn does it, in the quasi-static plant (which
/// slides the side along the bumper itself), over seeds with noise and wrong friction;
/// without sliding turns there is no plan.
#[test]
fn narrow_turn_is_done_by_a_sliding_turn_over_20_seeds() {
    let text = include_str!("../scenarios/narrow_turn.json");
    let base = Scenario::from_json(text).unwrap();
    let push_planner::Target::Pose(goal) = base.target else {
        panic!("a pose target")
    };
    let mut successes = 0;
    let mut failures = Vec::new();
    for seed in 0..20u64 {
        let mut rng = SplitMix64::new(2000 + seed);
        let s = Scenario {
            seed,
            plant_mu_contact: 0.2 * (0.7 + 0.6 * rng.uniform()),
            plant_mu_ground: 0.35 * (0.7 + 0.6 * rng.uniform()),
            ..base.clone()
        };
        let e = s.run(|_, _, _| {}).expect("episode runs");
        assert_eq!(e.collisions, 0, "seed {seed}");
        // Turned on the true pose: from 0 to within the tolerance of 42.5°.
        let heading = push_mechanics::normalize_angle(e.final_object.theta - goal.theta);
        if e.success && heading.abs() <= 0.2 {
            successes += 1;
        } else {
            failures.push((seed, e.reason, heading));
        }
    }
    eprintln!("narrow_turn: {successes} of 20 seeds; failures: {failures:?}");
    assert!(successes >= 19, "{successes} of 20; failures: {failures:?}");
    let mut sticking = base.clone();
    sticking.coordinator.planner.sliding_turn_radius = None;
    let e = sticking.run(|_, _, _| {}).unwrap();
    assert!(!e.success && e.reason.contains("no plan"), "{}", e.reason);
}

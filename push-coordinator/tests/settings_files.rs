//! Every settings struct round-trips through serde (JSON here; any serde format works), a
//! file may leave fields out, and an unknown (misspelt) field is refused, not ignored.

use push_coordinator::*;
use push_mpc::MpcSettings;
use serde::{de::DeserializeOwned, Serialize};
use std::time::Duration;

fn round_trip<T: Serialize + DeserializeOwned + PartialEq + std::fmt::Debug>(value: &T) {
    let text = serde_json::to_string(value).unwrap();
    let back: T = serde_json::from_str(&text).unwrap();
    assert_eq!(&back, value, "{text}");
}

fn refuses_unknown<T: DeserializeOwned>(json: &str) {
    let e = serde_json::from_str::<T>(json).err().expect("refused");
    assert!(e.to_string().contains("unknown field"), "{e}");
}

#[test]
fn coordinator_config() {
    round_trip(&CoordinatorConfig::default());
    let custom = CoordinatorConfig {
        tick_period: Duration::from_millis(250),
        feasibility: FeasibilityCondition::Both,
        planning: PlanningMode::Deterministic,
        planner: PlannerConfig {
            radius: Some(0.6),
            reposition: RepositionConfig {
                standoff: 0.3,
                ..RepositionConfig::default()
            },
            deadline: Some(Duration::from_secs(2)),
            ..PlannerConfig::default()
        },
        ..CoordinatorConfig::default()
    };
    round_trip(&custom);
    // A file holding only what differs.
    let partial: CoordinatorConfig = serde_json::from_str(
        r#"{"mu_contact": 0.3, "planner": {"reposition": {"standoff": 0.4}}}"#,
    )
    .unwrap();
    assert_eq!(partial.mu_contact, 0.3);
    assert_eq!(partial.planner.reposition.standoff, 0.4);
    assert_eq!(partial.tick_period, Duration::from_millis(200));
    refuses_unknown::<CoordinatorConfig>(r#"{"standof": 0.3}"#);
    refuses_unknown::<CoordinatorConfig>(r#"{"planner": {"radiuss": 0.5}}"#);
}

#[test]
fn planner_feasibility_and_reposition_settings() {
    round_trip(&PlannerConfig::default());
    round_trip(&RepositionConfig::default());
    round_trip(&FeasibilityConfig::default());
    round_trip(&FeasibilityConfig {
        tube: Some(ReferenceTube::default()),
        ..FeasibilityConfig::default()
    });
    round_trip(&FeasibilityConfig {
        rule: CollisionRule::OccupiedCells(OccupiedCellRule::default()),
        ..FeasibilityConfig::default()
    });
    round_trip(&WaypointTolerance::default());
    refuses_unknown::<RepositionConfig>(r#"{"stand_off": 1}"#);
    refuses_unknown::<FeasibilityConfig>(r#"{"radius": 0.47}"#);
}

#[test]
fn mpc_and_plant_settings() {
    round_trip(&MpcSettings::default());
    let s = MpcSettings {
        horizon: 50,
        deadline: Some(0.02),
        rate: Some([0.1, 0.5]),
        ..MpcSettings::default()
    };
    round_trip(&s);
    let built = push_mpc::MpcConfig::builder().settings(s).build().unwrap();
    assert_eq!(built.horizon(), 50);
    refuses_unknown::<MpcSettings>(r#"{"horizn": 50}"#);
    // Every pose tolerance is one type: a distance and a heading, by name.
    let c: CoordinatorConfig =
        serde_json::from_str(r#"{"push_done": {"distance": 0.02, "heading": 0.2}}"#).unwrap();
    assert_eq!(
        c.push_done,
        push_mechanics::PoseTolerance::new(0.02, 0.2).unwrap()
    );
    refuses_unknown::<push_mechanics::PoseTolerance>(r#"{"distance": 0.02, "angle": 0.2}"#);
    round_trip(&PlantParams::default());
    round_trip(&ContactTolerance::default());
    round_trip(&ConvergenceMetric::default());
}

#[test]
fn every_mpc_setting_is_reached_from_the_coordinators_settings() {
    let s = Scenario::from_json(
        r#"{"coordinator": {"mpc": {"horizon": 40, "control_horizon": 10,
            "v_max": 0.1, "omega_max": 9.0}}}"#,
    )
    .unwrap();
    let (_, c) = s.build().unwrap();
    assert!(!c.controllers().is_empty());
    for mpc in c.controllers() {
        let k = mpc.config();
        assert_eq!((k.horizon(), k.control_horizon()), (40, 10));
        assert_eq!(k.v_max(), 0.1);
        // Never more than the robot's limit: the Burger turns at 2.84 rad/s at most.
        assert_eq!(k.omega_max(), 2.84);
    }
    // Refused when loaded, naming the setting: a horizon of 0, and a sample time that is
    // not the reference's.
    for (json, says) in [
        (r#"{"mpc": {"horizon": 0}}"#, "mpc: "),
        (r#"{"mpc": {"sample_time": 0.05}}"#, "mpc.sample_time"),
    ] {
        let config: CoordinatorConfig = serde_json::from_str(json).unwrap();
        let e = config.validate().unwrap_err().to_string();
        assert!(e.contains(says), "{e}");
    }
}

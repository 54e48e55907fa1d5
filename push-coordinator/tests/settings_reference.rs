//! The settings reference is the code's: the committed `docs/SETTINGS.md` and JSON Schema
//! are what the settings types generate, and every range they declare is one the
//! validation enforces.

use push_coordinator::{settings_reference, settings_schema, CoordinatorConfig, Validate};
use push_mechanics::settings::{reference, Setting};
use serde_json::Value;

fn docs(name: &str) -> String {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../docs")
        .join(name);
    std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

#[test]
fn the_committed_reference_and_schema_are_what_the_code_generates() {
    let regenerate = "regenerate with `cargo run -p push-examples --example settings_reference`";
    assert!(
        docs("SETTINGS.md") == settings_reference(),
        "docs/SETTINGS.md is stale: {regenerate}"
    );
    assert!(
        docs("coordinator-settings.schema.json") == settings_schema(),
        "docs/coordinator-settings.schema.json is stale: {regenerate}"
    );
}

/// Whether `config` (the defaults with one setting changed) is refused: when read, or by
/// validation.
fn refused(config: Value) -> bool {
    match serde_json::from_value::<CoordinatorConfig>(config) {
        Ok(c) => c.validate().is_err(),
        Err(_) => true,
    }
}

/// How far past a bound of `row` at `v` a value is just out (or just in): a whole step
/// for whole numbers.
fn step(row: &Setting, v: f64) -> f64 {
    if row.integer {
        1.0
    } else {
        (v.abs() * 1e-3).max(1e-6)
    }
}

/// The defaults with the setting at `row.name` set to `v` (each element, for an array).
fn with(row: &Setting, v: f64) -> Value {
    let mut config = serde_json::to_value(CoordinatorConfig::default()).unwrap();
    let mut at = &mut config;
    for key in row.name.split('.') {
        at = at
            .get_mut(key)
            .unwrap_or_else(|| panic!("{}: no {key}", row.name));
    }
    let count = row
        .range
        .split_once(" numbers")
        .and_then(|(n, _)| n.parse::<usize>().ok());
    // Integers as integers (a setting of integer type reads no `1.0`).
    let number = |v: f64| match row.integer && v.fract() == 0.0 {
        true => Value::from(v as i64),
        false => Value::from(v),
    };
    *at = match count {
        Some(n) => Value::from(vec![number(v); n]),
        None => number(v),
    };
    config
}

/// Settings whose declared bound a rule between settings tightens (at the bound, another
/// setting's default breaks the rule), with the rule.
const TIED: &[&str] = &[
    // contact ⊆ contact_hold ⊆ contact_break, tolerance by tolerance.
    "contact_hold.along",
    "contact_hold.heading",
    "contact_break.along",
    "contact_break.heading",
    "contact_break.overhang",
    // max_clock_jump ≥ tick_period, control_period.
    "tick_period",
    "control_period",
    "max_clock_jump",
    // target_margin < target_tolerance.distance.
    "target_tolerance.distance",
    // mpc.sample_time = planner.sample_time; push_speed · sample_time ≥ 0.1 mm.
    "mpc.sample_time",
    "planner.sample_time",
    "planner.push_speed",
    // control_horizon ≤ horizon.
    "mpc.control_horizon",
    // step ≤ rewire_radius.
    "planner.step",
    "planner.rewire_radius",
    // resolution / 100 ≤ check_step ≤ resolution.
    "planner.reposition.motion.check_step",
    "planner.reposition.motion.resolution",
];

#[test]
fn every_value_within_a_declared_range_is_accepted() {
    let mut wrong = Vec::new();
    for row in reference::<CoordinatorConfig>().iter().filter(|r| !r.group) {
        let (lo, hi) = row.bounds;
        let step = |v: f64| step(row, v);
        let inside = [
            lo.map(|(v, i)| if i { v } else { v + step(v) }),
            hi.map(|(v, i)| if i { v } else { v - step(v) }),
        ];
        for v in inside.into_iter().flatten() {
            if refused(with(row, v)) && !TIED.contains(&row.name.as_str()) {
                wrong.push(format!("{} = {v}", row.name));
            }
        }
    }
    assert!(
        wrong.is_empty(),
        "refused within their declared ranges: {wrong:?}"
    );
}

#[test]
fn every_declared_range_is_enforced_and_holds_its_default() {
    let rows = reference::<CoordinatorConfig>();
    assert!(rows.len() > 100, "{} settings", rows.len());
    // What is refused below is refused for its one setting: the defaults, as a file writes
    // them, are accepted, and so is a bound itself where nothing else forbids it.
    let defaults = serde_json::to_value(CoordinatorConfig::default()).unwrap();
    assert!(!refused(defaults));
    let rrt_step = rows.iter().find(|r| r.name == "planner.step").unwrap();
    assert!(!refused(with(rrt_step, 0.01)) && refused(with(rrt_step, 0.0099)));
    let mut checked = 0;
    for row in rows.iter().filter(|r| !r.group) {
        assert!(
            !row.description.is_empty(),
            "{} has no description",
            row.name
        );
        let (lo, hi) = row.bounds;
        let step = |v: f64| step(row, v);
        if let Some((v, inclusive)) = lo {
            let out = if inclusive { v - step(v) } else { v };
            assert!(refused(with(row, out)), "{} = {out} is accepted", row.name);
            checked += 1;
        }
        if let Some((v, inclusive)) = hi {
            let out = if inclusive { v + step(v) } else { v };
            assert!(refused(with(row, out)), "{} = {out} is accepted", row.name);
            checked += 1;
        }
        // The default lies within (each element of an array).
        let defaults: Vec<f64> = match &row.default {
            Value::Array(a) => a.iter().filter_map(Value::as_f64).collect(),
            v => v.as_f64().into_iter().collect(),
        };
        for d in defaults {
            let above = lo.is_none_or(|(v, i)| if i { d >= v } else { d > v });
            let below = hi.is_none_or(|(v, i)| if i { d <= v } else { d < v });
            assert!(
                above && below,
                "{}'s default {d} is out of {}",
                row.name,
                row.range
            );
        }
        // Every number has a declared range.
        if row.default.is_number() && !row.name.ends_with("seed") {
            assert!(
                lo.is_some() || hi.is_some(),
                "{} declares no range",
                row.name
            );
        }
    }
    assert!(checked > 100, "{checked} bounds checked");
}

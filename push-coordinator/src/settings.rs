//! The reference of every coordinator setting and the JSON Schema of a settings file, both
//! read back from the settings types (their doc comments, defaults, units and ranges), as
//! `docs/SETTINGS.md` and `docs/coordinator-settings.schema.json` hold them.

use crate::CoordinatorConfig;
use push_mechanics::settings::{markdown_table, reference};

/// Every setting of [`CoordinatorConfig`] (its nested planner, MPC and tolerance settings
/// included): name, unit, default, range and description, as a Markdown document.
///
/// ```
/// let doc = push_coordinator::settings_reference();
/// assert!(doc.contains("| `planner.reposition.standoff` | m | `0.25` | (0, 1000] |"));
/// assert!(doc.contains("| `mpc.horizon` |  | `25` | [1, 1000] |"));
/// ```
pub fn settings_reference() -> String {
    let rows = reference::<CoordinatorConfig>();
    format!(
        "# Coordinator settings\n\n\
         Every setting of `CoordinatorConfig` (a scenario file's `\"coordinator\"` object, a \
         settings file): its path, SI unit, default and the values it takes, generated from \
         the settings types themselves by \
         `cargo run -p push-examples --example settings_reference -- --out docs`; \
         `push-coordinator/tests/settings_reference.rs` fails when this file no longer \
         matches the code. Numbers must be finite; durations are seconds (or a string with \
         a unit, `\"200 ms\"`). A settings file may leave any setting out (its default \
         applies) and may not name one that is not here. \
         `coordinator-settings.schema.json` is the same as a JSON Schema, for editors.\n\n\
         {} settings in {} groups.\n\n{}",
        rows.iter().filter(|r| !r.group).count(),
        rows.iter().filter(|r| r.group).count(),
        markdown_table(&rows)
    )
}

/// The JSON Schema (draft 2020-12) of [`CoordinatorConfig`]: what an editor checks a
/// settings file against.
pub fn settings_schema() -> String {
    let schema = schemars::schema_for!(CoordinatorConfig);
    let mut text = serde_json::to_string_pretty(&schema).unwrap_or_default();
    text.push('\n');
    text
}

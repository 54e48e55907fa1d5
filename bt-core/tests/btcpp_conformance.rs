//! Replays traces recorded from BehaviorTree.CPP 4 itself (`conformance/generate_btcpp.py`,
//! through PyPI's behaviortreepy) and requires an exact match: each case's XML is loaded
//! through the `Registry` with scripted leaves, and per tick the root status, the leaves
//! ticked in order, the actions started and the actions halted must equal BT.CPP's.

use bt_core::{Action, Blackboard, Event, HasBlackboard, Observer, Registry, Status, Value};
use serde::Deserialize;
use std::collections::BTreeMap;
use std::sync::{Arc, Mutex};

#[derive(Deserialize)]
struct Fixture {
    cases: Vec<Case>,
}

#[derive(Deserialize)]
struct Case {
    name: String,
    xml: String,
    leaves: Vec<Leaf>,
    /// Int blackboard entries that start at 0 (and `m`, text "0"), for scripted cases.
    #[serde(default)]
    variables: Vec<String>,
    ticks: Vec<Expected>,
}

#[derive(Deserialize)]
struct Leaf {
    id: String,
    kind: String,
    script: String,
}

#[derive(Deserialize, Debug, PartialEq)]
struct Expected {
    ticked: Vec<String>,
    started: Vec<String>,
    halted: Vec<String>,
    #[serde(default)]
    root: Option<String>,
    #[serde(default)]
    halt: bool,
    /// The variables after the tick, as BT.CPP prints them.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    blackboard: Option<BTreeMap<String, String>>,
}

/// The leaves' calls, in order: what BT.CPP's callbacks record.
#[derive(Default, Clone)]
struct Log(Arc<Mutex<Vec<String>>>);

impl Log {
    fn push(&self, name: &str) {
        self.0.lock().unwrap().push(name.to_string());
    }
    fn take(&self) -> Vec<String> {
        std::mem::take(&mut self.0.lock().unwrap())
    }
}

#[derive(Default)]
struct Ctx {
    tick: usize,
    ticked: Log,
    started: Vec<String>,
    bb: Blackboard,
}

impl HasBlackboard for Ctx {
    fn blackboard(&self) -> &Blackboard {
        &self.bb
    }
    fn blackboard_mut(&mut self) -> &mut Blackboard {
        &mut self.bb
    }
}

fn scripted(script: &[u8], tick: usize) -> Status {
    match script[tick % script.len()] {
        b'S' => Status::Success,
        b'F' => Status::Failure,
        _ => Status::Running,
    }
}

struct ScriptedAction {
    name: String,
    script: Vec<u8>,
}

impl Action<Ctx> for ScriptedAction {
    fn on_start(&mut self, ctx: &mut Ctx) -> Status {
        ctx.started.push(self.name.clone());
        self.on_running(ctx)
    }
    fn on_running(&mut self, ctx: &mut Ctx) -> Status {
        ctx.ticked.push(&self.name);
        scripted(&self.script, ctx.tick)
    }
}

/// Records the halts of the scripted actions.
struct Halts<'t> {
    scripted: &'t [bool],
    names: &'t [String],
    halted: Vec<String>,
}

impl Observer for Halts<'_> {
    fn on_event(&mut self, event: &Event<'_>) {
        if let Event::Halted { node, .. } = *event {
            if self.scripted[node.index()] {
                self.halted.push(self.names[node.index()].clone());
            }
        }
    }
}

fn registry(case: &Case, log: &Log) -> Registry<Ctx> {
    let mut registry = Registry::new();
    registry.with_blackboard();
    for leaf in &case.leaves {
        let (name, script) = (leaf.id.clone(), leaf.script.clone().into_bytes());
        if leaf.kind == "condition" {
            let log = log.clone();
            registry.register_condition(leaf.id.clone(), move |c: &Ctx| {
                log.push(&name);
                scripted(&script, c.tick) == Status::Success
            });
        } else {
            registry.register_action(leaf.id.clone(), move || ScriptedAction {
                name: name.clone(),
                script: script.clone(),
            });
        }
    }
    registry
}

/// Replays `case` on the tree loaded from its XML, or (`reexported`) from bt-core's own
/// export of that tree.
fn replay(case: &Case, reexported: bool) -> Result<(), String> {
    let mut ctx = Ctx::default();
    for v in &case.variables {
        ctx.bb.set_value(v, Value::Int(0)).unwrap();
    }
    if !case.variables.is_empty() {
        ctx.bb.set_value("m", Value::Str("0".into())).unwrap();
    }
    let mut tree = registry(case, &ctx.ticked)
        .load_tree(&case.xml)
        .map_err(|e| format!("case {}: {e}", case.name))?;
    if reexported {
        let xml = tree.to_btcpp_xml("Main");
        tree = registry(case, &ctx.ticked)
            .load_tree(&xml)
            .map_err(|e| format!("case {} re-exported: {e}\n{xml}", case.name))?;
    }
    let names: Vec<String> = tree
        .ids()
        .map(|id| tree.name(id).unwrap_or_default().to_string())
        .collect();
    let scripted_leaf: Vec<bool> = names
        .iter()
        .map(|n| case.leaves.iter().any(|l| &l.id == n))
        .collect();
    for (t, expected) in case.ticks.iter().enumerate() {
        ctx.tick = t;
        let mut halts = Halts {
            scripted: &scripted_leaf,
            names: &names,
            halted: Vec::new(),
        };
        let root = if expected.halt {
            tree.halt_with(&mut ctx, &mut halts);
            None
        } else {
            Some(tree.tick_with(&mut ctx, &mut halts).as_str().to_string())
        };
        let blackboard = expected.blackboard.as_ref().map(|b| {
            b.keys()
                .map(|k| {
                    (
                        k.clone(),
                        ctx.bb.value(k).map(|v| v.to_text()).unwrap_or_default(),
                    )
                })
                .collect()
        });
        let got = Expected {
            ticked: ctx.ticked.take(),
            started: std::mem::take(&mut ctx.started),
            halted: halts.halted,
            root,
            halt: expected.halt,
            blackboard,
        };
        if &got != expected {
            return Err(format!(
                "case {} tick {t}:\n  expected {expected:?}\n  got      {got:?}\n  error {:?}\n{}\n{}",
                case.name,
                ctx.bb.last_error(),
                tree.render_text(bt_core::Symbols::Ascii),
                case.xml
            ));
        }
    }
    Ok(())
}

fn fixture() -> Fixture {
    let text = include_str!("fixtures/btcpp_conformance.json");
    serde_json::from_str(text).expect("fixture parses")
}

#[test]
fn matches_behaviortree_cpp_4_exactly() {
    let fixture = fixture();
    assert!(
        fixture.cases.len() >= 400,
        "the suite has at least 400 trees"
    );
    let failures: Vec<String> = fixture
        .cases
        .iter()
        .filter_map(|c| replay(c, false).err())
        .collect();
    assert!(
        failures.is_empty(),
        "{} of {} cases differ from BehaviorTree.CPP; first:\n{}",
        failures.len(),
        fixture.cases.len(),
        failures[0]
    );
}

/// bt-core's export of each tree (SubTrees and their remapping included) ticks as BT.CPP's
/// original did.
#[test]
fn exports_tick_as_the_original_did() {
    let fixture = fixture();
    let cases: Vec<&Case> = fixture.cases.iter().collect();
    let failures: Vec<String> = cases.iter().filter_map(|c| replay(c, true).err()).collect();
    assert!(
        failures.is_empty(),
        "{} of {} differ; first:\n{}",
        failures.len(),
        cases.len(),
        failures[0]
    );
}

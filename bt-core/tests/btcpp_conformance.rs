//! Replays traces recorded from BehaviorTree.CPP 4 itself (`conformance/generate_btcpp.py`,
//! through PyPI's behaviortreepy) and requires an exact match: each case's XML is loaded
//! through the `Registry` with scripted leaves, and per tick the root status, the leaves
//! ticked in order, the actions started and the actions halted must equal BT.CPP's.

use bt_core::{Action, Event, Observer, Registry, Status};
use serde::Deserialize;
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

fn replay(case: &Case) -> Result<(), String> {
    let mut ctx = Ctx::default();
    let mut tree = registry(case, &ctx.ticked)
        .load_tree(&case.xml)
        .map_err(|e| format!("case {}: {e}", case.name))?;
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
        let got = Expected {
            ticked: ctx.ticked.take(),
            started: std::mem::take(&mut ctx.started),
            halted: halts.halted,
            root,
            halt: expected.halt,
        };
        if &got != expected {
            return Err(format!(
                "case {} tick {t}:\n  expected {expected:?}\n  got      {got:?}\n{}\n{}",
                case.name,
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
        .filter_map(|c| replay(c).err())
        .collect();
    assert!(
        failures.is_empty(),
        "{} of {} cases differ from BehaviorTree.CPP; first:\n{}",
        failures.len(),
        fixture.cases.len(),
        failures[0]
    );
}

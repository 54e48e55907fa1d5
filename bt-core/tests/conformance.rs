//! Replays the py_trees 2.6 fixtures (`conformance/generate.py`) and requires an exact match:
//! per tick the root status, the leaves ticked in order, the leaves started, the leaves halted.

use bt_core::{Action, Clock, Event, Node, Observer, ParallelPolicy, Status, Tree, VirtualClock};
use serde::Deserialize;
use std::time::Duration;

#[derive(Deserialize)]
struct Fixture {
    tick_period_s: f64,
    cases: Vec<Case>,
}

#[derive(Deserialize)]
struct Case {
    name: String,
    tree: Spec,
    ticks: Vec<Expected>,
}

#[derive(Deserialize)]
struct Spec {
    #[serde(rename = "type")]
    kind: String,
    name: String,
    #[serde(default)]
    children: Vec<Spec>,
    #[serde(default)]
    script: Vec<String>,
    #[serde(default)]
    memory: bool,
    #[serde(default)]
    policy: String,
    #[serde(default)]
    n: u32,
    #[serde(default)]
    seconds: f64,
}

#[derive(Deserialize, Debug, PartialEq, Default)]
struct Expected {
    ticked: Vec<String>,
    started: Vec<String>,
    halted: Vec<String>,
    #[serde(default)]
    root: Option<String>,
    #[serde(default)]
    halt: bool,
}

#[derive(Default)]
struct Ctx {
    tick: usize,
    started: Vec<String>,
}

fn scripted(script: &[String], tick: usize) -> Status {
    match script[tick % script.len()].as_str() {
        "S" => Status::Success,
        "F" => Status::Failure,
        _ => Status::Running,
    }
}

struct ScriptedAction {
    name: String,
    script: Vec<String>,
}

impl Action<Ctx> for ScriptedAction {
    fn on_start(&mut self, ctx: &mut Ctx) -> Status {
        ctx.started.push(self.name.clone());
        scripted(&self.script, ctx.tick)
    }
    fn on_running(&mut self, ctx: &mut Ctx) -> Status {
        scripted(&self.script, ctx.tick)
    }
}

fn build(spec: &Spec) -> Node<Ctx> {
    let mut kids = spec.children.iter().map(build);
    let name = spec.name.clone();
    match spec.kind.as_str() {
        "condition" => {
            let script = spec.script.clone();
            Node::condition(name, move |c: &Ctx| {
                scripted(&script, c.tick) == Status::Success
            })
        }
        "action" => Node::action(
            name.clone(),
            ScriptedAction {
                name,
                script: spec.script.clone(),
            },
        ),
        "sequence" if spec.memory => Node::sequence_with_memory(name, kids.collect()),
        "sequence" => Node::reactive_sequence(name, kids.collect()),
        "fallback" if spec.memory => Node::fallback_with_memory(name, kids.collect()),
        "fallback" => Node::reactive_fallback(name, kids.collect()),
        "parallel" => {
            let policy = match spec.policy.as_str() {
                "success_on_all" => ParallelPolicy::success_on_all(false),
                "success_on_all_synchronised" => ParallelPolicy::success_on_all(true),
                "success_on_one" => ParallelPolicy::success_on_one(),
                other => panic!("unknown policy {other}"),
            };
            Node::parallel(name, policy, kids.collect())
        }
        kind => {
            let child = kids.next().expect("decorator child");
            match kind {
                "inverter" => Node::inverter(name, child),
                "force_success" => Node::force_success(name, child),
                "force_failure" => Node::force_failure(name, child),
                "repeat" => Node::repeat(name, spec.n, child),
                "retry" => Node::retry(name, spec.n, child),
                "timeout" => Node::timeout(name, Duration::from_secs_f64(spec.seconds), child),
                "run_once" => Node::run_once(name, child),
                "guard" => {
                    let script = spec.script.clone();
                    Node::guard(
                        name,
                        "scripted",
                        move |c: &Ctx| script[c.tick % script.len()] == "T",
                        child,
                    )
                }
                other => panic!("unknown node type {other}"),
            }
        }
    }
}

/// Records leaf ticks and halts from the observer's events.
struct LeafEvents<'t> {
    is_leaf: &'t [bool],
    names: &'t [String],
    ticked: Vec<String>,
    halted: Vec<String>,
}

impl Observer for LeafEvents<'_> {
    fn on_event(&mut self, event: &Event<'_>) {
        match *event {
            Event::Ticked { node, .. } if self.is_leaf[node.index()] => {
                self.ticked.push(self.names[node.index()].clone())
            }
            Event::Halted { node, .. } if self.is_leaf[node.index()] => {
                self.halted.push(self.names[node.index()].clone())
            }
            _ => {}
        }
    }
}

fn condition_names(spec: &Spec, out: &mut Vec<String>) {
    if spec.kind == "condition" {
        out.push(spec.name.clone());
    }
    for child in &spec.children {
        condition_names(child, out);
    }
}

fn replay(case: &Case, period: Duration) -> Result<(), String> {
    // py_trees runs initialise() for conditions too; a bt-core condition has no on_start.
    let mut conditions = Vec::new();
    condition_names(&case.tree, &mut conditions);
    let clock = VirtualClock::new();
    let mut tree = Tree::new(build(&case.tree))
        .map_err(|e| e.to_string())?
        .with_clock(clock.clone());
    let is_leaf: Vec<bool> = tree.ids().map(|id| tree.children(id).is_empty()).collect();
    let names: Vec<String> = tree
        .ids()
        .map(|id| tree.name(id).unwrap_or_default().to_string())
        .collect();
    let mut ctx = Ctx::default();
    for (t, expected) in case.ticks.iter().enumerate() {
        ctx.tick = t;
        ctx.started.clear();
        clock.advance_to(period * t as u32);
        assert_eq!(clock.now(), period * t as u32);
        let mut events = LeafEvents {
            is_leaf: &is_leaf,
            names: &names,
            ticked: Vec::new(),
            halted: Vec::new(),
        };
        let root = if expected.halt {
            tree.halt_with(&mut ctx, &mut events);
            None
        } else {
            Some(tree.tick_with(&mut ctx, &mut events).as_str().to_string())
        };
        let got = Expected {
            ticked: events.ticked,
            started: std::mem::take(&mut ctx.started),
            halted: events.halted,
            root,
            halt: expected.halt,
        };
        let mut expected_started = expected.started.clone();
        expected_started.retain(|n| !conditions.contains(n));
        let expected = &Expected {
            ticked: expected.ticked.clone(),
            started: expected_started,
            halted: expected.halted.clone(),
            root: expected.root.clone(),
            halt: expected.halt,
        };
        if &got != expected {
            return Err(format!(
                "case {} tick {t}:\n  expected {expected:?}\n  got      {got:?}\n{}",
                case.name,
                tree.render_text(bt_core::Symbols::Ascii)
            ));
        }
    }
    Ok(())
}

#[test]
fn matches_py_trees_2_6_exactly() {
    let text = include_str!("fixtures/py_trees_conformance.json");
    let fixture: Fixture = serde_json::from_str(text).expect("fixture parses");
    let period = Duration::from_secs_f64(fixture.tick_period_s);
    assert!(fixture.cases.len() > 300, "fixture has hundreds of cases");
    let failures: Vec<String> = fixture
        .cases
        .iter()
        .filter_map(|case| replay(case, period).err())
        .collect();
    assert!(
        failures.is_empty(),
        "{} of {} cases differ from py_trees; first:\n{}",
        failures.len(),
        fixture.cases.len(),
        failures[0]
    );
}

#[test]
fn paper_tree_story_is_in_the_fixture() {
    let text = include_str!("fixtures/py_trees_conformance.json");
    let fixture: Fixture = serde_json::from_str(text).expect("fixture parses");
    let paper = &fixture.cases[0];
    assert_eq!(paper.name, "paper_fig6_story");
    // The memory sequence resumes at AlignWithSide! while its reactive parents re-tick it.
    let t5 = &paper.ticks[5];
    assert_eq!(
        t5.ticked,
        [
            "ObjectAtTarget?",
            "ReferenceFeasible?",
            "ProperContact?",
            "AlignWithSide!"
        ]
    );
    replay(paper, Duration::from_millis(200)).unwrap();
}

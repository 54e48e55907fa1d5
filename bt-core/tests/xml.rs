//! BehaviorTree.CPP v4 XML: round trips, typed errors that name the position, and fuzzing.

mod common;
mod paper;

use bt_core::{Error, Registry, Status, Tree, VirtualClock};
use common::{build, spec_strategy, Ctx};
use paper::PaperCtx;
use proptest::prelude::*;
use std::time::Duration;

fn paper_registry() -> Registry<PaperCtx> {
    paper::registry()
}

#[test]
fn paper_tree_round_trips_through_btcpp_xml() {
    let tree = paper::built();
    let xml = tree.to_btcpp_xml("ManipulationTask");
    assert!(xml.contains("<root BTCPP_format=\"4\" main_tree_to_execute=\"ManipulationTask\">"));
    assert!(
        xml.contains("<Sequence name=\"RepositionRobot\">"),
        "memory sequence is BT.CPP's Sequence"
    );
    assert!(xml.contains("<ReactiveSequence name=\"Manipulate\">"));
    assert!(xml.contains("<ProperContact name=\"ProperContact?\"/>"));
    assert!(xml.contains("<Condition ID=\"ProperContact\"/>"));
    assert!(xml.contains("<Action ID=\"PushAlongTrajectory\"/>"));
    let loaded = paper_registry().load_tree(&xml).unwrap();
    assert_eq!(loaded.render_structure(), tree.render_structure());
    assert_eq!(loaded.to_btcpp_xml("ManipulationTask"), xml);
}

#[test]
fn long_form_leaves_subtrees_and_attributes_load() {
    let xml = r#"<?xml version="1.0"?>
<root BTCPP_format="4" main_tree_to_execute="Main">
  <BehaviorTree ID="Main">
    <ReactiveFallback name="Task">
      <Condition ID="ObjectAtTarget" name="ObjectAtTarget?"/>
      <Timeout msec="1500">
        <Parallel success_count="-1" failure_count="1">
          <SubTree ID="Push"/>
          <Action ID="MoveAway"/>
        </Parallel>
      </Timeout>
    </ReactiveFallback>
  </BehaviorTree>
  <BehaviorTree ID="Push">
    <RetryUntilSuccessful num_attempts="2"><PushAlongTrajectory/></RetryUntilSuccessful>
  </BehaviorTree>
</root>"#;
    let tree = paper_registry().load_tree(xml).unwrap();
    assert_eq!(
        tree.render_structure(),
        "[o] Task\n    --> ObjectAtTarget?\n    -^- Timeout\n        /_/ Parallel\n            -^- Push\n                -^- RetryUntilSuccessful\n                    --> PushAlongTrajectory\n            --> MoveAway\n"
    );
    // Built-ins are BT.CPP's own nodes, with their ports.
    let t = tree.find("Timeout").unwrap();
    assert_eq!(tree.type_id(t), Some("Timeout"));
    assert!(matches!(
        tree.node_type(t),
        Some(bt_core::NodeType::Custom { attributes, .. })
            if attributes == &[("msec".to_string(), "1500".to_string())]
    ));
}

fn load_err(xml: &str) -> Error {
    match paper_registry().load_tree(xml) {
        Ok(_) => panic!("loaded: {xml}"),
        Err(e) => e,
    }
}

#[test]
fn errors_name_the_problem_and_the_position() {
    let e = load_err("<root BTCPP_format=\"4\">\n  <BehaviorTree ID=\"M\">\n    <Nope/>\n  </BehaviorTree>\n</root>");
    assert_eq!(
        e,
        Error::UnknownNode {
            id: "Nope".into(),
            line: 3,
            column: 5
        }
    );

    let e = load_err("<root><BehaviorTree ID=\"M\">\n<Inverter>\n<MoveAway/><MoveAway/>\n</Inverter></BehaviorTree></root>");
    assert!(
        matches!(e, Error::ChildCount { ref id, expected: "exactly 1", found: 2, line: 2, column: 1 } if id == "Inverter"),
        "{e:?}"
    );

    let e = load_err("<root><BehaviorTree ID=\"M\"><Sequence/></BehaviorTree></root>");
    assert!(
        matches!(
            e,
            Error::ChildCount {
                expected: "at least 1",
                found: 0,
                ..
            }
        ),
        "{e:?}"
    );

    let e = load_err("<root><BehaviorTree ID=\"M\"><ProperContact><MoveAway/></ProperContact></BehaviorTree></root>");
    assert!(
        matches!(
            e,
            Error::ChildCount {
                expected: "none",
                found: 1,
                ..
            }
        ),
        "{e:?}"
    );

    let e = load_err("<root>\n<BehaviorTree ID=\"M\">\n<Sequence>\n</BehaviorTree></root>");
    assert!(matches!(e, Error::MalformedXml { line: 4, .. }), "{e:?}");

    let e = load_err("<root><BehaviorTree ID=\"M\"><Repeat num_cycles=\"x\"><MoveAway/></Repeat></BehaviorTree></root>");
    assert!(
        matches!(e, Error::BadAttribute { ref attribute, .. } if attribute == "num_cycles"),
        "{e:?}"
    );

    let e = load_err("<root><BehaviorTree ID=\"M\"><Repeat num_cycles=\"0\"><MoveAway/></Repeat></BehaviorTree></root>");
    assert!(matches!(e, Error::BadAttribute { .. }), "{e:?}");

    // Attributes that would change behaviour are refused, never dropped.
    for (xml, attribute) in [
        ("<Sequence foo=\"1\"><MoveAway/></Sequence>", "foo"),
        (
            "<Parallel synchronise=\"false\"><MoveAway/></Parallel>",
            "synchronise",
        ),
        ("<MoveAway speed=\"0.2\"/>", "speed"),
        ("<MoveAway _unknown=\"1\"/>", "_unknown"),
        (
            "<Repeat num_cycles=\"{n}\"><MoveAway/></Repeat>",
            "num_cycles",
        ),
    ] {
        let e = load_err(&format!(
            "<root><BehaviorTree ID=\"M\">{xml}</BehaviorTree></root>"
        ));
        assert!(
            matches!(e, Error::BadAttribute { attribute: ref a, .. } if a == attribute),
            "{xml}: {e:?}"
        );
    }
    // What needs a blackboard is refused over a context without one.
    for xml in [
        "<MoveAway _skipIf=\"x == 1\"/>",
        "<Sequence _while=\"ok\"><MoveAway/></Sequence>",
        "<MoveAway _onSuccess=\"n := 1\"/>",
        "<Inverter _failureIf=\"true\"><MoveAway/></Inverter>",
        "<Script code=\"a := 1\"/>",
        "<Switch2 variable=\"{v}\" case_1=\"1\" case_2=\"2\"><MoveAway/><MoveAway/><MoveAway/></Switch2>",
    ] {
        let e = load_err(&format!("<root><BehaviorTree ID=\"M\">{xml}</BehaviorTree></root>"));
        assert!(matches!(e, Error::UnsupportedNode { .. }), "{xml}: {e:?}");
    }
    let e = load_err("<root main_tree_to_execute=\"M\"><BehaviorTree ID=\"M\"><Sequence><SubTree ID=\"S\" goal=\"{g}\"/></Sequence></BehaviorTree><BehaviorTree ID=\"S\"><MoveAway/></BehaviorTree></root>");
    assert!(
        matches!(e, Error::UnsupportedNode { .. }),
        "remapping: {e:?}"
    );

    let e = load_err("<root><BehaviorTree ID=\"A\"><SubTree ID=\"B\"/></BehaviorTree><BehaviorTree ID=\"B\"><SubTree ID=\"A\"/></BehaviorTree></root>");
    assert!(
        matches!(e, Error::InvalidXml { .. }),
        "recursive subtrees: {e:?}"
    );

    let e = load_err("<root><BehaviorTree ID=\"A\"><MoveAway/></BehaviorTree><BehaviorTree ID=\"B\"><MoveAway/></BehaviorTree></root>");
    assert!(
        matches!(e, Error::InvalidXml { ref message, .. } if message.contains("main_tree_to_execute")),
        "{e:?}"
    );

    let e = load_err(
        "<root BTCPP_format=\"3\"><BehaviorTree ID=\"A\"><MoveAway/></BehaviorTree></root>",
    );
    assert!(matches!(e, Error::InvalidXml { .. }), "{e:?}");

    let e = load_err("<root><BehaviorTree ID=\"A\"><Parallel success_count=\"4\"><MoveAway/></Parallel></BehaviorTree></root>");
    assert!(
        matches!(e, Error::BadAttribute { ref attribute, .. } if attribute == "success_count"),
        "{e:?}"
    );

    let e = load_err("<root><BehaviorTree ID=\"A\"><Guard condition=\"Missing\"><MoveAway/></Guard></BehaviorTree></root>");
    assert!(matches!(e, Error::BadAttribute { .. }), "{e:?}");

    let e = load_err(
        "<root><BehaviorTree ID=\"A\"><Action ID=\"ProperContact\"/></BehaviorTree></root>",
    );
    assert!(
        matches!(e, Error::UnknownNode { .. }),
        "a condition is not an action: {e:?}"
    );
}

#[test]
fn deep_nesting_and_subtree_bombs_are_refused() {
    let deep = format!(
        "<root><BehaviorTree ID=\"A\">{}<MoveAway/>{}</BehaviorTree></root>",
        "<Inverter>".repeat(10_000),
        "</Inverter>".repeat(10_000)
    );
    assert!(paper_registry().load(&deep).is_err());
    // Ten trees each including the next ten times: 10^10 nodes if inlined blindly.
    let mut xml = String::from("<root main_tree_to_execute=\"T0\">");
    for i in 0..10 {
        xml += &format!("<BehaviorTree ID=\"T{i}\"><Sequence>");
        for _ in 0..10 {
            xml += &format!("<SubTree ID=\"T{}\"/>", i + 1);
        }
        xml += "</Sequence></BehaviorTree>";
    }
    xml += "<BehaviorTree ID=\"T10\"><MoveAway/></BehaviorTree></root>";
    assert!(matches!(
        paper_registry().load(&xml),
        Err(Error::InvalidXml { .. })
    ));
}

/// Nodes whose BT.CPP counterparts tick, start and halt leaves as py_trees' do.
fn same_in_both_engines(spec: &common::Spec) -> bool {
    match spec {
        common::Spec::Action(_) | common::Spec::Condition(_) => true,
        common::Spec::Sequence(_, kids) | common::Spec::Fallback(_, kids) => {
            kids.iter().all(same_in_both_engines)
        }
        common::Spec::Parallel(..) => false,
        common::Spec::Decorator(kind, _, _, child) => {
            matches!(kind % 10, 0..=2 | 6) && same_in_both_engines(child)
        }
    }
}

fn has_guard(spec: &common::Spec) -> bool {
    match spec {
        common::Spec::Action(_) | common::Spec::Condition(_) => false,
        common::Spec::Sequence(_, kids)
        | common::Spec::Fallback(_, kids)
        | common::Spec::Parallel(_, kids) => kids.iter().any(has_guard),
        common::Spec::Decorator(kind, _, _, child) => kind % 10 >= 7 || has_guard(child),
    }
}

fn without_comments(xml: &str) -> String {
    xml.lines()
        .filter(|l| !l.trim_start().starts_with("<!--"))
        .map(|l| format!("{l}\n"))
        .collect()
}

fn structure_and_behaviour_survive(spec: &common::Spec) -> Result<(), TestCaseError> {
    let tree = Tree::new(build(spec, &mut 0)).unwrap();
    let xml = tree.to_btcpp_xml("T");
    // Leaves are exported with their names as IDs: register each as the same scripted leaf.
    let mut registry = Registry::new();
    register_leaves(spec, &mut 0, &mut registry);
    let loaded = registry
        .load_tree(&xml)
        .map_err(|e| TestCaseError::fail(e.to_string()))?;
    let again = loaded.to_btcpp_xml("T");
    // A Guard is exported as a ReactiveSequence over its condition; elsewhere the loaded
    // tree is the same tree (the export's notes on semantics aside).
    if !has_guard(spec) {
        prop_assert_eq!(loaded.render_structure(), tree.render_structure());
        prop_assert_eq!(&again, &without_comments(&xml));
    }
    // What was loaded exports to what loads back to itself.
    let reloaded = registry
        .load_tree(&again)
        .map_err(|e| TestCaseError::fail(e.to_string()))?;
    prop_assert_eq!(reloaded.to_btcpp_xml("T"), again);
    if !same_in_both_engines(spec) {
        return Ok(());
    }
    // Same behaviour tick for tick.
    let (c1, c2) = (VirtualClock::new(), VirtualClock::new());
    let mut a = Tree::new(build(spec, &mut 0))
        .unwrap()
        .with_clock(c1.clone());
    let mut b = loaded.with_clock(c2.clone());
    let (mut x, mut y) = (Ctx::default(), Ctx::default());
    for t in 0..30 {
        x.tick = t;
        y.tick = t;
        c1.advance(Duration::from_millis(100));
        c2.advance(Duration::from_millis(100));
        prop_assert_eq!(a.tick(&mut x), b.tick(&mut y));
        prop_assert_eq!(x.halts, y.halts);
    }
    Ok(())
}

fn register_leaves(spec: &common::Spec, counter: &mut usize, registry: &mut Registry<Ctx>) {
    *counter += 1;
    let id = format!("n{counter}");
    match spec {
        common::Spec::Action(script) => {
            let script = script.clone();
            registry.register_action(id, move || common::Scripted(script.clone()));
        }
        common::Spec::Condition(script) => {
            let script = script.clone();
            registry.register_condition(id, move |c: &Ctx| script[c.tick % script.len()]);
        }
        common::Spec::Sequence(_, kids)
        | common::Spec::Fallback(_, kids)
        | common::Spec::Parallel(_, kids) => {
            for k in kids {
                register_leaves(k, counter, registry);
            }
        }
        common::Spec::Decorator(kind, _, script, child) => {
            if kind % 10 >= 7 {
                let script = script.clone();
                registry.register_condition(format!("g{counter}"), move |c: &Ctx| {
                    script[c.tick % script.len()]
                });
            }
            register_leaves(child, counter, registry);
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(300))]

    #[test]
    fn random_trees_round_trip(spec in spec_strategy()) {
        structure_and_behaviour_survive(&spec)?;
    }

    #[test]
    fn random_bytes_never_panic(bytes in prop::collection::vec(any::<u8>(), 0..400)) {
        let text = String::from_utf8_lossy(&bytes);
        let _ = paper_registry().load(&text);
    }

    #[test]
    fn mutated_valid_files_never_panic(
        edits in prop::collection::vec((any::<prop::sample::Index>(), 0u8..4, any::<char>()), 1..8)
    ) {
        let mut text: Vec<char> = paper::built().to_btcpp_xml("ManipulationTask").chars().collect();
        for (at, op, c) in edits {
            if text.is_empty() { break; }
            let i = at.index(text.len());
            match op {
                0 => { text.remove(i); }
                1 => text.insert(i, c),
                2 => text[i] = c,
                _ => text.truncate(i),
            }
        }
        let text: String = text.into_iter().collect();
        if let Ok(tree) = paper_registry().load_tree(&text) {
            let mut ctx = PaperCtx::pushing();
            let mut tree = tree;
            let _ = tree.tick(&mut ctx);
            prop_assert!(matches!(tree.tick(&mut ctx), Status::Success | Status::Failure | Status::Running));
        }
    }
}

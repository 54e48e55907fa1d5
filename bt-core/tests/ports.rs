//! Ports as BehaviorTree.CPP declares them (defaults, descriptions, required inputs,
//! closure actions with ports) and exports that keep them: the leaves' port attributes,
//! the tree's own ID and a `TreeNodesModel` with every declared port, so that
//! export → load → export is a fixed point.

use bt_core::{nav2, Blackboard, Error, Port, PortMap, Registry, Status, Tree, Value};
use proptest::prelude::*;

/// Leaves of a small pushing task: `Near` reads a typed radius with a default and a
/// required target; `Push` is a closure action that counts its ticks into an output.
fn registry() -> Registry<Blackboard> {
    let mut r = Registry::new();
    nav2::register(&mut r);
    r.register_condition_with_ports(
        "Near",
        &[
            Port::input::<f64>("radius")
                .with_default(0.5)
                .describe("how near counts as there, in metres"),
            Port::input_any("target")
                .required()
                .describe("where to be near"),
        ],
        |bb: &Blackboard, ports: &PortMap| {
            let radius: f64 = ports.get(bb, "radius").ok().flatten().unwrap_or(-1.0);
            let target: Option<String> = ports.get(bb, "target").ok().flatten();
            bb.value("distance")
                .and_then(|d| d.as_f64())
                .is_some_and(|d| target.is_some() && d <= radius)
        },
    )
    .register_action_fn_with_ports(
        "Push",
        &[
            Port::input::<i64>("step").with_default("{default_step}"),
            Port::output("pushes").describe("ticks so far"),
        ],
        |bb: &mut Blackboard, ports: &PortMap| {
            let step: i64 = ports.get(bb, "step").ok().flatten().unwrap_or(0);
            let done: i64 = ports.get(bb, "pushes").ok().flatten().unwrap_or(0);
            match ports.set_value(bb, "pushes", Value::Int(done + step)) {
                Ok(()) => Status::Running,
                Err(_) => Status::Failure,
            }
        },
    );
    r
}

fn load_err(xml: &str) -> Error {
    registry().load_tree(xml).err().expect("refused")
}

fn one(leaf: &str) -> String {
    format!(
        "<root BTCPP_format=\"4\">\n<BehaviorTree ID=\"M\">\n    {leaf}\n</BehaviorTree></root>"
    )
}

#[test]
fn an_absent_port_reads_its_default_literal_or_entry() {
    let mut tree = registry()
        .load_tree(&one(
            r#"<ReactiveSequence><Near target="box"/><Push pushes="{n}"/></ReactiveSequence>"#,
        ))
        .unwrap();
    let mut bb = Blackboard::new();
    bb.set_value("distance", Value::Double(0.4)).unwrap();
    bb.set_value("default_step", Value::Int(3)).unwrap();
    // radius defaults to 0.5, so 0.4 is near; step defaults to the entry {default_step}.
    assert_eq!(tree.tick(&mut bb), Status::Running);
    assert_eq!(tree.tick(&mut bb), Status::Running);
    assert_eq!(bb.value("n"), Some(Value::Int(6)));
    bb.set_value("distance", Value::Double(0.6)).unwrap();
    assert_eq!(
        tree.tick(&mut bb),
        Status::Failure,
        "0.6 is beyond the default 0.5"
    );
}

#[test]
fn a_required_input_left_out_is_refused_at_load_with_its_position() {
    let err = load_err(&one(r#"<Near radius="0.2"/>"#));
    assert!(
        matches!(&err, Error::BadAttribute { id, attribute, line: 3, column: 5, .. }
            if id == "Near" && attribute == "target"),
        "{err}"
    );
    assert_eq!(
        err.to_string(),
        "node 'Near' at 3:5: attribute 'target' is missing (a required input)"
    );
    // Given as an entry it loads, whether or not the entry exists yet.
    assert!(registry()
        .load_tree(&one(r#"<Near target="{goal}"/>"#))
        .is_ok());
}

#[test]
fn a_default_that_does_not_fit_its_type_is_refused_where_it_is_used() {
    let mut r = registry();
    r.register_condition_with_ports(
        "Far",
        &[Port::input::<f64>("radius").with_default("wide")],
        |_: &Blackboard, _: &PortMap| true,
    );
    // Unused, the bad default costs nothing; used, it is a typed error at the element.
    assert!(r.load_tree(&one(r#"<Far radius="2"/>"#)).is_ok());
    let err = r.load_tree(&one("<Far/>")).err().unwrap();
    assert_eq!(
        err.to_string(),
        "node 'Far' at 3:5: attribute 'radius' has a default that does not fit: \"wide\" is not a number"
    );
}

#[test]
fn controls_take_declared_ports_too() {
    // RecoveryNode's number_of_retries is a typed u32 with Nav2's default (1).
    let err = load_err(&one(
        r#"<RecoveryNode number_of_retries="-2"><Push/><Push/></RecoveryNode>"#,
    ));
    assert!(matches!(err, Error::BadAttribute { line: 3, .. }), "{err}");
    let tree = registry()
        .load_tree(&one(r#"<RecoveryNode><Push/><Push/></RecoveryNode>"#))
        .unwrap();
    let xml = tree.to_btcpp_document();
    assert!(
        xml.contains(r#"<RecoveryNode name="RecoveryNode" number_of_retries="1">"#),
        "{xml}"
    );
    assert!(
        xml.contains(r#"<input_port name="number_of_retries" type="unsigned int" default="1">"#),
        "{xml}"
    );
}

/// Regression: a registered control whose `ControlNode::attributes` says nothing lost its
/// ports on export, so the reloaded tree ran with other settings.
#[test]
fn a_custom_controls_ports_survive_export_even_if_it_does_not_report_them() {
    struct Pass;
    impl bt_core::ControlNode<Blackboard> for Pass {
        fn tick(
            &mut self,
            ctx: &mut Blackboard,
            children: &mut bt_core::Children<'_, Blackboard>,
        ) -> Status {
            children.tick(0, ctx)
        }
        fn child_count(&self) -> std::ops::RangeInclusive<usize> {
            1..=1
        }
    }
    let mut r = registry();
    r.register_control(
        "Slow",
        &[Port::input::<f64>("factor")
            .with_default(2)
            .describe("how much slower")],
        |_| Ok(Box::new(Pass)),
    );
    let tree = r
        .load_tree(&one(r#"<Slow factor="3"><Push/></Slow>"#))
        .unwrap();
    let xml = tree.to_btcpp_document();
    assert!(xml.contains(r#"<Slow name="Slow" factor="3">"#), "{xml}");
    assert!(
        xml.contains(r#"<Decorator ID="Slow">"#)
            && xml.contains(r#"<input_port name="factor" type="double" default="2">how much slower</input_port>"#),
        "{xml}"
    );
    assert_eq!(r.load_tree(&xml).unwrap().to_btcpp_document(), xml);
}

const TASK: &str = r#"<?xml version="1.0"?>
<root BTCPP_format="4" main_tree_to_execute="Pushing">
  <BehaviorTree ID="Pushing">
    <ReactiveFallback name="Task">
      <Near name="AtTarget?" radius="0.05" target="{target}"/>
      <RateController hz="5">
        <SubTree ID="Manipulate" count="{pushes}" where="a &lt;b&gt; &amp; &quot;c&quot;"/>
      </RateController>
    </ReactiveFallback>
  </BehaviorTree>
  <BehaviorTree ID="Manipulate">
    <Sequence>
      <Near target="{where}"/>
      <Push step="2" pushes="{count}"/>
    </Sequence>
  </BehaviorTree>
</root>"#;

#[test]
fn export_keeps_ports_and_the_trees_id_and_is_a_fixed_point() {
    let r = registry();
    let tree = r.load_tree(TASK).unwrap();
    assert_eq!(tree.tree_id(), Some("Pushing"));
    let xml = tree.to_btcpp_document();
    for expected in [
        r#"main_tree_to_execute="Pushing""#,
        r#"<BehaviorTree ID="Pushing">"#,
        r#"<Near name="AtTarget?" radius="0.05" target="{target}"/>"#,
        r#"<RateController name="RateController" hz="5">"#,
        r#"<Push name="Push" step="2" pushes="{count}"/>"#,
        r#"where="a &lt;b&gt; &amp; &quot;c&quot;""#,
        r#"<Condition ID="Near">"#,
        r#"<input_port name="radius" type="double" default="0.5">how near counts as there, in metres</input_port>"#,
        r#"<input_port name="target">where to be near</input_port>"#,
        r#"<input_port name="step" type="long" default="{default_step}"/>"#,
        r#"<output_port name="pushes">ticks so far</output_port>"#,
        r#"<Decorator ID="RateController">"#,
    ] {
        assert!(xml.contains(expected), "{expected} missing from\n{xml}");
    }
    // Absent ports stay absent: a default is the model's, not the instance's.
    assert!(
        xml.contains(r#"<Near name="Near" target="{where}"/>"#),
        "{xml}"
    );
    let again = r.load_tree(&xml).unwrap();
    assert_eq!(again.to_btcpp_document(), xml, "export → load → export");
    assert_eq!(again.render_structure(), tree.render_structure());

    // And the reloaded tree behaves as the original, entry for entry.
    let run = |mut t: Tree<Blackboard>| {
        let mut bb = Blackboard::new();
        bb.set_value("distance", Value::Double(0.3)).unwrap();
        bb.set_value("target", Value::Str("goal".into())).unwrap();
        let statuses: Vec<Status> = (0..4).map(|_| t.tick(&mut bb)).collect();
        (statuses, bb.value("pushes"))
    };
    let original = run(tree);
    // A running child of a RateController is ticked on every tick (Nav2): 4 × step 2.
    assert_eq!(original.1, Some(Value::Int(8)), "{original:?}");
    assert_eq!(run(again), original);
}

#[test]
fn a_tree_built_in_rust_exports_as_main_tree() {
    let tree = Tree::new(bt_core::Node::action_fn("Go", |_: &mut Blackboard| {
        Status::Success
    }))
    .unwrap();
    assert_eq!(tree.tree_id(), None);
    assert!(tree
        .to_btcpp_document()
        .contains(r#"<BehaviorTree ID="MainTree">"#));
}

/// The document's text for an attribute value, escaped as export escapes it.
fn attribute_text(text: &str) -> String {
    text.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('"', "&quot;")
        .replace('\n', "&#10;")
        .replace('\r', "&#13;")
        .replace('\t', "&#9;")
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]

    /// Any literal text (quotes, markup, whitespace controls, any script) survives export
    /// and reload character for character, and the export is a fixed point.
    #[test]
    fn any_literal_port_value_survives_the_round_trip(
        text in "[^\u{0}-\u{8}\u{b}\u{c}\u{e}-\u{1f}{}\u{fffe}\u{ffff}]{0,24}"
    ) {
        let mut r = Registry::<Blackboard>::new();
        let want = text.clone();
        r.register_condition_with_ports(
            "Says",
            &[Port::input::<String>("words")],
            move |bb: &Blackboard, ports: &PortMap| {
                ports.get::<String>(bb, "words").ok().flatten().as_deref() == Some(want.as_str())
            },
        );
        let xml = format!(
            "<root BTCPP_format=\"4\"><BehaviorTree ID=\"Talk\"><Says words=\"{}\"/></BehaviorTree></root>",
            attribute_text(&text)
        );
        let mut tree = r.load_tree(&xml).map_err(|e| TestCaseError::fail(format!("{e}: {xml}")))?;
        let first = tree.to_btcpp_document();
        let mut reloaded = r.load_tree(&first).map_err(|e| TestCaseError::fail(e.to_string()))?;
        prop_assert_eq!(reloaded.to_btcpp_document(), first);
        let mut bb = Blackboard::new();
        prop_assert_eq!(tree.tick(&mut bb), Status::Success);
        prop_assert_eq!(reloaded.tick(&mut bb), Status::Success);
    }
}

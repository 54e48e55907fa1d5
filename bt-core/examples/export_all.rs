//! Writes BehaviorTree.CPP XML exports covering every node type bt-core exports, for CI
//! to load in BehaviorTree.CPP itself (`conformance/load_exports.py`).
//!
//! `cargo run -p bt-core --example export_all -- DIR`

use bt_core::{btcpp, nav2, Node, ParallelPolicy, Status, Tree};
use std::time::Duration;

fn c(name: &str) -> Node<()> {
    Node::condition(name, |_: &()| true)
}

fn a(name: &str) -> Node<()> {
    Node::action_fn(name, |_: &mut ()| Status::Success)
}

/// The paper's tree (Fig. 6).
fn paper() -> Node<()> {
    Node::reactive_fallback(
        "ManipulationTask",
        vec![
            c("ObjectAtTarget?"),
            Node::reactive_sequence(
                "Manipulate",
                vec![
                    Node::reactive_fallback(
                        "PlanFeasible",
                        vec![c("ReferenceFeasible?"), a("ComputePlan!")],
                    ),
                    Node::reactive_fallback(
                        "Contact",
                        vec![
                            c("ProperContact?"),
                            Node::sequence_with_memory(
                                "RepositionRobot",
                                vec![
                                    Node::reactive_fallback(
                                        "Clearance",
                                        vec![c("FarFromObject?"), a("MoveAway!")],
                                    ),
                                    a("AlignWithSide!"),
                                    a("MoveInContact!"),
                                ],
                            ),
                        ],
                    ),
                    a("PushAlongTrajectory!"),
                ],
            ),
        ],
    )
}

/// Every node built with the engine's own (py_trees-semantics) constructors.
fn engine_nodes() -> Node<()> {
    Node::reactive_sequence(
        "All",
        vec![
            Node::sequence_with_memory("Memory", vec![a("A1"), c("C1")]),
            Node::fallback_with_memory("MemoryFallback", vec![c("C2"), a("A2")]),
            Node::reactive_fallback("ReactiveFallback", vec![c("C3"), a("A3")]),
            Node::parallel(
                "Synchronised",
                ParallelPolicy::success_on_all(true),
                vec![a("A4"), a("A5")],
            ),
            Node::parallel(
                "NotSynchronised",
                ParallelPolicy::success_on_all(false),
                vec![a("A6")],
            ),
            Node::parallel(
                "One",
                ParallelPolicy::success_on_one(),
                vec![a("A7"), a("A8")],
            ),
            Node::parallel(
                "Thresholds",
                ParallelPolicy::thresholds(1, 2),
                vec![a("A9"), a("A10")],
            ),
            Node::inverter("Inverter", c("C4")),
            Node::force_success("ForceSuccess", a("A11")),
            Node::force_failure("ForceFailure", Node::inverter("Inner", a("A12"))),
            Node::repeat("Repeat", 2, a("A13")),
            Node::retry("Retry", 3, a("A14")),
            Node::timeout("Timeout", Duration::from_millis(1500), a("A15")),
            Node::run_once("RunOnce", a("A16")),
            Node::guard("Guard", "Safe", |_: &()| true, a("A17")),
        ],
    )
}

fn custom(
    name: &str,
    id: &str,
    node: impl bt_core::ControlNode<()> + 'static,
    kids: Vec<Node<()>>,
) -> Node<()> {
    Node::control(name, id, node, kids)
}

/// Every BT.CPP built-in, as `btcpp`'s nodes.
fn btcpp_nodes() -> Node<()> {
    custom(
        "All",
        "Sequence",
        btcpp::Sequence::default(),
        vec![
            custom(
                "RS",
                "ReactiveSequence",
                btcpp::ReactiveSequence,
                vec![a("B1")],
            ),
            custom(
                "SWM",
                "SequenceWithMemory",
                btcpp::SequenceWithMemory::default(),
                vec![a("B2")],
            ),
            custom(
                "F",
                "Fallback",
                btcpp::Fallback::default(),
                vec![c("D1"), a("B3")],
            ),
            custom(
                "RF",
                "ReactiveFallback",
                btcpp::ReactiveFallback,
                vec![c("D2"), a("B4")],
            ),
            custom(
                "P",
                "Parallel",
                btcpp::Parallel::new(-1, 1),
                vec![a("B5"), a("B6")],
            ),
            custom(
                "PA",
                "ParallelAll",
                btcpp::ParallelAll::new(1),
                vec![a("B7")],
            ),
            custom(
                "If",
                "IfThenElse",
                btcpp::IfThenElse::default(),
                vec![c("D3"), a("B8"), a("B9")],
            ),
            custom(
                "While",
                "WhileDoElse",
                btcpp::WhileDoElse,
                vec![c("D4"), a("B10")],
            ),
            custom(
                "Inv",
                "Inverter",
                btcpp::Inverter,
                vec![custom(
                    "FF",
                    "ForceFailure",
                    btcpp::ForceFailure,
                    vec![a("B11")],
                )],
            ),
            custom(
                "FS",
                "ForceSuccess",
                btcpp::ForceSuccess,
                vec![custom(
                    "K",
                    "KeepRunningUntilFailure",
                    btcpp::KeepRunningUntilFailure,
                    vec![a("B12")],
                )],
            ),
            custom("Rep", "Repeat", btcpp::Repeat::new(2), vec![a("B13")]),
            custom(
                "Retry",
                "RetryUntilSuccessful",
                btcpp::RetryUntilSuccessful::new(-1),
                vec![a("B14")],
            ),
            custom("Once", "RunOnce", btcpp::RunOnce::new(true), vec![a("B15")]),
            custom(
                "T",
                "Timeout",
                btcpp::Timeout::new(Duration::from_secs(2)),
                vec![a("B16")],
            ),
            custom(
                "D",
                "Delay",
                btcpp::Delay::new(Duration::from_millis(10)),
                vec![a("B17")],
            ),
            custom(
                "Ok",
                "AlwaysSuccess",
                btcpp::Always(Status::Success),
                vec![],
            ),
            custom(
                "Sleep",
                "Sleep",
                btcpp::Sleep::new(Duration::from_millis(5)),
                vec![],
            ),
            custom(
                "Fail",
                "AlwaysFailure",
                btcpp::Always(Status::Failure),
                vec![],
            ),
        ],
    )
}

fn main() {
    let dir = std::env::args()
        .nth(1)
        .unwrap_or_else(|| "target/exports".into());
    std::fs::create_dir_all(&dir).expect("output directory");
    let trees = [
        ("paper", paper()),
        ("engine_nodes", engine_nodes()),
        ("btcpp_nodes", btcpp_nodes()),
    ];
    for (name, root) in trees {
        let xml = Tree::new(root).expect("valid tree").to_btcpp_xml(name);
        let path = format!("{dir}/{name}.xml");
        std::fs::write(&path, xml).expect("write");
        println!("{path}");
    }
    // A tree loaded from XML, with BT.CPP's blackboard nodes, scripted conditions and a
    // remapped SubTree, exported back; its leaf declares a port, so the TreeNodesModel
    // carries an `<input_port>` for BT.CPP to read.
    let mut registry = bt_core::Registry::<bt_core::Blackboard>::new();
    registry.register_action_fn_with_ports(
        "Work",
        &[bt_core::Port::input::<f64>("effort")
            .with_default(1)
            .describe("how hard to work")],
        |_: &mut bt_core::Blackboard, _: &bt_core::PortMap| Status::Success,
    );
    let loaded = registry
        .load_tree(SCRIPTED)
        .expect("loads")
        .to_btcpp_xml("scripted");
    assert!(loaded.contains(r#"<input_port name="effort" type="double" default="1">"#));
    std::fs::write(format!("{dir}/scripted.xml"), loaded).expect("write");
    println!("{dir}/scripted.xml");

    // Nav2's nodes are exported too, but BT.CPP loads them only with Nav2's plugins.
    let nav = custom(
        "Nav",
        "PipelineSequence",
        nav2::PipelineSequence::default(),
        vec![a("Plan")],
    );
    let xml = Tree::new(nav).expect("valid tree").to_btcpp_xml("nav2");
    assert!(xml.contains("<Control ID=\"PipelineSequence\"/>"));
}

const SCRIPTED: &str = r#"<root BTCPP_format="4" main_tree_to_execute="Main">
  <BehaviorTree ID="Main">
    <Sequence>
      <Script code="a := 1; mode := 'go'"/>
      <SetBlackboard output_key="b" value="2"/>
      <ScriptCondition code="a < 3 && b == 2"/>
      <Precondition if="a == 1" else="FAILURE"><Work _onSuccess="a += 1"/></Precondition>
      <Switch2 variable="{mode}" case_1="go" case_2="stop">
        <SubTree ID="Go" speed="{a}" _autoremap="false"/>
        <AlwaysFailure/>
        <AlwaysSuccess/>
      </Switch2>
      <Work _skipIf="a > 5" _while="b == 2" _post="a := 3"/>
      <UnsetBlackboard key="b"/>
    </Sequence>
  </BehaviorTree>
  <BehaviorTree ID="Go">
    <ScriptCondition code="speed == 2"/>
  </BehaviorTree>
</root>"#;

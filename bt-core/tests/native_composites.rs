//! BT.CPP's `Sequence`, `Fallback`, `ReactiveSequence` and `ReactiveFallback` run natively
//! when loaded from XML (`btcpp::native`), and as boxed `ControlNode`s when a user composes
//! them with `Node::control`: the two must tick, halt and report exactly alike, observed or
//! not, inside random trees of every other BT.CPP and Nav2 node.

mod common;

use bt_core::{btcpp, Status, TickTrace, Tree, VirtualClock};
use common::{xml_registry, xml_strategy, Ctx};
use proptest::prelude::*;
use std::time::Duration;

const FOUR: [&str; 4] = [
    "Sequence",
    "Fallback",
    "ReactiveSequence",
    "ReactiveFallback",
];

/// The document with the four renamed `Boxed…`, registered as their `ControlNode`s.
fn boxed(spec: &common::XmlSpec) -> Tree<Ctx> {
    let mut xml = spec.to_xml();
    for id in FOUR {
        xml = xml
            .replace(&format!("<{id} "), &format!("<Boxed{id} "))
            .replace(&format!("</{id}>"), &format!("</Boxed{id}>"));
    }
    let mut registry = xml_registry(spec);
    registry
        .register_control("BoxedSequence", &[], |_| {
            Ok(Box::<btcpp::Sequence>::default())
        })
        .register_control("BoxedFallback", &[], |_| {
            Ok(Box::<btcpp::Fallback>::default())
        })
        .register_control("BoxedReactiveSequence", &[], |_| {
            Ok(Box::new(btcpp::ReactiveSequence))
        })
        .register_control("BoxedReactiveFallback", &[], |_| {
            Ok(Box::new(btcpp::ReactiveFallback))
        });
    registry.load_tree(&xml).expect("loads")
}

/// Statuses, action halts and (when observed) every tick's record.
fn run(tree: Tree<Ctx>, ops: &[bool], observed: bool) -> (Vec<Status>, usize, TickTrace) {
    let clock = VirtualClock::new();
    let mut tree = tree.with_clock(clock.clone());
    let mut ctx = Ctx::default();
    let mut trace = TickTrace::default();
    let mut statuses = Vec::new();
    for (t, &tick) in ops.iter().enumerate() {
        ctx.tick = t;
        clock.advance(Duration::from_millis(100));
        match (tick, observed) {
            (true, true) => statuses.push(tree.tick_with(&mut ctx, &mut trace)),
            (true, false) => statuses.push(tree.tick(&mut ctx)),
            (false, true) => tree.halt_with(&mut ctx, &mut trace),
            (false, false) => tree.halt(&mut ctx),
        }
    }
    (statuses, ctx.halts, trace)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(300))]

    #[test]
    fn native_composites_tick_as_their_control_nodes(
        spec in xml_strategy(),
        ops in prop::collection::vec(prop::bool::weighted(0.92), 1..40),
    ) {
        let native = || xml_registry(&spec).load_tree(&spec.to_xml()).expect("loads");
        for observed in [false, true] {
            let (a, a_halts, a_trace) = run(native(), &ops, observed);
            let (b, b_halts, b_trace) = run(boxed(&spec), &ops, observed);
            prop_assert_eq!(&a, &b, "statuses, observed: {}", observed);
            prop_assert_eq!(a_halts, b_halts, "action halts, observed: {}", observed);
            prop_assert_eq!(a_trace.records(), b_trace.records());
        }
    }
}

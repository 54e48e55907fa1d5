//! The halt contract, property-tested over random trees and leaf scripts: a node that
//! returned Running and is then abandoned is halted exactly once, before the tick returns,
//! children before parents; a completed node is never halted; halting the tree halts
//! every running node.

mod common;

use bt_core::{Event, NodeId, Observer, Status, Tree, VirtualClock};
use common::{build, spec_strategy, xml_registry, xml_strategy, Ctx};
use proptest::prelude::*;
use std::collections::BTreeSet;
use std::time::Duration;

/// Checks the contract event by event.
struct Contract<'t> {
    parent: &'t [Option<NodeId>],
    is_action: &'t [bool],
    action_halts: usize,
    running: BTreeSet<NodeId>,
    ticked_running: BTreeSet<NodeId>,
    halts: usize,
    violations: Vec<String>,
}

impl Contract<'_> {
    fn is_ancestor(&self, a: NodeId, mut n: NodeId) -> bool {
        while let Some(p) = self.parent[n.index()] {
            if p == a {
                return true;
            }
            n = p;
        }
        false
    }
}

impl Observer for Contract<'_> {
    fn on_event(&mut self, event: &Event<'_>) {
        match *event {
            Event::TickStarted { .. } => self.ticked_running.clear(),
            Event::Ticked { node, status, .. } => {
                if status == Status::Running {
                    self.running.insert(node);
                    self.ticked_running.insert(node);
                } else {
                    self.running.remove(&node);
                    self.ticked_running.remove(&node);
                }
            }
            Event::Halted { node, .. } => {
                self.halts += 1;
                if self.is_action[node.index()] {
                    self.action_halts += 1;
                }
                if !self.running.remove(&node) {
                    self.violations
                        .push(format!("{node:?} halted but it was not running"));
                }
                self.ticked_running.remove(&node);
                if let Some(d) = self.running.iter().find(|&&d| self.is_ancestor(node, d)) {
                    self.violations.push(format!(
                        "{node:?} halted before its running descendant {d:?}"
                    ));
                }
            }
            Event::TickFinished { .. } => {
                // Every node still running must have been ticked (and returned Running)
                // in this tick; any other was abandoned without a halt.
                for n in &self.running {
                    if !self.ticked_running.contains(n) {
                        self.violations
                            .push(format!("{n:?} abandoned while running, never halted"));
                    }
                    // A running node under a parent that completed was abandoned too.
                    if let Some(p) = self.parent[n.index()] {
                        if !self.running.contains(&p) {
                            self.violations
                                .push(format!("{n:?} still running under {p:?}, which is not"));
                        }
                    }
                }
            }
            Event::StatusChanged { .. } => {}
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(1500))]

    #[test]
    fn abandoned_running_nodes_are_halted_exactly_once(
        spec in spec_strategy(),
        ops in prop::collection::vec(prop::bool::weighted(0.92), 1..40),
    ) {
        check_contract(Tree::new(build(&spec, &mut 0)).unwrap(), &ops)?;
    }

    /// The same contract for BT.CPP's and Nav2's nodes, which are `ControlNode`s: the
    /// engine keeps it whatever their tick logic does.
    #[test]
    fn control_nodes_keep_the_halt_contract(
        spec in xml_strategy(),
        ops in prop::collection::vec(prop::bool::weighted(0.92), 1..40),
    ) {
        let tree = xml_registry(&spec).load_tree(&spec.to_xml()).unwrap();
        check_contract(tree, &ops)?;
    }
}

fn check_contract(tree: Tree<Ctx>, ops: &[bool]) -> Result<(), TestCaseError> {
    {
        let clock = VirtualClock::new();
        let mut tree = tree.with_clock(clock.clone());
        let parent: Vec<_> = tree.ids().map(|id| tree.parent(id)).collect();
        let is_action: Vec<_> = tree
            .ids()
            .map(|id| tree.node_type(id) == Some(&bt_core::NodeType::Action))
            .collect();
        let mut contract = Contract {
            parent: &parent,
            is_action: &is_action,
            action_halts: 0,
            running: BTreeSet::new(),
            ticked_running: BTreeSet::new(),
            halts: 0,
            violations: Vec::new(),
        };
        let mut ctx = Ctx::default();
        for (t, tick) in ops.iter().enumerate() {
            ctx.tick = t;
            clock.advance(Duration::from_millis(100));
            if *tick {
                tree.tick_with(&mut ctx, &mut contract);
            } else {
                tree.halt_with(&mut ctx, &mut contract);
                prop_assert!(
                    contract.running.is_empty(),
                    "halt left {:?} running",
                    contract.running
                );
                prop_assert!(tree.ids().all(|id| tree.status(id).is_none()));
            }
            prop_assert!(
                contract.violations.is_empty(),
                "tick {}: {:?}",
                t,
                contract.violations
            );
            // The engine's own statuses agree with what the events said.
            for id in tree.ids() {
                prop_assert_eq!(
                    tree.status(id) == Some(Status::Running),
                    contract.running.contains(&id),
                    "status of {:?} disagrees with the events",
                    id
                );
            }
        }
        tree.halt_with(&mut ctx, &mut contract);
        prop_assert!(
            contract.violations.is_empty(),
            "final halt: {:?}",
            contract.violations
        );
        prop_assert!(contract.running.is_empty());
        // Every Halted event of an action is one on_halted call, and nothing else calls it.
        prop_assert_eq!(ctx.halts, contract.action_halts);
    }
    Ok(())
}

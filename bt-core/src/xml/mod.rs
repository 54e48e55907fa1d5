//! BehaviorTree.CPP v4 XML (`BTCPP_format="4"`): export any tree, import through a
//! `Registry` (feature `xml`, on by default).
//!
//! Built-in element names and their meaning here:
//!
//! | element | attributes | this engine |
//! |---|---|---|
//! | `ReactiveSequence` / `Sequence` | — | [`Node::reactive_sequence`](crate::Node::reactive_sequence) / [`Node::sequence_with_memory`](crate::Node::sequence_with_memory) |
//! | `ReactiveFallback` / `Fallback` | — | [`Node::reactive_fallback`](crate::Node::reactive_fallback) / [`Node::fallback_with_memory`](crate::Node::fallback_with_memory) |
//! | `Parallel` | `success_count` (−1: all), `failure_count` (default 1), `synchronise` (ours, default `true`) | [`Node::parallel`](crate::Node::parallel) |
//! | `Inverter`, `ForceSuccess`, `ForceFailure` | — | the decorators of the same name |
//! | `Repeat` | `num_cycles` ≥ 1 | [`Node::repeat`](crate::Node::repeat) (one child tick per tree tick, as py_trees) |
//! | `RetryUntilSuccessful` | `num_attempts` ≥ 1 | [`Node::retry`](crate::Node::retry) |
//! | `Timeout` | `msec` | [`Node::timeout`](crate::Node::timeout) |
//! | `RunOnce` | `then_skip="false"` | [`Node::run_once`](crate::Node::run_once) |
//! | `Guard` (ours) | `condition` (a registered condition ID) | [`Node::guard`](crate::Node::guard) |
//! | `SubTree` | `ID` | the named `BehaviorTree`, inlined |
//!
//! Leaves are written `<TypeId name="…"/>` (or `<Action ID="…"/>`, `<Condition ID="…"/>`)
//! and looked up in the `Registry`. BT.CPP's `SequenceWithMemory` (which does not restart
//! after a failure) and blackboard port remapping (`{key}`) are refused with a typed error
//! rather than silently given other semantics.

use crate::{NodeId, NodeType, SuccessThreshold, Tree};
use std::collections::BTreeMap;
use std::fmt::Write;

#[cfg(feature = "xml")]
mod load;
#[cfg(feature = "xml")]
pub use load::Registry;

/// Deepest element nesting accepted on import.
pub const MAX_XML_DEPTH: usize = 256;
/// Most nodes an import may produce (after inlining subtrees).
pub const MAX_XML_NODES: usize = 100_000;

/// The BT.CPP element name of a built-in node type (`None` for leaves).
pub(crate) fn builtin_id(kind: &NodeType) -> Option<&'static str> {
    Some(match kind {
        NodeType::Condition | NodeType::Action => return None,
        NodeType::Sequence { memory: true } => "Sequence",
        NodeType::Sequence { memory: false } => "ReactiveSequence",
        NodeType::Fallback { memory: true } => "Fallback",
        NodeType::Fallback { memory: false } => "ReactiveFallback",
        NodeType::Parallel(_) => "Parallel",
        NodeType::Inverter => "Inverter",
        NodeType::ForceSuccess => "ForceSuccess",
        NodeType::ForceFailure => "ForceFailure",
        NodeType::Repeat(_) => "Repeat",
        NodeType::Retry(_) => "RetryUntilSuccessful",
        NodeType::Timeout(_) => "Timeout",
        NodeType::RunOnce => "RunOnce",
        NodeType::Guard { .. } => "Guard",
    })
}

fn escape(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&apos;"),
            '\n' => out.push_str("&#10;"),
            '\t' => out.push_str("&#9;"),
            '\r' => out.push_str("&#13;"),
            c => out.push(c),
        }
    }
    out
}

impl<C> Tree<C> {
    /// The tree as a BehaviorTree.CPP v4 XML document with one `BehaviorTree` named
    /// `tree_id` and a `TreeNodesModel` declaring its leaves (so Groot2 opens it).
    /// Timeouts are written in whole milliseconds.
    ///
    /// ```
    /// use bt_core::{Node, Tree};
    /// let tree = Tree::new(Node::reactive_fallback("Task", vec![
    ///     Node::condition("Done?", |d: &bool| *d).with_id("Done"),
    /// ])).unwrap();
    /// let xml = tree.to_btcpp_xml("Main");
    /// assert!(xml.contains(r#"<ReactiveFallback name="Task">"#));
    /// # #[cfg(feature = "xml")] {
    /// // With the `xml` feature it loads back to the same tree.
    /// let mut registry = bt_core::Registry::new();
    /// registry.register_condition("Done", |d: &bool| *d);
    /// let again = registry.load_tree(&xml).unwrap();
    /// assert_eq!(again.to_btcpp_xml("Main"), xml);
    /// # }
    /// ```
    pub fn to_btcpp_xml(&self, tree_id: &str) -> String {
        let mut out = String::new();
        out.push_str("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
        let _ = writeln!(
            out,
            "<root BTCPP_format=\"4\" main_tree_to_execute=\"{}\">",
            escape(tree_id)
        );
        let _ = writeln!(out, "  <BehaviorTree ID=\"{}\">", escape(tree_id));
        self.write_xml_node(self.root(), 2, &mut out);
        out.push_str("  </BehaviorTree>\n");
        out.push_str("  <TreeNodesModel>\n");
        let mut leaves: BTreeMap<&str, &'static str> = BTreeMap::new();
        let mut guard = false;
        for id in self.ids() {
            match self.node_type(id) {
                Some(NodeType::Condition) => {
                    leaves.insert(self.type_id(id).unwrap_or_default(), "Condition");
                }
                Some(NodeType::Action) => {
                    leaves.insert(self.type_id(id).unwrap_or_default(), "Action");
                }
                Some(NodeType::Guard { .. }) => guard = true,
                _ => {}
            }
        }
        for (id, kind) in leaves {
            let _ = writeln!(out, "    <{kind} ID=\"{}\"/>", escape(id));
        }
        if guard {
            out.push_str("    <Decorator ID=\"Guard\">\n      <input_port name=\"condition\">ID of the condition re-checked every tick</input_port>\n    </Decorator>\n");
        }
        out.push_str("  </TreeNodesModel>\n</root>\n");
        out
    }

    fn write_xml_node(&self, id: NodeId, depth: usize, out: &mut String) {
        let indent = "  ".repeat(depth);
        let kind = self.node_type(id).cloned().unwrap_or(NodeType::Action);
        let element = self.type_id(id).unwrap_or("Leaf");
        let mut attrs = format!(" name=\"{}\"", escape(self.name(id).unwrap_or_default()));
        match &kind {
            NodeType::Parallel(p) => {
                let success = match p.success {
                    SuccessThreshold::All => -1,
                    SuccessThreshold::AtLeast(n) => n as i64,
                };
                let _ = write!(
                    attrs,
                    " success_count=\"{success}\" failure_count=\"{}\"",
                    p.failure_threshold
                );
                if !p.synchronise {
                    attrs.push_str(" synchronise=\"false\"");
                }
            }
            NodeType::Repeat(n) => {
                let _ = write!(attrs, " num_cycles=\"{n}\"");
            }
            NodeType::Retry(n) => {
                let _ = write!(attrs, " num_attempts=\"{n}\"");
            }
            NodeType::Timeout(d) => {
                let _ = write!(attrs, " msec=\"{}\"", d.as_millis());
            }
            NodeType::RunOnce => attrs.push_str(" then_skip=\"false\""),
            NodeType::Guard { condition } => {
                let _ = write!(attrs, " condition=\"{}\"", escape(condition));
            }
            _ => {}
        }
        let children = self.children(id);
        if children.is_empty() {
            let _ = writeln!(out, "{indent}<{element}{attrs}/>");
        } else {
            let _ = writeln!(out, "{indent}<{element}{attrs}>");
            for &child in children {
                self.write_xml_node(child, depth + 1, out);
            }
            let _ = writeln!(out, "{indent}</{element}>");
        }
    }
}

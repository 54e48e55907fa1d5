//! BehaviorTree.CPP v4 XML (`BTCPP_format="4"`): export any tree, import through a
//! `Registry` (feature `xml`, on by default).
//!
//! **Import** builds BT.CPP's built-ins with BT.CPP's semantics ([`crate::btcpp`], checked
//! against traces recorded from BehaviorTree.CPP itself), and leaves from the `Registry`;
//! a `SubTree` becomes a [`btcpp::SubTree`](crate::btcpp::SubTree) node above the tree it
//! names, with its own blackboard scope. Beyond BT.CPP: `Guard condition="ID"` is
//! [`Node::guard`](crate::Node::guard) over a registered condition. Every attribute is
//! either used or refused with a typed error naming its line and column: a port a node
//! does not have, a blackboard reference (`{key}`) and BT.CPP's scripting pre- and
//! post-conditions (`_skipIf`, `_while`, `_successIf`, `_failureIf`, `_onSuccess`,
//! `_onFailure`, `_onHalted`, `_post`) are refused, never ignored.
//!
//! **Export** ([`Tree::to_btcpp_xml`]) writes each node as its BT.CPP counterpart:
//!
//! | this engine | exported as | BT.CPP's behaviour differs where |
//! |---|---|---|
//! | reactive / memory Sequence, Fallback | `ReactiveSequence`, `Sequence`, `ReactiveFallback`, `Fallback` | — |
//! | Inverter, ForceSuccess, ForceFailure, RunOnce | same names (`then_skip="false"`) | — |
//! | Parallel | `Parallel success_count failure_count` | BT.CPP checks after each child and never re-ticks completed ones (an XML comment marks a py_trees `synchronise=False` policy) |
//! | Repeat, Retry | `Repeat num_cycles`, `RetryUntilSuccessful num_attempts` | BT.CPP restarts a child that completes a run begun on an earlier tick within the same tick |
//! | Timeout | `Timeout msec` (whole ms) | BT.CPP fails on the tick after the deadline without ticking the child |
//! | Guard | `ReactiveSequence` over the condition and the child | — (same ticks, halts and result) |
//! | [`ControlNode`](crate::ControlNode)s | their type ID with their [`attributes`](crate::ControlNode::attributes) | — |
//! | [`btcpp::SubTree`](crate::btcpp::SubTree) | `<SubTree ID … remapping/>`, the tree it names as a `BehaviorTree` of its own | — |
//! | scripted pre- and post-conditions | the same attributes | — |
//!
//! Leaves and custom nodes that are not BT.CPP built-ins are declared in the document's
//! `TreeNodesModel`, with the [`Port`]s they were registered with, so that Groot2 opens it
//! and shows their ports. A loaded tree exports under its own ID ([`Tree::tree_id`]) with
//! every port attribute it was written with: export → load → export is a fixed point.

use crate::{NodeId, NodeType, SuccessThreshold, Tree};
use std::collections::BTreeMap;
use std::fmt::Write;

#[cfg(feature = "xml")]
mod blackboard_nodes;
#[cfg(feature = "xml")]
mod document;
#[cfg(feature = "xml")]
mod load;
#[cfg(feature = "xml")]
mod ports;
#[cfg(feature = "xml")]
mod registered;
#[cfg(feature = "xml")]
pub use blackboard_nodes::PortMap;
#[cfg(feature = "xml")]
pub use load::Registry;
#[cfg(feature = "xml")]
pub use ports::{FromPort, Port, PortDirection, Ports};

/// Deepest element nesting accepted on import.
pub const MAX_XML_DEPTH: usize = 256;
/// Largest document loaded, as text or as each file (bytes): 16 MiB.
pub const MAX_XML_BYTES: usize = 16 << 20;
/// Most nodes an import may produce (after inlining subtrees).
pub const MAX_XML_NODES: usize = 100_000;

/// The ID a tree built in Rust is exported under (BT.CPP's customary main tree ID).
pub(crate) const MAIN_TREE: &str = "MainTree";

/// The BT.CPP element name of a built-in node type (`None` for leaves).
pub(crate) fn builtin_id(kind: &NodeType) -> Option<&'static str> {
    Some(match kind {
        NodeType::Condition | NodeType::Action | NodeType::Custom { .. } => return None,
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
        self.write_document(tree_id, false)
    }

    /// [`Tree::to_btcpp_xml`] under the tree's own ID ([`Tree::tree_id`]; `MainTree` for a
    /// tree built in Rust). A loaded tree exports with its IDs, its leaves' port
    /// attributes as they were written, and their declared ports in the `TreeNodesModel`,
    /// so that export → load → export is a fixed point.
    ///
    /// ```
    /// # #[cfg(feature = "xml")] {
    /// use bt_core::{Blackboard, Port, PortMap, Registry};
    /// let mut registry = Registry::<Blackboard>::new();
    /// registry.register_condition_with_ports(
    ///     "Near",
    ///     &[Port::input::<f64>("radius").with_default(0.5).describe("metres")],
    ///     |_: &Blackboard, _: &PortMap| true,
    /// );
    /// let tree = registry.load_tree(r#"<root BTCPP_format="4"><BehaviorTree ID="Approach">
    ///   <Near radius="0.2"/></BehaviorTree></root>"#).unwrap();
    /// let xml = tree.to_btcpp_document();
    /// assert!(xml.contains(r#"<BehaviorTree ID="Approach">"#));
    /// assert!(xml.contains(r#"<Near name="Near" radius="0.2"/>"#));
    /// assert!(xml.contains(r#"<input_port name="radius" type="double" default="0.5">metres</input_port>"#));
    /// assert_eq!(registry.load_tree(&xml).unwrap().to_btcpp_document(), xml);
    /// # }
    /// ```
    pub fn to_btcpp_document(&self) -> String {
        self.write_document(self.tree_id().unwrap_or(MAIN_TREE), false)
    }

    /// The document; `uids`: with BT.CPP's `_uid` on every node (its Groot2 publisher's
    /// form: uids are NodeIds + 1, in pre-order across subtrees, as BT.CPP numbers them).
    pub(crate) fn write_document(&self, tree_id: &str, uids: bool) -> String {
        let mut out = String::new();
        out.push_str("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
        let _ = writeln!(
            out,
            "<root BTCPP_format=\"4\" main_tree_to_execute=\"{}\">",
            escape(tree_id)
        );
        // SubTree nodes are written as references; each subtree once, after the main one.
        let mut pending = vec![(tree_id.to_string(), self.root())];
        let mut written: Vec<String> = Vec::new();
        while let Some((name, top)) = pending.pop() {
            if written.contains(&name) {
                continue;
            }
            let _ = writeln!(out, "  <BehaviorTree ID=\"{}\">", escape(&name));
            let mut subtrees = Vec::new();
            self.write_xml_node(top, 2, uids, &mut out, &mut subtrees);
            out.push_str("  </BehaviorTree>\n");
            written.push(name);
            pending.extend(subtrees.into_iter().rev());
        }
        out.push_str("  <TreeNodesModel>\n");
        let mut models: BTreeMap<&str, (&'static str, Option<NodeId>)> = BTreeMap::new();
        for id in self.ids() {
            let type_id = self.type_id(id).unwrap_or_default();
            let kind = match self.node_type(id) {
                Some(NodeType::Condition) => "Condition",
                Some(NodeType::Action) => "Action",
                Some(NodeType::Guard { condition }) => {
                    models.insert(condition.as_str(), ("Condition", None));
                    continue;
                }
                Some(k @ NodeType::Custom { .. })
                    if !crate::btcpp::BUILTIN_IDS.contains(&type_id) =>
                {
                    if k.is_leaf() {
                        "Action"
                    } else if k.is_decorator() {
                        "Decorator"
                    } else {
                        "Control"
                    }
                }
                _ => continue,
            };
            // The first node of a type speaks for its declared ports.
            models.entry(type_id).or_insert((kind, Some(id)));
        }
        for (type_id, (kind, node)) in models {
            let ports = self.declared_ports(node);
            if ports.is_empty() {
                let _ = writeln!(out, "    <{kind} ID=\"{}\"/>", escape(type_id));
                continue;
            }
            let _ = writeln!(out, "    <{kind} ID=\"{}\">", escape(type_id));
            out.push_str(&ports);
            let _ = writeln!(out, "    </{kind}>");
        }
        out.push_str("  </TreeNodesModel>\n</root>\n");
        out
    }

    /// Without the `xml` feature no node declares ports.
    #[cfg(not(feature = "xml"))]
    fn declared_ports(&self, _: Option<NodeId>) -> String {
        String::new()
    }

    /// A node type's declared ports as `TreeNodesModel` elements (BT.CPP's
    /// `<input_port name type default>description</input_port>`), one per line.
    #[cfg(feature = "xml")]
    fn declared_ports(&self, node: Option<NodeId>) -> String {
        let mut out = String::new();
        for port in node
            .and_then(|id| self.model(id))
            .map_or(&[][..], |m| &m.ports)
        {
            let element = match port.direction() {
                PortDirection::Input => "input_port",
                PortDirection::Output => "output_port",
                PortDirection::InOut => "inout_port",
            };
            let _ = write!(out, "      <{element} name=\"{}\"", escape(port.name()));
            if port.type_name() != ports::ANY_TYPE {
                let _ = write!(out, " type=\"{}\"", escape(port.type_name()));
            }
            if let Some(default) = port.default_value() {
                let _ = write!(out, " default=\"{}\"", escape(default));
            }
            match port.description() {
                Some(text) => {
                    let _ = writeln!(out, ">{}</{element}>", escape(text));
                }
                None => out.push_str("/>\n"),
            }
        }
        out
    }

    /// Writes a node and its subtree; a SubTree's body goes to `subtrees` (its ID and
    /// root) to be written as a `BehaviorTree` of its own.
    fn write_xml_node(
        &self,
        id: NodeId,
        depth: usize,
        uids: bool,
        out: &mut String,
        subtrees: &mut Vec<(String, NodeId)>,
    ) {
        let indent = "  ".repeat(depth);
        let kind = self.node_type(id).cloned().unwrap_or(NodeType::Action);
        let mut element = self.type_id(id).unwrap_or("Leaf");
        let mut attrs = format!(" name=\"{}\"", escape(self.name(id).unwrap_or_default()));
        let mut guard = None;
        let mut children = self.children(id);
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
                    let _ = writeln!(
                        out,
                        "{indent}<!-- py_trees' Parallel re-ticks completed children; BT.CPP's does not -->"
                    );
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
                // BT.CPP has no such decorator; a ReactiveSequence over the condition and
                // the child ticks, halts and fails exactly as the guard does.
                element = "ReactiveSequence";
                guard = Some(condition.as_str());
            }
            NodeType::Custom { attributes, .. } => {
                for (k, v) in attributes {
                    let _ = write!(attrs, " {}=\"{}\"", escape(k), escape(v));
                }
                if element == "SubTree" {
                    let sub = attributes
                        .iter()
                        .find(|(k, _)| k == "ID")
                        .map(|(_, v)| v.clone());
                    if let (Some(sub), [body]) = (sub, children) {
                        subtrees.push((sub, *body));
                        children = &[];
                    }
                }
            }
            _ => {}
        }
        // A loaded node's ports as they were written, where its type did not write them.
        let own = match &kind {
            NodeType::Custom { attributes, .. } => attributes.as_slice(),
            _ => &[],
        };
        for (k, v) in self.model(id).map_or(&[][..], |m| &m.attributes) {
            if !own.iter().any(|(o, _)| o == k) {
                let _ = write!(attrs, " {}=\"{}\"", escape(k), escape(v));
            }
        }
        for (k, v) in self.condition_attributes(id) {
            let _ = write!(attrs, " {}=\"{}\"", escape(k), escape(v));
        }
        if uids {
            let _ = write!(attrs, " _uid=\"{}\"", id.index() + 1);
        }
        if children.is_empty() {
            let _ = writeln!(out, "{indent}<{element}{attrs}/>");
        } else {
            let _ = writeln!(out, "{indent}<{element}{attrs}>");
            if let Some(condition) = guard {
                let c = escape(condition);
                let _ = writeln!(out, "{indent}  <{c} name=\"{c}\"/>");
            }
            for &child in children {
                self.write_xml_node(child, depth + 1, uids, out, subtrees);
            }
            let _ = writeln!(out, "{indent}</{element}>");
        }
    }
}

//! Pictures of a tree: text with statuses (like py_trees' `unicode_tree`) and Graphviz DOT.

use crate::{NodeId, NodeType, Status, Tree};
use std::fmt::Write;

/// Character set for [`Tree::render_text`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Symbols {
    /// `✓ ✕ * -`, as py_trees' `unicode_tree`.
    Unicode,
    /// `o x * -`, as py_trees' `ascii_tree`.
    Ascii,
}

fn node_symbol(kind: &NodeType, type_id: &str) -> &'static str {
    // py_trees 2.6 display symbols; BT.CPP's composites by their element names.
    if let NodeType::Custom { .. } = kind {
        match type_id {
            "Sequence" | "SequenceWithMemory" => return "{-}",
            "ReactiveSequence" => return "[-]",
            "Fallback" => return "{o}",
            "ReactiveFallback" => return "[o]",
            "Parallel" | "ParallelAll" => return "/_/",
            _ => {}
        }
    }
    match kind {
        NodeType::Sequence { memory: true } => "{-}",
        NodeType::Sequence { memory: false } => "[-]",
        NodeType::Fallback { memory: true } => "{o}",
        NodeType::Fallback { memory: false } => "[o]",
        NodeType::Parallel(_) => "/_/",
        NodeType::Condition | NodeType::Action => "-->",
        k if k.is_leaf() => "-->",
        NodeType::Custom { .. } if !kind.is_decorator() => "[+]",
        _ => "-^-",
    }
}

fn status_symbol(status: Option<Status>, symbols: Symbols) -> &'static str {
    match (status, symbols) {
        (Some(Status::Success), Symbols::Unicode) => "✓",
        (Some(Status::Failure), Symbols::Unicode) => "✕",
        (Some(Status::Success), Symbols::Ascii) => "o",
        (Some(Status::Failure), Symbols::Ascii) => "x",
        (Some(Status::Running), _) => "*",
        (Some(Status::Skipped), _) => "~",
        (None, _) => "-",
    }
}

impl<C> Tree<C> {
    /// The tree as indented text with each node's status, one node per line, e.g.
    ///
    /// ```text
    /// [o] Task [*]
    ///     --> ObjectAtTarget? [✕]
    ///     [-] Manipulate [*]
    /// ```
    pub fn render_text(&self, symbols: Symbols) -> String {
        let mut out = String::new();
        self.render_node(self.root(), 0, symbols, &mut out);
        out
    }

    /// The tree as indented text without statuses: its structure alone.
    pub fn render_structure(&self) -> String {
        let mut out = String::new();
        for (id, depth) in self.depth_first() {
            let kind = &self.meta_kind(id);
            let _ = writeln!(
                out,
                "{}{} {}",
                "    ".repeat(depth),
                node_symbol(kind, self.type_id(id).unwrap_or_default()),
                self.name(id).unwrap_or_default()
            );
        }
        out
    }

    fn meta_kind(&self, id: NodeId) -> NodeType {
        self.node_type(id).cloned().unwrap_or(NodeType::Action)
    }

    fn render_node(&self, id: NodeId, depth: usize, symbols: Symbols, out: &mut String) {
        let kind = self.meta_kind(id);
        let _ = writeln!(
            out,
            "{}{} {} [{}]",
            "    ".repeat(depth),
            node_symbol(&kind, self.type_id(id).unwrap_or_default()),
            self.name(id).unwrap_or_default(),
            status_symbol(self.status(id), symbols)
        );
        for &child in self.children(id) {
            self.render_node(child, depth + 1, symbols, out);
        }
    }

    /// Every node with its depth, in pre-order.
    pub fn depth_first(&self) -> Vec<(NodeId, usize)> {
        let mut out = Vec::with_capacity(self.len());
        let mut stack = vec![(self.root(), 0)];
        while let Some((id, depth)) = stack.pop() {
            out.push((id, depth));
            for &child in self.children(id).iter().rev() {
                stack.push((child, depth + 1));
            }
        }
        out
    }

    /// The tree as Graphviz DOT, coloured as the paper's Fig. 6: Fallback cyan, Sequence
    /// orange, Condition light grey, Action dark grey (Parallel gold, decorators white).
    /// Running nodes get a thick blue border, failed ones red, succeeded ones green.
    ///
    /// ```
    /// use bt_core::{Node, Tree};
    /// let tree = Tree::new(Node::reactive_fallback("Task", vec![
    ///     Node::condition("Done?", |_: &()| false),
    /// ])).unwrap();
    /// let dot = tree.to_dot();
    /// assert!(dot.starts_with("digraph"));
    /// assert!(dot.contains("fillcolor=cyan"));
    /// ```
    pub fn to_dot(&self) -> String {
        let mut out = String::from(
            "digraph behavior_tree {\n  graph [ordering=out];\n  node [fontname=\"Helvetica\", style=filled];\n",
        );
        for id in self.ids() {
            let kind = self.meta_kind(id);
            let (shape, fill, font) = match kind {
                NodeType::Fallback { .. } => ("box", "cyan", "black"),
                NodeType::Sequence { .. } => ("box", "orange", "black"),
                NodeType::Parallel(_) => ("parallelogram", "gold", "black"),
                NodeType::Condition => ("ellipse", "lightgray", "black"),
                NodeType::Action => ("box", "gray40", "white"),
                _ => ("ellipse", "white", "black"),
            };
            let mut label = dot_escape(self.name(id).unwrap_or_default());
            match kind {
                NodeType::Sequence { memory: true } | NodeType::Fallback { memory: true } => {
                    label.push_str("\\n(memory)")
                }
                NodeType::Sequence { memory: false } => label = format!("→ {label}"),
                NodeType::Fallback { memory: false } => label = format!("? {label}"),
                _ => {}
            }
            let border = match self.status(id) {
                Some(Status::Running) => ", color=blue, penwidth=3",
                Some(Status::Failure) => ", color=red, penwidth=2",
                Some(Status::Success) => ", color=darkgreen, penwidth=2",
                Some(Status::Skipped) => ", color=gray60, style=\"filled,dashed\"",
                None => "",
            };
            let _ = writeln!(
                out,
                "  n{} [label=\"{}\", shape={shape}, fillcolor={fill}, fontcolor={font}{border}];",
                id.0, label
            );
        }
        for id in self.ids() {
            for child in self.children(id) {
                let _ = writeln!(out, "  n{} -> n{};", id.0, child.0);
            }
        }
        out.push_str("}\n");
        out
    }
}

fn dot_escape(s: &str) -> String {
    s.replace('\\', "\\\\").replace('"', "\\\"")
}

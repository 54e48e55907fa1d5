//! Import: BT.CPP v4 XML into a tree over your context, through a [`Registry`] of leaves.

use super::{Ports, MAX_XML_DEPTH, MAX_XML_NODES};
use crate::node::ConditionFn;
use crate::{btcpp, Action, Error, Node, Status, Tree};
use std::collections::HashMap;
use std::time::Duration;

type ConditionFactory<C> = Box<dyn Fn() -> ConditionFn<C> + Send>;
type ControlFactory<C> =
    Box<dyn Fn(&Ports<'_>) -> Result<Box<dyn crate::ControlNode<C>>, Error> + Send>;
type ActionFactory<C> = Box<dyn Fn() -> Box<dyn Action<C> + Send> + Send>;
/// An action's factory, and whether its leaves hold a completed status (BT.CPP's
/// `StatefulActionNode`).
type ActionEntry<C> = (ActionFactory<C>, bool);

/// Maps leaf type IDs to builders, so BehaviorTree.CPP XML can be loaded into a tree over
/// your context type `C`. Built-in control nodes and decorators need no registration.
///
/// ```
/// use bt_core::{Registry, Status};
///
/// let xml = r#"<root BTCPP_format="4">
///   <BehaviorTree ID="Main">
///     <ReactiveSequence name="Go">
///       <BatteryOk name="BatteryOk?"/>
///       <Drive name="Drive!"/>
///     </ReactiveSequence>
///   </BehaviorTree>
/// </root>"#;
/// let mut registry = Registry::new();
/// registry
///     .register_condition("BatteryOk", |level: &f64| *level > 0.2)
///     .register_action_fn("Drive", |_: &mut f64| Status::Running);
/// let mut tree = registry.load_tree(xml).unwrap();
/// assert_eq!(tree.tick(&mut 0.9), Status::Running);
///
/// let err = Registry::<f64>::new().load_tree(xml).err().unwrap();
/// assert_eq!(err.to_string(), "unknown node 'BatteryOk' at 4:7: register it in the Registry");
/// ```
pub struct Registry<C> {
    conditions: HashMap<String, ConditionFactory<C>>,
    actions: HashMap<String, ActionEntry<C>>,
    controls: HashMap<String, (Vec<&'static str>, ControlFactory<C>)>,
}

impl<C> Default for Registry<C> {
    fn default() -> Self {
        Registry {
            conditions: HashMap::new(),
            actions: HashMap::new(),
            controls: HashMap::new(),
        }
    }
}

struct Loader<'r, 'x, 'i, C> {
    registry: &'r Registry<C>,
    doc: &'x roxmltree::Document<'i>,
    trees: HashMap<&'x str, roxmltree::Node<'x, 'i>>,
    subtree_stack: Vec<&'x str>,
    nodes: usize,
}

impl<C: 'static> Registry<C> {
    /// An empty registry (built-in nodes only).
    pub fn new() -> Self {
        Self::default()
    }

    /// Registers a condition leaf under `id`. Built-in element names take precedence.
    pub fn register_condition(
        &mut self,
        id: impl Into<String>,
        f: impl Fn(&C) -> bool + Clone + Send + 'static,
    ) -> &mut Self {
        self.conditions
            .insert(id.into(), Box::new(move || Box::new(f.clone())));
        self
    }

    /// Registers an action leaf under `id`; `factory` makes a fresh action per node.
    pub fn register_action<A: Action<C> + Send + 'static>(
        &mut self,
        id: impl Into<String>,
        factory: impl Fn() -> A + Send + 'static,
    ) -> &mut Self {
        self.actions
            .insert(id.into(), (Box::new(move || Box::new(factory())), true));
        self
    }

    /// Registers a closure action (called on every tick) under `id`.
    pub fn register_action_fn(
        &mut self,
        id: impl Into<String>,
        f: impl FnMut(&mut C) -> Status + Clone + Send + 'static,
    ) -> &mut Self {
        self.actions.insert(
            id.into(),
            (
                Box::new(move || Box::new(crate::node::FnAction(f.clone()))),
                false,
            ),
        );
        self
    }

    /// Registers a control node, decorator or leaf with its own tick logic (a
    /// [`ControlNode`](crate::ControlNode)) under `id`, with the ports (attributes) it
    /// reads: `factory` builds a fresh node per element from their values. Any other
    /// attribute is refused; the node's child count is checked at load. BT.CPP's
    /// built-in element names take precedence.
    pub fn register_control(
        &mut self,
        id: impl Into<String>,
        ports: &[&'static str],
        factory: impl Fn(&Ports<'_>) -> Result<Box<dyn crate::ControlNode<C>>, Error> + Send + 'static,
    ) -> &mut Self {
        self.controls
            .insert(id.into(), (ports.to_vec(), Box::new(factory)));
        self
    }

    /// `true` if `id` is registered (condition, action or control node).
    pub fn contains(&self, id: &str) -> bool {
        self.conditions.contains_key(id)
            || self.actions.contains_key(id)
            || self.controls.contains_key(id)
    }

    /// Parses a BehaviorTree.CPP v4 document into the description of its main tree.
    pub fn load(&self, xml: &str) -> Result<Node<C>, Error> {
        let options = roxmltree::ParsingOptions {
            allow_dtd: false,
            ..roxmltree::ParsingOptions::default()
        };
        let doc = roxmltree::Document::parse_with_options(xml, options).map_err(|e| {
            let pos = e.pos();
            Error::MalformedXml {
                line: pos.row,
                column: pos.col,
                message: e.to_string(),
            }
        })?;
        let root = doc.root_element();
        let at = |n: roxmltree::Node| {
            let p = doc.text_pos_at(n.range().start);
            (p.row, p.col)
        };
        let invalid = |n: roxmltree::Node, message: String| {
            let (line, column) = at(n);
            Error::InvalidXml {
                line,
                column,
                message,
            }
        };
        if root.tag_name().name() != "root" {
            return Err(invalid(
                root,
                format!(
                    "the document element is <{}>, expected <root>",
                    root.tag_name().name()
                ),
            ));
        }
        if let Some(format) = root.attribute("BTCPP_format") {
            if format.trim() != "4" {
                return Err(invalid(
                    root,
                    format!("BTCPP_format=\"{format}\" is not supported, only \"4\""),
                ));
            }
        }
        let mut trees = HashMap::new();
        let mut order = Vec::new();
        for t in root
            .children()
            .filter(|n| n.is_element() && n.tag_name().name() == "BehaviorTree")
        {
            let id = t
                .attribute("ID")
                .ok_or_else(|| invalid(t, "<BehaviorTree> without an ID".into()))?;
            if trees.insert(id, t).is_some() {
                return Err(invalid(t, format!("two BehaviorTrees with ID \"{id}\"")));
            }
            order.push(id);
        }
        let main = match root.attribute("main_tree_to_execute") {
            Some(id) => *trees.get_key_value(id).map(|(k, _)| k).ok_or_else(|| {
                invalid(
                    root,
                    format!("main_tree_to_execute=\"{id}\" names no BehaviorTree"),
                )
            })?,
            None => match order.as_slice() {
                [only] => only,
                [] => return Err(invalid(root, "the document has no <BehaviorTree>".into())),
                _ => {
                    return Err(invalid(
                        root,
                        "several BehaviorTrees and no main_tree_to_execute".into(),
                    ))
                }
            },
        };
        let mut loader = Loader {
            registry: self,
            doc: &doc,
            trees,
            subtree_stack: Vec::new(),
            nodes: 0,
        };
        loader.behavior_tree(main, 0)
    }

    /// [`Registry::load`] and [`Tree::new`] in one.
    pub fn load_tree(&self, xml: &str) -> Result<Tree<C>, Error> {
        Tree::new(self.load(xml)?)
    }
}

impl<'x, 'i, C: 'static> Loader<'_, 'x, 'i, C> {
    fn pos(&self, n: roxmltree::Node) -> (u32, u32) {
        let p = self.doc.text_pos_at(n.range().start);
        (p.row, p.col)
    }

    fn invalid(&self, n: roxmltree::Node, message: String) -> Error {
        let (line, column) = self.pos(n);
        Error::InvalidXml {
            line,
            column,
            message,
        }
    }

    fn behavior_tree(&mut self, id: &'x str, depth: usize) -> Result<Node<C>, Error> {
        let Some(&tree) = self.trees.get(id) else {
            return Err(Error::InvalidXml {
                line: 0,
                column: 0,
                message: format!("no BehaviorTree with ID \"{id}\""),
            });
        };
        let children: Vec<_> = tree.children().filter(|n| n.is_element()).collect();
        if children.len() != 1 {
            let (line, column) = self.pos(tree);
            return Err(Error::ChildCount {
                id: format!("BehaviorTree {id}"),
                expected: "exactly 1",
                found: children.len(),
                line,
                column,
            });
        }
        self.subtree_stack.push(id);
        let node = self.element(children[0], depth + 1);
        self.subtree_stack.pop();
        node
    }

    fn element(&mut self, n: roxmltree::Node<'x, 'i>, depth: usize) -> Result<Node<C>, Error> {
        if depth > MAX_XML_DEPTH {
            return Err(self.invalid(n, format!("nesting deeper than {MAX_XML_DEPTH} levels")));
        }
        self.nodes += 1;
        if self.nodes > MAX_XML_NODES {
            return Err(self.invalid(n, format!("more than {MAX_XML_NODES} nodes")));
        }
        let tag = n.tag_name().name();
        // `<Action ID="X"/>`, `<Condition ID="X"/>`, `<Control ID="X">`, `<Decorator ID="X">`
        let generic = matches!(
            tag,
            "Action" | "Condition" | "Control" | "Decorator" | "SubTree"
        );
        let id: &'x str = if generic {
            n.attribute("ID")
                .ok_or_else(|| self.bad_attr(n, tag, "ID", "is missing"))?
        } else {
            tag
        };
        for a in n.attributes() {
            if a.value().trim_start().starts_with('{') && a.name() != "name" {
                return Err(self.bad_attr(
                    n,
                    id,
                    a.name(),
                    "is a blackboard reference ({key}); use the context type instead",
                ));
            }
            if a.name().starts_with('_') && !(tag == "SubTree" && a.name() == "_autoremap") {
                return Err(self.bad_attr(
                    n,
                    id,
                    a.name(),
                    "is a BT.CPP scripting pre/post-condition, which this engine does not implement",
                ));
            }
        }
        let name = n.attribute("name").unwrap_or(id).to_string();
        let kids: Vec<_> = n.children().filter(|c| c.is_element()).collect();

        if tag == "SubTree" {
            self.expect_attributes(n, id, &["ID", "name", "_autoremap"])?;
            self.expect_children(n, id, &kids, Arity::None)?;
            if self.subtree_stack.contains(&id) {
                return Err(self.invalid(n, format!("SubTree \"{id}\" includes itself")));
            }
            return self.behavior_tree(id, depth);
        }
        if let Some(node) = self.builtin(n, id, name.clone(), &kids, depth)? {
            return Ok(node);
        }
        if let Some((ports, factory)) = self.registry.controls.get(id) {
            let mut allowed = vec!["ID", "name"];
            allowed.extend_from_slice(ports);
            self.expect_attributes(n, id, &allowed)?;
            let (line, column) = self.pos(n);
            let values = n.attributes().map(|a| (a.name(), a.value())).collect();
            let node = factory(&Ports {
                id,
                values,
                line,
                column,
            })?;
            let accepts = node.child_count();
            if !accepts.contains(&kids.len()) {
                return Err(Error::ChildCount {
                    id: id.into(),
                    expected: describe(&accepts),
                    found: kids.len(),
                    line,
                    column,
                });
            }
            let children = kids
                .iter()
                .map(|&k| self.element(k, depth + 1))
                .collect::<Result<Vec<_>, _>>()?;
            return Ok(Node::boxed_control(name, id, node, children));
        }
        let want_condition = tag != "Action";
        let want_action = tag != "Condition";
        let node = match (
            self.registry.conditions.get(id).filter(|_| want_condition),
            self.registry.actions.get(id).filter(|_| want_action),
        ) {
            (Some(make), _) => Node::boxed_condition(name, make()),
            (None, Some((make, hold))) => {
                let node = Node::boxed_action(name, make());
                if *hold {
                    node.holding_result()
                } else {
                    node
                }
            }
            (None, None) => {
                let (line, column) = self.pos(n);
                return Err(Error::UnknownNode {
                    id: id.into(),
                    line,
                    column,
                });
            }
        };
        self.expect_attributes(n, id, &["ID", "name"])?;
        self.expect_children(n, id, &kids, Arity::None)?;
        Ok(node.with_id(id))
    }

    /// A BT.CPP built-in with BT.CPP's semantics ([`crate::btcpp`]), or `None` if `id`
    /// is not one. (py_trees' nodes keep completed children's statuses, which BT.CPP's
    /// actions would then hold: the two families are not mixed.)
    fn builtin(
        &mut self,
        n: roxmltree::Node<'x, 'i>,
        id: &str,
        name: String,
        kids: &[roxmltree::Node<'x, 'i>],
        depth: usize,
    ) -> Result<Option<Node<C>>, Error> {
        let (ports, arity): (&[&str], Arity) = match id {
            "Sequence" | "ReactiveSequence" | "SequenceWithMemory" | "Fallback"
            | "ReactiveFallback" => (&[], Arity::AtLeastOne),
            "Parallel" => (&["success_count", "failure_count"], Arity::AtLeastOne),
            "ParallelAll" => (&["max_failures"], Arity::AtLeastOne),
            "IfThenElse" | "WhileDoElse" => (&[], Arity::TwoOrThree),
            "Inverter" | "ForceSuccess" | "ForceFailure" | "KeepRunningUntilFailure" => {
                (&[], Arity::One)
            }
            "Repeat" => (&["num_cycles"], Arity::One),
            "RetryUntilSuccessful" => (&["num_attempts"], Arity::One),
            "RunOnce" => (&["then_skip"], Arity::One),
            "Timeout" => (&["msec"], Arity::One),
            "Delay" => (&["delay_msec"], Arity::One),
            "Guard" => (&["condition"], Arity::One),
            "AlwaysSuccess" | "AlwaysFailure" => (&[], Arity::None),
            "Sleep" => (&["msec"], Arity::None),
            _ => return Ok(None),
        };
        let mut allowed = vec!["ID", "name"];
        allowed.extend_from_slice(ports);
        self.expect_attributes(n, id, &allowed)?;
        self.expect_children(n, id, kids, arity)?;
        let mut children = kids
            .iter()
            .map(|&k| self.element(k, depth + 1))
            .collect::<Result<Vec<_>, _>>()?;
        let count = children.len();
        let custom = |node: Box<dyn crate::ControlNode<C>>, children: Vec<Node<C>>| {
            Node::boxed_control(name.clone(), id, node, children)
        };
        let node = match id {
            "Sequence" => custom(Box::<btcpp::Sequence>::default(), children),
            "ReactiveSequence" => custom(Box::new(btcpp::ReactiveSequence), children),
            "Fallback" => custom(Box::<btcpp::Fallback>::default(), children),
            "ReactiveFallback" => custom(Box::new(btcpp::ReactiveFallback), children),
            "SequenceWithMemory" => custom(Box::<btcpp::SequenceWithMemory>::default(), children),
            "Parallel" => {
                let success = self.int_attr(n, id, "success_count", Some(-1))?;
                let failure = self.int_attr(n, id, "failure_count", Some(1))?;
                for (port, t) in [("success_count", success), ("failure_count", failure)] {
                    if t == 0 || t > count as i64 || t < -(count as i64) - 1 {
                        return Err(self.bad_attr(n, id, port, &format!(
                            "{t} is impossible with {count} children (1..={count}, or -1 for all, -2 all but one, ...)"
                        )));
                    }
                }
                custom(Box::new(btcpp::Parallel::new(success, failure)), children)
            }
            "ParallelAll" => {
                let max = self.int_attr(n, id, "max_failures", Some(1))?;
                if max > count as i64 || max < -(count as i64) - 1 {
                    return Err(self.bad_attr(
                        n,
                        id,
                        "max_failures",
                        &format!("{max} is impossible with {count} children"),
                    ));
                }
                custom(Box::new(btcpp::ParallelAll::new(max)), children)
            }
            "IfThenElse" => custom(Box::<btcpp::IfThenElse>::default(), children),
            "WhileDoElse" => custom(Box::new(btcpp::WhileDoElse), children),
            "AlwaysSuccess" => custom(Box::new(btcpp::Always(Status::Success)), children),
            "AlwaysFailure" => custom(Box::new(btcpp::Always(Status::Failure)), children),
            "Sleep" => {
                let d = self.msec_attr(n, id, "msec")?;
                custom(Box::new(btcpp::Sleep::new(d)), children)
            }
            _ => {
                let child = children.pop().expect("arity checked");
                match id {
                    "Inverter" => custom(Box::new(btcpp::Inverter), vec![child]),
                    "ForceSuccess" => custom(Box::new(btcpp::ForceSuccess), vec![child]),
                    "ForceFailure" => custom(Box::new(btcpp::ForceFailure), vec![child]),
                    "KeepRunningUntilFailure" => {
                        custom(Box::new(btcpp::KeepRunningUntilFailure), vec![child])
                    }
                    "Repeat" => {
                        let n_ = self.cycles_attr(n, id, "num_cycles")?;
                        custom(Box::new(btcpp::Repeat::new(n_)), vec![child])
                    }
                    "RetryUntilSuccessful" => {
                        let n_ = self.cycles_attr(n, id, "num_attempts")?;
                        custom(Box::new(btcpp::RetryUntilSuccessful::new(n_)), vec![child])
                    }
                    "Timeout" => {
                        let d = self.msec_attr(n, id, "msec")?;
                        custom(Box::new(btcpp::Timeout::new(d)), vec![child])
                    }
                    "Delay" => {
                        let d = self.msec_attr(n, id, "delay_msec")?;
                        custom(Box::new(btcpp::Delay::new(d)), vec![child])
                    }
                    "RunOnce" => {
                        let skip = self.bool_attr(n, id, "then_skip", true)?;
                        custom(Box::new(btcpp::RunOnce::new(skip)), vec![child])
                    }
                    _ => {
                        let cond_id = n
                            .attribute("condition")
                            .ok_or_else(|| self.bad_attr(n, id, "condition", "is missing"))?;
                        let factory = self.registry.conditions.get(cond_id).ok_or_else(|| {
                            self.bad_attr(n, id, "condition", "names no registered condition")
                        })?;
                        Node::guard(name, cond_id, factory(), child)
                    }
                }
            }
        };
        Ok(Some(node))
    }

    /// Refuses any attribute not in `allowed`: one that changes behaviour must never be
    /// ignored.
    fn expect_attributes(
        &self,
        n: roxmltree::Node,
        id: &str,
        allowed: &[&str],
    ) -> Result<(), Error> {
        match n.attributes().find(|a| !allowed.contains(&a.name())) {
            None => Ok(()),
            Some(a) => Err(self.bad_attr(
                n,
                id,
                a.name(),
                &format!(
                    "is not a port of {id} (its ports: {})",
                    port_list(&allowed[2..])
                ),
            )),
        }
    }

    fn expect_children(
        &self,
        n: roxmltree::Node,
        id: &str,
        kids: &[roxmltree::Node],
        arity: Arity,
    ) -> Result<(), Error> {
        let (ok, expected) = match arity {
            Arity::None => (kids.is_empty(), "none"),
            Arity::One => (kids.len() == 1, "exactly 1"),
            Arity::TwoOrThree => ((2..=3).contains(&kids.len()), "2 or 3"),
            Arity::AtLeastOne => (!kids.is_empty(), "at least 1"),
        };
        if ok {
            return Ok(());
        }
        let (line, column) = self.pos(n);
        Err(Error::ChildCount {
            id: id.into(),
            expected,
            found: kids.len(),
            line,
            column,
        })
    }

    fn bad_attr(&self, n: roxmltree::Node, id: &str, attribute: &str, problem: &str) -> Error {
        let (line, column) = self.pos(n);
        Error::BadAttribute {
            id: id.into(),
            attribute: attribute.into(),
            problem: problem.into(),
            line,
            column,
        }
    }

    fn int_attr(
        &self,
        n: roxmltree::Node,
        id: &str,
        attribute: &str,
        default: Option<i64>,
    ) -> Result<i64, Error> {
        match (n.attribute(attribute), default) {
            (Some(v), _) => v.trim().parse::<i64>().map_err(|_| {
                self.bad_attr(n, id, attribute, &format!("\"{v}\" is not an integer"))
            }),
            (None, Some(d)) => Ok(d),
            (None, None) => Err(self.bad_attr(n, id, attribute, "is missing")),
        }
    }

    /// A count from 1, or −1 for "forever" (BT.CPP's `num_cycles`, `num_attempts`).
    fn cycles_attr(&self, n: roxmltree::Node, id: &str, attribute: &str) -> Result<i64, Error> {
        match self.int_attr(n, id, attribute, None)? {
            v if v >= 1 || v == -1 => Ok(v),
            v => Err(self.bad_attr(
                n,
                id,
                attribute,
                &format!("{v} is not a count from 1 (or -1: forever)"),
            )),
        }
    }

    fn msec_attr(&self, n: roxmltree::Node, id: &str, attribute: &str) -> Result<Duration, Error> {
        match self.int_attr(n, id, attribute, None)? {
            ms if ms >= 0 => Ok(Duration::from_millis(ms as u64)),
            _ => Err(self.bad_attr(n, id, attribute, "must not be negative")),
        }
    }

    fn bool_attr(
        &self,
        n: roxmltree::Node,
        id: &str,
        attribute: &str,
        default: bool,
    ) -> Result<bool, Error> {
        match n.attribute(attribute).map(str::trim) {
            None => Ok(default),
            Some("true") | Some("1") => Ok(true),
            Some("false") | Some("0") => Ok(false),
            Some(v) => Err(self.bad_attr(n, id, attribute, &format!("\"{v}\" is not true/false"))),
        }
    }
}

#[derive(Clone, Copy)]
enum Arity {
    None,
    One,
    TwoOrThree,
    AtLeastOne,
}

fn describe(range: &std::ops::RangeInclusive<usize>) -> &'static str {
    match (*range.start(), *range.end()) {
        (0, 0) => "none",
        (1, 1) => "exactly 1",
        (2, 2) => "exactly 2",
        (2, 3) => "2 or 3",
        (1, usize::MAX) => "at least 1",
        (2, usize::MAX) => "at least 2",
        _ => "another number (see the node's child_count)",
    }
}

fn port_list(ports: &[&str]) -> String {
    if ports.is_empty() {
        "none".into()
    } else {
        ports.join(", ")
    }
}

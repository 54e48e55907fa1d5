//! Import: BT.CPP v4 XML into a tree over your context, through a [`Registry`] of leaves.

use super::{MAX_XML_DEPTH, MAX_XML_NODES};
use crate::node::ConditionFn;
use crate::{Action, Error, Node, ParallelPolicy, Status, SuccessThreshold, Tree};
use std::collections::HashMap;
use std::time::Duration;

type ConditionFactory<C> = Box<dyn Fn() -> ConditionFn<C> + Send>;
type ActionFactory<C> = Box<dyn Fn() -> Box<dyn Action<C> + Send> + Send>;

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
    actions: HashMap<String, ActionFactory<C>>,
}

impl<C> Default for Registry<C> {
    fn default() -> Self {
        Registry {
            conditions: HashMap::new(),
            actions: HashMap::new(),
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
            .insert(id.into(), Box::new(move || Box::new(factory())));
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
            Box::new(move || Box::new(crate::node::FnAction(f.clone()))),
        );
        self
    }

    /// `true` if `id` is registered as a condition or an action.
    pub fn contains(&self, id: &str) -> bool {
        self.conditions.contains_key(id) || self.actions.contains_key(id)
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
        }
        let name = n.attribute("name").unwrap_or(id).to_string();
        let kids: Vec<_> = n.children().filter(|c| c.is_element()).collect();

        if tag == "SubTree" {
            self.expect_children(n, id, &kids, Arity::None)?;
            if self.subtree_stack.contains(&id) {
                return Err(self.invalid(n, format!("SubTree \"{id}\" includes itself")));
            }
            return self.behavior_tree(id, depth);
        }

        let composite = |this: &mut Self, kids: &[roxmltree::Node<'x, 'i>]| {
            this.expect_children(n, id, kids, Arity::AtLeastOne)?;
            kids.iter()
                .map(|&k| this.element(k, depth + 1))
                .collect::<Result<Vec<_>, _>>()
        };
        let node = match id {
            "Sequence" => Node::sequence_with_memory(name, composite(self, &kids)?),
            "ReactiveSequence" => Node::reactive_sequence(name, composite(self, &kids)?),
            "Fallback" => Node::fallback_with_memory(name, composite(self, &kids)?),
            "ReactiveFallback" => Node::reactive_fallback(name, composite(self, &kids)?),
            "SequenceWithMemory" => {
                let (line, column) = self.pos(n);
                return Err(Error::UnsupportedNode {
                    id: id.into(),
                    reason: "BT.CPP's SequenceWithMemory does not restart after a failure, which py_trees has no node for; use Sequence (py_trees' memory sequence)",
                    line,
                    column,
                });
            }
            "Parallel" => {
                let children = composite(self, &kids)?;
                let count = children.len() as i64;
                let resolve = |v: i64| if v < 0 { count + v + 1 } else { v };
                let success = self.int_attr(n, id, "success_count", Some(-1))?;
                let failure = self.int_attr(n, id, "failure_count", Some(1))?;
                let synchronise = self.bool_attr(n, id, "synchronise", true)?;
                let success = if success == -1 {
                    SuccessThreshold::All
                } else {
                    SuccessThreshold::AtLeast(resolve(success).max(0) as usize)
                };
                let policy = ParallelPolicy {
                    success,
                    failure_threshold: resolve(failure).max(0) as usize,
                    synchronise,
                };
                Node::parallel(name, policy, children)
            }
            "Inverter"
            | "ForceSuccess"
            | "ForceFailure"
            | "Repeat"
            | "RetryUntilSuccessful"
            | "Timeout"
            | "RunOnce"
            | "Guard" => {
                self.expect_children(n, id, &kids, Arity::One)?;
                let child = self.element(kids[0], depth + 1)?;
                match id {
                    "Inverter" => Node::inverter(name, child),
                    "ForceSuccess" => Node::force_success(name, child),
                    "ForceFailure" => Node::force_failure(name, child),
                    "Repeat" => Node::repeat(name, self.count_attr(n, id, "num_cycles")?, child),
                    "RetryUntilSuccessful" => {
                        Node::retry(name, self.count_attr(n, id, "num_attempts")?, child)
                    }
                    "Timeout" => {
                        let ms = self.int_attr(n, id, "msec", None)?;
                        if ms < 0 {
                            return Err(self.bad_attr(n, id, "msec", "must not be negative"));
                        }
                        Node::timeout(name, Duration::from_millis(ms as u64), child)
                    }
                    "RunOnce" => {
                        if self.bool_attr(n, id, "then_skip", true)? {
                            return Err(self.bad_attr(n, id, "then_skip",
                                "must be \"false\": this engine has no SKIPPED status (the default \"true\" needs one)"));
                        }
                        Node::run_once(name, child)
                    }
                    _ => {
                        let cond_id = n
                            .attribute("condition")
                            .ok_or_else(|| self.bad_attr(n, id, "condition", "is missing"))?;
                        let factory = self.registry.conditions.get(cond_id).ok_or_else(|| {
                            self.bad_attr(n, id, "condition", "names no registered condition")
                        })?;
                        let f = factory();
                        Node::guard(name, cond_id, f, child)
                    }
                }
            }
            _ => {
                let want_condition = tag != "Action";
                let want_action = tag != "Condition";
                let node = match (
                    self.registry.conditions.get(id).filter(|_| want_condition),
                    self.registry.actions.get(id).filter(|_| want_action),
                ) {
                    (Some(make), _) => Node::boxed_condition(name, make()),
                    (None, Some(make)) => Node::boxed_action(name, make()),
                    (None, None) => {
                        let (line, column) = self.pos(n);
                        return Err(Error::UnknownNode {
                            id: id.into(),
                            line,
                            column,
                        });
                    }
                };
                self.expect_children(n, id, &kids, Arity::None)?;
                node.with_id(id)
            }
        };
        Ok(node)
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

    fn count_attr(&self, n: roxmltree::Node, id: &str, attribute: &str) -> Result<u32, Error> {
        let v = self.int_attr(n, id, attribute, None)?;
        u32::try_from(v)
            .ok()
            .filter(|&v| v >= 1)
            .ok_or_else(|| self.bad_attr(n, id, attribute, &format!("{v} is not a count from 1")))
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
    AtLeastOne,
}

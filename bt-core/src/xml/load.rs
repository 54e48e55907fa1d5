//! Import: BT.CPP v4 XML into a tree over your context, through a [`Registry`] of leaves.

use super::blackboard_nodes::{
    Access, Place, PortMap, PortValue, PreKind, Precondition, ScriptHooks, ScriptNode,
    SetBlackboard, Switch,
};
use super::document::Document;
use super::{Port, Ports, MAX_XML_DEPTH, MAX_XML_NODES};
use crate::blackboard::{Layout, ScopeSpec};
use crate::node::ConditionFn;
use crate::script::Script;
use crate::{btcpp, Action, Error, HasBlackboard, Node, Status, Tree};
use std::collections::HashMap;
use std::sync::{Arc, OnceLock};
use std::time::Duration;

type ConditionFactory<C> = Box<dyn Fn(PortMap) -> ConditionFn<C> + Send>;
type ControlFactory<C> =
    Box<dyn Fn(&Ports<'_>) -> Result<Box<dyn crate::ControlNode<C>>, Error> + Send>;
type ActionFactory<C> = Box<dyn Fn(PortMap) -> Box<dyn Action<C> + Send> + Send>;
/// A leaf's declared ports and factory; an action's also says whether its leaves hold
/// a completed status (BT.CPP's `StatefulActionNode`).
type ConditionEntry<C> = (Vec<Port>, ConditionFactory<C>);
type ActionEntry<C> = (Vec<Port>, ActionFactory<C>, bool);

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
    conditions: HashMap<String, ConditionEntry<C>>,
    actions: HashMap<String, ActionEntry<C>>,
    controls: HashMap<String, (Vec<Port>, ControlFactory<C>)>,
    /// Set when `C` has a blackboard: ports, remapping and scripts are then available.
    access: Option<Access<C>>,
    /// A folder every loaded file and include must resolve under ([`Registry::include_root`]).
    pub(super) root: Option<std::path::PathBuf>,
    /// Documents registered for later loads ([`Registry::register_trees`]), lenient-escaped.
    pub(super) documents: Vec<String>,
}

impl<C> Default for Registry<C> {
    fn default() -> Self {
        Registry {
            conditions: HashMap::new(),
            actions: HashMap::new(),
            controls: HashMap::new(),
            access: None,
            root: None,
            documents: Vec::new(),
        }
    }
}

struct Loader<'r, 'x, 'i, C> {
    registry: &'r Registry<C>,
    doc: &'x Document<'i>,
    subtree_stack: Vec<&'x str>,
    nodes: usize,
    /// The blackboard scopes of SubTree instances, and the scope being loaded.
    scopes: Vec<ScopeSpec>,
    scope: usize,
    layout: Arc<OnceLock<Layout>>,
}

/// BT.CPP 4's scripted pre- and post-condition attributes.
const HOOKS: &[&str] = &[
    "_failureIf",
    "_successIf",
    "_skipIf",
    "_while",
    "_onSuccess",
    "_onFailure",
    "_post",
    "_onHalted",
];

const NEEDS_BLACKBOARD: &str = "needs a blackboard: load it with a Registry over a context that has one (Registry::with_blackboard, C: HasBlackboard)";

impl<C: HasBlackboard + 'static> Registry<C> {
    /// Enables what needs the context's blackboard: `{key}` ports, SubTree remapping,
    /// `Script`, `ScriptCondition`, `SetBlackboard`, `UnsetBlackboard`, `Precondition`,
    /// `Switch2`..`Switch6`, and the scripted pre- and post-conditions (`_skipIf`,
    /// `_while`, `_successIf`, `_failureIf`, `_onSuccess`, `_onFailure`, `_onHalted`,
    /// `_post`). Without it they are refused with a typed error.
    ///
    /// ```
    /// use bt_core::{Blackboard, Registry, Status, Value};
    /// let mut registry = Registry::<Blackboard>::new();
    /// registry.with_blackboard();
    /// let mut tree = registry.load_tree(r#"<root BTCPP_format="4"><BehaviorTree ID="M">
    ///   <Sequence>
    ///     <Script code="tries := 0"/>
    ///     <RetryUntilSuccessful num_attempts="5">
    ///       <ScriptCondition code="tries += 1; tries >= 3"/>
    ///     </RetryUntilSuccessful>
    ///     <AlwaysSuccess _onSuccess="done := true"/>
    ///   </Sequence></BehaviorTree></root>"#)?;
    /// let mut bb = Blackboard::new();
    /// while tree.tick(&mut bb) == Status::Running {}
    /// assert_eq!(bb.value("tries"), Some(Value::Int(3)));
    /// assert_eq!(bb.value("done"), Some(Value::Bool(true)));
    /// # Ok::<(), bt_core::Error>(())
    /// ```
    pub fn with_blackboard(&mut self) -> &mut Self {
        self.access = Some(Access {
            get: C::blackboard,
            get_mut: C::blackboard_mut,
        });
        self
    }

    /// Registers a condition leaf whose `ports` (attributes) are literal values or
    /// blackboard entries (`{key}`), read through its [`PortMap`] on each tick.
    pub fn register_condition_with_ports(
        &mut self,
        id: impl Into<String>,
        ports: &[Port],
        f: impl Fn(&C, &PortMap) -> bool + Clone + Send + 'static,
    ) -> &mut Self {
        self.with_blackboard();
        self.conditions.insert(
            id.into(),
            (
                ports.to_vec(),
                Box::new(move |map: PortMap| {
                    let f = f.clone();
                    Box::new(move |c: &C| f(c, &map))
                }),
            ),
        );
        self
    }

    /// Registers an action leaf with ports: `factory` makes a fresh action per node from
    /// its [`PortMap`] (keep it to read inputs and write outputs on each tick).
    pub fn register_action_with_ports<A: Action<C> + Send + 'static>(
        &mut self,
        id: impl Into<String>,
        ports: &[Port],
        factory: impl Fn(PortMap) -> A + Send + 'static,
    ) -> &mut Self {
        self.with_blackboard();
        self.actions.insert(
            id.into(),
            (
                ports.to_vec(),
                Box::new(move |map| Box::new(factory(map))),
                true,
            ),
        );
        self
    }
}

impl<C: HasBlackboard + 'static> Registry<C> {
    /// Registers a closure action with ports, called on every tick with the node's
    /// [`PortMap`] (BT.CPP's `registerSimpleAction` with a port list).
    ///
    /// ```
    /// use bt_core::{Blackboard, Port, PortMap, Registry, Status, Value};
    /// let mut registry = Registry::<Blackboard>::new();
    /// registry.register_action_fn_with_ports(
    ///     "Count",
    ///     &[Port::input::<i64>("by").with_default(1), Port::output("total")],
    ///     |bb: &mut Blackboard, ports: &PortMap| {
    ///         let by: i64 = ports.get(bb, "by").ok().flatten().unwrap_or(0);
    ///         let total: i64 = ports.get(bb, "total").ok().flatten().unwrap_or(0);
    ///         match ports.set_value(bb, "total", Value::Int(total + by)) {
    ///             Ok(()) => Status::Success,
    ///             Err(_) => Status::Failure,
    ///         }
    ///     },
    /// );
    /// let mut tree = registry.load_tree(r#"<root BTCPP_format="4"><BehaviorTree ID="M">
    ///   <Sequence><Count total="{n}"/><Count by="2" total="{n}"/></Sequence>
    /// </BehaviorTree></root>"#)?;
    /// let mut bb = Blackboard::new();
    /// assert_eq!(tree.tick(&mut bb), Status::Success);
    /// assert_eq!(bb.value("n"), Some(Value::Int(3)));
    /// # Ok::<(), bt_core::Error>(())
    /// ```
    pub fn register_action_fn_with_ports(
        &mut self,
        id: impl Into<String>,
        ports: &[Port],
        f: impl FnMut(&mut C, &PortMap) -> Status + Clone + Send + 'static,
    ) -> &mut Self {
        self.with_blackboard();
        self.actions.insert(
            id.into(),
            (
                ports.to_vec(),
                Box::new(move |map| {
                    let mut f = f.clone();
                    Box::new(crate::node::FnAction(move |c: &mut C| f(c, &map)))
                }),
                false,
            ),
        );
        self
    }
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
        self.conditions.insert(
            id.into(),
            (Vec::new(), Box::new(move |_| Box::new(f.clone()))),
        );
        self
    }

    /// Registers an action leaf under `id`; `factory` makes a fresh action per node.
    pub fn register_action<A: Action<C> + Send + 'static>(
        &mut self,
        id: impl Into<String>,
        factory: impl Fn() -> A + Send + 'static,
    ) -> &mut Self {
        self.actions.insert(
            id.into(),
            (Vec::new(), Box::new(move |_| Box::new(factory())), true),
        );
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
                Vec::new(),
                Box::new(move |_| Box::new(crate::node::FnAction(f.clone()))),
                false,
            ),
        );
        self
    }

    /// Registers a control node, decorator or leaf with its own tick logic (a
    /// [`ControlNode`](crate::ControlNode)) under `id`, with the [`Port`]s (attributes) it
    /// reads: `factory` builds a fresh node per element from their values (a port's
    /// default where the attribute is absent). Any other attribute is refused; the
    /// node's child count is checked at load. BT.CPP's built-in element names take
    /// precedence.
    pub fn register_control(
        &mut self,
        id: impl Into<String>,
        ports: &[Port],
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

    /// Confines [`Registry::load_file`] to `root`: the file and every `<include>` must
    /// resolve (links followed) to a path under it, or the load is refused.
    pub fn include_root(&mut self, root: impl Into<std::path::PathBuf>) -> &mut Self {
        self.root = Some(root.into());
        self
    }

    /// Parses a BehaviorTree.CPP v4 document into the description of its main tree
    /// (`main_tree_to_execute`, or its only `<BehaviorTree>`). A text longer than
    /// [`MAX_XML_BYTES`](crate::xml::MAX_XML_BYTES) is refused before it is parsed.
    ///
    /// SubTrees may name trees of the documents registered with [`Registry::register_trees`].
    pub fn load(&self, xml: &str) -> Result<Node<C>, Error> {
        let texts = self.with_registered(xml)?;
        self.load_from(&Document::parse(&texts, true)?, None)
    }

    /// [`Registry::load`], choosing the tree by its ID.
    pub fn load_id(&self, xml: &str, tree_id: &str) -> Result<Node<C>, Error> {
        let texts = self.with_registered(xml)?;
        self.load_from(&Document::parse(&texts, true)?, Some(tree_id))
    }

    /// `xml` (checked and lenient-escaped) followed by the registered documents.
    pub(super) fn with_registered(&self, xml: &str) -> Result<Vec<String>, Error> {
        super::document::check_length(xml)?;
        let mut texts = vec![super::document::lenient(xml).into_owned()];
        texts.extend(self.documents.iter().cloned());
        Ok(texts)
    }

    /// Loads a file, with the files its `<include path="…"/>` elements name (relative to
    /// the including file; each read once, at most 64 regular files of
    /// [`MAX_XML_BYTES`](crate::xml::MAX_XML_BYTES), read through that limit: a device,
    /// FIFO or socket is refused without being read); `tree_id` chooses the tree (default:
    /// the main one).
    pub fn load_file(
        &self,
        path: impl AsRef<std::path::Path>,
        tree_id: Option<&str>,
    ) -> Result<Node<C>, Error> {
        let mut texts = super::document::read_with_includes(path.as_ref(), self.root.as_deref())?;
        texts.extend(self.documents.iter().cloned());
        self.load_from(&Document::parse(&texts, false)?, tree_id)
    }

    pub(super) fn load_from(
        &self,
        doc: &Document<'_>,
        tree_id: Option<&str>,
    ) -> Result<Node<C>, Error> {
        let main = match tree_id.map(str::to_string).or_else(|| doc.main.clone()) {
            Some(id) => id,
            None if doc.ids().is_empty() => {
                return Err(super::document::invalid(doc.root(), "the document has no <BehaviorTree>".into()))
            }
            None => {
                return Err(super::document::invalid(
                    doc.root(),
                    format!(
                        "several BehaviorTrees ({}) and no main_tree_to_execute: choose one with Registry::load_id",
                        doc.ids().join(", ")
                    ),
                ))
            }
        };
        let layout = Arc::new(OnceLock::new());
        let mut loader = Loader {
            registry: self,
            doc,
            subtree_stack: Vec::new(),
            nodes: 0,
            scopes: vec![ScopeSpec::default()],
            scope: 0,
            layout: layout.clone(),
        };
        let mut node = loader.behavior_tree(&main, 0)?;
        node.model_mut().tree_id = Some(main);
        let _ = layout.set(Layout {
            scopes: std::mem::take(&mut loader.scopes),
        });
        Ok(node)
    }

    /// [`Registry::load`] and [`Tree::new`] in one.
    pub fn load_tree(&self, xml: &str) -> Result<Tree<C>, Error> {
        Tree::new(self.load(xml)?)
    }
}

impl<'x, 'i, C: 'static> Loader<'_, 'x, 'i, C> {
    fn pos(&self, n: roxmltree::Node) -> (u32, u32) {
        let p = n.document().text_pos_at(n.range().start);
        (p.row, p.col)
    }

    fn invalid(&self, n: roxmltree::Node, message: String) -> Error {
        super::document::invalid(n, message)
    }

    fn place(&self) -> Place {
        Place {
            layout: self.layout.clone(),
            scope: self.scope,
        }
    }

    /// The blackboard access, or a typed refusal of what needs it.
    fn access(&self, n: roxmltree::Node, id: &str) -> Result<Access<C>, Error> {
        self.registry.access.ok_or_else(|| {
            let (line, column) = self.pos(n);
            Error::UnsupportedNode {
                id: id.into(),
                reason: NEEDS_BLACKBOARD,
                line,
                column,
            }
        })
    }

    fn behavior_tree(&mut self, id: &str, depth: usize) -> Result<Node<C>, Error> {
        let Some(tree) = self.doc.tree(id) else {
            return Err(Error::InvalidXml {
                line: 0,
                column: 0,
                message: format!(
                    "no BehaviorTree with ID \"{id}\" (the document has: {})",
                    self.doc.ids().join(", ")
                ),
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
        let id: &'x str = tree.attribute("ID").unwrap_or("");
        self.subtree_stack.push(id);
        let node = self.element(children[0], depth + 1);
        self.subtree_stack.pop();
        node
    }

    /// A SubTree instance: its own blackboard scope, remapped to the parent's by its
    /// attributes (`port="{key}"`, a literal `port="value"`, `_autoremap`).
    fn subtree(
        &mut self,
        n: roxmltree::Node<'x, 'i>,
        id: &'x str,
        depth: usize,
    ) -> Result<Node<C>, Error> {
        if self.subtree_stack.contains(&id) {
            return Err(self.invalid(n, format!("SubTree \"{id}\" includes itself")));
        }
        let mut spec = ScopeSpec {
            parent: Some(self.scope),
            ..ScopeSpec::default()
        };
        for a in n.attributes() {
            match a.name() {
                "ID" | "name" => {}
                "_autoremap" => spec.autoremap = self.bool_attr(n, id, "_autoremap", false)?,
                port => {
                    self.access(n, id)?;
                    match PortValue::parse(a.value()) {
                        PortValue::Key(key) => spec.remap.insert(port.to_string(), key),
                        PortValue::Literal(text) => spec.literals.insert(port.to_string(), text),
                    };
                }
            }
        }
        let remapping = n
            .attributes()
            .filter(|a| !matches!(a.name(), "ID" | "name"))
            .map(|a| (a.name().to_string(), a.value().to_string()))
            .collect();
        let outer = self.scope;
        self.scopes.push(spec);
        self.scope = self.scopes.len() - 1;
        let body = self.behavior_tree(id, depth);
        self.scope = outer;
        let name = n.attribute("name").unwrap_or(id);
        Ok(Node::boxed_control(
            name,
            "SubTree",
            Box::new(btcpp::SubTree::new(id, remapping)),
            vec![body?],
        ))
    }

    /// The scripted pre- and post-conditions among an element's attributes.
    fn hooks(&self, n: roxmltree::Node, id: &str) -> Result<Option<ScriptHooks<C>>, Error> {
        let mut pre = Vec::new();
        let mut source = Vec::new();
        let (mut on_success, mut on_failure, mut post, mut on_halted) = (None, None, None, None);
        for a in n.attributes().filter(|a| a.name().starts_with('_')) {
            let kind = match a.name() {
                "_failureIf" => Some(PreKind::FailureIf),
                "_successIf" => Some(PreKind::SuccessIf),
                "_skipIf" => Some(PreKind::SkipIf),
                "_while" => Some(PreKind::While),
                "_onSuccess" | "_onFailure" | "_post" | "_onHalted" => None,
                "_autoremap" if n.tag_name().name() == "SubTree" => continue,
                other => {
                    return Err(self.bad_attr(
                        n,
                        id,
                        other,
                        "is not a BT.CPP 4 pre- or post-condition",
                    ))
                }
            };
            self.access(n, id)?;
            let script = Script::parse(a.value()).map_err(|e| {
                self.bad_attr(
                    n,
                    id,
                    a.name(),
                    &format!("is not a script this engine runs: {e}"),
                )
            })?;
            source.push((a.name().to_string(), a.value().to_string()));
            match (kind, a.name()) {
                (Some(k), _) => pre.push((k, script)),
                (None, "_onSuccess") => on_success = Some(script),
                (None, "_onFailure") => on_failure = Some(script),
                (None, "_post") => post = Some(script),
                _ => on_halted = Some(script),
            }
        }
        if pre.is_empty()
            && on_success.is_none()
            && on_failure.is_none()
            && post.is_none()
            && on_halted.is_none()
        {
            return Ok(None);
        }
        // BT.CPP's order of evaluation.
        pre.sort_by_key(|(k, _)| *k as u8);
        Ok(Some(ScriptHooks {
            source,
            pre,
            on_success,
            on_failure,
            post,
            on_halted,
            place: self.place(),
            access: self.access(n, id)?,
        }))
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
        let name = n.attribute("name").unwrap_or(id).to_string();
        let kids: Vec<_> = n.children().filter(|c| c.is_element()).collect();
        if tag == "SubTree" {
            self.expect_children(n, id, &kids, Arity::None)?;
            return self.subtree(n, id, depth);
        }
        let hooks = self.hooks(n, id)?;
        let mut node = self.node(n, tag, id, name, &kids, depth)?;
        if let Some(hooks) = hooks {
            node.hooks = Some(Box::new(hooks));
        }
        Ok(node)
    }

    /// An element that is not a SubTree, its pre- and post-conditions aside.
    fn node(
        &mut self,
        n: roxmltree::Node<'x, 'i>,
        tag: &str,
        id: &'x str,
        name: String,
        kids: &[roxmltree::Node<'x, 'i>],
        depth: usize,
    ) -> Result<Node<C>, Error> {
        if let Some(node) = self.blackboard_node(n, id, &name, kids, depth)? {
            return Ok(node);
        }
        if let Some(node) = self.builtin(n, id, name.clone(), kids, depth)? {
            return Ok(node);
        }
        if let Some((ports, factory)) = self.registry.controls.get(id) {
            let mut allowed = vec!["ID", "name"];
            allowed.extend(ports.iter().map(Port::name));
            self.expect_attributes(n, id, &allowed)?;
            let (line, column) = self.pos(n);
            let texts = self.port_texts(n, id, ports)?;
            let values = texts.iter().map(|(k, v, _)| (*k, v.as_str())).collect();
            let node = factory(&Ports {
                id,
                values,
                line,
                column,
                place: self.place(),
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
            let mut node = Node::boxed_control(name, id, node, children);
            let model = node.model_mut();
            model.ports = ports.clone();
            model.attributes = texts
                .into_iter()
                .filter(|(_, _, given)| *given)
                .map(|(k, v, _)| (k.to_string(), v))
                .collect();
            return Ok(node);
        }
        let want_condition = tag != "Action";
        let want_action = tag != "Condition";
        enum Leaf<'f, C> {
            Condition(&'f ConditionFactory<C>),
            Action(&'f ActionFactory<C>, bool),
        }
        let condition = self.registry.conditions.get(id).filter(|_| want_condition);
        let action = self.registry.actions.get(id).filter(|_| want_action);
        let (ports, leaf): (&[Port], Leaf<C>) = match (condition, action) {
            (Some((ports, make)), _) => (ports, Leaf::Condition(make)),
            (None, Some((ports, make, hold))) => (ports, Leaf::Action(make, *hold)),
            (None, None) => {
                let (line, column) = self.pos(n);
                return Err(Error::UnknownNode {
                    id: id.into(),
                    line,
                    column,
                });
            }
        };
        let mut allowed = vec!["ID", "name"];
        allowed.extend(ports.iter().map(Port::name));
        self.expect_attributes(n, id, &allowed)?;
        self.expect_children(n, id, kids, Arity::None)?;
        let mut values = Vec::new();
        let mut written = Vec::new();
        for (port, text, given) in self.port_texts(n, id, ports)? {
            values.push((port.to_string(), PortValue::parse(&text)));
            if given {
                written.push((port.to_string(), text));
            }
        }
        let map = PortMap::new(self.place(), values);
        let mut node = match leaf {
            Leaf::Condition(make) => Node::boxed_condition(name, make(map)),
            Leaf::Action(make, true) => Node::boxed_action(name, make(map)).holding_result(),
            Leaf::Action(make, false) => Node::boxed_action(name, make(map)),
        };
        if !ports.is_empty() {
            let model = node.model_mut();
            model.attributes = written;
            model.ports = ports.to_vec();
        }
        Ok(node.with_id(id))
    }

    /// Each declared port's text on this element: its attribute, else its default (`given`
    /// says which). A required port with neither, and a text that does not fit its port,
    /// are typed errors; a blackboard entry needs a blackboard.
    fn port_texts(
        &self,
        n: roxmltree::Node,
        id: &str,
        ports: &[Port],
    ) -> Result<Vec<(&'static str, String, bool)>, Error> {
        let mut texts = Vec::with_capacity(ports.len());
        for port in ports {
            let (text, given) = match (n.attribute(port.name()), port.default_value()) {
                (Some(text), _) => (text, true),
                (None, Some(default)) => (default, false),
                (None, None) if port.is_required() => {
                    return Err(self.bad_attr(n, id, port.name(), "is missing (a required input)"))
                }
                (None, None) => continue,
            };
            port.check(text).map_err(|e| {
                let e = if given {
                    e
                } else {
                    format!("has a default that does not fit: {e}")
                };
                self.bad_attr(n, id, port.name(), &e)
            })?;
            if matches!(PortValue::parse(text), PortValue::Key(_)) {
                self.access(n, id)?;
            }
            texts.push((port.name(), text.to_string(), given));
        }
        Ok(texts)
    }

    /// Refuses blackboard references (`{key}`) among a node's settings that are read
    /// once, when the tree is built.
    fn expect_literal(&self, n: roxmltree::Node, id: &str) -> Result<(), Error> {
        match n.attributes().find(|a| a.name() != "name" && matches!(PortValue::parse(a.value()), PortValue::Key(_))) {
            None => Ok(()),
            Some(a) => Err(self.bad_attr(n, id, a.name(), "takes a literal value here: a blackboard reference ({key}) is not supported for this node's settings")),
        }
    }

    /// BT.CPP's nodes that work on the blackboard, or `None` if `id` is not one.
    fn blackboard_node(
        &mut self,
        n: roxmltree::Node<'x, 'i>,
        id: &str,
        name: &str,
        kids: &[roxmltree::Node<'x, 'i>],
        depth: usize,
    ) -> Result<Option<Node<C>>, Error> {
        let switch_cases = id
            .strip_prefix("Switch")
            .and_then(|k| k.parse::<usize>().ok())
            .filter(|k| (2..=6).contains(k));
        let ports: Vec<String> = match id {
            "Script" | "ScriptCondition" => vec!["code".into()],
            "SetBlackboard" => vec!["output_key".into(), "value".into()],
            "UnsetBlackboard" => vec!["key".into()],
            "Precondition" => vec!["if".into(), "else".into()],
            _ => match switch_cases {
                Some(k) => std::iter::once("variable".to_string())
                    .chain((1..=k).map(|c| format!("case_{c}")))
                    .collect(),
                None => return Ok(None),
            },
        };
        let access = self.access(n, id)?;
        let mut allowed = vec!["ID", "name"];
        allowed.extend(ports.iter().map(String::as_str));
        self.expect_attributes(n, id, &allowed)?;
        let place = self.place();
        let required = |port: &str| {
            n.attribute(port)
                .ok_or_else(|| self.bad_attr(n, id, port, "is missing"))
        };
        let script = |port: &str| -> Result<(String, Script), Error> {
            let code = required(port)?;
            let script = Script::parse(code).map_err(|e| {
                self.bad_attr(
                    n,
                    id,
                    port,
                    &format!("is not a script this engine runs: {e}"),
                )
            })?;
            Ok((code.to_string(), script))
        };
        let key = |port: &str| -> Result<String, Error> {
            Ok(match PortValue::parse(required(port)?) {
                PortValue::Key(k) | PortValue::Literal(k) => k.trim().to_string(),
            })
        };
        let (node, arity): (Box<dyn crate::ControlNode<C>>, Arity) = match id {
            "Script" | "ScriptCondition" => {
                let (code, script) = script("code")?;
                (
                    Box::new(ScriptNode {
                        code,
                        script,
                        condition: id == "ScriptCondition",
                        place,
                        access,
                    }),
                    Arity::None,
                )
            }
            "SetBlackboard" => {
                let value = Some(PortValue::parse(required("value")?));
                (
                    Box::new(SetBlackboard {
                        key: key("output_key")?,
                        value,
                        place,
                        access,
                    }),
                    Arity::None,
                )
            }
            "UnsetBlackboard" => (
                Box::new(SetBlackboard {
                    key: key("key")?,
                    value: None,
                    place,
                    access,
                }),
                Arity::None,
            ),
            "Precondition" => {
                let (code, script) = script("if")?;
                let otherwise = match n.attribute("else").unwrap_or("FAILURE").trim() {
                    "SUCCESS" => Status::Success,
                    "FAILURE" => Status::Failure,
                    "RUNNING" => Status::Running,
                    "SKIPPED" => Status::Skipped,
                    other => {
                        return Err(self.bad_attr(
                            n,
                            id,
                            "else",
                            &format!("\"{other}\" is not SUCCESS, FAILURE, RUNNING or SKIPPED"),
                        ))
                    }
                };
                (
                    Box::new(Precondition {
                        code,
                        script,
                        otherwise,
                        place,
                        access,
                    }),
                    Arity::One,
                )
            }
            _ => {
                let k = switch_cases.unwrap_or(2);
                let variable = PortValue::parse(required("variable")?);
                let cases = (1..=k)
                    .map(|c| required(&format!("case_{c}")).map(PortValue::parse))
                    .collect::<Result<Vec<_>, _>>()?;
                (
                    Box::new(Switch {
                        variable,
                        cases,
                        running: None,
                        place,
                        access,
                    }),
                    Arity::Exactly(k + 1),
                )
            }
        };
        self.expect_children(n, id, kids, arity)?;
        let children = kids
            .iter()
            .map(|&k| self.element(k, depth + 1))
            .collect::<Result<Vec<_>, _>>()?;
        Ok(Some(Node::boxed_control(name, id, node, children)))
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
        self.expect_literal(n, id)?;
        self.expect_children(n, id, kids, arity)?;
        let children = kids
            .iter()
            .map(|&k| self.element(k, depth + 1))
            .collect::<Result<Vec<_>, _>>()?;
        let count = children.len();
        let custom = |node: Box<dyn crate::ControlNode<C>>, children: Vec<Node<C>>| {
            Node::boxed_control(name.clone(), id, node, children)
        };
        let mut children = match Node::btcpp_composite(name.clone(), id, children) {
            Ok(node) => return Ok(Some(node)),
            Err(children) => children,
        };
        let node = match id {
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
                let Some(child) = children.pop() else {
                    return Err(self.invalid(n, format!("{id} needs a child")));
                };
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
                        Node::guard(
                            name,
                            cond_id,
                            (factory.1)(PortMap::new(self.place(), Vec::new())),
                            child,
                        )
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
        // Pre- and post-conditions are checked (and used) by `hooks`.
        match n
            .attributes()
            .find(|a| !allowed.contains(&a.name()) && !HOOKS.contains(&a.name()))
        {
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
            Arity::Exactly(k) => (kids.len() == k, describe(&(k..=k))),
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
    Exactly(usize),
    AtLeastOne,
}

fn describe(range: &std::ops::RangeInclusive<usize>) -> &'static str {
    match (*range.start(), *range.end()) {
        (0, 0) => "none",
        (1, 1) => "exactly 1",
        (2, 2) => "exactly 2",
        (3, 3) => "exactly 3",
        (4, 4) => "exactly 4",
        (5, 5) => "exactly 5",
        (6, 6) => "exactly 6",
        (7, 7) => "exactly 7",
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

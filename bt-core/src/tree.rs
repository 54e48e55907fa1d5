//! A built tree: the arena of nodes and the tick and halt algorithms.

use crate::btcpp::native::{Composite, Native};
use crate::clock::{Clock, MonotonicClock};
use crate::control::{Children, ObserverRef};
use crate::hooks::{NodeHooks, Pre};
use crate::node::{Body, ConditionFn, DecoratorKind, Node, NodeType, SuccessThreshold};
use crate::observer::{Event, NoObserver, Observer};
use crate::{Action, ControlNode, Error, Status};
use std::time::Duration;

/// A node's index in its [`Tree`]; ids are assigned in depth-first pre-order, so the root
/// is `NodeId(0)` and every node's children follow it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(transparent))]
pub struct NodeId(pub u32);

impl NodeId {
    /// The index as `usize`.
    pub fn index(self) -> usize {
        self.0 as usize
    }
}

const NONE: u32 = u32::MAX;

/// What the tick needs of a node, kept apart from names so the hot loop stays compact.
struct Slot<C> {
    status: Option<Status>,
    /// Has pre- or post-conditions (in `Tree::hooks`).
    hooked: bool,
    first_child: u32,
    child_count: u32,
    exec: Exec<C>,
}

enum Exec<C> {
    Condition(ConditionFn<C>),
    Action(Box<dyn Action<C> + Send>, bool),
    Sequence {
        memory: bool,
        current: u32,
    },
    Fallback {
        memory: bool,
        current: u32,
    },
    Parallel {
        success_needed: u32,
        failure_threshold: u32,
        synchronise: bool,
    },
    Inverter,
    ForceSuccess,
    ForceFailure,
    Repeat {
        n: u32,
        count: u32,
    },
    Retry {
        n: u32,
        failures: u32,
    },
    Timeout {
        duration: Duration,
        deadline: Duration,
    },
    RunOnce {
        result: Option<Status>,
    },
    Guard(ConditionFn<C>),
    // Boxed: the common nodes' slots stay small.
    Custom(Box<Custom<C>>),
    Btcpp {
        kind: Composite,
        current: usize,
        all_skipped: bool,
    },
}

struct Custom<C> {
    // Taken out while it ticks, so that it can reach the rest of the tree.
    node: Option<Box<dyn ControlNode<C>>>,
}

struct Meta {
    name: String,
    type_id: String,
    kind: NodeType,
    parent: Option<NodeId>,
    /// Pre- and post-condition attributes (`_skipIf`, ...), for export.
    hook_attributes: Vec<(String, String)>,
    /// A loaded node's ports and tree ID, for export.
    model: Option<Box<crate::node::NodeModel>>,
}

/// A behavior tree over a context (blackboard) type `C`, ready to tick.
///
/// Semantics are py_trees 2.6's, node for node, including which running nodes are halted
/// and when (see [`Node`] for each node). Ticking allocates nothing, takes no lock and
/// reads the [`Clock`] only when a timing node asks for the time.
///
/// **Halt contract.** A node that returned `Running` and is then abandoned (a
/// higher-priority branch took over, a reactive parent restarted, a Parallel completed, a
/// Guard or Timeout fired, or [`Tree::halt`] was called) is halted exactly once, before
/// the call that abandoned it returns, children before parents. A completed node is
/// never halted.
///
/// ```
/// use bt_core::{Node, Status, Tree};
///
/// let mut tree = Tree::new(Node::reactive_sequence("Root", vec![
///     Node::condition("Ready?", |ready: &bool| *ready),
///     Node::action_fn("Work!", |_: &mut bool| Status::Running),
/// ])).unwrap();
/// let mut ready = true;
/// assert_eq!(tree.tick(&mut ready), Status::Running);
/// ready = false; // the reactive sequence halts Work! and fails
/// assert_eq!(tree.tick(&mut ready), Status::Failure);
/// ```
pub struct Tree<C> {
    slots: Vec<Slot<C>>,
    meta: Vec<Meta>,
    child_ids: Vec<NodeId>,
    clock: Box<dyn Clock + Send>,
    tick_count: u64,
    /// Pre- and post-conditions by node index (empty when no node has any).
    hooks: Vec<Option<Box<dyn NodeHooks<C>>>>,
    /// By node index: the stamp of the custom node's tick that last ticked it.
    pub(crate) ticked_by: Vec<u64>,
    /// Custom-node ticks so far: the next one's stamp.
    custom_ticks: u64,
}

impl<C> Tree<C> {
    /// Builds a tree from its root, checking every node (Parallel thresholds,
    /// decorator counts). The clock is a [`MonotonicClock`]; see [`Tree::with_clock`].
    pub fn new(root: Node<C>) -> Result<Self, Error> {
        let mut tree = Tree {
            slots: Vec::new(),
            meta: Vec::new(),
            child_ids: Vec::new(),
            clock: Box::new(MonotonicClock::new()),
            tick_count: 0,
            hooks: Vec::new(),
            ticked_by: Vec::new(),
            custom_ticks: 0,
        };
        tree.add(root, None)?;
        tree.ticked_by = vec![0; tree.slots.len()];
        if tree.slots.len() >= NONE as usize {
            return Err(Error::TooManyNodes(tree.slots.len()));
        }
        Ok(tree)
    }

    /// Replaces the clock used by timing nodes (a [`VirtualClock`](crate::VirtualClock) in
    /// simulation, monotonic time on hardware).
    pub fn with_clock(mut self, clock: impl Clock + Send + 'static) -> Self {
        self.clock = Box::new(clock);
        self
    }

    fn add(&mut self, node: Node<C>, parent: Option<NodeId>) -> Result<NodeId, Error> {
        let index = self.slots.len();
        if index >= NONE as usize {
            return Err(Error::TooManyNodes(index));
        }
        let id = NodeId(index as u32);
        let Node {
            name,
            id: type_id,
            body,
            hooks,
            model,
        } = node;
        let hooked = hooks.is_some();
        let hook_attributes = hooks.as_ref().map(|h| h.attributes()).unwrap_or_default();
        if hooked {
            self.hooks.resize_with(index + 1, || None);
            self.hooks[index] = hooks;
        }
        let kind = body.node_type();
        let type_id = type_id.unwrap_or_else(|| default_type_id(&name, &kind));
        let (exec, children): (Exec<C>, Vec<Node<C>>) = match body {
            Body::Condition(f) => (Exec::Condition(f), Vec::new()),
            Body::Action(a, hold) => (Exec::Action(a, hold), Vec::new()),
            Body::Sequence(memory, children) => (
                Exec::Sequence {
                    memory,
                    current: NONE,
                },
                children,
            ),
            Body::Fallback(memory, children) => (
                Exec::Fallback {
                    memory,
                    current: NONE,
                },
                children,
            ),
            Body::Parallel(policy, children) => {
                let n = children.len();
                let success_needed = match policy.success {
                    SuccessThreshold::All => n,
                    SuccessThreshold::AtLeast(k) if k == 0 || k > n => {
                        return Err(Error::ParallelThreshold {
                            node: name,
                            which: "success",
                            threshold: k,
                            children: n,
                        })
                    }
                    SuccessThreshold::AtLeast(k) => k,
                };
                let f = policy.failure_threshold;
                if n > 0 && (f == 0 || f > n) {
                    return Err(Error::ParallelThreshold {
                        node: name,
                        which: "failure",
                        threshold: f,
                        children: n,
                    });
                }
                let exec = Exec::Parallel {
                    success_needed: success_needed as u32,
                    failure_threshold: f.max(1) as u32,
                    synchronise: policy.synchronise,
                };
                (exec, children)
            }
            Body::Decorator(decorator, child) => {
                let exec = match decorator {
                    DecoratorKind::Inverter => Exec::Inverter,
                    DecoratorKind::ForceSuccess => Exec::ForceSuccess,
                    DecoratorKind::ForceFailure => Exec::ForceFailure,
                    DecoratorKind::Repeat(0) | DecoratorKind::Retry(0) => {
                        let decorator = if matches!(kind, NodeType::Repeat(_)) {
                            "Repeat"
                        } else {
                            "Retry"
                        };
                        return Err(Error::ZeroCount {
                            node: name,
                            decorator,
                        });
                    }
                    DecoratorKind::Repeat(n) => Exec::Repeat { n, count: 0 },
                    DecoratorKind::Retry(n) => Exec::Retry { n, failures: 0 },
                    DecoratorKind::Timeout(duration) => Exec::Timeout {
                        duration,
                        deadline: Duration::ZERO,
                    },
                    DecoratorKind::RunOnce => Exec::RunOnce { result: None },
                    DecoratorKind::Guard(_, f) => Exec::Guard(f),
                };
                (exec, vec![*child])
            }
            Body::Custom(mut node, children) => {
                node.prepare(children.len());
                let accepts = node.child_count();
                if !accepts.contains(&children.len()) {
                    return Err(Error::Arity {
                        node: name,
                        expected: format!("{}..={}", accepts.start(), accepts.end()),
                        found: children.len(),
                    });
                }
                let exec = Exec::Custom(Box::new(Custom { node: Some(node) }));
                (exec, children)
            }
            Body::Btcpp(kind, children) => {
                if children.is_empty() {
                    return Err(Error::Arity {
                        node: name,
                        expected: "1..".into(),
                        found: 0,
                    });
                }
                let exec = Exec::Btcpp {
                    kind,
                    current: 0,
                    all_skipped: false,
                };
                (exec, children)
            }
        };
        self.slots.push(Slot {
            status: None,
            hooked,
            first_child: self.child_ids.len() as u32,
            child_count: children.len() as u32,
            exec,
        });
        self.meta.push(Meta {
            name,
            type_id,
            kind,
            parent,
            hook_attributes,
            model,
        });
        // Reserve this node's contiguous run of child ids, then fill it depth-first.
        let first = self.child_ids.len();
        self.child_ids
            .extend(std::iter::repeat_n(NodeId(NONE), children.len()));
        for (k, child) in children.into_iter().enumerate() {
            let child_id = self.add(child, Some(id))?;
            self.child_ids[first + k] = child_id;
        }
        Ok(id)
    }

    // ---------------------------------------------------------------- introspection

    /// The root's id (always `NodeId(0)`).
    pub fn root(&self) -> NodeId {
        NodeId(0)
    }
    /// Number of nodes.
    pub fn len(&self) -> usize {
        self.slots.len()
    }
    /// Never true: a tree has at least its root.
    pub fn is_empty(&self) -> bool {
        self.slots.is_empty()
    }
    /// All node ids in pre-order.
    pub fn ids(&self) -> impl Iterator<Item = NodeId> + '_ {
        (0..self.slots.len() as u32).map(NodeId)
    }
    /// A node's name, or `None` for an id not in this tree.
    pub fn name(&self, id: NodeId) -> Option<&str> {
        self.meta.get(id.index()).map(|m| m.name.as_str())
    }
    /// A node's type ID (its element name in BehaviorTree.CPP XML).
    pub fn type_id(&self, id: NodeId) -> Option<&str> {
        self.meta.get(id.index()).map(|m| m.type_id.as_str())
    }
    /// A node's scripted pre- and post-conditions as XML attributes (`_skipIf`, ...;
    /// empty for most nodes).
    pub fn condition_attributes(&self, id: NodeId) -> &[(String, String)] {
        self.meta
            .get(id.index())
            .map(|m| m.hook_attributes.as_slice())
            .unwrap_or_default()
    }

    /// The ID of the `BehaviorTree` the tree was loaded from (`None` for a tree built in
    /// Rust); export and Groot2 name the main tree with it.
    pub fn tree_id(&self) -> Option<&str> {
        self.model(self.root())?.tree_id.as_deref()
    }

    pub(crate) fn model(&self, id: NodeId) -> Option<&crate::node::NodeModel> {
        self.meta.get(id.index())?.model.as_deref()
    }

    /// What a node is.
    pub fn node_type(&self, id: NodeId) -> Option<&NodeType> {
        self.meta.get(id.index()).map(|m| &m.kind)
    }
    /// A node's parent (`None` for the root or an unknown id).
    pub fn parent(&self, id: NodeId) -> Option<NodeId> {
        self.meta.get(id.index()).and_then(|m| m.parent)
    }
    /// A node's children in order (empty for leaves and unknown ids).
    pub fn children(&self, id: NodeId) -> &[NodeId] {
        match self.slots.get(id.index()) {
            Some(s) => {
                let a = s.first_child as usize;
                &self.child_ids[a..a + s.child_count as usize]
            }
            None => &[],
        }
    }
    /// A node's status after the last tick; `None` if not ticked since it was reset or halted.
    pub fn status(&self, id: NodeId) -> Option<Status> {
        self.slots.get(id.index()).and_then(|s| s.status)
    }
    /// The first node (in pre-order) with this name.
    pub fn find(&self, name: &str) -> Option<NodeId> {
        self.meta
            .iter()
            .position(|m| m.name == name)
            .map(|i| NodeId(i as u32))
    }
    /// How many times the tree has been ticked.
    pub fn tick_count(&self) -> u64 {
        self.tick_count
    }
    /// The clock timing nodes read.
    pub fn clock(&self) -> &dyn Clock {
        self.clock.as_ref()
    }
    /// The leaves that are running after the last tick, in pre-order (py_trees' `tip`
    /// generalised to parallels): what the tree is doing now.
    pub fn running_leaves(&self) -> impl Iterator<Item = NodeId> + '_ {
        self.ids().filter(|&id| {
            let s = &self.slots[id.index()];
            s.child_count == 0 && s.status == Some(Status::Running) && self.is_active(id)
        })
    }

    /// A node is active if it and every ancestor are running.
    fn is_active(&self, mut id: NodeId) -> bool {
        loop {
            if self.slots[id.index()].status != Some(Status::Running) {
                return false;
            }
            match self.meta[id.index()].parent {
                Some(p) => id = p,
                None => return true,
            }
        }
    }

    // ---------------------------------------------------------------- ticking

    /// Ticks the tree once from the root.
    pub fn tick(&mut self, ctx: &mut C) -> Status {
        self.tick_with(ctx, &mut NoObserver)
    }

    /// Ticks the tree once, reporting every event to `observer`.
    pub fn tick_with<O: Observer + ?Sized>(&mut self, ctx: &mut C, observer: &mut O) -> Status {
        self.tick_count += 1;
        let tick = self.tick_count;
        observer.on_event(&Event::TickStarted { tick });
        let status = self.tick_node(0, ctx, observer);
        observer.on_event(&Event::TickFinished { tick, status });
        status
    }

    /// Halts every running node (children before parents) and resets the tree, as
    /// py_trees' `root.stop(INVALID)` and BT.CPP's `haltTree()`.
    pub fn halt(&mut self, ctx: &mut C) {
        self.halt_with(ctx, &mut NoObserver)
    }

    /// [`Tree::halt`], reporting the halts to `observer`.
    pub fn halt_with<O: Observer + ?Sized>(&mut self, ctx: &mut C, observer: &mut O) {
        if self.slots[0].status.is_some() {
            self.reset(0, ctx, observer);
        }
        // As BT.CPP's haltTree, which halts every node: nodes left with a status under an
        // idle parent (BT.CPP's halts are shallow) are made idle, and every control
        // node's state is cleared.
        for slot in &mut self.slots {
            slot.status = None;
            match &mut slot.exec {
                Exec::Custom(custom) => {
                    if let Some(node) = custom.node.as_mut() {
                        node.on_halted(ctx);
                    }
                }
                Exec::Btcpp { current, .. } => *current = 0,
                _ => {}
            }
        }
    }

    #[inline]
    fn child(&self, i: usize, k: u32) -> usize {
        self.child_ids[(self.slots[i].first_child + k) as usize].index()
    }

    pub(crate) fn tick_node<O: Observer + ?Sized>(
        &mut self,
        i: usize,
        ctx: &mut C,
        obs: &mut O,
    ) -> Status {
        if self.slots[i].hooked {
            return self.tick_hooked(i, ctx, obs);
        }
        let previous = self.slots[i].status;
        let status = match &mut self.slots[i].exec {
            Exec::Condition(f) => Status::from(f(ctx)),
            Exec::Action(a, hold) => match previous {
                Some(Status::Running) => a.on_running(ctx),
                // BT.CPP's tick loop makes a completed root idle: it never holds.
                Some(done) if *hold && done.is_completed() && i != 0 => done,
                _ => a.on_start(ctx),
            },
            Exec::Sequence { memory, .. } => {
                let memory = *memory;
                self.tick_sequence(i, memory, ctx, obs)
            }
            Exec::Fallback { memory, .. } => {
                let memory = *memory;
                self.tick_fallback(i, memory, ctx, obs)
            }
            Exec::Parallel { .. } => self.tick_parallel(i, ctx, obs),
            Exec::Custom(_) => self.tick_custom(i, previous, ctx, obs),
            Exec::Btcpp { .. } => self.tick_btcpp(i, previous, ctx, obs),
            _ => self.tick_decorator(i, ctx, obs),
        };
        self.slots[i].status = Some(status);
        if obs.enabled() {
            let tick = self.tick_count;
            let node = NodeId(i as u32);
            let name = self.meta[i].name.as_str();
            obs.on_event(&Event::Ticked {
                tick,
                node,
                name,
                previous,
                status,
            });
            if previous != Some(status) {
                obs.on_event(&Event::StatusChanged {
                    tick,
                    node,
                    name,
                    from: previous,
                    to: Some(status),
                });
            }
        }
        status
    }

    /// The node's own tick, its hooks aside (they are off while it runs).
    #[cold]
    #[inline(never)]
    fn tick_unhooked<O: Observer + ?Sized>(
        &mut self,
        i: usize,
        ctx: &mut C,
        obs: &mut O,
    ) -> Status {
        self.slots[i].hooked = false;
        let status = self.tick_node(i, ctx, obs);
        self.slots[i].hooked = true;
        status
    }

    /// A node with pre- and post-conditions (BT.CPP's `_skipIf`, `_onSuccess`, ...).
    #[cold]
    #[inline(never)]
    fn tick_hooked<O: Observer + ?Sized>(&mut self, i: usize, ctx: &mut C, obs: &mut O) -> Status {
        let Some(mut hooks) = self.hooks[i].take() else {
            return self.tick_unhooked(i, ctx, obs);
        };
        let previous = self.slots[i].status;
        let status = match hooks.before(ctx, previous) {
            Pre::Tick => self.tick_unhooked(i, ctx, obs),
            Pre::Return(status) => self.set_unticked(i, status, obs),
            Pre::HaltAndSkip => {
                self.hooks[i] = Some(hooks);
                self.halt_child(i, ctx, obs);
                let Some(h) = self.hooks[i].take() else {
                    return Status::Skipped;
                };
                hooks = h;
                self.set_unticked(i, Status::Skipped, obs)
            }
        };
        hooks.after(ctx, status);
        self.hooks[i] = Some(hooks);
        status
    }

    /// A hooked node was halted: its `_onHalted`.
    #[cold]
    #[inline(never)]
    fn halted_hook(&mut self, i: usize, ctx: &mut C) {
        if let Some(h) = self.hooks[i].as_mut() {
            h.halted(ctx);
        }
    }

    /// A node's status decided without ticking it (by a pre-condition).
    #[cold]
    #[inline(never)]
    fn set_unticked<O: Observer + ?Sized>(
        &mut self,
        i: usize,
        status: Status,
        obs: &mut O,
    ) -> Status {
        let previous = self.slots[i].status;
        self.slots[i].status = Some(status);
        if obs.enabled() && previous != Some(status) {
            obs.on_event(&Event::StatusChanged {
                tick: self.tick_count,
                node: NodeId(i as u32),
                name: self.meta[i].name.as_str(),
                from: previous,
                to: Some(status),
            });
        }
        status
    }

    /// Ticks a child, evaluating a condition in place (no call, no event to build) when
    /// nobody observes: conditions are most of a tree's leaves.
    #[inline(always)]
    pub(crate) fn tick_child<O: Observer + ?Sized>(
        &mut self,
        c: usize,
        ctx: &mut C,
        obs: &mut O,
    ) -> Status {
        if !obs.enabled() && !self.slots[c].hooked {
            if let Exec::Condition(f) = &self.slots[c].exec {
                let s = Status::from(f(ctx));
                self.slots[c].status = Some(s);
                return s;
            }
        }
        self.tick_node(c, ctx, obs)
    }

    fn set_current(&mut self, i: usize, k: u32) {
        if let Exec::Sequence { current, .. } | Exec::Fallback { current, .. } =
            &mut self.slots[i].exec
        {
            *current = k;
        }
    }

    fn current(&self, i: usize) -> u32 {
        match &self.slots[i].exec {
            Exec::Sequence { current, .. } | Exec::Fallback { current, .. } => *current,
            _ => NONE,
        }
    }

    /// Resets children `from..` of node `i` that have a status (halting running ones).
    fn reset_children_from<O: Observer + ?Sized>(
        &mut self,
        i: usize,
        from: u32,
        to: u32,
        ctx: &mut C,
        obs: &mut O,
    ) {
        for k in from..to {
            let c = self.child(i, k);
            if self.slots[c].status.is_some() {
                self.reset(c, ctx, obs);
            }
        }
    }

    // py_trees 2.6 composites.Sequence.tick
    fn tick_sequence<O: Observer + ?Sized>(
        &mut self,
        i: usize,
        memory: bool,
        ctx: &mut C,
        obs: &mut O,
    ) -> Status {
        let len = self.slots[i].child_count;
        let mut index = 0;
        if self.slots[i].status != Some(Status::Running) {
            self.set_current(i, 0);
            self.reset_children_from(i, 0, len, ctx, obs);
        } else if memory && self.current(i) != NONE {
            index = self.current(i);
        } else {
            self.set_current(i, 0);
        }
        if len == 0 {
            self.set_current(i, NONE);
            return Status::Success;
        }
        let mut skipped = 0;
        for k in index..len {
            let c = self.child(i, k);
            match self.tick_child(c, ctx, obs) {
                Status::Success => {}
                Status::Skipped => skipped += 1,
                s => {
                    self.set_current(i, k);
                    if !memory {
                        self.reset_children_from(i, k + 1, len, ctx, obs);
                    }
                    return s;
                }
            }
        }
        self.set_current(i, len - 1);
        if skipped == len {
            Status::Skipped
        } else {
            Status::Success
        }
    }

    // py_trees 2.6 composites.Selector.tick
    fn tick_fallback<O: Observer + ?Sized>(
        &mut self,
        i: usize,
        memory: bool,
        ctx: &mut C,
        obs: &mut O,
    ) -> Status {
        let len = self.slots[i].child_count;
        if self.slots[i].status != Some(Status::Running) {
            self.set_current(i, 0);
        }
        if len == 0 {
            self.set_current(i, NONE);
            return Status::Failure;
        }
        let index = if memory {
            let current = self.current(i);
            self.reset_children_from(i, 0, current, ctx, obs);
            current
        } else {
            0
        };
        let previous = self.current(i);
        let mut skipped = 0;
        for k in index..len {
            let c = self.child(i, k);
            match self.tick_child(c, ctx, obs) {
                Status::Failure => {}
                Status::Skipped => skipped += 1,
                s => {
                    self.set_current(i, k);
                    if previous != k {
                        self.reset_children_from(i, k + 1, len, ctx, obs);
                    }
                    return s;
                }
            }
        }
        self.set_current(i, len - 1);
        if skipped == len {
            Status::Skipped
        } else {
            Status::Failure
        }
    }

    // py_trees 2.6 composites.Parallel.tick, generalised to thresholds
    fn tick_parallel<O: Observer + ?Sized>(
        &mut self,
        i: usize,
        ctx: &mut C,
        obs: &mut O,
    ) -> Status {
        let (needed, failure_threshold, synchronise) = match self.slots[i].exec {
            Exec::Parallel {
                success_needed,
                failure_threshold,
                synchronise,
            } => (success_needed, failure_threshold, synchronise),
            _ => return Status::Failure,
        };
        let len = self.slots[i].child_count;
        if self.slots[i].status != Some(Status::Running) {
            self.reset_children_from(i, 0, len, ctx, obs);
        }
        if len == 0 {
            return Status::Success;
        }
        let (mut successes, mut failures, mut skipped) = (0u32, 0u32, 0u32);
        for k in 0..len {
            let c = self.child(i, k);
            let s = match self.slots[c].status {
                Some(done) if synchronise && done.is_completed() => done,
                _ => self.tick_node(c, ctx, obs),
            };
            match s {
                Status::Success => successes += 1,
                Status::Failure => failures += 1,
                Status::Skipped => skipped += 1,
                Status::Running => {}
            }
        }
        // A skipped child counts neither way; "all" means all that ran.
        let needed = if needed == len { len - skipped } else { needed };
        let status = if skipped == len {
            Status::Skipped
        } else if failures >= failure_threshold || len - skipped - failures < needed {
            Status::Failure
        } else if successes >= needed {
            Status::Success
        } else {
            Status::Running
        };
        if status != Status::Running {
            for k in 0..len {
                let c = self.child(i, k);
                if self.slots[c].status == Some(Status::Running) {
                    self.reset(c, ctx, obs);
                }
            }
        }
        status
    }

    // py_trees 2.6 decorators: Decorator.tick plus each one's initialise/update/terminate
    fn tick_decorator<O: Observer + ?Sized>(
        &mut self,
        i: usize,
        ctx: &mut C,
        obs: &mut O,
    ) -> Status {
        let c = self.child(i, 0);
        let started = self.slots[i].status != Some(Status::Running);
        match &mut self.slots[i].exec {
            Exec::Guard(condition) if !condition(ctx) => {
                if self.slots[c].status == Some(Status::Running) {
                    self.reset(c, ctx, obs);
                }
                return Status::Failure;
            }
            Exec::RunOnce { result: Some(s) } => return *s,
            Exec::Repeat { count, .. } if started => *count = 0,
            Exec::Retry { failures, .. } if started => *failures = 0,
            Exec::Timeout { duration, deadline } if started => {
                *deadline = self.clock.now() + *duration;
            }
            _ => {}
        }
        let child_status = self.tick_node(c, ctx, obs);
        let status = match &mut self.slots[i].exec {
            Exec::Inverter => child_status.inverted(),
            Exec::ForceSuccess if child_status == Status::Failure => Status::Success,
            Exec::ForceFailure if child_status == Status::Success => Status::Failure,
            Exec::Repeat { n, count } if child_status == Status::Success => {
                *count += 1;
                if *count >= *n {
                    Status::Success
                } else {
                    Status::Running
                }
            }
            Exec::Retry { n, failures } if child_status == Status::Failure => {
                *failures += 1;
                if *failures < *n {
                    Status::Running
                } else {
                    Status::Failure
                }
            }
            Exec::Timeout { deadline, .. } if child_status == Status::Running => {
                let deadline = *deadline;
                if self.clock.now() > deadline {
                    self.reset(c, ctx, obs);
                    Status::Failure
                } else {
                    Status::Running
                }
            }
            Exec::RunOnce { result } if child_status.is_completed() => {
                *result = Some(child_status);
                child_status
            }
            _ => child_status,
        };
        if status != Status::Running && self.slots[c].status == Some(Status::Running) {
            self.reset(c, ctx, obs);
        }
        status
    }

    // A ControlNode's tick, then the halt contract: abandoned or left-over running children
    // are halted.
    #[inline(never)]
    fn tick_custom<O: Observer + ?Sized>(
        &mut self,
        i: usize,
        previous: Option<Status>,
        ctx: &mut C,
        obs: &mut O,
    ) -> Status {
        let Exec::Custom(custom) = &mut self.slots[i].exec else {
            return Status::Failure;
        };
        let Some(mut node) = custom.node.take() else {
            return Status::Failure;
        };
        // Each custom tick has its own stamp (a u64 never wraps), so nothing is cleared.
        self.custom_ticks += 1;
        let stamp = self.custom_ticks;
        let enabled = obs.enabled();
        let mut observer = ObserverRef(obs);
        let status = {
            let mut children = Children {
                len: self.slots[i].child_count as usize,
                tree: self,
                node: i,
                previous,
                stamp,
                observer: if enabled { Some(&mut observer) } else { None },
            };
            node.tick(ctx, &mut children)
        };
        for k in 0..self.slots[i].child_count {
            let c = self.child(i, k);
            if self.slots[c].status == Some(Status::Running)
                && (self.ticked_by[c] != stamp || status != Status::Running)
            {
                self.halt_child(c, ctx, observer.0);
            }
        }
        if let Exec::Custom(custom) = &mut self.slots[i].exec {
            custom.node = Some(node);
        }
        status
    }

    /// A native BT.CPP composite's tick (`btcpp::native`); its state is copied out and
    /// back, since its children, not it, are reached during the tick.
    fn tick_btcpp<O: Observer + ?Sized>(
        &mut self,
        i: usize,
        previous: Option<Status>,
        ctx: &mut C,
        obs: &mut O,
    ) -> Status {
        let Exec::Btcpp {
            kind,
            mut current,
            mut all_skipped,
        } = self.slots[i].exec
        else {
            return Status::Failure;
        };
        let mut children = Native {
            first: self.slots[i].first_child as usize,
            len: self.slots[i].child_count as usize,
            tree: self,
            previous,
            observer: obs,
        };
        let status = kind.tick(&mut current, &mut all_skipped, ctx, &mut children);
        if kind.has_memory() {
            if let Exec::Btcpp {
                current: c,
                all_skipped: a,
                ..
            } = &mut self.slots[i].exec
            {
                (*c, *a) = (current, all_skipped);
            }
        }
        status
    }

    /// The `k`-th of the child ids starting at `first` (a node's run of them).
    #[inline(always)]
    pub(crate) fn child_at(&self, first: usize, k: usize) -> usize {
        self.child_ids[first + k].index()
    }

    #[inline(always)]
    pub(crate) fn child_index(&self, i: usize, k: usize) -> usize {
        assert!(
            k < self.slots[i].child_count as usize,
            "child {k} of a node with {} children",
            self.slots[i].child_count
        );
        self.child(i, k as u32)
    }

    pub(crate) fn slot_status(&self, i: usize) -> Option<Status> {
        self.slots[i].status
    }

    /// BT.CPP's `haltChild`: a running node is halted (each of its children in turn
    /// gets this same treatment), then the node is made idle. Unlike py_trees' `stop`,
    /// the subtree of a node that is not running keeps its statuses.
    #[inline(always)]
    pub(crate) fn halt_child<O: Observer + ?Sized>(&mut self, i: usize, ctx: &mut C, obs: &mut O) {
        if self.slots[i].status == Some(Status::Running) {
            self.halt_running(i, ctx, obs);
        }
        self.slots[i].status = None;
    }

    /// [`Tree::halt_child`] of a running node.
    #[inline(never)]
    fn halt_running<O: Observer + ?Sized>(&mut self, i: usize, ctx: &mut C, obs: &mut O) {
        for k in 0..self.slots[i].child_count {
            let c = self.child(i, k);
            self.halt_child(c, ctx, obs);
        }
        match &mut self.slots[i].exec {
            Exec::Action(a, _) => a.on_halted(ctx),
            Exec::Custom(custom) => {
                if let Some(node) = custom.node.as_mut() {
                    node.on_halted(ctx);
                }
            }
            Exec::Sequence { current, .. } | Exec::Fallback { current, .. } => *current = NONE,
            Exec::Btcpp { current, .. } => *current = 0,
            _ => {}
        }
        if self.slots[i].hooked {
            self.halted_hook(i, ctx);
        }
        if obs.enabled() {
            obs.on_event(&Event::Halted {
                tick: self.tick_count,
                node: NodeId(i as u32),
                name: self.meta[i].name.as_str(),
            });
        }
    }

    /// py_trees `stop(INVALID)`: halts the node if it runs, resets it and its subtree.
    fn reset<O: Observer + ?Sized>(&mut self, i: usize, ctx: &mut C, obs: &mut O) {
        let was_running = self.slots[i].status == Some(Status::Running);
        let len = self.slots[i].child_count;
        match &mut self.slots[i].exec {
            Exec::Condition(_) => {}
            Exec::Action(a, _) => {
                if was_running {
                    a.on_halted(ctx);
                }
            }
            Exec::Sequence { current, .. } | Exec::Fallback { current, .. } => {
                *current = NONE;
                self.reset_children_from(i, 0, len, ctx, obs);
            }
            Exec::Btcpp { .. } => {
                self.reset_children_from(i, 0, len, ctx, obs);
                if let Exec::Btcpp { current, .. } = &mut self.slots[i].exec {
                    if was_running {
                        *current = 0;
                    }
                }
            }
            Exec::Custom(_) => {
                self.reset_children_from(i, 0, len, ctx, obs);
                if was_running {
                    if let Exec::Custom(custom) = &mut self.slots[i].exec {
                        if let Some(node) = custom.node.as_mut() {
                            node.on_halted(ctx);
                        }
                    }
                }
            }
            _ => self.reset_children_from(i, 0, len, ctx, obs),
        }
        self.slots[i].status = None;
        if was_running && self.slots[i].hooked {
            self.halted_hook(i, ctx);
        }
        if was_running && obs.enabled() {
            obs.on_event(&Event::Halted {
                tick: self.tick_count,
                node: NodeId(i as u32),
                name: self.meta[i].name.as_str(),
            });
        }
    }
}

fn default_type_id(name: &str, kind: &NodeType) -> String {
    match crate::xml::builtin_id(kind) {
        Some(id) => id.to_string(),
        None => {
            let id: String = name
                .chars()
                .filter(|c| c.is_ascii_alphanumeric() || *c == '_')
                .collect();
            if id.is_empty() || id.starts_with(|c: char| c.is_ascii_digit()) {
                format!("Leaf{id}")
            } else {
                id
            }
        }
    }
}

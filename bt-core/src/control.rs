//! Custom control nodes and decorators: [`ControlNode`] and its view of the children.

use crate::observer::{NoObserver, Observer};
use crate::tree::Tree;
use crate::Status;
use std::ops::RangeInclusive;
use std::time::Duration;

/// A control node or decorator with its own tick logic over its children.
///
/// The node decides which children to tick and what its own status is; it reaches them
/// only through [`Children`], which ticks, halts and reads them. Whatever the node does,
/// the engine keeps the halt contract every built-in node keeps:
///
/// * a child the node leaves `Running` without ticking it on a tick of the node (it was
///   abandoned) is halted when that tick returns;
/// * when the node completes (any status but `Running`), its running children are halted;
/// * when the node itself is halted, its running children are halted first (children
///   before parents), then [`ControlNode::on_halted`] is called.
///
/// So a child is halted exactly once, and only if it was running. BehaviorTree.CPP's
/// built-ins ([`crate::btcpp`]) and Nav2's control nodes ([`crate::nav2`]) are written
/// with this trait.
///
/// ```
/// use bt_core::{Children, ControlNode, Node, Status, Tree};
///
/// /// Ticks its children in turn, one per tick, succeeding after a full round.
/// struct OnePerTick { next: usize }
///
/// impl<C> ControlNode<C> for OnePerTick {
///     fn tick(&mut self, ctx: &mut C, children: &mut Children<'_, C>) -> Status {
///         match children.tick(self.next, ctx) {
///             Status::Failure => { self.next = 0; Status::Failure }
///             Status::Running => Status::Running,
///             _ if self.next + 1 == children.len() => { self.next = 0; Status::Success }
///             _ => { self.next += 1; Status::Running }
///         }
///     }
///     fn on_halted(&mut self, _ctx: &mut C) { self.next = 0; }
///     fn child_count(&self) -> std::ops::RangeInclusive<usize> { 1..=usize::MAX }
/// }
///
/// let root = Node::control("Round", "OnePerTick", OnePerTick { next: 0 }, vec![
///     Node::condition("A", |_: &()| true),
///     Node::condition("B", |_: &()| true),
/// ]);
/// let mut tree = Tree::new(root)?;
/// assert_eq!(tree.tick(&mut ()), Status::Running);
/// assert_eq!(tree.tick(&mut ()), Status::Success);
/// # Ok::<(), bt_core::Error>(())
/// ```
pub trait ControlNode<C>: Send {
    /// One tick of the node: tick children through `children`, return the node's status.
    fn tick(&mut self, ctx: &mut C, children: &mut Children<'_, C>) -> Status;

    /// The node was running and has been halted (its running children already were), or
    /// the whole tree was halted ([`Tree::halt`], running or not): clear its state so
    /// that its next tick starts afresh.
    fn on_halted(&mut self, ctx: &mut C) {
        let _ = ctx;
    }

    /// Called once when the tree is built, with the node's number of children: size any
    /// per-child state here, so that ticks allocate nothing (default: nothing to do).
    fn prepare(&mut self, children: usize) {
        let _ = children;
    }

    /// How many children the node accepts, checked when the tree is built (default: any).
    fn child_count(&self) -> RangeInclusive<usize> {
        0..=usize::MAX
    }

    /// The node's settings as XML attributes, for export (default: none).
    fn attributes(&self) -> Vec<(String, String)> {
        Vec::new()
    }
}

/// What the BT.CPP composites' algorithms need of their children, so that each is
/// written once and runs both as a [`ControlNode`] (through [`Children`]) and natively
/// (`btcpp::native`).
pub(crate) trait ChildAccess<C> {
    fn len(&self) -> usize;
    fn tick(&mut self, k: usize, ctx: &mut C) -> Status;
    fn halt(&mut self, k: usize, ctx: &mut C);
    fn previous_status(&self) -> Option<Status>;
    #[inline(always)]
    fn halt_all(&mut self, ctx: &mut C) {
        for k in 0..self.len() {
            self.halt(k, ctx);
        }
    }
}

impl<C> ChildAccess<C> for Children<'_, C> {
    #[inline(always)]
    fn len(&self) -> usize {
        Children::len(self)
    }
    #[inline(always)]
    fn tick(&mut self, k: usize, ctx: &mut C) -> Status {
        Children::tick(self, k, ctx)
    }
    #[inline(always)]
    fn halt(&mut self, k: usize, ctx: &mut C) {
        Children::halt(self, k, ctx)
    }
    #[inline(always)]
    fn previous_status(&self) -> Option<Status> {
        Children::previous_status(self)
    }
}

/// Object-safe view of an observer whose type may be unsized.
pub(crate) struct ObserverRef<'o, O: ?Sized>(pub(crate) &'o mut O);

impl<O: Observer + ?Sized> Observer for ObserverRef<'_, O> {
    fn enabled(&self) -> bool {
        self.0.enabled()
    }
    fn on_event(&mut self, event: &crate::Event<'_>) {
        self.0.on_event(event)
    }
}

/// A [`ControlNode`]'s access to its children during one of its ticks.
///
/// Child indices run from 0 to [`len`](Children::len)` - 1`; an index out of that range
/// is a bug in the node and panics, as slice indexing does.
pub struct Children<'a, C> {
    pub(crate) tree: &'a mut Tree<C>,
    pub(crate) node: usize,
    pub(crate) previous: Option<Status>,
    pub(crate) len: usize,
    /// This tick's stamp, left on each child it ticks (`Tree::ticked_by`).
    pub(crate) stamp: u64,
    /// `None` when nothing observes: children then tick on the observer-free path.
    pub(crate) observer: Option<&'a mut dyn Observer>,
}

impl<C> Children<'_, C> {
    /// Number of children.
    #[inline]
    pub fn len(&self) -> usize {
        self.len
    }

    /// `true` for a node without children.
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// Ticks child `k` and returns its status.
    #[inline(always)]
    pub fn tick(&mut self, k: usize, ctx: &mut C) -> Status {
        let c = self.tree.child_index(self.node, k);
        self.tree.ticked_by[c] = self.stamp;
        match self.observer.as_deref_mut() {
            Some(observer) => self.tree.tick_node(c, ctx, observer),
            None => self.tree.tick_node(c, ctx, &mut NoObserver),
        }
    }

    /// Child `k`'s status after its last tick; `None` if idle (never ticked, or halted).
    #[inline(always)]
    pub fn status(&self, k: usize) -> Option<Status> {
        let c = self.tree.child_index(self.node, k);
        self.tree.slot_status(c)
    }

    /// BT.CPP's `haltChild`: halts child `k` if it runs (and, in turn, its running
    /// descendants), and makes it idle either way, so that its next tick starts it
    /// afresh. As in BT.CPP, the subtree of a child that was not running keeps its
    /// statuses.
    #[inline(always)]
    pub fn halt(&mut self, k: usize, ctx: &mut C) {
        let c = self.tree.child_index(self.node, k);
        match self.observer.as_deref_mut() {
            Some(observer) => self.tree.halt_child(c, ctx, observer),
            None => self.tree.halt_child(c, ctx, &mut NoObserver),
        }
    }

    /// BT.CPP's `resetChildren`: [`halt`](Children::halt) on every child.
    pub fn halt_all(&mut self, ctx: &mut C) {
        for k in 0..self.len() {
            self.halt(k, ctx);
        }
    }

    /// This node's own status before this tick: `Some(Running)` when it resumes; anything
    /// else (`None` when idle, or the status it completed with) means it starts afresh.
    pub fn previous_status(&self) -> Option<Status> {
        self.previous
    }

    /// The tree's clock, for nodes that wait or limit a rate.
    pub fn now(&self) -> Duration {
        self.tree.clock().now()
    }
}

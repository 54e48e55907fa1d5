//! Watching a tree tick: events, a JSON-lines recorder, and an in-memory trace.

use crate::{NodeId, Status};

/// Something that happened during a tick (or a halt).
///
/// Per tick: `TickStarted`, then for each node ticked, in the order their ticks
/// *return* (children before parents), `Ticked` and, if its status differs from before,
/// `StatusChanged`; `Halted` when a running node is abandoned; `TickFinished` last.
/// Completed nodes that a parent resets to idle emit nothing.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
#[cfg_attr(feature = "serde", serde(tag = "event", rename_all = "snake_case"))]
pub enum Event<'a> {
    /// A tick of the root begins.
    TickStarted {
        /// Tick number (1 for the first tick).
        tick: u64,
    },
    /// A node was ticked and returned `status`.
    Ticked {
        /// Tick number.
        tick: u64,
        /// The node.
        node: NodeId,
        /// Its name.
        name: &'a str,
        /// Its status before this tick (`None`: idle).
        previous: Option<Status>,
        /// What it returned.
        status: Status,
    },
    /// A node's status changed as a result of being ticked.
    StatusChanged {
        /// Tick number.
        tick: u64,
        /// The node.
        node: NodeId,
        /// Its name.
        name: &'a str,
        /// Before.
        from: Option<Status>,
        /// After.
        to: Option<Status>,
    },
    /// A running node was abandoned and halted.
    Halted {
        /// Tick number (the last tick's, for a halt between ticks).
        tick: u64,
        /// The node.
        node: NodeId,
        /// Its name.
        name: &'a str,
    },
    /// The tick of the root returned.
    TickFinished {
        /// Tick number.
        tick: u64,
        /// The root's status.
        status: Status,
    },
}

/// Receives the events of [`Tree::tick_with`](crate::Tree::tick_with).
pub trait Observer {
    /// One event; called synchronously from the tick, so keep it cheap.
    fn on_event(&mut self, event: &Event<'_>);
    /// `false` lets the engine skip building events altogether (only [`NoObserver`]).
    fn enabled(&self) -> bool {
        true
    }
}

/// The observer of [`Tree::tick`](crate::Tree::tick): does nothing, compiled away.
#[derive(Debug, Clone, Copy, Default)]
pub struct NoObserver;

impl Observer for NoObserver {
    #[inline(always)]
    fn on_event(&mut self, _: &Event<'_>) {}
    #[inline(always)]
    fn enabled(&self) -> bool {
        false
    }
}

impl<O: Observer + ?Sized> Observer for &mut O {
    fn on_event(&mut self, event: &Event<'_>) {
        (**self).on_event(event)
    }
    fn enabled(&self) -> bool {
        (**self).enabled()
    }
}

impl<A: Observer, B: Observer> Observer for (A, B) {
    fn on_event(&mut self, event: &Event<'_>) {
        self.0.on_event(event);
        self.1.on_event(event);
    }
}

/// One tick as a [`TickTrace`] saw it.
#[derive(Debug, Clone, PartialEq, Eq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct TickRecord {
    /// Tick number.
    pub tick: u64,
    /// The root's status (`None` for halts outside a tick).
    pub status: Option<Status>,
    /// Nodes ticked, in the order their ticks returned.
    pub ticked: Vec<NodeId>,
    /// Nodes halted, in order.
    pub halted: Vec<NodeId>,
}

/// Keeps every tick's record in memory: for tests, replay and post-mortems.
///
/// ```
/// use bt_core::{Node, Status, TickTrace, Tree};
///
/// let mut tree = Tree::new(Node::reactive_fallback("F", vec![
///     Node::condition("A?", |_: &()| false),
///     Node::action_fn("B!", |_: &mut ()| Status::Running),
/// ])).unwrap();
/// let mut trace = TickTrace::default();
/// tree.tick_with(&mut (), &mut trace);
/// let names: Vec<_> = trace.records()[0].ticked.iter().map(|&id| tree.name(id).unwrap()).collect();
/// assert_eq!(names, ["A?", "B!", "F"]);
/// ```
#[derive(Debug, Clone, Default)]
pub struct TickTrace {
    records: Vec<TickRecord>,
}

impl TickTrace {
    /// The ticks recorded so far.
    pub fn records(&self) -> &[TickRecord] {
        &self.records
    }
    /// Forgets the ticks recorded so far.
    pub fn clear(&mut self) {
        self.records.clear();
    }
    fn current(&mut self, tick: u64) -> &mut TickRecord {
        if self.records.last().is_none_or(|r| r.tick != tick) {
            self.records.push(TickRecord {
                tick,
                ..TickRecord::default()
            });
        }
        let last = self.records.len() - 1;
        &mut self.records[last]
    }
}

impl Observer for TickTrace {
    fn on_event(&mut self, event: &Event<'_>) {
        match *event {
            Event::TickStarted { tick } => {
                self.records.push(TickRecord {
                    tick,
                    ..TickRecord::default()
                });
            }
            Event::Ticked { tick, node, .. } => self.current(tick).ticked.push(node),
            Event::Halted { tick, node, .. } => self.current(tick).halted.push(node),
            Event::TickFinished { tick, status } => self.current(tick).status = Some(status),
            Event::StatusChanged { .. } => {}
        }
    }
}

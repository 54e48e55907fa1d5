//! Describing a tree: leaves, control nodes and decorators, before it is built.

use crate::{ControlNode, Status};
use std::time::Duration;

/// A long-running leaf with a life cycle, like BehaviorTree.CPP's `StatefulActionNode`
/// and py_trees' `initialise` / `update` / `terminate(INVALID)`.
///
/// * [`on_start`](Action::on_start) is called on a tick when the action is not already
///   running (first tick, or after it completed or was halted).
/// * [`on_running`](Action::on_running) is called on the following ticks while it runs.
/// * [`on_halted`](Action::on_halted) is called exactly once if the action returned
///   `Running` and was then abandoned by its parent or by [`Tree::halt`](crate::Tree::halt).
///   It is never called for an action that completed.
///
/// A tick must not block: long work is started in `on_start` (a thread, a request),
/// polled in `on_running`, and cancelled in `on_halted`.
///
/// ```
/// use bt_core::{Action, Node, Status, Tree};
///
/// struct Countdown(u32);
/// impl Action<u32> for Countdown {
///     fn on_start(&mut self, _ctx: &mut u32) -> Status {
///         self.0 = 2;
///         Status::Running
///     }
///     fn on_running(&mut self, ticks: &mut u32) -> Status {
///         *ticks += 1;
///         self.0 -= 1;
///         if self.0 == 0 { Status::Success } else { Status::Running }
///     }
/// }
///
/// let mut tree = Tree::new(Node::action("Countdown", Countdown(0))).unwrap();
/// let mut ticks = 0;
/// assert_eq!(tree.tick(&mut ticks), Status::Running);
/// assert_eq!(tree.tick(&mut ticks), Status::Running);
/// assert_eq!(tree.tick(&mut ticks), Status::Success);
/// assert_eq!(ticks, 2);
/// ```
pub trait Action<C> {
    /// First tick of a run of this action.
    fn on_start(&mut self, ctx: &mut C) -> Status;
    /// Every later tick while the action is running.
    fn on_running(&mut self, ctx: &mut C) -> Status;
    /// The action was running and has been abandoned: stop its work.
    fn on_halted(&mut self, ctx: &mut C) {
        let _ = ctx;
    }
}

/// An [`Action`] made of one closure, called on every tick; it has nothing to cancel.
pub(crate) struct FnAction<F>(pub(crate) F);

impl<C, F: FnMut(&mut C) -> Status> Action<C> for FnAction<F> {
    fn on_start(&mut self, ctx: &mut C) -> Status {
        (self.0)(ctx)
    }
    fn on_running(&mut self, ctx: &mut C) -> Status {
        (self.0)(ctx)
    }
}

/// How many successes a [`Parallel`](Node::parallel) needs.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SuccessThreshold {
    /// Every child must succeed.
    All,
    /// At least this many children must succeed.
    AtLeast(usize),
}

/// When a Parallel succeeds or fails, and whether it re-ticks completed children.
///
/// The Parallel ticks all its (not skipped) children on every tick, then decides:
/// failure if at least `failure_threshold` children failed or success became impossible,
/// else success if the success threshold is met, else running. On completion it halts its
/// running children.
///
/// | py_trees 2.6 | BehaviorTree.CPP v4 | this |
/// |---|---|---|
/// | `SuccessOnAll(synchronise=False)` | — | [`ParallelPolicy::success_on_all`]`(false)` |
/// | `SuccessOnAll(synchronise=True)` | `Parallel` with `success_count=-1` | [`ParallelPolicy::success_on_all`]`(true)` |
/// | `SuccessOnOne()` | — (its `Parallel` skips completed children) | [`ParallelPolicy::success_on_one()`] |
/// | — | `Parallel success_count=M failure_count=K` | [`ParallelPolicy::thresholds(M, K)`] |
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ParallelPolicy {
    /// Successes needed.
    pub success: SuccessThreshold,
    /// Failures that fail the Parallel (py_trees: always 1).
    pub failure_threshold: usize,
    /// Skip children that already completed until the Parallel itself completes.
    pub synchronise: bool,
}

impl ParallelPolicy {
    /// Succeed when all children succeed; fail on the first failure.
    pub fn success_on_all(synchronise: bool) -> Self {
        ParallelPolicy {
            success: SuccessThreshold::All,
            failure_threshold: 1,
            synchronise,
        }
    }
    /// Succeed as soon as one child succeeds; fail on the first failure.
    pub fn success_on_one() -> Self {
        ParallelPolicy {
            success: SuccessThreshold::AtLeast(1),
            failure_threshold: 1,
            synchronise: false,
        }
    }
    /// BehaviorTree.CPP's thresholds: `success` successes or `failure` failures, completed
    /// children not re-ticked.
    pub fn thresholds(success: usize, failure: usize) -> Self {
        ParallelPolicy {
            success: SuccessThreshold::AtLeast(success),
            failure_threshold: failure,
            synchronise: true,
        }
    }
}

/// What a node is, for rendering, export and introspection.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum NodeType {
    /// A condition: `Success` or `Failure`, never `Running`.
    Condition,
    /// An action.
    Action,
    /// A Sequence; `memory` as in py_trees.
    Sequence {
        /// `false`: reactive (restarts at child 0 every tick).
        memory: bool,
    },
    /// A Fallback (py_trees Selector); `memory` as in py_trees.
    Fallback {
        /// `false`: reactive (restarts at child 0 every tick).
        memory: bool,
    },
    /// A Parallel.
    Parallel(ParallelPolicy),
    /// Success and Failure swapped.
    Inverter,
    /// Failure becomes Success.
    ForceSuccess,
    /// Success becomes Failure.
    ForceFailure,
    /// Succeeds after the child succeeded n times.
    Repeat(u32),
    /// Fails after the child failed n times.
    Retry(u32),
    /// Fails (halting the child) if the child still runs after the duration.
    Timeout(Duration),
    /// Ticks the child until it completes, then returns that status forever.
    RunOnce,
    /// Ticks the child only while the named condition holds, re-checked every tick.
    Guard {
        /// The condition's name.
        condition: String,
    },
    /// A [`ControlNode`](crate::ControlNode) (its element name is the node's type ID).
    Custom {
        /// How many children it accepts.
        children: std::ops::RangeInclusive<usize>,
        /// Its settings, as XML attributes.
        attributes: Vec<(String, String)>,
    },
}

impl NodeType {
    /// `true` for decorators (exactly one child).
    pub fn is_decorator(&self) -> bool {
        match self {
            NodeType::Custom { children, .. } => *children == (1..=1),
            _ => !matches!(
                self,
                NodeType::Condition
                    | NodeType::Action
                    | NodeType::Sequence { .. }
                    | NodeType::Fallback { .. }
                    | NodeType::Parallel(_)
            ),
        }
    }
    /// `true` for conditions, actions and custom nodes that take no children.
    pub fn is_leaf(&self) -> bool {
        match self {
            NodeType::Custom { children, .. } => *children == (0..=0),
            _ => matches!(self, NodeType::Condition | NodeType::Action),
        }
    }
}

pub(crate) type ConditionFn<C> = Box<dyn Fn(&C) -> bool + Send>;

pub(crate) enum Body<C> {
    Condition(ConditionFn<C>),
    /// The action, and whether a completed run's status is held (BT.CPP's leaves).
    Action(Box<dyn Action<C> + Send>, bool),
    Sequence(bool, Vec<Node<C>>),
    Fallback(bool, Vec<Node<C>>),
    Parallel(ParallelPolicy, Vec<Node<C>>),
    Decorator(DecoratorKind<C>, Box<Node<C>>),
    Custom(Box<dyn ControlNode<C>>, Vec<Node<C>>),
    /// One of BT.CPP's four everyday composites, run natively (`btcpp::native`).
    #[cfg_attr(not(feature = "xml"), allow(dead_code))] // only the loader builds them
    Btcpp(crate::btcpp::native::Composite, Vec<Node<C>>),
}

pub(crate) enum DecoratorKind<C> {
    Inverter,
    ForceSuccess,
    ForceFailure,
    Repeat(u32),
    Retry(u32),
    Timeout(Duration),
    RunOnce,
    Guard(String, ConditionFn<C>),
}

impl<C> Body<C> {
    /// The public description of this body.
    pub(crate) fn node_type(&self) -> NodeType {
        match self {
            Body::Condition(_) => NodeType::Condition,
            Body::Action(..) => NodeType::Action,
            Body::Sequence(memory, _) => NodeType::Sequence { memory: *memory },
            Body::Fallback(memory, _) => NodeType::Fallback { memory: *memory },
            Body::Parallel(policy, _) => NodeType::Parallel(*policy),
            Body::Decorator(d, _) => match d {
                DecoratorKind::Inverter => NodeType::Inverter,
                DecoratorKind::ForceSuccess => NodeType::ForceSuccess,
                DecoratorKind::ForceFailure => NodeType::ForceFailure,
                DecoratorKind::Repeat(n) => NodeType::Repeat(*n),
                DecoratorKind::Retry(n) => NodeType::Retry(*n),
                DecoratorKind::Timeout(d) => NodeType::Timeout(*d),
                DecoratorKind::RunOnce => NodeType::RunOnce,
                DecoratorKind::Guard(name, _) => NodeType::Guard {
                    condition: name.clone(),
                },
            },
            Body::Custom(node, _) => NodeType::Custom {
                children: node.child_count(),
                attributes: node.attributes(),
            },
            // As their ControlNodes describe themselves.
            Body::Btcpp(..) => NodeType::Custom {
                children: 1..=usize::MAX,
                attributes: Vec::new(),
            },
        }
    }
}

/// A node of a tree being described; [`Tree::new`](crate::Tree::new) builds it.
///
/// The constructors name py_trees' `memory` flag explicitly, since BehaviorTree.CPP's
/// names differ: [`reactive_sequence`](Node::reactive_sequence) is py_trees'
/// `Sequence(memory=False)` and BT.CPP's `ReactiveSequence`;
/// [`sequence_with_memory`](Node::sequence_with_memory) is py_trees' `Sequence(memory=True)`
/// and BT.CPP's `Sequence` (not BT.CPP's `SequenceWithMemory`, which does not restart
/// after a failure).
///
/// ```
/// use bt_core::{Node, Status, Tree};
///
/// struct Robot { battery_ok: bool, at_goal: bool }
/// let root = Node::reactive_fallback("Task", vec![
///     Node::condition("AtGoal?", |r: &Robot| r.at_goal),
///     Node::reactive_sequence("Go", vec![
///         Node::condition("BatteryOk?", |r: &Robot| r.battery_ok),
///         Node::action_fn("Drive!", |r: &mut Robot| { r.at_goal = true; Status::Running }),
///     ]),
/// ]);
/// let mut tree = Tree::new(root).unwrap();
/// let mut robot = Robot { battery_ok: true, at_goal: false };
/// assert_eq!(tree.tick(&mut robot), Status::Running);
/// assert_eq!(tree.tick(&mut robot), Status::Success);
/// ```
pub struct Node<C> {
    pub(crate) name: String,
    pub(crate) id: Option<String>,
    pub(crate) body: Body<C>,
    pub(crate) hooks: Option<Box<dyn crate::hooks::NodeHooks<C>>>,
    /// What export writes back for a node loaded from XML (boxed: most nodes have none).
    pub(crate) model: Option<Box<NodeModel>>,
}

/// A loaded node's XML as export writes it back: the ID of the `BehaviorTree` it is the
/// root of, a leaf's port attributes as they were written, and the ports its type declares
/// (for the `TreeNodesModel`).
#[derive(Debug, Clone, Default)]
pub(crate) struct NodeModel {
    pub(crate) tree_id: Option<String>,
    pub(crate) attributes: Vec<(String, String)>,
    #[cfg(feature = "xml")]
    pub(crate) ports: Vec<crate::Port>,
}

impl<C> Node<C> {
    fn new(name: impl Into<String>, body: Body<C>) -> Self {
        Node {
            name: name.into(),
            id: None,
            body,
            hooks: None,
            model: None,
        }
    }

    /// BT.CPP's `Sequence`, `Fallback`, `ReactiveSequence` or `ReactiveFallback`, run
    /// natively: what the XML loader builds for those elements (any other `type_id`
    /// gives the children back).
    #[cfg(feature = "xml")]
    pub(crate) fn btcpp_composite(
        name: impl Into<String>,
        type_id: &str,
        children: Vec<Node<C>>,
    ) -> Result<Self, Vec<Node<C>>> {
        match crate::btcpp::native::Composite::from_id(type_id) {
            Some(kind) => Ok(Node::new(name, Body::Btcpp(kind, children)).with_id(type_id)),
            None => Err(children),
        }
    }

    /// Edits the node's export model, making one if it has none.
    #[cfg(feature = "xml")]
    pub(crate) fn model_mut(&mut self) -> &mut NodeModel {
        self.model.get_or_insert_with(Default::default)
    }

    /// A condition leaf: `Success` when `f` is true, else `Failure`.
    pub fn condition(name: impl Into<String>, f: impl Fn(&C) -> bool + Send + 'static) -> Self {
        Node::new(name, Body::Condition(Box::new(f)))
    }

    #[cfg(feature = "xml")]
    pub(crate) fn boxed_condition(name: impl Into<String>, f: ConditionFn<C>) -> Self {
        Node::new(name, Body::Condition(f))
    }

    /// An action leaf with a life cycle (see [`Action`]).
    pub fn action(name: impl Into<String>, action: impl Action<C> + Send + 'static) -> Self {
        Node::new(name, Body::Action(Box::new(action), false))
    }

    /// An action leaf from a boxed [`Action`].
    pub fn boxed_action(name: impl Into<String>, action: Box<dyn Action<C> + Send>) -> Self {
        Node::new(name, Body::Action(action, false))
    }

    /// An action leaf from a closure called on every tick (nothing to cancel on halt).
    pub fn action_fn(
        name: impl Into<String>,
        f: impl FnMut(&mut C) -> Status + Send + 'static,
    ) -> Self {
        Node::new(name, Body::Action(Box::new(FnAction(f)), false))
    }

    /// py_trees `Sequence(memory=False)`, BT.CPP `ReactiveSequence`: every tick restarts at
    /// child 0; a child that fails or runs halts the running children after it.
    pub fn reactive_sequence(name: impl Into<String>, children: Vec<Node<C>>) -> Self {
        Node::new(name, Body::Sequence(false, children))
    }

    /// py_trees `Sequence(memory=True)`, BT.CPP `Sequence`: resumes at the running child;
    /// children that succeeded are not ticked again until the sequence completes or is halted.
    pub fn sequence_with_memory(name: impl Into<String>, children: Vec<Node<C>>) -> Self {
        Node::new(name, Body::Sequence(true, children))
    }

    /// py_trees `Selector(memory=False)`, BT.CPP `ReactiveFallback`: every tick restarts at
    /// child 0; when a higher-priority child runs or succeeds, lower running children are halted.
    pub fn reactive_fallback(name: impl Into<String>, children: Vec<Node<C>>) -> Self {
        Node::new(name, Body::Fallback(false, children))
    }

    /// py_trees `Selector(memory=True)`, BT.CPP `Fallback`: resumes at the running child.
    pub fn fallback_with_memory(name: impl Into<String>, children: Vec<Node<C>>) -> Self {
        Node::new(name, Body::Fallback(true, children))
    }

    /// A Parallel with the given policy (see [`ParallelPolicy`]). Its thresholds are
    /// checked when the tree is built.
    pub fn parallel(
        name: impl Into<String>,
        policy: ParallelPolicy,
        children: Vec<Node<C>>,
    ) -> Self {
        Node::new(name, Body::Parallel(policy, children))
    }

    fn decorator(name: impl Into<String>, kind: DecoratorKind<C>, child: Node<C>) -> Self {
        Node::new(name, Body::Decorator(kind, Box::new(child)))
    }

    /// py_trees `Inverter`, BT.CPP `Inverter`.
    pub fn inverter(name: impl Into<String>, child: Node<C>) -> Self {
        Node::decorator(name, DecoratorKind::Inverter, child)
    }

    /// BT.CPP `ForceSuccess`, py_trees `FailureIsSuccess`: Failure becomes Success.
    pub fn force_success(name: impl Into<String>, child: Node<C>) -> Self {
        Node::decorator(name, DecoratorKind::ForceSuccess, child)
    }

    /// BT.CPP `ForceFailure`, py_trees `SuccessIsFailure`: Success becomes Failure.
    pub fn force_failure(name: impl Into<String>, child: Node<C>) -> Self {
        Node::decorator(name, DecoratorKind::ForceFailure, child)
    }

    /// py_trees `Repeat(num_success=n)`: each success of the child counts and returns
    /// `Running` until the n-th, which returns `Success`; a failure fails. One child tick
    /// per tree tick (BT.CPP's `Repeat` loops within a tick instead).
    pub fn repeat(name: impl Into<String>, n: u32, child: Node<C>) -> Self {
        Node::decorator(name, DecoratorKind::Repeat(n), child)
    }

    /// py_trees `Retry(num_failures=n)`, BT.CPP `RetryUntilSuccessful(num_attempts=n)`
    /// (one attempt per tick): a failure returns `Running` until the n-th, which fails.
    pub fn retry(name: impl Into<String>, n: u32, child: Node<C>) -> Self {
        Node::decorator(name, DecoratorKind::Retry(n), child)
    }

    /// py_trees `Timeout(duration)`, BT.CPP `Timeout(msec)`: the clock is read when the
    /// decorator starts and on every tick; if the child is still running once more than
    /// `duration` has passed, the child is halted and the decorator fails.
    pub fn timeout(name: impl Into<String>, duration: Duration, child: Node<C>) -> Self {
        Node::decorator(name, DecoratorKind::Timeout(duration), child)
    }

    /// py_trees `OneShot(ON_COMPLETION)`, BT.CPP `RunOnce(then_skip=false)`: the child is
    /// ticked until it completes; afterwards the decorator returns that status without
    /// ticking it, for the life of the tree.
    pub fn run_once(name: impl Into<String>, child: Node<C>) -> Self {
        Node::decorator(name, DecoratorKind::RunOnce, child)
    }

    /// py_trees `EternalGuard`, BT.CPP's `_while` precondition: `condition` is checked on
    /// every tick before the child; when false the running child is halted and the guard
    /// fails without ticking it.
    pub fn guard(
        name: impl Into<String>,
        condition_name: impl Into<String>,
        condition: impl Fn(&C) -> bool + Send + 'static,
        child: Node<C>,
    ) -> Self {
        Node::new(
            name,
            Body::Decorator(
                DecoratorKind::Guard(condition_name.into(), Box::new(condition)),
                Box::new(child),
            ),
        )
    }

    /// A node with its own tick logic over `children` (see [`ControlNode`]), written in
    /// BehaviorTree.CPP XML as `<type_id>`. The child count is checked when the tree is
    /// built.
    pub fn control(
        name: impl Into<String>,
        type_id: impl Into<String>,
        node: impl ControlNode<C> + 'static,
        children: Vec<Node<C>>,
    ) -> Self {
        Node::boxed_control(name, type_id, Box::new(node), children)
    }

    /// [`Node::control`] from a boxed node.
    pub fn boxed_control(
        name: impl Into<String>,
        type_id: impl Into<String>,
        node: Box<dyn ControlNode<C>>,
        children: Vec<Node<C>>,
    ) -> Self {
        Node::new(name, Body::Custom(node, children)).with_id(type_id)
    }

    /// For an action leaf, BehaviorTree.CPP's `StatefulActionNode` rule: once a run has
    /// completed, further ticks return its status without calling the action, until the
    /// parent makes the leaf idle (halts or resets it). py_trees (the default) starts a
    /// new run instead. The XML loader sets it for actions registered with
    /// [`Registry::register_action`](crate::Registry::register_action). No effect on
    /// other nodes.
    pub fn holding_result(mut self) -> Self {
        if let Body::Action(_, hold) = &mut self.body {
            *hold = true;
        }
        self
    }

    /// Sets the node's type ID, used as the element name in BehaviorTree.CPP XML
    /// (default: the name with every character that is not alphanumeric or `_` removed).
    pub fn with_id(mut self, id: impl Into<String>) -> Self {
        self.id = Some(id.into());
        self
    }

    /// The node's name.
    pub fn name(&self) -> &str {
        &self.name
    }
}

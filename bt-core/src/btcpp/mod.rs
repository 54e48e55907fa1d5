//! BehaviorTree.CPP 4's built-in nodes, with BT.CPP's semantics, written as
//! [`ControlNode`](crate::ControlNode)s.
//!
//! The XML loader ([`Registry`](crate::Registry)) builds these for BT.CPP's element
//! names, so a BT.CPP document ticks here as it does in BT.CPP's `tickExactlyOnce()`:
//! `tests/btcpp_conformance.rs` replays traces recorded from BehaviorTree.CPP itself
//! (`conformance/generate_btcpp.py`) and matches, tick by tick, the root's status and the
//! leaves ticked, started and halted. Where BT.CPP differs from py_trees (whose
//! semantics the [`Node`](crate::Node) constructors keep):
//!
//! * `Sequence` / `Fallback` restart from child 0 after a failure / success as py_trees'
//!   memory composites do, but BT.CPP's `SequenceWithMemory` resumes at the failed child;
//! * `Repeat` and `RetryUntilSuccessful` loop within one tick when the child completes a
//!   run it started on an earlier tick (`tickOnce` would also follow the wake-up signal
//!   they emit after a child that completes at once; `tickExactlyOnce` does not);
//! * `Parallel` checks its thresholds after each child, so it may complete before
//!   ticking the later ones; completed children are not ticked again;
//! * `RunOnce` is skipped after its run by default (`then_skip="true"`), a
//!   [`Status::Skipped`](crate::Status::Skipped) that sequences and fallbacks pass over.
//!
//! Timing nodes (`Timeout`, `Delay`, `Sleep`) read the tree's [`Clock`](crate::Clock)
//! on ticks, where BT.CPP runs timer threads: a deadline takes effect on the first tick
//! at or after it.
//!
//! | element | ports | here |
//! |---|---|---|
//! | `Sequence`, `ReactiveSequence`, `SequenceWithMemory` | — | [`Sequence`], [`ReactiveSequence`], [`SequenceWithMemory`] |
//! | `Fallback`, `ReactiveFallback` | — | [`Fallback`], [`ReactiveFallback`] |
//! | `Parallel` | `success_count` (−1), `failure_count` (1) | [`Parallel`] |
//! | `ParallelAll` | `max_failures` (1) | [`ParallelAll`] |
//! | `IfThenElse`, `WhileDoElse` | — | [`IfThenElse`], [`WhileDoElse`] |
//! | `Inverter`, `ForceSuccess`, `ForceFailure`, `KeepRunningUntilFailure` | — | [`Inverter`], [`ForceSuccess`], [`ForceFailure`], [`KeepRunningUntilFailure`] |
//! | `Repeat` | `num_cycles` | [`Repeat`] |
//! | `RetryUntilSuccessful` | `num_attempts` | [`RetryUntilSuccessful`] |
//! | `RunOnce` | `then_skip` (true) | [`RunOnce`] |
//! | `Timeout` | `msec` | [`Timeout`] |
//! | `Delay` | `delay_msec` | [`Delay`] |
//! | `AlwaysSuccess`, `AlwaysFailure` | — | [`Always`] |
//! | `Sleep` | `msec` | [`Sleep`] |
//! | `SubTree` | `ID`, remapping, `_autoremap` | [`SubTree`] (the tree it names below it) |

mod conditional;
mod decorators;
mod fallback;
mod leaves;
pub(crate) mod native;
mod parallel;
mod sequence;

pub use conditional::{IfThenElse, WhileDoElse};
pub use decorators::{
    Delay, ForceFailure, ForceSuccess, Inverter, KeepRunningUntilFailure, Repeat,
    RetryUntilSuccessful, RunOnce, SubTree, Timeout,
};
pub use fallback::{Fallback, ReactiveFallback};
pub use leaves::{Always, Sleep};
pub use parallel::{Parallel, ParallelAll};
pub use sequence::{ReactiveSequence, Sequence, SequenceWithMemory};

/// Element names BT.CPP registers itself (an exported document declares none of them in
/// its `TreeNodesModel`).
pub const BUILTIN_IDS: &[&str] = &[
    "Sequence",
    "ReactiveSequence",
    "SequenceWithMemory",
    "Fallback",
    "ReactiveFallback",
    "Parallel",
    "ParallelAll",
    "IfThenElse",
    "WhileDoElse",
    "Inverter",
    "ForceSuccess",
    "ForceFailure",
    "KeepRunningUntilFailure",
    "Repeat",
    "RetryUntilSuccessful",
    "RunOnce",
    "Timeout",
    "Delay",
    "AlwaysSuccess",
    "AlwaysFailure",
    "Sleep",
    "SubTree",
    // Loaded with a blackboard (`Registry::with_blackboard`).
    "Script",
    "ScriptCondition",
    "SetBlackboard",
    "UnsetBlackboard",
    "Precondition",
    "Switch2",
    "Switch3",
    "Switch4",
    "Switch5",
    "Switch6",
];

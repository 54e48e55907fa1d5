//! A behavior-tree engine with py_trees 2.6 semantics: reactive and memory Sequences and
//! Fallbacks, Parallels, decorators, exact halts, injectable time, observable ticks,
//! text and Graphviz renderings, and BehaviorTree.CPP v4 XML.
//!
//! It knows nothing of robots: the context type `C` is your blackboard, a plain struct
//! whose fields every condition and action reads and writes with compile-time types.
//!
//! ```
//! use bt_core::{Node, Status, Symbols, Tree};
//!
//! #[derive(Default)]
//! struct Blackboard { have_plan: bool, pushes: u32 }
//!
//! let root = Node::reactive_fallback("Task", vec![
//!     Node::condition("AtTarget?", |b: &Blackboard| b.pushes >= 3),
//!     Node::reactive_sequence("Manipulate", vec![
//!         Node::reactive_fallback("Plan", vec![
//!             Node::condition("HavePlan?", |b: &Blackboard| b.have_plan),
//!             Node::action_fn("ComputePlan!", |b: &mut Blackboard| {
//!                 b.have_plan = true;
//!                 Status::Running
//!             }),
//!         ]),
//!         Node::action_fn("Push!", |b: &mut Blackboard| {
//!             b.pushes += 1;
//!             Status::Running
//!         }),
//!     ]),
//! ]);
//! let mut tree = Tree::new(root)?;
//! let mut bb = Blackboard::default();
//! let mut ticks = 0;
//! while tree.tick(&mut bb) == Status::Running {
//!     ticks += 1;
//! }
//! assert_eq!(ticks, 4); // plan, push, push, push
//! println!("{}", tree.render_text(Symbols::Unicode));
//! # Ok::<(), bt_core::Error>(())
//! ```
//!
//! | paper / py_trees 2.6 | BehaviorTree.CPP v4 | here |
//! |---|---|---|
//! | `Sequence(memory=False)` | `ReactiveSequence` | [`Node::reactive_sequence`] |
//! | `Sequence(memory=True)` | `Sequence` | [`Node::sequence_with_memory`] |
//! | `Selector(memory=False)` | `ReactiveFallback` | [`Node::reactive_fallback`] |
//! | `Selector(memory=True)` | `Fallback` | [`Node::fallback_with_memory`] |
//! | `Parallel(policy)` | `Parallel` | [`Node::parallel`], [`ParallelPolicy`] |
//! | `Inverter`, `FailureIsSuccess`, `SuccessIsFailure` | `Inverter`, `ForceSuccess`, `ForceFailure` | [`Node::inverter`], [`Node::force_success`], [`Node::force_failure`] |
//! | `Repeat`, `Retry`, `Timeout`, `OneShot` | `Repeat`, `RetryUntilSuccessful`, `Timeout`, `RunOnce` | [`Node::repeat`], [`Node::retry`], [`Node::timeout`], [`Node::run_once`] |
//! | `EternalGuard` | `_while` | [`Node::guard`] |
//! | `terminate(INVALID)` | `halt()` | [`Action::on_halted`] |
//!
//! Trees, registries and clocks are `Send`: build a tree on one thread and tick it on
//! another (every leaf closure, action and clock is required to be `Send`).
//!
//! ## BehaviorTree.CPP and Nav2 trees
//!
//! Trees loaded from BT.CPP 4 XML through a [`Registry`] tick with BT.CPP's semantics
//! ([`btcpp`], checked against traces recorded from BehaviorTree.CPP itself): ports,
//! a scoped [`Blackboard`] with SubTree remapping, BT.CPP's scripts and pre/post-conditions
//! (see [`xml`]). Your own control nodes and decorators implement [`ControlNode`]; Nav2's
//! are in [`nav2`]. With the `groot2` feature a running tree can be watched in Groot2.
//!
//! ## Features
//!
//! | feature | default | what it adds | dependencies |
//! |---|---|---|---|
//! | `serde` | on | `Serialize` / `Deserialize` on [`Status`], [`NodeId`], [`Event`], [`TickRecord`]; `JsonLinesRecorder` | serde, serde_json |
//! | `xml` | on | `Registry`: loading BehaviorTree.CPP v4 XML (export, [`Tree::to_btcpp_xml`], needs no feature) | roxmltree |
//! | `groot2` | off | `groot2::Groot2Publisher`: a live monitor for Groot2 and other clients of BT.CPP 4's protocol | — (std only) |
//!
//! With `default-features = false` the engine's one dependency is thiserror.
#![forbid(unsafe_code)]
#![deny(missing_docs)]

mod blackboard;
pub mod btcpp;
mod clock;
mod control;
mod error;
#[cfg(feature = "groot2")]
pub mod groot2;
mod hooks;
pub mod nav2;
mod node;
mod observer;
#[cfg(feature = "serde")]
mod recorder;
mod render;
#[cfg(feature = "xml")]
mod script;
mod status;
mod tree;
pub mod xml;

pub use blackboard::{Blackboard, HasBlackboard, Value};
pub use clock::{Clock, LoopReport, MonotonicClock, TickLoop, TickTiming, VirtualClock};
pub use control::{Children, ControlNode};
pub use error::Error;
pub use node::{Action, Node, NodeType, ParallelPolicy, SuccessThreshold};
pub use observer::{Event, NoObserver, Observer, TickRecord, TickTrace};
#[cfg(feature = "serde")]
pub use recorder::JsonLinesRecorder;
pub use render::Symbols;
pub use status::Status;

/// This crate's README, its example compiled and run as a doctest.
#[doc = include_str!("../README.md")]
#[cfg(all(doctest, feature = "xml"))]
pub struct ReadmeDoctests;
pub use tree::{NodeId, Tree};
#[cfg(feature = "xml")]
pub use xml::{Port, PortDirection, PortMap, Registry};

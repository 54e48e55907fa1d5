//! Nav2's control nodes and decorators (`nav2_behavior_tree`), written as
//! [`ControlNode`](crate::ControlNode)s with Nav2's semantics (Jazzy), so that trees in
//! the style of Nav2's navigators load and tick here.
//!
//! | element | ports (default) | here |
//! |---|---|---|
//! | `PipelineSequence` | — | [`PipelineSequence`] |
//! | `RecoveryNode` | `number_of_retries` (1) | [`RecoveryNode`] |
//! | `RoundRobin` | — | [`RoundRobin`] |
//! | `RateController` | `hz` (10) | [`RateController`] |
//! | `DistanceController` | `distance` (1.0 m) | [`DistanceController`], with your robot's position |
//! | `SpeedController` | `min_rate` (0.1), `max_rate` (1.0), `min_speed` (0.0), `max_speed` (0.5) | [`SpeedController`], with your robot's speed |
//!
//! [`register`] adds the first four to a [`Registry`](crate::Registry); the two that
//! read the robot's state take a function of your context, registered with
//! [`Registry::register_control`](crate::Registry::register_control) (see their docs).
//! BehaviorTree.CPP cannot load these without Nav2's plugins, so the BT.CPP-recorded
//! conformance suite does not cover them: their unit tests pin Nav2's source behaviour.

mod pipeline;
mod rate;
mod recovery;
mod round_robin;

pub use pipeline::PipelineSequence;
pub use rate::{DistanceController, RateController, SpeedController};
pub use recovery::RecoveryNode;
pub use round_robin::RoundRobin;

#[cfg(feature = "xml")]
mod registry;
#[cfg(feature = "xml")]
pub use registry::register;

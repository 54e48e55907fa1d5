//! Nav2's control nodes and decorators (`nav2_behavior_tree`), written as
//! [`ControlNode`](crate::ControlNode)s with Nav2's semantics, so that trees in the style
//! of Nav2's navigators load and tick here. Each follows the Nav2 source named below
//! (ros-navigation/navigation2, `nav2_behavior_tree/plugins/…`), and Nav2's own unit tests
//! of it are transcribed in `tests/nav2_upstream.rs`, each naming its file and commit.
//!
//! | element | ports (default) | here | follows |
//! |---|---|---|---|
//! | `PipelineSequence` | — | [`PipelineSequence`] | `control/pipeline_sequence.cpp` |
//! | `RecoveryNode` | `number_of_retries` (1) | [`RecoveryNode`] | `control/recovery_node.cpp`, humble → main: recovery and retry in the same tick; tests @ 4074d04 (main's `reset_distance` / `reset_time` ports are not ported) |
//! | `RoundRobin` | — | [`RoundRobin`] | `control/round_robin_node.cpp` with wrap-around and skipping; tests @ 224218d (main's `wrap_around` port is not ported) |
//! | `RateController` | `hz` (10) | [`RateController`] | `decorator/rate_controller.cpp` @ 09337b5; tests @ 224218d |
//! | `DistanceController` | `distance` (1.0 m) | [`DistanceController`], with your robot's position | `decorator/distance_controller.cpp`; tests @ 0f9d571 |
//! | `SpeedController` | `min_rate` (0.1), `max_rate` (1.0), `min_speed` (0.0), `max_speed` (0.5) | [`SpeedController`], with your robot's speed | `decorator/speed_controller.cpp` @ a852208 (first period at `max_rate`, timer restarted when it elapses); tests @ 09337b5 |
//!
//! The three decorators make a completed child idle, as BehaviorTree.CPP 4's decorators
//! do, so that "replan at 1 Hz" runs the planner again each second even when it is a
//! stateful action.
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

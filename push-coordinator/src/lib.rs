//! Composes the paper's behavior tree (Fig. 6) from bt-core, push-planner and push-mpc
//! through `Robot`, `Localization` and `Obstacles` traits; runs it at its rates; a
//! simulated world over push-mechanics' plant; logs and pictures of a run.
#![forbid(unsafe_code)]
#![deny(missing_docs)]

mod config;
mod coordinator;
mod error;
mod log;
mod safety;
mod sim;
mod traits;

pub use config::{CoordinatorConfig, FeasibilityCondition, PlanningMode, PushingTask};
pub use coordinator::{paper_tree, Blackboard, Coordinator, CoordinatorEvent, StepReport};
pub use error::{Error, HardwareError};
pub use log::{RunLog, RunRecord};
pub use safety::{PoseGuard, SafeRobot, SafetyCause};
pub use sim::{Disturbance, SimConfig, SimHandles, SimWorld};
pub use traits::{Localization, Obstacles, Robot, Stamped};

/// The README's examples, compiled and run as doctests.
#[doc = include_str!("../../README.md")]
#[cfg(doctest)]
pub struct ReadmeDoctests;

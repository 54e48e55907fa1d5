//! Composes the paper's behavior tree (Fig. 6) from bt-core, push-planner and push-mpc
//! through `Robot`, `Localization` and `Obstacles` traits; runs it at its rates behind
//! safety wrappers; a simulated world over push-mechanics' plant; logs and pictures of a
//! run.
//!
//! Everything needed to drive the coordinator is re-exported here, so a robot stack needs
//! this one dependency: poses and commands (`Pose2`, `Unicycle`), the robot and the object
//! (`PusherGeometry`, `VelocityLimits`, `ObjectShape`, `ConvexPolygon`), the target
//! (`Target`), and the settings of the layers below (`PlannerConfig`, `RepositionConfig`,
//! `FeasibilityConfig`, `ReferenceTube`, `ContactTolerance`, `ConvergenceMetric`,
//! `WaypointTolerance`, `PlantParams`, `PoseNoise`), and the plant `SimWorld` runs on
//! (`QuasiStaticPlant`) for a simulated base of your own.
//!
//! `Robot`, `Localization` and `Obstacles` are `Send`, and so is the `Coordinator`: run it
//! on its own thread and keep a handle on your base through an `Arc<Mutex<_>>` (each trait
//! is implemented for it). `examples/downstream/` in the repository is such a robot stack,
//! a crate of its own that depends on this one alone.
#![forbid(unsafe_code)]
#![deny(missing_docs)]

mod blackboard;
mod config;
mod coordinator;
mod error;
mod events;
mod leaves;
mod log;
mod paper_tree;
mod safety;
pub mod scenario;
mod sim;
mod task_clock;
mod traits;

pub use blackboard::Blackboard;
pub use config::{
    ContactBreak, CoordinatorConfig, FeasibilityCondition, PlanningMode, PushingTask,
};
pub use coordinator::{Coordinator, StepReport};
pub use error::{Error, HardwareError};
pub use events::{CoordinatorEvent, ReplanReason};
pub use leaves::names as leaf_names;
pub use log::{RunLog, RunRecord};
pub use paper_tree::{paper_tree, recovery_tree};
pub use safety::{PoseGuard, SafeRobot, SafetyCause};
pub use scenario::{Episode, GridSpec, MismatchSpec, Scenario};
pub use sim::{Disturbance, SimConfig, SimHandles, SimWorld};
pub use traits::{Localization, Obstacles, Robot, Stamped};

pub use bt_core::Status;
pub use push_mechanics::{
    read_user_file, read_user_text, seconds, Actuator, ContactTolerance, ConvexPolygon,
    FileProblem, ModelMismatch, ObjectShape, PlantParams, Pose2, PoseNoise, PusherGeometry,
    QuasiStaticPlant, SideContact, Unicycle, Vector2, VelocityLimits, MAX_DATA_BYTES,
    MAX_SETTINGS_BYTES,
};
pub use push_mpc::{ConvergenceMetric, WaypointTolerance};
pub use push_planner::{
    CollisionWorld, FeasibilityConfig, MapOptions, OccupancyGrid, PathGuide, PlannerConfig,
    ReferenceTube, RepositionConfig, Target, AUTHORS_ARENA_RECTANGLES, MAX_MAP_EXTENT,
};

/// This crate's README, its examples compiled and run as doctests.
#[doc = include_str!("../README.md")]
#[cfg(doctest)]
pub struct ReadmeDoctests;

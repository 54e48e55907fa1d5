#![doc = include_str!("../README.md")]
#![forbid(unsafe_code)]
#![deny(missing_docs)]

mod bag;
mod blackboard;
mod config;
mod coordinator;
mod error;
mod events;
mod latency;
mod leaves;
mod log;
mod progress;
mod safety;
pub mod scenario;
mod settings;
mod sim;
mod task_clock;
#[cfg(feature = "tracing")]
mod trace;
mod traits;
mod tree;

#[cfg(feature = "foxglove")]
pub use bag::LiveView;
pub use bag::{RosBag, TOPICS as BAG_TOPICS};
pub use blackboard::Blackboard;
pub use config::{CoordinatorConfig, FeasibilityCondition, PlanningMode, PushingTask};
pub use coordinator::{Coordinator, StepReport};
pub use error::{Error, HardwareError};
pub use events::{CoordinatorEvent, ReplanReason};
pub use leaves::names as leaf_names;
pub use log::{RunLog, RunRecord};
pub use progress::{BoundCause, ProgressBound, Recoveries};
/// The settings types' one validation idiom (re-exported from push-mechanics).
pub use push_mechanics::Validate;
pub use safety::{PoseGuard, SafeRobot, SafetyCause};
pub use scenario::{Episode, GridSpec, MismatchSpec, Scenario};
pub use settings::{settings_reference, settings_schema};
pub use sim::{Disturbance, SimConfig, SimHandles, SimWorld};
pub use traits::{Localization, Obstacles, Robot, Stamped};
pub use tree::{
    paper_tree, recovery_tree, tree_registry, PAPER_TASK, PUSHING_TREES, RECOVERING_TASK,
};

pub use bt_core::Status;
pub use push_mechanics::{
    read_user_file, read_user_text, seconds, Actuator, ContactTolerance, ConvexPolygon,
    FileProblem, ModelMismatch, ObjectShape, PlantParams, Pose2, PoseNoise, PusherGeometry,
    QuasiStaticPlant, SideContact, Unicycle, Vector2, VelocityLimits, MAX_DATA_BYTES,
    MAX_SETTINGS_BYTES,
};
pub use push_mpc::{ConvergenceMetric, WaypointTolerance};
pub use push_planner::{
    CollisionRule, CollisionWorld, FeasibilityConfig, MapOptions, OccupancyGrid, OccupiedCellRule,
    PathGuide, PlannerConfig, ReferenceTube, RepositionConfig, Target, AUTHORS_ARENA_RECTANGLES,
    MAX_MAP_EXTENT,
};

//! The crate's error types.

/// A failure reported by hardware behind [`Robot`](crate::Robot) or
/// [`Localization`](crate::Localization).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum HardwareError {
    /// The link to the device is down.
    #[error("disconnected: {0}")]
    Disconnected(String),
    /// The device did not answer in time.
    #[error("timed out: {0}")]
    Timeout(String),
    /// No data yet (e.g. the object is not tracked).
    #[error("no data: {0}")]
    NoData(String),
    /// Anything else the device reported.
    #[error("{0}")]
    Other(String),
}

/// What went wrong setting up or running the coordinator.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// The task cannot be attempted (target in an obstacle or outside the map, bad shape…).
    #[error("invalid task: {0}")]
    InvalidTask(String),
    /// A configuration value out of range.
    #[error("invalid config: {0}")]
    Config(String),
    /// The behavior tree could not be built.
    #[error(transparent)]
    Tree(#[from] bt_core::Error),
    /// push-mechanics rejected an input.
    #[error(transparent)]
    Mechanics(#[from] push_mechanics::Error),
    /// The planner rejected an input.
    #[error(transparent)]
    Planner(#[from] push_planner::Error),
    /// The MPC rejected its configuration.
    #[error(transparent)]
    Mpc(#[from] push_mpc::Error),
    /// The robot refused a command.
    #[error("robot: {0}")]
    Robot(HardwareError),
    /// A run could not be recorded (a bag's folder or file).
    #[error("recording: {0}")]
    Record(String),
}

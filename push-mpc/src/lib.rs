#![doc = include_str!("../README.md")]
#![forbid(unsafe_code)]
#![deny(missing_docs)]

mod config;
mod error;
mod feasibility;
mod ltv;
mod qp;
mod robot;

pub use config::{FootprintCircle, MpcConfig, MpcConfigBuilder, MpcSettings};
pub use error::Error;
pub use feasibility::{prediction_converges, ConvergenceMetric};
pub use ltv::{LtvMpc, MpcSolution, SolveStatus};
/// The settings types' one validation idiom (re-exported from push-mechanics).
pub use push_mechanics::Validate;
pub use robot::{PoseController, WaypointTolerance, TURN_IN_PLACE_BEYOND};

//! The LTV-MPC that makes a pushed object track its reference under no-slip (motion-cone)
//! and obstacle constraints on clarabel, its prediction, and the prediction-based
//! feasibility check of the paper; plus a controller for repositioning moves.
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
pub use robot::{PoseController, WaypointTolerance, TURN_IN_PLACE_BEYOND};

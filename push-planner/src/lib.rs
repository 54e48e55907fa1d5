//! Plans and checks pushing trajectories: Dubins curves, collision checking on parry2d-f64,
//! the paper's Alg. 1 `is_reference_feasible`, and the two-layer RRT* + A* planner.
#![forbid(unsafe_code)]
#![deny(missing_docs)]

mod dubins;
mod error;

pub use dubins::{DubinsPath, DubinsWord, Segment};
pub use error::Error;

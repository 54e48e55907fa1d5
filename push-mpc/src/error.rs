//! The crate's error type.

/// What went wrong configuring or running the MPC.
///
/// On any error from [`LtvMpc::solve`](crate::LtvMpc::solve) the caller's safe action is to
/// **stop the robot** (command `(0, 0)`) and retry at the next control period.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// A configuration value that is out of range (names the field and why).
    #[error("invalid MPC config: {field} {problem}")]
    Config {
        /// Which field.
        field: &'static str,
        /// What is wrong.
        problem: String,
    },
    /// A state, command, obstacle or reference was rejected by push-mechanics.
    #[error(transparent)]
    Mechanics(#[from] push_mechanics::Error),
    /// The solver did not return a usable solution.
    #[error("QP solver failed: {status} after {iterations} iterations")]
    Solver {
        /// Clarabel's status, e.g. `MaxTime`, `PrimalInfeasible`, `NumericalError`.
        status: String,
        /// Iterations done.
        iterations: u32,
    },
    /// The solver could not be set up or updated.
    #[error("QP setup failed: {0}")]
    Setup(String),
}

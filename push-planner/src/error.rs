//! The crate's error type.

/// What went wrong planning or checking.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// An input rejected by push-mechanics (non-finite pose, bad polygon, …).
    #[error(transparent)]
    Mechanics(#[from] push_mechanics::Error),
    /// A turning radius that is not positive and finite.
    #[error("turning radius must be positive and finite, got {0}")]
    BadRadius(f64),
    /// A turning radius tighter than the contact's motion cone allows: the pushed object
    /// would slip.
    #[error("turning radius {radius} m is below the motion cone's R_min of {min_radius} m")]
    RadiusBelowMotionCone {
        /// The radius asked for (m).
        radius: f64,
        /// The smallest the contact allows (m).
        min_radius: f64,
    },
    /// A sampling step or gap that is not positive and finite.
    #[error("{what} must be positive and finite, got {value}")]
    BadStep {
        /// Which quantity.
        what: &'static str,
        /// The value.
        value: f64,
    },
    /// This Dubins word cannot connect the two configurations.
    #[error("no {0:?} path between these configurations")]
    NoPath(crate::DubinsWord),
    /// An occupancy-grid file or array that cannot be read.
    #[error("map: {0}")]
    Map(String),
    /// The start pose collides or lies outside the map.
    #[error("start {0}")]
    StartInvalid(&'static str),
    /// The target lies in an obstacle or outside the map.
    #[error("target {0}")]
    TargetInvalid(&'static str),
    /// No plan exists (or none was found within the budget).
    #[error("no plan found: {0}")]
    NoPlan(String),
    /// An input that would need more memory or time than the documented limit.
    #[error("{what}: {size} exceeds the limit of {limit}")]
    TooLarge {
        /// What would be too large.
        what: &'static str,
        /// How large it would be.
        size: f64,
        /// The limit.
        limit: usize,
    },
    /// A planner setting out of range.
    #[error("planner config: {field} {problem}")]
    Config {
        /// Which setting.
        field: &'static str,
        /// What is wrong.
        problem: &'static str,
    },
}

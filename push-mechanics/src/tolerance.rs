//! How near one pose must come to another: the one type for every pose tolerance (a
//! push's end, an alignment, a repositioning move's arrival).

use crate::error::non_negative;
use crate::settings::Validate;
use crate::{normalize_angle, Error, Pose2};
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

/// A distance and a heading within which two poses count as the same (SI units).
///
/// ```
/// use push_mechanics::{Pose2, PoseTolerance};
/// let within = PoseTolerance::new(0.01, 0.1).unwrap();
/// let goal = Pose2::new(1.0, 0.0, 3.1).unwrap();
/// // 5 mm off, the heading 0.08 rad off across ±π.
/// assert!(within.holds(Pose2::new(1.005, 0.0, -3.1032).unwrap(), goal));
/// assert!(!within.holds(Pose2::new(1.02, 0.0, 3.1).unwrap(), goal));
/// assert!(PoseTolerance::new(f64::NAN, 0.1).is_err());
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct PoseTolerance {
    /// Between the positions.
    #[schemars(range(min = 0.0), extend("unit" = "m"))]
    pub distance: f64,
    /// Between the headings.
    #[schemars(range(min = 0.0), extend("unit" = "rad"))]
    pub heading: f64,
}

impl PoseTolerance {
    /// A tolerance of `distance` (m) and `heading` (rad), both finite and not negative.
    pub fn new(distance: f64, heading: f64) -> Result<Self, Error> {
        PoseTolerance { distance, heading }.validated()
    }

    /// Whether `pose` is within this tolerance of `goal` (both in one frame).
    pub fn holds(&self, pose: Pose2, goal: Pose2) -> bool {
        pose.distance(goal) <= self.distance
            && normalize_angle(pose.theta - goal.theta).abs() <= self.heading
    }
}

impl Validate for PoseTolerance {
    type Error = Error;
    /// Both finite and not negative.
    fn validate(&self) -> Result<(), Error> {
        non_negative("pose tolerance distance", self.distance)?;
        non_negative("pose tolerance heading", self.heading)?;
        Ok(())
    }
}

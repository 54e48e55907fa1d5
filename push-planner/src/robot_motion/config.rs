//! The robot-alone motion planner's settings.

use crate::Error;
use push_mechanics::Validate;
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};
use smart_default::SmartDefault;

/// Settings of the robot-alone motion planner (SI units).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, JsonSchema, SmartDefault)]
#[serde(default, deny_unknown_fields)]
pub struct RobotMotionConfig {
    /// Lattice spacing.
    #[default(0.05)]
    #[schemars(range(min = 1e-3, max = 10.0), extend("unit" = "m"))]
    pub resolution: f64,
    /// Clearance from obstacles and the object: about the pose controller's tracking error
    /// off a leg (under 2.5 cm in push-mpc's tests; a larger margin leaves a robot parked
    /// near a wall no way out).
    #[default(0.02)]
    #[schemars(range(min = 0.0, max = 1.0), extend("unit" = "m"))]
    pub margin: f64,
    /// Near a start or goal closer than `margin`, the clearance asked is its own within
    /// this distance of it (one lattice step by default).
    #[default(0.05)]
    #[schemars(range(min = 0.0, max = 10.0), extend("unit" = "m"))]
    pub hold: f64,
    /// …and beyond, grows by this much per metre farther away.
    #[default(0.5)]
    #[schemars(range(min = 0.0, max = 10.0), extend("unit" = "m/m"))]
    pub ramp: f64,
    /// Backing up costs this many times driving forwards (the robot sees less behind).
    #[default(1.5)]
    #[schemars(range(min = 1.0, max = 100.0))]
    pub reverse_cost: f64,
    /// A turn in place costs this many metres per radian.
    #[default(0.1)]
    #[schemars(range(min = 0.0, max = 100.0), extend("unit" = "m/rad"))]
    pub turn_cost: f64,
    /// Footprint checks along a move, every this many metres (a turn: this much at the
    /// footprint's radius), between `resolution` / 100 and `resolution`.
    #[default(0.01)]
    #[schemars(range(min = 1e-5, max = 10.0), extend("unit" = "m"))]
    pub check_step: f64,
    /// Most A* expansions for one path (a count: a seeded run is the same on any machine).
    #[default(40_000)]
    #[schemars(range(min = 1, max = 10_000_000))]
    pub max_expansions: usize,
}

impl Validate for RobotMotionConfig {
    type Error = Error;
    fn validate(&self) -> Result<(), Error> {
        let bad = |field, problem| Err(Error::Config { field, problem });
        let within = |v: f64, lo: f64, hi: f64| v.is_finite() && v >= lo && v <= hi;
        if !within(self.resolution, 1e-3, 10.0) {
            return bad("reposition.motion.resolution", "must be in [0.001, 10] m");
        }
        if !within(self.margin, 0.0, 1.0) {
            return bad("reposition.motion.margin", "must be in [0, 1] m");
        }
        if !within(self.hold, 0.0, 10.0) {
            return bad("reposition.motion.hold", "must be in [0, 10] m");
        }
        if !within(self.ramp, 0.0, 10.0) {
            return bad("reposition.motion.ramp", "must be in [0, 10]");
        }
        if !within(self.reverse_cost, 1.0, 100.0) {
            return bad("reposition.motion.reverse_cost", "must be in [1, 100]");
        }
        if !within(self.turn_cost, 0.0, 100.0) {
            return bad("reposition.motion.turn_cost", "must be in [0, 100] m/rad");
        }
        // At most 100 checks per move, so that a search's effort is bounded by its budget:
        // max_expansions × 8 moves × 100 footprint checks.
        if !within(self.check_step, self.resolution / 100.0, self.resolution) {
            return bad(
                "reposition.motion.check_step",
                "must be in [resolution / 100, resolution]",
            );
        }
        if !(1..=10_000_000).contains(&self.max_expansions) {
            return bad("reposition.motion.max_expansions", "must be in 1..=10⁷");
        }
        Ok(())
    }
}

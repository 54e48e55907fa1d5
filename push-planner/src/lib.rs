#![doc = include_str!("../README.md")]
#![forbid(unsafe_code)]
#![deny(missing_docs)]

mod dubins;
mod error;
mod feasibility;
mod footprint;
mod index;
mod map;
mod open_list;
mod planner;
mod reposition;
mod robot_motion;
mod svg;
mod world;

pub use dubins::{DubinsPath, DubinsWord, Segment};
pub use error::{Error, MapError, NoPlan, Placement};
pub use feasibility::{
    is_reference_feasible, CollisionRule, Feasibility, FeasibilityChecker, FeasibilityConfig,
    Infeasibility, OccupiedCellRule, ReferenceTube, Sampling, MAX_PATH_CHECKS,
};
pub use footprint::{Footprint, MAX_PART_VERTICES};
pub use index::occupied_cells::MAX_OCCUPIED_CELLS;
pub use map::occupancy_grid::{OccupancyGrid, MAX_GRID_OBSTACLES};
pub use map::ros_map::{MapMode, MapOptions, RosMapMeta, MAX_MAP_PIXELS, MAX_MAP_YAML_BYTES};
pub use planner::{
    ManipulationPlan, PathGuide, Planner, PlannerConfig, Primitive, PushAction, PushMotion,
    SidePush, SlidingTurnPush, Target, FINEST_GUIDE_CELL, MAX_ESCAPE_PLANS, MAX_GUIDE_CELLS,
    MAX_PLACEMENT_PLANS, MAX_REFERENCE_SAMPLES, MAX_WAYPOINTS, PLACEMENT_LENGTHS,
};
/// The settings types' one validation idiom (re-exported from push-mechanics).
pub use push_mechanics::Validate;
pub use reposition::{RepositionConfig, GUARD_CLEARANCE};
pub use robot_motion::{robot_path, RobotGoal, RobotMotionConfig};
pub use svg::{nice_step, render_svg, Mark, SvgFrame, SIDE_COLOURS};
pub use world::{
    Blocker, CollisionWorld, AUTHORS_ARENA_RECTANGLES, LINEAR_SCAN_LIMIT, MAX_MAP_EXTENT,
};

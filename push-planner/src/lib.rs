#![doc = include_str!("../README.md")]
#![forbid(unsafe_code)]
#![deny(missing_docs)]

mod clearance_field;
mod dubins;
mod error;
mod feasibility;
mod grid;
mod kdtree;
mod obstacle_grid;
mod open_list;
mod planner;
mod reposition;
mod robot_motion;
mod ros_map;
mod svg;
mod world;

pub use dubins::{DubinsPath, DubinsWord, Segment};
pub use error::{Error, MapError, NoPlan, Placement};
pub use feasibility::{
    is_reference_feasible, Feasibility, FeasibilityChecker, FeasibilityConfig, Infeasibility,
    ReferenceTube, Sampling, MAX_PATH_CHECKS,
};
pub use grid::{OccupancyGrid, MAX_GRID_OBSTACLES};
pub use planner::{
    ManipulationPlan, PathGuide, Planner, PlannerConfig, PushAction, Target, FINEST_GUIDE_CELL,
    MAX_ESCAPE_PLANS, MAX_GUIDE_CELLS, MAX_PLACEMENT_PLANS, MAX_REFERENCE_SAMPLES, MAX_WAYPOINTS,
    PLACEMENT_LENGTHS,
};
pub use reposition::{RepositionConfig, GUARD_CLEARANCE};
pub use robot_motion::{robot_path, RobotGoal, RobotMotionConfig};
pub use ros_map::{MapMode, MapOptions, RosMapMeta, MAX_MAP_PIXELS, MAX_MAP_YAML_BYTES};
pub use svg::{nice_step, render_svg, Mark, SvgFrame, SIDE_COLOURS};
pub use world::{
    Blocker, CollisionWorld, Footprint, AUTHORS_ARENA_RECTANGLES, LINEAR_SCAN_LIMIT,
    MAX_MAP_EXTENT, MAX_PART_VERTICES,
};

//! Spatial indexes: what makes the planner's queries visit only what is near (RRT*'s
//! k-d tree, the obstacles' bucket grid, the clearance field).

pub(crate) mod clearance_field;
pub(crate) mod kdtree;
pub(crate) mod obstacle_grid;

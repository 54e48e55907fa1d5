//! Maps: occupancy grids (PGM images or arrays) and ROS `map_server` maps, each turned into
//! the convex obstacles of a [`CollisionWorld`](crate::CollisionWorld).

pub(crate) mod occupancy_grid;
pub(crate) mod ros_map;

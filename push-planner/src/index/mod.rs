//! Spatial indexes: what makes the planner's queries visit only what is near (RRT*'s
//! k-d tree, the obstacles' bucket grid, the clearance field, the authors' occupied cells).

pub(crate) mod clearance_field;
pub(crate) mod kdtree;
pub(crate) mod obstacle_grid;
pub(crate) mod occupied_cells;

/// The cell (0 to `n − 1`, clamped) that coordinate `v` falls in on an axis of `n` cells of
/// side `h` from `origin`; a NaN falls in cell 0. Truncation is the floor for the positive
/// quotients that are not clamped, without `floor`'s library call on a hot path.
pub(crate) fn cell_index(v: f64, origin: f64, h: f64, n: usize) -> usize {
    let k = (v - origin) / h;
    if k > 0.0 {
        (k as usize).min(n - 1)
    } else {
        0
    }
}

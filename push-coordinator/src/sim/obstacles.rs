//! The simulated world's known obstacles.

use crate::Obstacles;
use push_mechanics::ConvexPolygon;

/// The obstacles and bounds behind the [`Obstacles`] trait.
pub(crate) struct SimObstacles {
    pub(crate) bounds: [f64; 4],
    pub(crate) obstacles: Vec<ConvexPolygon>,
}

impl Obstacles for SimObstacles {
    fn obstacles(&self) -> Vec<ConvexPolygon> {
        self.obstacles.clone()
    }
    fn bounds(&self) -> [f64; 4] {
        self.bounds
    }
}

#[cfg(test)]
mod tests {
    use crate::sim::tests::world;

    #[test]
    fn the_map_is_the_configured_one() {
        let w = world();
        let obstacles = w.handles().obstacles;
        assert_eq!(obstacles.bounds(), [-0.75, -1.0, 2.25, 1.5]);
        assert_eq!(
            obstacles.obstacles().len(),
            push_planner::AUTHORS_ARENA_RECTANGLES.len()
        );
    }
}

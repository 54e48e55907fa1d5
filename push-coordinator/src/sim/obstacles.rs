//! The simulated world's known obstacles: the configured ones, and walls that appear.

use super::{lock, Inner};
use crate::Obstacles;
use push_mechanics::ConvexPolygon;
use std::sync::{Arc, Mutex};

/// The obstacles and bounds behind the [`Obstacles`] trait; the version counts the walls
/// that appeared.
pub(crate) struct SimObstacles {
    pub(crate) bounds: [f64; 4],
    pub(crate) inner: Arc<Mutex<Inner>>,
}

impl Obstacles for SimObstacles {
    fn obstacles(&self) -> Vec<ConvexPolygon> {
        lock(&self.inner).known.clone()
    }
    fn bounds(&self) -> [f64; 4] {
        self.bounds
    }
    fn version(&self) -> u64 {
        lock(&self.inner).known_version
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

    #[test]
    fn a_wall_that_appears_is_solid_and_known_with_a_new_version() {
        let mut config = crate::sim::tests::config(100.0, 101.0);
        let wall = vec![[1.5, -0.5], [1.6, -0.5], [1.6, 0.5], [1.5, 0.5]];
        config.disturbances = vec![crate::Disturbance::Wall {
            at: 0.2,
            vertices: wall.clone(),
        }];
        let mut w = crate::SimWorld::new(config).unwrap();
        let obstacles = w.handles().obstacles;
        assert_eq!(obstacles.version(), 0);
        w.advance(0.1).unwrap();
        assert_eq!(obstacles.version(), 0);
        w.advance(0.2).unwrap();
        assert_eq!(obstacles.version(), 1);
        let known = obstacles.obstacles();
        assert_eq!(
            known.len(),
            push_planner::AUTHORS_ARENA_RECTANGLES.len() + 1
        );
        assert!(
            known
                .last()
                .unwrap()
                .distance(push_mechanics::Vector2::new(1.55, 0.0))
                <= 0.0
        );
        // A wall on top of the robot is refused: nothing changes.
        let mut config = crate::sim::tests::config(100.0, 101.0);
        let robot = config.robot;
        config.disturbances = vec![crate::Disturbance::Wall {
            at: 0.1,
            vertices: vec![
                [robot.x - 0.05, robot.y - 0.05],
                [robot.x + 0.05, robot.y - 0.05],
                [robot.x + 0.05, robot.y + 0.05],
                [robot.x - 0.05, robot.y + 0.05],
            ],
        }];
        let mut w = crate::SimWorld::new(config).unwrap();
        let obstacles = w.handles().obstacles;
        w.advance(0.2).unwrap();
        assert_eq!(obstacles.version(), 0);
    }
}

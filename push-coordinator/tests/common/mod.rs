// Shared by the integration tests: the authors' arena as a simulated world.
#![allow(dead_code)]

use push_coordinator::*;

/// The authors' arena with the 9 cm box at (−0.35, −0.5) and the Burger at (−0.55, −0.6),
/// no disturbance, ideal models.
pub fn arena() -> SimConfig {
    SimConfig {
        shape: ObjectShape::square(0.09).unwrap(),
        pusher: PusherGeometry::turtlebot3_burger(),
        plant: PlantParams::default(),
        bounds: [-0.75, -1.0, 2.25, 1.5],
        obstacles: AUTHORS_ARENA_RECTANGLES
            .iter()
            .map(|r| ConvexPolygon::rectangle(r[0], r[1], r[2], r[3]).unwrap())
            .collect(),
        robot: Pose2::new(-0.55, -0.6, 0.0).unwrap(),
        object: Pose2::new(-0.35, -0.5, 0.0).unwrap(),
        disturbances: vec![],
        dropouts: vec![],
        mismatch: ModelMismatch::ideal(),
    }
}

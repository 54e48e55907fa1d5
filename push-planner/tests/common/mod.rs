//! What the planner's integration tests share: the authors' box, robot and arena.
#![allow(dead_code)] // each test binary uses its own part of this

use push_mechanics::{ObjectShape, PusherGeometry, SideContact, Vector2};
use push_planner::{CollisionWorld, Planner, PlannerConfig, Target};

/// The contact models of the 9 cm box pushed by a TurtleBot3 Burger, μ_c 0.2.
pub fn contacts() -> Vec<Option<SideContact>> {
    SideContact::all_sides(
        &ObjectShape::square(0.09).unwrap(),
        &PusherGeometry::turtlebot3_burger(),
        0.2,
    )
    .unwrap()
}

/// A planner in the authors' arena.
pub fn planner(config: PlannerConfig) -> Planner {
    Planner::new(&contacts(), CollisionWorld::authors_arena(), config).unwrap()
}

/// The corridor task's target.
pub const TARGET: Target = Target::Position(Vector2::new(1.9, 1.0));

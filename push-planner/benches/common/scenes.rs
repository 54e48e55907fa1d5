//! Worlds for the scale benchmarks and the `scale` example (shared by both with `#[path]`).
#![allow(dead_code)]

use push_mechanics::{
    ConvexPolygon, ObjectShape, Pose2, PusherGeometry, ReferenceTrajectory, SideContact,
    SplitMix64, Vector2,
};
use push_planner::{CollisionWorld, Planner, PlannerConfig, Target};

/// The corridor task's lane (object positions), kept free of clutter so the task stays
/// feasible: start, the corridor's mouth, its exit, the target.
const LANE: [[f64; 2]; 4] = [[-0.35, -0.5], [-0.35, 0.5], [1.9, 0.5], [1.9, 1.0]];

fn near_lane(p: Vector2<f64>, margin: f64) -> bool {
    LANE.windows(2).any(|w| {
        let (a, b) = (
            Vector2::new(w[0][0], w[0][1]),
            Vector2::new(w[1][0], w[1][1]),
        );
        let t = ((p - a).dot(&(b - a)) / (b - a).norm_squared()).clamp(0.0, 1.0);
        (a + (b - a) * t - p).norm() < margin
    })
}

/// Adds a 2 cm square at `p` unless it lies within 0.35 m of the task's lane.
fn add_square(world: &mut CollisionWorld, p: Vector2<f64>) -> bool {
    if near_lane(p, 0.35) {
        return false;
    }
    let square = ConvexPolygon::rectangle(p.x, p.y, p.x + 0.02, p.y + 0.02).expect("a square");
    world.add_obstacle(square).expect("a valid obstacle");
    true
}

/// The authors' arena plus `n` 2 cm squares scattered (seeded) over the free space, none
/// within 0.35 m of the task's lane.
pub fn cluttered_arena(n: usize, seed: u64) -> CollisionWorld {
    let mut world = CollisionWorld::authors_arena();
    let mut rng = SplitMix64::new(seed);
    let mut added = 0;
    while added < n {
        let p = Vector2::new(-0.7 + 2.9 * rng.uniform(), -0.95 + 2.4 * rng.uniform());
        added += usize::from(add_square(&mut world, p));
    }
    world
}

/// The authors' arena plus `n` 2 cm squares in eight clusters (seeded centres, squares within
/// 0.15 m of theirs), none within 0.35 m of the task's lane: the same count, piled up.
pub fn clustered_arena(n: usize, seed: u64) -> CollisionWorld {
    let mut world = CollisionWorld::authors_arena();
    let mut rng = SplitMix64::new(seed);
    let mut centres = Vec::new();
    while centres.len() < 8 {
        let p = Vector2::new(-0.55 + 2.6 * rng.uniform(), -0.8 + 2.1 * rng.uniform());
        if !near_lane(p, 0.5) {
            centres.push(p);
        }
    }
    let mut added = 0;
    while added < n {
        let c = centres[added % 8];
        let p = c + Vector2::new(rng.uniform() - 0.5, rng.uniform() - 0.5) * 0.3;
        added += usize::from(add_square(&mut world, p));
    }
    world
}

/// One contact model per side of the paper's box on the TurtleBot3 Burger.
pub fn contacts() -> Vec<Option<SideContact>> {
    SideContact::all_sides(
        &ObjectShape::square(0.09).expect("a square"),
        &PusherGeometry::turtlebot3_burger(),
        0.2,
    )
    .expect("the paper's box fits")
}

/// A planner for the paper's box and robot in `world`.
pub fn planner(world: CollisionWorld, config: PlannerConfig) -> Planner {
    Planner::new(&contacts(), world, config).expect("valid settings")
}

/// The corridor task's start and target.
pub fn corridor_task() -> (Pose2, Target) {
    (
        Pose2 {
            x: -0.35,
            y: -0.5,
            theta: 0.0,
        },
        Target::Position(Vector2::new(1.9, 1.0)),
    )
}

/// Alg. 1's worst case: a straight 200-pose reference beyond the lower block, so every
/// candidate path runs into it.
pub fn unreachable_reference() -> (ReferenceTrajectory, Pose2) {
    let model = *contacts()[2].as_ref().expect("side 2").model();
    let r = ReferenceTrajectory::from_commands(
        Pose2 {
            x: 1.45,
            y: -0.6,
            theta: 0.0,
        },
        &[push_mechanics::Unicycle::new(0.05, 0.0); 199],
        0.1,
        &model,
        2,
    )
    .expect("a reference");
    (
        r,
        Pose2 {
            x: -0.35,
            y: -0.5,
            theta: 0.0,
        },
    )
}

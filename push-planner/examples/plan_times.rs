//! Median and p95 time of a full plan in the authors' arena over 100 seeds (criterion gives
//! no percentiles): `cargo run --release -p push-planner --example plan_times`

use push_mechanics::{ObjectShape, Pose2, PusherGeometry, SideContact, Vector2};
use push_planner::{CollisionWorld, Planner, PlannerConfig, Target};
use std::time::Instant;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut times = Vec::new();
    let mut lengths = Vec::new();
    let mut failures = 0;
    for seed in 0..100 {
        let planner = Planner::new(
            &SideContact::all_sides(
                &ObjectShape::square(0.09)?,
                &PusherGeometry::turtlebot3_burger(),
                0.2,
            )?,
            CollisionWorld::authors_arena(),
            PlannerConfig {
                seed,
                ..PlannerConfig::default()
            },
        )?;
        let t = Instant::now();
        match planner.plan(
            Pose2::new(-0.35, -0.5, 0.0)?,
            Target::Position(Vector2::new(1.9, 1.0)),
        ) {
            Ok(plan) => lengths.push(plan.length),
            Err(_) => failures += 1,
        }
        times.push(t.elapsed().as_secs_f64() * 1e3);
    }
    times.sort_by(f64::total_cmp);
    lengths.sort_by(f64::total_cmp);
    println!("100 seeds: median {:.1} ms, p95 {:.1} ms, max {:.1} ms; {} failed; length median {:.2} m (min {:.2}, max {:.2})",
        times[50], times[95], times[99], failures, lengths[lengths.len() / 2], lengths[0], lengths[lengths.len() - 1]);
    Ok(())
}

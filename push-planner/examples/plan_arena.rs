//! Plans the paper's corridor task in the authors' arena and prints the plan; with
//! `--svg FILE` also draws it. `cargo run --release -p push-planner --example plan_arena`

use push_mechanics::{ObjectShape, Pose2, PusherGeometry, SideContact, Vector2};
use push_planner::{render_svg, CollisionWorld, Planner, PlannerConfig, Target};
use std::time::Instant;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().collect();
    let seed = args
        .iter()
        .position(|a| a == "--seed")
        .and_then(|i| args.get(i + 1))
        .and_then(|s| s.parse().ok())
        .unwrap_or(1);
    let config = PlannerConfig {
        seed,
        ..PlannerConfig::default()
    };
    let planner = Planner::new(
        &SideContact::all_sides(
            &ObjectShape::square(0.09)?,
            &PusherGeometry::turtlebot3_burger(),
            0.2,
        )?,
        CollisionWorld::authors_arena(),
        config,
    )?;
    let start = Pose2::new(-0.35, -0.5, 0.0)?;
    let t = Instant::now();
    let plan = planner.plan(start, Target::Position(Vector2::new(1.9, 1.0)))?;
    println!(
        "plan in {:.1} ms: {} actions, {:.2} m, {} side changes, {} guide iterations",
        t.elapsed().as_secs_f64() * 1e3,
        plan.actions.len(),
        plan.length,
        plan.side_changes,
        plan.iterations
    );
    for a in &plan.actions {
        let (f, l) = (a.trajectory.first().state, a.trajectory.last().state);
        println!(
            "  side {}: {} samples, ({:.2}, {:.2}) -> ({:.2}, {:.2}), {:.1} s",
            a.side,
            a.trajectory.len(),
            f.x,
            f.y,
            l.x,
            l.y,
            a.trajectory.duration()
        );
    }
    if let Some(i) = args.iter().position(|a| a == "--svg") {
        let path = args.get(i + 1).ok_or("--svg needs a file")?;
        std::fs::write(path, render_svg(planner.world(), Some(&plan), Some(start)))?;
        println!("wrote {path}");
    }
    Ok(())
}

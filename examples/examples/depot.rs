//! A long push across a real map: Nav2's `depot` (a ROS `map_server` map, 30 × 15 m at
//! 5 cm, `examples/maps/`), from the open hall to the aisle below the shelves, ≥ 10 m.
//! First plans `--plans N` seeds and prints the plan-time percentiles; with `--episodes N`
//! simulates N seeded episodes (noise σ 2 mm / 0.02 rad, plant friction within ±30 % of the
//! model's) and prints how many succeed on the true pose and how many obstacle contacts the
//! plant refused; then simulates one episode and writes its log and picture.
//!
//! `cargo run --release -p push-examples --example depot -- [--scenario FILE] [--plans 20] [--episodes 0] [--seed N] [--out DIR] [--bag DIR]`

use clap::Parser;
use push_coordinator::SideContact;
use push_examples::cli::DepotCli;
use push_examples::Scenario;
use push_mechanics::Pose2;
use push_planner::{CollisionWorld, Planner};
use std::time::Instant;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let cli = DepotCli::parse();
    let scenario = cli.scenario.load(Some("depot.json"))?;
    let plans = cli.plans;
    let out = cli.out.dir("depot");

    let loaded = Instant::now();
    let (obstacles, b) = scenario.obstacle_polygons()?;
    let mut world = CollisionWorld::new(b[0], b[1], b[2], b[3])?;
    for o in obstacles {
        world.add_obstacle(o)?;
    }
    println!(
        "map: {:.1} × {:.1} m, {} obstacle rectangles, loaded in {:.0} ms",
        b[2] - b[0],
        b[3] - b[1],
        world.obstacle_count(),
        loaded.elapsed().as_secs_f64() * 1e3
    );
    let contacts = SideContact::all_sides(
        &scenario.shape()?,
        &scenario.pusher_geometry(),
        scenario.model_mu_contact,
    )?;
    let config = scenario.coordinator_config()?.planner;
    let target = scenario.target;
    let start = Pose2::new(scenario.object.x, scenario.object.y, scenario.object.theta)?;
    let mut times = Vec::new();
    let mut lengths = Vec::new();
    let mut failures = Vec::new();
    for seed in 0..plans {
        let planner = Planner::new(
            &contacts,
            world.clone(),
            push_planner::PlannerConfig { seed, ..config },
        )?;
        let t = Instant::now();
        match planner.plan(start, target) {
            Ok(p) => lengths.push(p.length),
            Err(e) => failures.push((seed, e.to_string())),
        }
        times.push(t.elapsed().as_secs_f64() * 1e3);
    }
    if !times.is_empty() {
        times.sort_by(f64::total_cmp);
        let pct = |q: f64| times[((times.len() - 1) as f64 * q).round() as usize];
        let median_length = {
            let mut l = lengths.clone();
            l.sort_by(f64::total_cmp);
            l.get(l.len() / 2).copied().unwrap_or(f64::NAN)
        };
        println!(
            "{plans} plans: median {:.1} ms, p95 {:.1} ms, max {:.1} ms; {} failed; median push {:.1} m",
            pct(0.5),
            pct(0.95),
            pct(1.0),
            failures.len(),
            median_length
        );
        for (seed, why) in &failures {
            println!("  seed {seed}: {why}");
        }
    }

    let episodes = cli.episodes;
    if episodes > 0 {
        let (mut successes, mut contacts, mut failures) = (0, 0, Vec::new());
        let started = Instant::now();
        for seed in 0..episodes {
            let mut rng = push_mechanics::SplitMix64::new(1000 + seed);
            let s = Scenario {
                seed,
                plant_mu_contact: 0.2 * (0.7 + 0.6 * rng.uniform()),
                plant_mu_ground: 0.35 * (0.7 + 0.6 * rng.uniform()),
                ..scenario.clone()
            };
            let e = s.run(|_, _, _| {})?;
            // Success on the true pose: the plant's object within the target tolerance.
            let goal = s.target.position();
            let truly = e.success
                && (e.final_object.position() - goal).norm()
                    <= s.coordinator.target_tolerance.distance;
            successes += usize::from(truly);
            contacts += e.collisions;
            if !truly {
                failures.push((seed, e.reason.clone()));
            }
        }
        println!(
            "{episodes} episodes: {successes} succeeded on the true pose, {contacts} obstacle contacts refused; {:.1} s wall",
            started.elapsed().as_secs_f64()
        );
        for (seed, why) in failures {
            println!("  seed {seed}: {why}");
        }
    }

    let started = Instant::now();
    let progress = |t: f64, active: &str, d: f64| {
        if (t as u64).is_multiple_of(30) && t.fract() < 0.05 {
            println!("t = {t:6.1} s  {active:<22} {d:6.2} m to target");
        }
    };
    let episode = cli.bag.run(&scenario, progress, |_, _, _, _| {})?;
    std::fs::create_dir_all(&out)?;
    let mut f = std::fs::File::create(format!("{out}/run.jsonl"))?;
    episode.log.write_jsonl(&mut f)?;
    std::fs::write(format!("{out}/run.svg"), episode.log.to_svg(&episode.world))?;
    let wall = started.elapsed().as_secs_f64();
    println!(
        "{}: {} after {:.1} s simulated ({:.1} s wall), {} plan(s), {} collisions; {out}/run.svg",
        if episode.success {
            "success"
        } else {
            "failure"
        },
        episode.reason,
        episode.time,
        wall,
        episode.log.plans.len(),
        episode.collisions
    );
    if !episode.success {
        std::process::exit(1);
    }
    Ok(())
}

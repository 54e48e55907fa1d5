//! How the planner scales: Alg. 1 and a full plan against the obstacle count, the depot map
//! (a real ROS map) over seeds, and a generated 100 × 100 m map's load time and memory.
//! Prints tables for BENCHMARKS.md (criterion gives no percentiles):
//! `cargo run --release -p push-planner --example scale -- [--seeds 100]`

#[path = "../benches/common/scenes.rs"]
mod scenes;

use push_mechanics::{Pose2, SplitMix64, Vector2};
use push_planner::{
    CollisionWorld, FeasibilityChecker, FeasibilityConfig, MapOptions, OccupancyGrid,
    PlannerConfig, Target,
};
use std::time::Instant;

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn percentile(mut v: Vec<f64>, q: f64) -> f64 {
    v.sort_by(f64::total_cmp);
    v[((v.len() - 1) as f64 * q).round() as usize]
}

/// Peak resident memory of this process (MiB), from /proc (Linux).
fn peak_rss_mib() -> f64 {
    std::fs::read_to_string("/proc/self/status")
        .ok()
        .and_then(|s| {
            s.lines()
                .find(|l| l.starts_with("VmHWM:"))
                .and_then(|l| l.split_whitespace().nth(1)?.parse::<f64>().ok())
        })
        .map_or(f64::NAN, |kb| kb / 1024.0)
}

fn ms(t: Instant) -> f64 {
    t.elapsed().as_secs_f64() * 1e3
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().collect();
    let seeds: u64 = args
        .iter()
        .position(|a| a == "--seeds")
        .and_then(|i| args.get(i + 1)?.parse().ok())
        .unwrap_or(100);

    // 1. Obstacle count: Alg. 1 worst and typical, and a full plan of the corridor task.
    let contact = scenes::contacts()[2].clone().expect("side 2");
    let checker = FeasibilityChecker::new(&contact, 0.47, FeasibilityConfig::default())?;
    let (unreachable, object) = scenes::unreachable_reference();
    let model = *contact.model();
    let ahead = push_mechanics::ReferenceTrajectory::from_commands(
        Pose2::new(-0.35, -0.5, 0.0)?,
        &[push_mechanics::Unicycle::new(0.05, 0.01); 199],
        0.1,
        &model,
        2,
    )?;
    let near = Pose2::new(-0.3, -0.505, 0.02)?;
    println!("| obstacles | Alg. 1 worst (median) | Alg. 1 typical | full plan median (10 plans) | plans failed |");
    println!("|---|---|---|---|---|");
    for n in [0, 100, 300, 1000, 3000, 10_000] {
        let world = scenes::cluttered_arena(n, 7);
        let time = |reference, at, reps: usize| {
            median(
                (0..reps)
                    .map(|_| {
                        let t = Instant::now();
                        let _ = std::hint::black_box(checker.check(reference, at, &world));
                        t.elapsed().as_secs_f64() * 1e6
                    })
                    .collect(),
            )
        };
        let (worst, typical) = (time(&unreachable, object, 51), time(&ahead, near, 501));
        let (start, target) = scenes::corridor_task();
        let (mut plans, mut failed) = (Vec::new(), 0);
        {
            for seed in 0..10 {
                let p = scenes::planner(
                    world.clone(),
                    PlannerConfig {
                        seed,
                        ..PlannerConfig::default()
                    },
                );
                let t = Instant::now();
                failed += usize::from(p.plan(start, target).is_err());
                plans.push(ms(t));
            }
        }
        let plan = if plans.is_empty() {
            "—".to_string()
        } else {
            format!("{:.1} ms", median(plans))
        };
        println!(
            "| {} | {worst:.0} µs | {typical:.1} µs | {plan} | {failed} |",
            world.obstacle_count()
        );
    }

    // 2. The depot map: a push of ≥ 10 m between the hall and the lower aisle.
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/../examples/maps/depot.yaml");
    let t = Instant::now();
    let depot = OccupancyGrid::from_ros_yaml(dir, MapOptions::default())?.to_world()?;
    let load = ms(t);
    // The default settings: no planner setting is made per map.
    let config = PlannerConfig::default();
    let (start, target) = (
        Pose2::new(6.0, 7.5, 0.0)?,
        Target::Position(Vector2::new(21.0, 1.3)),
    );
    let (mut times, mut lengths, mut failed) = (Vec::new(), Vec::new(), 0);
    for seed in 0..seeds {
        let p = scenes::planner(depot.clone(), PlannerConfig { seed, ..config });
        let t = Instant::now();
        match p.plan(start, target) {
            Ok(plan) => lengths.push(plan.length),
            Err(_) => failed += 1,
        }
        times.push(ms(t));
    }
    println!(
        "\ndepot ({} obstacles, loaded in {load:.1} ms): {seeds} seeds, {failed} failed; plan median {:.1} ms, p95 {:.1} ms; push length min {:.1} m, median {:.1} m",
        depot.obstacle_count(),
        percentile(times.clone(), 0.5),
        percentile(times, 0.95),
        lengths.iter().copied().fold(f64::INFINITY, f64::min),
        median(lengths)
    );

    // 3. A generated 100 × 100 m map at 5 cm (2000² cells) with 10,000 boxes of 0.2–0.6 m.
    let (w, h, res) = (2000usize, 2000usize, 0.05);
    let mut pixels = vec![254u8; w * h];
    let mut rng = SplitMix64::new(3);
    for _ in 0..10_000 {
        let (x0, y0) = (
            (rng.uniform() * w as f64) as usize,
            (rng.uniform() * h as f64) as usize,
        );
        let (bw, bh) = (
            4 + (rng.uniform() * 8.0) as usize,
            4 + (rng.uniform() * 8.0) as usize,
        );
        for y in y0..(y0 + bh).min(h) {
            for x in x0..(x0 + bw).min(w) {
                pixels[y * w + x] = 0;
            }
        }
    }
    // Room to start and finish: 2 m free round each end.
    for (cx, cy) in [(3.0, 3.0), (97.0, 97.0)] {
        for y in 0..h {
            for x in 0..w {
                let (px, py) = (x as f64 * res, (h - 1 - y) as f64 * res);
                if (px - cx).hypot(py - cy) < 2.0 {
                    pixels[y * w + x] = 254;
                }
            }
        }
    }
    let tmp = std::env::temp_dir().join("push_planner_scale");
    std::fs::create_dir_all(&tmp)?;
    let mut pgm = format!("P5 {w} {h} 255\n").into_bytes();
    pgm.extend(&pixels);
    std::fs::write(tmp.join("big.pgm"), pgm)?;
    std::fs::write(
        tmp.join("big.yaml"),
        format!("image: big.pgm\nresolution: {res}\norigin: [0.0, 0.0, 0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n"),
    )?;
    drop(pixels);
    let before = peak_rss_mib();
    let t = Instant::now();
    let big: CollisionWorld =
        OccupancyGrid::from_ros_yaml(tmp.join("big.yaml"), MapOptions::default())?.to_world()?;
    let load = ms(t);
    let peak = peak_rss_mib();
    let p = scenes::planner(big.clone(), PlannerConfig::default());
    let t = Instant::now();
    let planned = p.plan(
        Pose2::new(3.0, 3.0, 0.0)?,
        Target::Position(Vector2::new(97.0, 97.0)),
    );
    println!(
        "100 × 100 m map: {} obstacles, loaded in {load:.0} ms, peak memory {peak:.0} MiB ({before:.0} MiB before loading); a 133 m diagonal plan: {} in {:.0} ms",
        big.obstacle_count(),
        match &planned {
            Ok(plan) => format!("{:.1} m of pushing", plan.length),
            Err(e) => format!("failed ({e})"),
        },
        ms(t)
    );
    Ok(())
}

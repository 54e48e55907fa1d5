//! The paper's first task: push the 9 cm box from the bottom left of the authors' arena
//! through the 0.5 m corridor to the top right, in simulation (motion-capture noise,
//! plant friction as the scenario says). Prints progress, writes the run log (JSON lines)
//! and an SVG picture, exits 0 on success and 1 with the reason on failure.
//!
//! `cargo run --release -p push-examples --example corridor -- [--scenario FILE] [--seed N] [--out DIR] [--bag DIR]`
//!
//! Record it as a ROS 2 bag (rosbag2, MCAP; see `push_coordinator::RosBag` for the topics)
//! with `--bag DIR`; serve the same topics live to the Foxglove app with `--foxglove 8765
//! --real-time`.
//!
//! Watch it live in Groot2 (connect to localhost:1667) or with `btview watch --port 1667`:
//! add `--groot2 1667 --real-time`.

use bt_core::groot2::Groot2Publisher;
use clap::Parser;
use push_coordinator::Coordinator;
use push_examples::cli::CorridorCli;
use std::io::{IsTerminal, Write};
use std::time::{Duration, Instant};

fn main() {
    let cli = CorridorCli::parse();
    let scenario = cli.scenario.load(None).unwrap_or_else(|e| {
        eprintln!("cannot read the scenario: {e}");
        std::process::exit(2);
    });
    let out = cli.out.dir("corridor");
    let terminal = std::io::stdout().is_terminal();
    let started = Instant::now();
    let mut publisher: Option<Groot2Publisher> = None;
    let progress = |t: f64, active: &str, distance: f64| {
        if terminal {
            print!("\r t = {t:6.1} s  {active:<22} {distance:6.3} m to target ");
            let _ = std::io::stdout().flush();
        } else if (t as u64).is_multiple_of(10) {
            println!("t = {t:6.1} s  {active:<22} {distance:6.3} m to target");
        }
    };
    let tick = |t: f64,
                coordinator: &Coordinator,
                _: &push_coordinator::SimWorld,
                _: &[push_coordinator::CoordinatorEvent]| {
        if let Some(port) = cli.groot2 {
            let p = publisher.get_or_insert_with(|| {
                Groot2Publisher::new(coordinator.tree(), port).unwrap_or_else(|e| {
                    eprintln!("cannot serve Groot2: {e}");
                    std::process::exit(2);
                })
            });
            p.update(coordinator.tree());
        }
        if cli.real_time {
            let ahead = Duration::from_secs_f64(t).saturating_sub(started.elapsed());
            std::thread::sleep(ahead);
        }
    };
    let episode = cli.bag.run(&scenario, progress, tick);
    if terminal {
        println!();
    }
    let episode = match episode {
        Ok(e) => e,
        Err(e) => {
            eprintln!("failure: {e}");
            std::process::exit(1);
        }
    };
    let _ = std::fs::create_dir_all(&out);
    let log_path = format!("{out}/run.jsonl");
    let svg_path = format!("{out}/run.svg");
    if let Ok(mut f) = std::fs::File::create(&log_path) {
        let _ = episode.log.write_jsonl(&mut f);
    }
    let _ = std::fs::write(&svg_path, episode.log.to_svg(&episode.world));
    let wall = started.elapsed().as_secs_f64();
    println!(
        "{}: {} after {:.1} s simulated ({:.2} s wall, {:.0}× real time), {} plan(s), {} collisions; log {log_path}, picture {svg_path}",
        if episode.success { "success" } else { "failure" },
        episode.reason,
        episode.time,
        wall,
        episode.time / wall.max(1e-9),
        episode.log.plans.len(),
        episode.collisions
    );
    if !episode.success {
        std::process::exit(1);
    }
}

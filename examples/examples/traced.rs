//! Watch the coordinator decide: the corridor task with the `tracing` feature of the
//! coordinator, the planner and the MPC, printed on stderr by `tracing-subscriber`: every
//! plan with its two layers' sizes and timings, every replan and realignment with its
//! reason, safety stops, and the leaf that takes over.
//!
//! `cargo run --release -p push-examples --features tracing --example traced -- [--level debug] [--scenario FILE] [--seed N]`
//! (`--level trace` adds one line per MPC solve.)

use clap::Parser;
use push_examples::cli::ScenarioArgs;
use std::io::IsTerminal;
use tracing_subscriber::filter::LevelFilter;

/// The corridor task, traced.
#[derive(Debug, Parser)]
#[command(
    name = "traced",
    about = "The corridor task with the coordinator's tracing on stderr"
)]
struct Cli {
    #[command(flatten)]
    scenario: ScenarioArgs,
    /// Most verbose level shown: error, warn, info, debug or trace
    #[arg(long, value_name = "LEVEL", default_value = "debug")]
    level: LevelFilter,
}

fn main() {
    let cli = Cli::parse();
    tracing_subscriber::fmt()
        .with_max_level(cli.level)
        .with_writer(std::io::stderr)
        .with_ansi(std::io::stderr().is_terminal())
        .with_target(true)
        .init();
    let scenario = cli.scenario.load(None).unwrap_or_else(|e| {
        eprintln!("cannot read the scenario: {e}");
        std::process::exit(2);
    });
    match scenario.run(|_, _, _| {}) {
        Ok(e) if e.success => println!("success after {:.1} s", e.time),
        Ok(e) => {
            println!("failure: {}", e.reason);
            std::process::exit(1);
        }
        Err(e) => {
            println!("failure: {e}");
            std::process::exit(1);
        }
    }
}

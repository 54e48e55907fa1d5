//! Drives the pushing coordinator over JSON lines on stdin/stdout (protocol:
//! `push_examples::bridge`). `cargo run --release -p push-examples --bin bridge -- [--scenario FILE] [--seed N]`

use clap::Parser;
use push_examples::{bridge::Bridge, cli::BridgeCli};

fn main() {
    let cli = BridgeCli::parse();
    let scenario = cli.scenario.load(None).unwrap_or_else(|e| {
        eprintln!("cannot read the scenario: {e}");
        std::process::exit(2);
    });
    let mut bridge = match Bridge::new(&scenario) {
        Ok(b) => b,
        Err(e) => {
            eprintln!("cannot start: {e}");
            std::process::exit(2);
        }
    };
    let stdin = std::io::stdin();
    if let Err(e) = bridge.serve(stdin.lock(), std::io::stdout().lock()) {
        // A broken pipe is the host going away: a clean end, like end of input.
        if e.kind() != std::io::ErrorKind::BrokenPipe {
            eprintln!("bridge: {e}");
            std::process::exit(1);
        }
    }
}

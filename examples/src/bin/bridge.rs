//! Drives the pushing coordinator over JSON lines on stdin/stdout (protocol:
//! `push_examples::bridge`). `cargo run --release -p push-examples --bin bridge -- [--scenario FILE]`

use push_examples::{bridge::Bridge, Scenario};

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let scenario = match args
        .iter()
        .position(|a| a == "--scenario")
        .and_then(|i| args.get(i + 1))
    {
        Some(path) => match Scenario::from_file(path) {
            Ok(s) => s,
            Err(e) => {
                eprintln!("cannot read {path}: {e}");
                std::process::exit(2);
            }
        },
        None => Scenario::default(),
    };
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

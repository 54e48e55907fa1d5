//! The paper's tree (Fig. 6) ticking at 5 Hz through a scripted story, served live to
//! Groot2 (or `btview`) on a port, for a number of seconds.
//!
//! `cargo run -p bt-core --features groot2 --example groot2_monitor -- [PORT] [SECONDS]`
//! (defaults 1667, 60), then in Groot2 connect to localhost:PORT, or
//! `btview snapshot --port PORT`.

#[path = "../tests/paper/mod.rs"]
mod paper;

use bt_core::groot2::Groot2Publisher;
use bt_core::Status;
use paper::PaperCtx;
use std::time::{Duration, Instant};

/// The leaves' flags at tick `t` of a one-minute story: plan, push, lose contact and
/// reposition (move away, align, move in), push again, reach the target.
fn story(t: u32) -> PaperCtx {
    let t = t % 60;
    let running_in = |lo: u32, hi: u32| {
        if (lo..hi).contains(&t) {
            Status::Running
        } else {
            Status::Success
        }
    };
    PaperCtx {
        at_target: t == 59,
        feasible: t >= 5,
        plan: Status::Running,
        contact: !(20..35).contains(&t),
        far: t >= 24,
        move_away: Status::Running,
        align: running_in(24, 30),
        move_in: running_in(30, 35),
        push: Status::Running,
    }
}

fn main() {
    let mut args = std::env::args().skip(1);
    let port: u16 = args.next().and_then(|a| a.parse().ok()).unwrap_or(1667);
    let seconds: u64 = args.next().and_then(|a| a.parse().ok()).unwrap_or(60);
    let mut tree = paper::built();
    let publisher = match Groot2Publisher::new(&tree, port) {
        Ok(p) => p,
        Err(e) => {
            eprintln!("groot2_monitor: {e}");
            std::process::exit(1);
        }
    };
    println!(
        "serving the paper's tree on port {} (and {}) for {seconds} s",
        publisher.port(),
        publisher.port() + 1
    );
    let end = Instant::now() + Duration::from_secs(seconds);
    let mut t = 0;
    while Instant::now() < end {
        tree.tick(&mut story(t));
        publisher.update(&tree);
        t += 1;
        std::thread::sleep(Duration::from_millis(200));
    }
}

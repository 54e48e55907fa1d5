//! The paper's tree (Fig. 6) ticking at 5 Hz through a scripted story, served live to
//! Groot2 (or `btview`) on a port, for a number of seconds.
//!
//! `cargo run -p bt-core --features groot2 --example groot2_monitor -- [PORT] [SECONDS]`
//! (defaults 1667, 60), then in Groot2 connect to localhost:PORT, or
//! `btview snapshot --port PORT`.

use bt_core::groot2::Groot2Publisher;
use bt_core::{Node, Status, Tree};
use std::time::{Duration, Instant};

/// What the leaves see: the tick number, and a story told by it.
struct Story {
    tick: u32,
}

impl Story {
    /// In contact and pushing except for a repositioning between ticks 20 and 35.
    fn contact(&self) -> bool {
        !(20..35).contains(&(self.tick % 60))
    }
}

fn tree() -> Tree<Story> {
    let phase = |lo: u32, hi: u32| {
        move |s: &mut Story| {
            if (lo..hi).contains(&(s.tick % 60)) {
                Status::Running
            } else {
                Status::Success
            }
        }
    };
    Tree::new(Node::reactive_fallback(
        "ManipulationTask",
        vec![
            Node::condition("ObjectAtTarget?", |s: &Story| s.tick % 60 == 59),
            Node::reactive_sequence(
                "Manipulate",
                vec![
                    Node::reactive_fallback(
                        "PlanIsFeasible",
                        vec![
                            Node::condition("ReferenceFeasible?", |s: &Story| s.tick % 60 >= 5),
                            Node::action_fn("ComputePlan!", |_: &mut Story| Status::Running),
                        ],
                    ),
                    Node::reactive_fallback(
                        "RobotInContact",
                        vec![
                            Node::condition("ProperContact?", Story::contact),
                            Node::sequence_with_memory(
                                "RepositionRobot",
                                vec![
                                    Node::reactive_fallback(
                                        "Clearance",
                                        vec![
                                            Node::condition("FarFromObject?", |s: &Story| {
                                                s.tick % 60 >= 24
                                            }),
                                            Node::action_fn("MoveAway!", |_: &mut Story| {
                                                Status::Running
                                            }),
                                        ],
                                    ),
                                    Node::action_fn("AlignWithSide!", phase(24, 30)),
                                    Node::action_fn("MoveInContact!", phase(30, 35)),
                                ],
                            ),
                        ],
                    ),
                    Node::action_fn("PushAlongTrajectory!", |_: &mut Story| Status::Running),
                ],
            ),
        ],
    ))
    .expect("valid tree")
}

fn main() {
    let mut args = std::env::args().skip(1);
    let port: u16 = args.next().and_then(|a| a.parse().ok()).unwrap_or(1667);
    let seconds: u64 = args.next().and_then(|a| a.parse().ok()).unwrap_or(60);
    let mut tree = tree();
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
    let mut story = Story { tick: 0 };
    let end = Instant::now() + Duration::from_secs(seconds);
    while Instant::now() < end {
        tree.tick(&mut story);
        publisher.update(&tree);
        story.tick += 1;
        std::thread::sleep(Duration::from_millis(200));
    }
}

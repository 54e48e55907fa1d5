//! Long work off the tick: an action starts a planner on a worker thread, returns Running
//! while it works, collects the result when it is ready, and cancels it when halted.
//!
//! The tick itself never blocks: a 200 ms tick loop keeps its rate while planning takes
//! seconds, and a higher-priority branch (here: an emergency stop) can interrupt it at
//! any tick, which halts the action and tells the worker to stop.
//!
//! `cargo run -p bt-core --example background_work`

use bt_core::{Action, Node, Status, Tree};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{mpsc, Arc};
use std::thread;
use std::time::Duration;

#[derive(Default)]
struct Blackboard {
    emergency: bool,
    plan: Option<Vec<f64>>,
}

/// A planner job: its result channel and its cancel flag.
struct Job {
    result: mpsc::Receiver<Vec<f64>>,
    cancel: Arc<AtomicBool>,
    worker: thread::JoinHandle<()>,
}

#[derive(Default)]
struct ComputePlan {
    job: Option<Job>,
}

impl Action<Blackboard> for ComputePlan {
    fn on_start(&mut self, _: &mut Blackboard) -> Status {
        let (tx, result) = mpsc::channel();
        let cancel = Arc::new(AtomicBool::new(false));
        let stop = cancel.clone();
        let worker = thread::spawn(move || {
            let mut waypoints = Vec::new();
            for i in 0..50 {
                if stop.load(Ordering::Relaxed) {
                    return; // cancelled: drop the half-made plan
                }
                waypoints.push(f64::from(i) * 0.1);
                thread::sleep(Duration::from_millis(10)); // the "hard" part
            }
            let _ = tx.send(waypoints);
        });
        self.job = Some(Job {
            result,
            cancel,
            worker,
        });
        Status::Running
    }

    fn on_running(&mut self, bb: &mut Blackboard) -> Status {
        let Some(job) = &self.job else {
            return Status::Failure;
        };
        match job.result.try_recv() {
            Ok(plan) => {
                bb.plan = Some(plan);
                self.job = None;
                Status::Success
            }
            Err(mpsc::TryRecvError::Empty) => Status::Running,
            Err(mpsc::TryRecvError::Disconnected) => Status::Failure, // the worker died
        }
    }

    fn on_halted(&mut self, _: &mut Blackboard) {
        if let Some(job) = self.job.take() {
            job.cancel.store(true, Ordering::Relaxed);
            let _ = job.worker.join(); // returns within one planning step
            println!("    planner cancelled");
        }
    }
}

fn main() -> Result<(), bt_core::Error> {
    let root = Node::reactive_fallback(
        "Root",
        vec![
            Node::condition("Emergency?", |bb: &Blackboard| bb.emergency),
            Node::action("ComputePlan!", ComputePlan::default()),
        ],
    );
    let mut tree = Tree::new(root)?;
    let mut bb = Blackboard::default();

    // Run 1: the plan arrives while the tree keeps ticking.
    let mut ticks = 0;
    while tree.tick(&mut bb) == Status::Running {
        ticks += 1;
        thread::sleep(Duration::from_millis(50)); // a 20 Hz loop, for the demo
    }
    let waypoints = bb.plan.as_ref().map_or(0, Vec::len);
    println!("plan ready after {ticks} non-blocking ticks: {waypoints} waypoints");

    // Run 2: an emergency interrupts planning; the action is halted and cancels the worker.
    bb.plan = None;
    tree.halt(&mut bb);
    assert_eq!(tree.tick(&mut bb), Status::Running);
    thread::sleep(Duration::from_millis(50));
    bb.emergency = true;
    println!("emergency raised:");
    assert_eq!(tree.tick(&mut bb), Status::Success);
    println!(
        "root succeeded through Emergency?; plan: {:?}",
        bb.plan.as_ref().map(Vec::len)
    );
    Ok(())
}

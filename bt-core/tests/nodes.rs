//! Behaviour of each node type, time, background work, observers and renderings.

mod paper;

use bt_core::{
    Action, Clock, Error, JsonLinesRecorder, Node, ParallelPolicy, Status, Symbols, TickLoop,
    TickTrace, Tree, VirtualClock,
};
use paper::PaperCtx;
use proptest::prelude::*;
use std::ops::ControlFlow;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{mpsc, Arc};
use std::time::Duration;

fn names<C>(tree: &Tree<C>, ids: &[bt_core::NodeId]) -> Vec<String> {
    ids.iter()
        .map(|&id| tree.name(id).unwrap().to_string())
        .collect()
}

fn leaves_ticked<C>(tree: &Tree<C>, trace: &TickTrace) -> Vec<String> {
    let ids: Vec<_> = trace
        .records()
        .last()
        .unwrap()
        .ticked
        .iter()
        .copied()
        .filter(|&id| tree.children(id).is_empty())
        .collect();
    names(tree, &ids)
}

#[test]
fn memory_sequence_keeps_its_memory_under_reactive_parents() {
    // bonsai-bt's reactive nodes lose this: the paper's Reposition sequence needs it.
    let mut tree = paper::built();
    let mut ctx = PaperCtx::pushing();
    ctx.contact = false;
    ctx.far = false;
    let mut trace = TickTrace::default();
    tree.tick_with(&mut ctx, &mut trace);
    assert_eq!(
        leaves_ticked(&tree, &trace),
        [
            "ObjectAtTarget?",
            "ReferenceFeasible?",
            "ProperContact?",
            "FarFromObject?",
            "MoveAway!"
        ]
    );
    ctx.far = true; // far enough: MoveAway! is halted by its reactive fallback
    tree.tick_with(&mut ctx, &mut trace);
    assert_eq!(names(&tree, &trace.records()[1].halted), ["MoveAway!"]);
    ctx.far = false; // moving to align brings the robot close again: must not restart
    for _ in 0..3 {
        tree.tick_with(&mut ctx, &mut trace);
        assert_eq!(
            leaves_ticked(&tree, &trace),
            [
                "ObjectAtTarget?",
                "ReferenceFeasible?",
                "ProperContact?",
                "AlignWithSide!"
            ]
        );
    }
    ctx.align = Status::Success;
    tree.tick_with(&mut ctx, &mut trace);
    assert_eq!(
        leaves_ticked(&tree, &trace),
        [
            "ObjectAtTarget?",
            "ReferenceFeasible?",
            "ProperContact?",
            "AlignWithSide!",
            "MoveInContact!"
        ]
    );
    ctx.contact = true; // in contact: Reposition is halted and pushing starts
    tree.tick_with(&mut ctx, &mut trace);
    assert_eq!(
        names(&tree, &trace.records().last().unwrap().halted),
        ["MoveInContact!", "RepositionRobot"]
    );
    assert_eq!(
        leaves_ticked(&tree, &trace),
        [
            "ObjectAtTarget?",
            "ReferenceFeasible?",
            "ProperContact?",
            "PushAlongTrajectory!"
        ]
    );
    // Contact lost again: the memory sequence starts from its first child.
    ctx.contact = false;
    tree.tick_with(&mut ctx, &mut trace);
    assert_eq!(
        leaves_ticked(&tree, &trace),
        [
            "ObjectAtTarget?",
            "ReferenceFeasible?",
            "ProperContact?",
            "FarFromObject?",
            "MoveAway!"
        ]
    );
}

#[test]
fn paper_tree_text_rendering_shows_structure_and_statuses() {
    let mut tree = paper::built();
    let mut ctx = PaperCtx::pushing();
    assert_eq!(tree.tick(&mut ctx), Status::Running);
    let expected = "\
[o] ManipulationTask [*]
    --> ObjectAtTarget? [x]
    [-] Manipulate [*]
        [o] PlanIsFeasible [o]
            --> ReferenceFeasible? [o]
            --> ComputePlan! [-]
        [o] RobotInContact [o]
            --> ProperContact? [o]
            {-} RepositionRobot [-]
                [o] RobotIsFree [-]
                    --> FarFromObject? [-]
                    --> MoveAway! [-]
                --> AlignWithSide! [-]
                --> MoveInContact! [-]
        --> PushAlongTrajectory! [*]
";
    assert_eq!(tree.render_text(Symbols::Ascii), expected);
    assert!(tree
        .render_text(Symbols::Unicode)
        .contains("ObjectAtTarget? [✕]"));
    let running: Vec<_> = tree.running_leaves().collect();
    assert_eq!(names(&tree, &running), ["PushAlongTrajectory!"]);
}

#[test]
fn dot_colours_follow_fig_6() {
    let tree = paper::built();
    let dot = tree.to_dot();
    let line = |name: &str| {
        dot.lines()
            .find(|l| l.contains(&format!("{name}\"")))
            .unwrap_or_else(|| panic!("{name} in dot"))
            .to_string()
    };
    assert!(line("? ManipulationTask").contains("fillcolor=cyan"));
    assert!(line("→ Manipulate").contains("fillcolor=orange"));
    assert!(line("RepositionRobot\\n(memory)").contains("fillcolor=orange"));
    assert!(line("ObjectAtTarget?").contains("fillcolor=lightgray"));
    assert!(line("PushAlongTrajectory!").contains("fillcolor=gray40"));
    assert_eq!(dot.matches(" -> ").count(), tree.len() - 1);
}

#[test]
fn timeout_fails_strictly_after_its_duration_and_halts_the_child() {
    let clock = VirtualClock::new();
    let halted = Arc::new(AtomicBool::new(false));
    struct Forever(Arc<AtomicBool>);
    impl Action<()> for Forever {
        fn on_start(&mut self, _: &mut ()) -> Status {
            Status::Running
        }
        fn on_running(&mut self, _: &mut ()) -> Status {
            Status::Running
        }
        fn on_halted(&mut self, _: &mut ()) {
            self.0.store(true, Ordering::SeqCst);
        }
    }
    let mut tree = Tree::new(Node::timeout(
        "Timeout",
        Duration::from_millis(400),
        Node::action("Forever!", Forever(halted.clone())),
    ))
    .unwrap()
    .with_clock(clock.clone());
    clock.advance(Duration::from_secs(10)); // the epoch does not matter
    assert_eq!(tree.tick(&mut ()), Status::Running);
    clock.advance(Duration::from_millis(400)); // exactly at the deadline: not yet
    assert_eq!(tree.tick(&mut ()), Status::Running);
    assert!(!halted.load(Ordering::SeqCst));
    clock.advance(Duration::from_nanos(1));
    assert_eq!(tree.tick(&mut ()), Status::Failure);
    assert!(halted.load(Ordering::SeqCst));
    // Restarts with a fresh deadline.
    assert_eq!(tree.tick(&mut ()), Status::Running);
}

#[test]
fn guard_halts_its_running_child_when_the_condition_drops() {
    let mut tree = Tree::new(Node::guard(
        "WhileSafe",
        "Safe?",
        |safe: &bool| *safe,
        Node::action_fn("Drive!", |_: &mut bool| Status::Running),
    ))
    .unwrap();
    let mut trace = TickTrace::default();
    assert_eq!(tree.tick_with(&mut true, &mut trace), Status::Running);
    assert_eq!(tree.tick_with(&mut false, &mut trace), Status::Failure);
    assert_eq!(names(&tree, &trace.records()[1].halted), ["Drive!"]);
    assert_eq!(
        trace.records()[1].ticked.len(),
        1,
        "child not ticked when the guard is false"
    );
}

#[test]
fn repeat_retry_run_once_and_forcing() {
    let counter = |n: u32| {
        move |c: &mut u32| {
            *c += 1;
            if (*c).is_multiple_of(n) {
                Status::Success
            } else {
                Status::Failure
            }
        }
    };
    // Repeat(3) of a child that always succeeds: Running, Running, Success.
    let mut t = Tree::new(Node::repeat(
        "R",
        3,
        Node::action_fn("ok", |_: &mut u32| Status::Success),
    ))
    .unwrap();
    let got: Vec<_> = (0..4).map(|_| t.tick(&mut 0)).collect();
    assert_eq!(
        got,
        [
            Status::Running,
            Status::Running,
            Status::Success,
            Status::Running
        ]
    );
    // Retry(3) of a child that succeeds on its 3rd attempt.
    let mut t = Tree::new(Node::retry("T", 3, Node::action_fn("third", counter(3)))).unwrap();
    let mut c = 0;
    let got: Vec<_> = (0..3).map(|_| t.tick(&mut c)).collect();
    assert_eq!(got, [Status::Running, Status::Running, Status::Success]);
    // Retry(2) gives up after two failures.
    let mut t = Tree::new(Node::retry(
        "T",
        2,
        Node::action_fn("never", |_: &mut u32| Status::Failure),
    ))
    .unwrap();
    assert_eq!(
        [t.tick(&mut 0), t.tick(&mut 0)],
        [Status::Running, Status::Failure]
    );
    // RunOnce keeps the first result, even across a halt, and no longer ticks the child.
    let mut t = Tree::new(Node::run_once(
        "Once",
        Node::action_fn("count", |c: &mut u32| {
            *c += 1;
            Status::Failure
        }),
    ))
    .unwrap();
    let mut c = 0;
    assert_eq!(t.tick(&mut c), Status::Failure);
    t.halt(&mut c);
    assert_eq!(t.tick(&mut c), Status::Failure);
    assert_eq!(c, 1);
    let always = |s: Status| move |_: &mut u32| s;
    for (node, child, want) in [
        ("inv", Status::Success, Status::Failure),
        ("inv", Status::Running, Status::Running),
        ("fs", Status::Failure, Status::Success),
        ("fs", Status::Running, Status::Running),
        ("ff", Status::Success, Status::Failure),
        ("ff", Status::Running, Status::Running),
    ] {
        let leaf = Node::action_fn("leaf", always(child));
        let root = match node {
            "inv" => Node::inverter(node, leaf),
            "fs" => Node::force_success(node, leaf),
            _ => Node::force_failure(node, leaf),
        };
        assert_eq!(
            Tree::new(root).unwrap().tick(&mut 0),
            want,
            "{node} of {child}"
        );
    }
}

#[test]
fn parallel_policies() {
    let leaf = |s: Status| Node::action_fn(format!("{s}"), move |_: &mut ()| s);
    let run = |policy, kids: Vec<Status>| {
        let kids = kids.into_iter().map(leaf).collect();
        Tree::new(Node::parallel("P", policy, kids))
            .unwrap()
            .tick(&mut ())
    };
    use Status::*;
    assert_eq!(
        run(
            ParallelPolicy::success_on_all(false),
            vec![Success, Running]
        ),
        Running
    );
    assert_eq!(
        run(
            ParallelPolicy::success_on_all(false),
            vec![Success, Success]
        ),
        Success
    );
    assert_eq!(
        run(ParallelPolicy::success_on_one(), vec![Success, Running]),
        Success
    );
    assert_eq!(
        run(ParallelPolicy::success_on_one(), vec![Success, Failure]),
        Failure
    );
    assert_eq!(
        run(
            ParallelPolicy::thresholds(2, 2),
            vec![Success, Failure, Running]
        ),
        Running
    );
    assert_eq!(
        run(
            ParallelPolicy::thresholds(2, 2),
            vec![Success, Failure, Success]
        ),
        Success
    );
    assert_eq!(
        run(
            ParallelPolicy::thresholds(2, 2),
            vec![Failure, Failure, Success]
        ),
        Failure
    );
    // Two successes needed, two failures tolerated: one success and two still possible.
    assert_eq!(
        run(
            ParallelPolicy::thresholds(3, 3),
            vec![Success, Failure, Running]
        ),
        Failure
    );
}

proptest! {
    #[test]
    fn parallel_thresholds_are_validated(n in 0usize..6, success in 0usize..8, failure in 0usize..8) {
        let kids = (0..n).map(|i| Node::condition(format!("c{i}"), |_: &()| true)).collect();
        let built = Tree::new(Node::parallel("P", ParallelPolicy::thresholds(success, failure), kids));
        let valid = success >= 1 && success <= n && (n == 0 || (failure >= 1 && failure <= n));
        match built {
            Ok(_) => prop_assert!(valid),
            Err(Error::ParallelThreshold { .. }) => prop_assert!(!valid),
            Err(e) => prop_assert!(false, "unexpected error {e}"),
        }
    }
}

#[test]
fn zero_counts_are_refused() {
    let leaf = || Node::condition("c", |_: &()| true);
    assert!(matches!(
        Tree::new(Node::repeat("R", 0, leaf())),
        Err(Error::ZeroCount {
            decorator: "Repeat",
            ..
        })
    ));
    assert!(matches!(
        Tree::new(Node::retry("T", 0, leaf())),
        Err(Error::ZeroCount {
            decorator: "Retry",
            ..
        })
    ));
    assert!(matches!(
        TickLoop::new(Duration::ZERO),
        Err(Error::NonPositivePeriod(_))
    ));
}

/// Long work off the tick: a planner on a thread, polled while Running, cancelled on halt.
struct Plan {
    job: Option<(mpsc::Receiver<u64>, Arc<AtomicBool>)>,
    cancelled: Arc<AtomicBool>,
}

impl Action<Option<u64>> for Plan {
    fn on_start(&mut self, _: &mut Option<u64>) -> Status {
        let (tx, rx) = mpsc::channel();
        let cancel = Arc::new(AtomicBool::new(false));
        let stop = cancel.clone();
        std::thread::spawn(move || {
            let mut x = 0u64;
            for i in 0..200 {
                if stop.load(Ordering::SeqCst) {
                    return;
                }
                x += i;
                std::thread::sleep(Duration::from_millis(1));
            }
            let _ = tx.send(x);
        });
        self.job = Some((rx, cancel));
        Status::Running
    }
    fn on_running(&mut self, plan: &mut Option<u64>) -> Status {
        let Some((rx, _)) = &self.job else {
            return Status::Failure;
        };
        match rx.try_recv() {
            Ok(result) => {
                *plan = Some(result);
                self.job = None;
                Status::Success
            }
            Err(mpsc::TryRecvError::Empty) => Status::Running,
            Err(mpsc::TryRecvError::Disconnected) => Status::Failure,
        }
    }
    fn on_halted(&mut self, _: &mut Option<u64>) {
        if let Some((_, cancel)) = self.job.take() {
            cancel.store(true, Ordering::SeqCst);
            self.cancelled.store(true, Ordering::SeqCst);
        }
    }
}

#[test]
fn background_work_is_collected_or_cancelled() {
    let cancelled = Arc::new(AtomicBool::new(false));
    let mut tree = Tree::new(Node::action(
        "ComputePlan!",
        Plan {
            job: None,
            cancelled: cancelled.clone(),
        },
    ))
    .unwrap();
    let mut plan = None;
    let mut ticks = 0;
    while tree.tick(&mut plan) == Status::Running {
        ticks += 1;
        std::thread::sleep(Duration::from_millis(5));
    }
    assert_eq!(plan, Some((0..200).sum()));
    assert!(ticks > 1, "the tick never waited for the work");
    // Start again and halt it: the worker is told to stop.
    assert_eq!(tree.tick(&mut plan), Status::Running);
    tree.halt(&mut plan);
    assert!(cancelled.load(Ordering::SeqCst));
}

#[test]
fn tick_loop_counts_overruns_and_skips_missed_deadlines() {
    let clock = VirtualClock::new();
    let slow = clock.clone();
    // Tick 3 takes 500 ms of (virtual) time: two deadlines are missed.
    let mut tree = Tree::new(Node::action_fn("Work!", move |n: &mut u32| {
        *n += 1;
        if *n == 3 {
            slow.advance(Duration::from_millis(500));
        }
        Status::Running
    }))
    .unwrap();
    let period = Duration::from_millis(200);
    let mut starts = Vec::new();
    let report =
        TickLoop::new(period)
            .unwrap()
            .run(&mut tree, &mut 0, &clock, |_, _, _, timing| {
                starts.push(timing.started.as_millis());
                if timing.tick == 6 {
                    ControlFlow::Break(())
                } else {
                    ControlFlow::Continue(())
                }
            });
    assert_eq!(starts, [0, 200, 400, 900, 1100, 1300]);
    assert_eq!(report.ticks, 6);
    assert_eq!(report.overruns, 1);
    assert_eq!(report.missed_deadlines, 1);
    assert_eq!(report.worst_overrun, Duration::from_millis(300));
    assert_eq!(clock.now(), Duration::from_millis(1300));
}

#[test]
fn json_lines_recorder_writes_one_parsable_event_per_line() {
    let mut tree = paper::built();
    let mut ctx = PaperCtx::pushing();
    let mut recorder = JsonLinesRecorder::new(Vec::new());
    tree.tick_with(&mut ctx, &mut recorder);
    ctx.contact = false;
    tree.tick_with(&mut ctx, &mut recorder);
    let text = String::from_utf8(recorder.finish().unwrap()).unwrap();
    let events: Vec<serde_json::Value> = text
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    assert_eq!(events[0]["event"], "tick_started");
    assert_eq!(events.last().unwrap()["event"], "tick_finished");
    let halted: Vec<_> = events
        .iter()
        .filter(|e| e["event"] == "halted")
        .map(|e| e["name"].as_str().unwrap())
        .collect();
    assert_eq!(halted, ["PushAlongTrajectory!"]);
    let changed = events
        .iter()
        .filter(|e| e["event"] == "status_changed")
        .count();
    assert!(changed > 0);
}

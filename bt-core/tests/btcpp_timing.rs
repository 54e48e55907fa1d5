//! BT.CPP's timing nodes on the tree's clock (BT.CPP runs them on timer threads, so the
//! recorded conformance traces leave them out): Timeout, Delay, Sleep.

use bt_core::{Error, Registry, Status, Tree, VirtualClock};
use std::time::Duration;

#[derive(Default)]
struct Ctx {
    work_ticks: u32,
    halts: u32,
}

struct Work;

impl bt_core::Action<Ctx> for Work {
    fn on_start(&mut self, c: &mut Ctx) -> Status {
        self.on_running(c)
    }
    fn on_running(&mut self, c: &mut Ctx) -> Status {
        c.work_ticks += 1;
        Status::Running
    }
    fn on_halted(&mut self, c: &mut Ctx) {
        c.halts += 1;
    }
}

fn load(body: &str) -> Result<(Tree<Ctx>, VirtualClock), Error> {
    let mut registry = Registry::new();
    registry
        .register_action("Work", || Work)
        .register_action_fn("Done", |_: &mut Ctx| Status::Success);
    let xml =
        format!("<root BTCPP_format=\"4\"><BehaviorTree ID=\"T\">{body}</BehaviorTree></root>");
    let clock = VirtualClock::new();
    Ok((registry.load_tree(&xml)?.with_clock(clock.clone()), clock))
}

/// Ticks every 100 ms, returning the statuses.
fn run(tree: &mut Tree<Ctx>, clock: &VirtualClock, ctx: &mut Ctx, n: usize) -> Vec<Status> {
    (0..n)
        .map(|_| {
            let s = tree.tick(ctx);
            clock.advance(Duration::from_millis(100));
            s
        })
        .collect()
}

use Status::{Failure as F, Running as R, Success as S};

#[test]
fn timeout_fails_on_the_first_tick_at_its_deadline_without_ticking_the_child() {
    let (mut tree, clock) = load("<Timeout msec=\"250\"><Work/></Timeout>").unwrap();
    let mut ctx = Ctx::default();
    // Started at 0 ms; ticks at 100, 200 run the child; at 300 ms it is halted unticked.
    assert_eq!(run(&mut tree, &clock, &mut ctx, 4), [R, R, R, F]);
    assert_eq!((ctx.work_ticks, ctx.halts), (3, 1));
    // The next run starts a new deadline.
    assert_eq!(run(&mut tree, &clock, &mut ctx, 2), [R, R]);
}

#[test]
fn delay_waits_then_ticks_its_child() {
    let (mut tree, clock) = load("<Delay delay_msec=\"200\"><Done/></Delay>").unwrap();
    let mut ctx = Ctx::default();
    assert_eq!(run(&mut tree, &clock, &mut ctx, 4), [R, R, S, R]);
    // A zero delay still yields once, as BT.CPP's timer thread does.
    let (mut tree, clock) = load("<Delay delay_msec=\"0\"><Done/></Delay>").unwrap();
    assert_eq!(run(&mut tree, &clock, &mut ctx, 2), [R, S]);
}

#[test]
fn sleep_runs_for_its_duration() {
    let (mut tree, clock) = load("<Sleep msec=\"300\"/>").unwrap();
    let mut ctx = Ctx::default();
    assert_eq!(run(&mut tree, &clock, &mut ctx, 5), [R, R, R, S, R]);
    let (mut tree, clock) = load("<Sleep msec=\"0\"/>").unwrap();
    assert_eq!(run(&mut tree, &clock, &mut ctx, 1), [S]);
}

#[test]
fn timing_ports_are_validated() {
    for body in [
        "<Sleep msec=\"-1\"/>",
        "<Sleep/>",
        "<Timeout msec=\"soon\"><Work/></Timeout>",
        "<Delay msec=\"10\"><Work/></Delay>",
    ] {
        assert!(
            matches!(load(body), Err(Error::BadAttribute { .. })),
            "{body}"
        );
    }
}

//! BT.CPP's decorators: `Inverter`, `ForceSuccess`, `ForceFailure`, `Repeat`,
//! `RetryUntilSuccessful`, `KeepRunningUntilFailure`, `RunOnce`, `Timeout`, `Delay`.
//!
//! Every one makes its child idle when the child completes, as BT.CPP's do.

use crate::{Children, ControlNode, Status};
use std::ops::RangeInclusive;
use std::time::Duration;

const ONE: RangeInclusive<usize> = 1..=1;

/// Ticks the only child; makes it idle if it completed.
fn tick_child<C>(ctx: &mut C, children: &mut Children<'_, C>) -> Status {
    let status = children.tick(0, ctx);
    if status.is_completed() {
        children.halt(0, ctx);
    }
    status
}

/// BT.CPP `Inverter`: success and failure swapped.
#[derive(Debug, Default)]
pub struct Inverter;

impl<C> ControlNode<C> for Inverter {
    fn tick(&mut self, ctx: &mut C, children: &mut Children<'_, C>) -> Status {
        tick_child(ctx, children).inverted()
    }
    fn child_count(&self) -> RangeInclusive<usize> {
        ONE
    }
}

/// BT.CPP `ForceSuccess`: a completed child makes it succeed.
#[derive(Debug, Default)]
pub struct ForceSuccess;

impl<C> ControlNode<C> for ForceSuccess {
    fn tick(&mut self, ctx: &mut C, children: &mut Children<'_, C>) -> Status {
        match tick_child(ctx, children) {
            s if s.is_completed() => Status::Success,
            s => s,
        }
    }
    fn child_count(&self) -> RangeInclusive<usize> {
        ONE
    }
}

/// BT.CPP `ForceFailure`: a completed child makes it fail.
#[derive(Debug, Default)]
pub struct ForceFailure;

impl<C> ControlNode<C> for ForceFailure {
    fn tick(&mut self, ctx: &mut C, children: &mut Children<'_, C>) -> Status {
        match tick_child(ctx, children) {
            s if s.is_completed() => Status::Failure,
            s => s,
        }
    }
    fn child_count(&self) -> RangeInclusive<usize> {
        ONE
    }
}

/// BT.CPP `Repeat num_cycles=N` (−1: forever): succeeds once the child has succeeded N
/// times, fails on its first failure.
///
/// Within one tick it loops: a child that finishes a run it started on an earlier tick
/// is started again at once; a child that completed on the tick it started ends the tick
/// with `Running` (BT.CPP's wake-up signal, which `tickExactlyOnce` does not follow).
#[derive(Debug)]
pub struct Repeat {
    cycles: i64,
    count: i64,
}

impl Repeat {
    /// BT.CPP's port `num_cycles` (−1: forever).
    pub fn new(num_cycles: i64) -> Self {
        Repeat {
            cycles: num_cycles,
            count: 0,
        }
    }
}

impl<C> ControlNode<C> for Repeat {
    fn tick(&mut self, ctx: &mut C, children: &mut Children<'_, C>) -> Status {
        counting_tick(&mut self.count, self.cycles, Status::Success, ctx, children)
    }
    fn on_halted(&mut self, _ctx: &mut C) {
        self.count = 0;
    }
    fn child_count(&self) -> RangeInclusive<usize> {
        ONE
    }
    fn attributes(&self) -> Vec<(String, String)> {
        vec![("num_cycles".into(), self.cycles.to_string())]
    }
}

/// BT.CPP's `Repeat` and `RetryUntilSuccessful`, which mirror each other: each `counted`
/// result of the child (Success for Repeat, Failure for Retry) counts, and the child runs
/// again until `limit` (−1: never) is reached, which returns `counted`; the other result
/// returns at once. A child that completes a run begun on an earlier tick is restarted
/// within the tick; one that completed on the tick it started ends the tick `Running`.
fn counting_tick<C>(
    count: &mut i64,
    limit: i64,
    counted: Status,
    ctx: &mut C,
    children: &mut Children<'_, C>,
) -> Status {
    let more = |count: i64| limit == -1 || count < limit;
    while more(*count) {
        let resumed = children.status(0) == Some(Status::Running);
        match tick_child(ctx, children) {
            s if s == counted => {
                *count += 1;
                if !resumed && more(*count) {
                    return Status::Running;
                }
            }
            s if s.is_completed() => {
                *count = 0;
                return s;
            }
            other => return other,
        }
    }
    *count = 0;
    counted
}

/// BT.CPP `RetryUntilSuccessful num_attempts=N` (−1: forever): succeeds on the child's
/// first success, fails once it has failed N times. It loops within a tick as
/// [`Repeat`] does.
#[derive(Debug)]
pub struct RetryUntilSuccessful {
    attempts: i64,
    tries: i64,
}

impl RetryUntilSuccessful {
    /// BT.CPP's port `num_attempts` (−1: forever).
    pub fn new(num_attempts: i64) -> Self {
        RetryUntilSuccessful {
            attempts: num_attempts,
            tries: 0,
        }
    }
}

impl<C> ControlNode<C> for RetryUntilSuccessful {
    fn tick(&mut self, ctx: &mut C, children: &mut Children<'_, C>) -> Status {
        counting_tick(
            &mut self.tries,
            self.attempts,
            Status::Failure,
            ctx,
            children,
        )
    }
    fn on_halted(&mut self, _ctx: &mut C) {
        self.tries = 0;
    }
    fn child_count(&self) -> RangeInclusive<usize> {
        ONE
    }
    fn attributes(&self) -> Vec<(String, String)> {
        vec![("num_attempts".into(), self.attempts.to_string())]
    }
}

/// BT.CPP `KeepRunningUntilFailure`: runs while the child succeeds (restarting it) or is
/// skipped, fails when it fails.
#[derive(Debug, Default)]
pub struct KeepRunningUntilFailure;

impl<C> ControlNode<C> for KeepRunningUntilFailure {
    fn tick(&mut self, ctx: &mut C, children: &mut Children<'_, C>) -> Status {
        match tick_child(ctx, children) {
            Status::Failure => Status::Failure,
            _ => Status::Running,
        }
    }
    fn child_count(&self) -> RangeInclusive<usize> {
        ONE
    }
}

/// BT.CPP `RunOnce then_skip=…` (default `true`): ticks the child until it completes
/// once; afterwards, for the life of the tree, it is skipped (`then_skip`) or returns
/// the child's result without ticking it.
#[derive(Debug)]
pub struct RunOnce {
    then_skip: bool,
    result: Option<Status>,
}

impl RunOnce {
    /// BT.CPP's port `then_skip`.
    pub fn new(then_skip: bool) -> Self {
        RunOnce {
            then_skip,
            result: None,
        }
    }
}

impl Default for RunOnce {
    fn default() -> Self {
        RunOnce::new(true)
    }
}

impl<C> ControlNode<C> for RunOnce {
    fn tick(&mut self, ctx: &mut C, children: &mut Children<'_, C>) -> Status {
        if let Some(result) = self.result {
            return if self.then_skip {
                Status::Skipped
            } else {
                result
            };
        }
        let status = tick_child(ctx, children);
        if status.is_completed() {
            self.result = Some(status);
        }
        status
    }
    fn child_count(&self) -> RangeInclusive<usize> {
        ONE
    }
    fn attributes(&self) -> Vec<(String, String)> {
        vec![("then_skip".into(), self.then_skip.to_string())]
    }
}

/// BT.CPP `Timeout msec=T`: the child runs for at most T from the tick the decorator
/// started on; on the first tick at or after that, the child (still running) is halted
/// without being ticked and the decorator fails. Time is the tree's clock.
#[derive(Debug)]
pub struct Timeout {
    duration: Duration,
    deadline: Option<Duration>,
}

impl Timeout {
    /// BT.CPP's port `msec`.
    pub fn new(duration: Duration) -> Self {
        Timeout {
            duration,
            deadline: None,
        }
    }
}

impl<C> ControlNode<C> for Timeout {
    fn tick(&mut self, ctx: &mut C, children: &mut Children<'_, C>) -> Status {
        let now = children.now();
        match self.deadline {
            Some(deadline) if children.previous_status() == Some(Status::Running) => {
                if now >= deadline {
                    children.halt(0, ctx);
                    self.deadline = None;
                    return Status::Failure;
                }
            }
            _ => self.deadline = Some(now + self.duration),
        }
        let status = tick_child(ctx, children);
        if status != Status::Running {
            self.deadline = None;
        }
        status
    }
    fn on_halted(&mut self, _ctx: &mut C) {
        self.deadline = None;
    }
    fn child_count(&self) -> RangeInclusive<usize> {
        ONE
    }
    fn attributes(&self) -> Vec<(String, String)> {
        vec![("msec".into(), self.duration.as_millis().to_string())]
    }
}

/// BT.CPP `Delay delay_msec=T`: runs without ticking the child until T has passed since
/// the tick it started on, then ticks the child until it completes. The starting tick
/// always returns `Running` (in BT.CPP a timer thread ends the wait, never within the
/// tick that started it). Time is the tree's clock.
#[derive(Debug)]
pub struct Delay {
    delay: Duration,
    since: Option<Duration>,
}

impl Delay {
    /// BT.CPP's port `delay_msec`.
    pub fn new(delay: Duration) -> Self {
        Delay { delay, since: None }
    }
}

impl<C> ControlNode<C> for Delay {
    fn tick(&mut self, ctx: &mut C, children: &mut Children<'_, C>) -> Status {
        let now = children.now();
        let since = match self.since {
            Some(since) if children.previous_status() == Some(Status::Running) => since,
            _ => {
                self.since = Some(now);
                return Status::Running;
            }
        };
        if now.saturating_sub(since) < self.delay {
            return Status::Running;
        }
        let status = tick_child(ctx, children);
        if status != Status::Running {
            self.since = None;
        }
        status
    }
    fn on_halted(&mut self, _ctx: &mut C) {
        self.since = None;
    }
    fn child_count(&self) -> RangeInclusive<usize> {
        ONE
    }
    fn attributes(&self) -> Vec<(String, String)> {
        vec![("delay_msec".into(), self.delay.as_millis().to_string())]
    }
}

/// BT.CPP `SubTree ID=…`: an instance of another tree, ticked through; when it completes
/// it is made idle (a leaf at its root starts afresh next time, as in BT.CPP). Its
/// attributes (the ID, the blackboard remapping) are kept for export and Groot2.
#[derive(Debug)]
pub struct SubTree {
    attributes: Vec<(String, String)>,
}

impl SubTree {
    /// An instance of tree `id`, with its remapping attributes (`port="{key}"`, …).
    pub fn new(id: &str, remapping: Vec<(String, String)>) -> Self {
        let mut attributes = vec![("ID".to_string(), id.to_string())];
        attributes.extend(remapping);
        SubTree { attributes }
    }
}

impl<C> ControlNode<C> for SubTree {
    fn tick(&mut self, ctx: &mut C, children: &mut Children<'_, C>) -> Status {
        tick_child(ctx, children)
    }
    fn child_count(&self) -> RangeInclusive<usize> {
        ONE
    }
    fn attributes(&self) -> Vec<(String, String)> {
        self.attributes.clone()
    }
}

//! Time for timing nodes and the fixed-rate tick loop: virtual in simulation, monotonic on hardware.

use crate::{Error, NoObserver, Observer, Status, Tree};
use std::ops::ControlFlow;
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::Arc;
use std::time::{Duration, Instant};

/// A source of time, measured from the clock's own epoch.
///
/// The engine reads it only where a node asks for the time ([`Node::timeout`](crate::Node::timeout))
/// and in [`TickLoop`]; nothing reads wall-clock time behind the user's back.
pub trait Clock {
    /// Time since the clock's epoch.
    fn now(&self) -> Duration;
    /// Waits until `now() >= deadline` (a virtual clock jumps there).
    fn sleep_until(&self, deadline: Duration);
}

impl<T: Clock + ?Sized> Clock for Arc<T> {
    fn now(&self) -> Duration {
        (**self).now()
    }
    fn sleep_until(&self, deadline: Duration) {
        (**self).sleep_until(deadline)
    }
}

/// Monotonic time (`std::time::Instant`) since the clock was created, for hardware.
#[derive(Debug, Clone, Copy)]
pub struct MonotonicClock {
    epoch: Instant,
}

impl MonotonicClock {
    /// A clock whose epoch is now.
    pub fn new() -> Self {
        MonotonicClock {
            epoch: Instant::now(),
        }
    }
}

impl Default for MonotonicClock {
    fn default() -> Self {
        Self::new()
    }
}

impl Clock for MonotonicClock {
    fn now(&self) -> Duration {
        self.epoch.elapsed()
    }
    fn sleep_until(&self, deadline: Duration) {
        let now = self.now();
        if deadline > now {
            std::thread::sleep(deadline - now);
        }
    }
}

/// Simulated time that moves only when told to; clones share the same time, so a
/// simulation can hold one handle and give another to the tree.
///
/// ```
/// use bt_core::{Clock, VirtualClock};
/// use std::time::Duration;
///
/// let clock = VirtualClock::new();
/// let for_the_tree = clock.clone();
/// clock.advance(Duration::from_millis(200));
/// assert_eq!(for_the_tree.now(), Duration::from_millis(200));
/// ```
#[derive(Debug, Clone, Default)]
pub struct VirtualClock {
    nanos: Arc<AtomicU64>,
}

impl VirtualClock {
    /// A virtual clock at time zero.
    pub fn new() -> Self {
        Self::default()
    }
    /// Moves time forward by `dt`.
    pub fn advance(&self, dt: Duration) {
        self.nanos.fetch_add(duration_nanos(dt), Ordering::SeqCst);
    }
    /// Moves time forward to `t`; a `t` in the past leaves the clock where it is, so time
    /// never goes backwards.
    pub fn advance_to(&self, t: Duration) {
        self.nanos.fetch_max(duration_nanos(t), Ordering::SeqCst);
    }
}

fn duration_nanos(d: Duration) -> u64 {
    u64::try_from(d.as_nanos()).unwrap_or(u64::MAX)
}

impl Clock for VirtualClock {
    fn now(&self) -> Duration {
        Duration::from_nanos(self.nanos.load(Ordering::SeqCst))
    }
    fn sleep_until(&self, deadline: Duration) {
        self.advance_to(deadline);
    }
}

/// Timing of one tick of a [`TickLoop`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct TickTiming {
    /// 1-based tick number within this run.
    pub tick: u64,
    /// When the tick was due.
    pub scheduled: Duration,
    /// When it started.
    pub started: Duration,
    /// How long the tick (and the callback) took.
    pub elapsed: Duration,
}

/// What a [`TickLoop`] run did.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct LoopReport {
    /// Ticks performed.
    pub ticks: u64,
    /// Ticks that ended after the next one was due.
    pub overruns: u64,
    /// Deadlines skipped because of overruns.
    pub missed_deadlines: u64,
    /// The worst lateness of a tick's end past the next deadline.
    pub worst_overrun: Duration,
    /// The root's status on the last tick.
    pub last_status: Option<Status>,
}

/// Ticks a tree at a fixed period (200 ms in the paper), with overrun accounting.
///
/// Deadlines are `start + k·period`. A tick that ends after the next deadline is an
/// overrun: the loop starts the next tick at once and skips the deadlines already passed,
/// so it never bursts to catch up.
///
/// ```
/// use bt_core::{Node, Status, Tree, TickLoop, VirtualClock, Clock};
/// use std::{ops::ControlFlow, time::Duration};
///
/// let clock = VirtualClock::new();
/// let mut tree = Tree::new(Node::action_fn("Count!", |n: &mut u32| {
///     *n += 1;
///     if *n == 5 { Status::Success } else { Status::Running }
/// })).unwrap();
/// let tick_loop = TickLoop::new(Duration::from_millis(200)).unwrap();
/// let mut n = 0;
/// let report = tick_loop.run(&mut tree, &mut n, &clock, |_, _, status, _| {
///     if status.is_running() { ControlFlow::Continue(()) } else { ControlFlow::Break(()) }
/// });
/// assert_eq!(report.ticks, 5);
/// assert_eq!(report.overruns, 0);
/// assert_eq!(clock.now(), Duration::from_millis(800));
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct TickLoop {
    period: Duration,
}

impl TickLoop {
    /// A loop with the given period, which must be positive.
    pub fn new(period: Duration) -> Result<Self, Error> {
        if period.is_zero() {
            return Err(Error::NonPositivePeriod(period));
        }
        Ok(TickLoop { period })
    }

    /// The period.
    pub fn period(&self) -> Duration {
        self.period
    }

    /// Ticks `tree` until `after_tick` breaks, sleeping on `clock` between ticks.
    /// `after_tick` sees the tree (for its statuses), the context, the root status and the
    /// tick's timing.
    pub fn run<C>(
        &self,
        tree: &mut Tree<C>,
        ctx: &mut C,
        clock: &dyn Clock,
        after_tick: impl FnMut(&Tree<C>, &mut C, Status, &TickTiming) -> ControlFlow<()>,
    ) -> LoopReport {
        self.run_with(tree, ctx, clock, &mut NoObserver, after_tick)
    }

    /// [`TickLoop::run`], reporting every tick's events to `observer`.
    pub fn run_with<C, O: Observer + ?Sized>(
        &self,
        tree: &mut Tree<C>,
        ctx: &mut C,
        clock: &dyn Clock,
        observer: &mut O,
        mut after_tick: impl FnMut(&Tree<C>, &mut C, Status, &TickTiming) -> ControlFlow<()>,
    ) -> LoopReport {
        let mut report = LoopReport::default();
        let mut deadline = clock.now();
        loop {
            let started = clock.now();
            let status = tree.tick_with(ctx, observer);
            report.ticks += 1;
            report.last_status = Some(status);
            let timing = TickTiming {
                tick: report.ticks,
                scheduled: deadline,
                started,
                elapsed: clock.now().saturating_sub(started),
            };
            if after_tick(tree, ctx, status, &timing).is_break() {
                return report;
            }
            deadline = deadline.saturating_add(self.period);
            let now = clock.now();
            if now > deadline {
                let late = now - deadline;
                report.overruns += 1;
                report.worst_overrun = report.worst_overrun.max(late);
                // Arithmetic, not a loop, and saturating: a clock jump of any size is
                // answered at once.
                let skipped = late.as_nanos() / self.period.as_nanos();
                report.missed_deadlines = report
                    .missed_deadlines
                    .saturating_add(u64::try_from(skipped).unwrap_or(u64::MAX));
                deadline = deadline.max(now);
            }
            clock.sleep_until(deadline);
        }
    }
}

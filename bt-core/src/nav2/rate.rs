//! Nav2's gating decorators: the child is ticked the first time through, whenever its
//! trigger fires (a period elapsed, a distance travelled), and on every tick while it
//! runs; between triggers the decorator runs without ticking it. A child that completes
//! is made idle at once (BehaviorTree.CPP 4's `DecoratorNode` resets a completed child),
//! so that the next trigger runs it afresh: a stateful action (a BT.CPP `StatefulAction`,
//! a registered action) is started again, not answered with its held status.

use crate::{Children, ControlNode, Status};
use std::ops::RangeInclusive;
use std::time::Duration;

/// Started afresh: idle before (or skipped), not resuming or re-ticked after completing.
fn starting<C>(children: &Children<'_, C>) -> bool {
    matches!(children.previous_status(), None | Some(Status::Skipped))
}

/// Ticks the child if `due` or running, else keeps running; also says whether the child
/// succeeded. A completed child is made idle.
fn gate<C>(due: bool, ctx: &mut C, children: &mut Children<'_, C>) -> (Status, bool) {
    if !(due || children.status(0) == Some(Status::Running)) {
        return (Status::Running, false);
    }
    let status = children.tick(0, ctx);
    if status != Status::Running {
        children.halt(0, ctx);
    }
    match status {
        Status::Running => (Status::Running, false),
        Status::Success => (Status::Success, true),
        _ => (Status::Failure, false),
    }
}

/// Nav2 `RateController hz=F`: ticks its child at most F times a second (its tree's
/// clock), and on every tick while the child runs. Nav2 uses it to replan at 1 Hz.
///
/// ```
/// use bt_core::{nav2, Node, Status, Tree, VirtualClock};
/// use std::time::Duration;
/// let clock = VirtualClock::new();
/// let replan = Node::control("Replan", "RateController", nav2::RateController::new(1.0),
///     vec![Node::action_fn("ComputePath!", |n: &mut u32| { *n += 1; Status::Success })]);
/// let mut tree = Tree::new(replan)?.with_clock(clock.clone());
/// let mut plans = 0;
/// for _ in 0..10 {
///     tree.tick(&mut plans);
///     clock.advance(Duration::from_millis(250));
/// }
/// assert_eq!(plans, 3); // at 0 s, 1 s and 2 s
/// # Ok::<(), bt_core::Error>(())
/// ```
#[derive(Debug)]
pub struct RateController {
    period: Duration,
    start: Duration,
    first: bool,
}

impl RateController {
    /// Nav2's port `hz` (default 10); a rate that is not positive and finite never
    /// re-ticks a completed child.
    pub fn new(hz: f64) -> Self {
        let period = if hz.is_finite() && hz > 0.0 {
            Duration::try_from_secs_f64(1.0 / hz).unwrap_or(Duration::MAX)
        } else {
            Duration::MAX
        };
        RateController {
            period,
            start: Duration::ZERO,
            first: true,
        }
    }
}

impl<C> ControlNode<C> for RateController {
    fn tick(&mut self, ctx: &mut C, children: &mut Children<'_, C>) -> Status {
        let now = children.now();
        if starting(children) {
            self.start = now;
            self.first = true;
        }
        let due = std::mem::take(&mut self.first) || now.saturating_sub(self.start) >= self.period;
        let (status, succeeded) = gate(due, ctx, children);
        if succeeded {
            self.start = now;
        }
        status
    }
    fn child_count(&self) -> RangeInclusive<usize> {
        1..=1
    }
    fn attributes(&self) -> Vec<(String, String)> {
        vec![("hz".into(), (1.0 / self.period.as_secs_f64()).to_string())]
    }
}

/// A function of the context giving the robot's position (m), or `None` if unknown.
pub type PositionFn<C> = Box<dyn Fn(&C) -> Option<[f64; 2]> + Send>;

/// Nav2 `DistanceController distance=D`: ticks its child the first time through and
/// whenever the robot has travelled D (straight-line, from where the child last
/// succeeded or the decorator started), and on every tick while it runs. Fails when
/// the position is unknown (`None`), as Nav2 does without a transform.
///
/// ```
/// use bt_core::{nav2, Node, Status, Tree};
/// struct Robot { x: f64, plans: u32 }
/// let control = nav2::DistanceController::new(1.0, Box::new(|r: &Robot| Some([r.x, 0.0])));
/// let mut tree = Tree::new(Node::control("Replan", "DistanceController", control,
///     vec![Node::action_fn("Plan!", |r: &mut Robot| { r.plans += 1; Status::Success })]))?;
/// let mut robot = Robot { x: 0.0, plans: 0 };
/// for _ in 0..10 {
///     tree.tick(&mut robot);
///     robot.x += 0.25;
/// }
/// assert_eq!(robot.plans, 3); // at 0 m, 1 m and 2 m
/// # Ok::<(), bt_core::Error>(())
/// ```
pub struct DistanceController<C> {
    distance: f64,
    position: PositionFn<C>,
    start: [f64; 2],
    first: bool,
}

impl<C> DistanceController<C> {
    /// Nav2's port `distance` (m, default 1.0), and the robot's position in `C`.
    pub fn new(distance: f64, position: PositionFn<C>) -> Self {
        DistanceController {
            distance,
            position,
            start: [0.0; 2],
            first: true,
        }
    }
}

impl<C> ControlNode<C> for DistanceController<C> {
    fn tick(&mut self, ctx: &mut C, children: &mut Children<'_, C>) -> Status {
        let Some(here) = (self.position)(ctx).filter(|p| p.iter().all(|v| v.is_finite())) else {
            return Status::Failure;
        };
        if starting(children) {
            self.start = here;
            self.first = true;
        }
        let travelled = (here[0] - self.start[0]).hypot(here[1] - self.start[1]);
        let due = std::mem::take(&mut self.first) || travelled >= self.distance;
        let (status, succeeded) = gate(due, ctx, children);
        if succeeded {
            self.start = here;
        }
        status
    }
    fn child_count(&self) -> RangeInclusive<usize> {
        1..=1
    }
    fn attributes(&self) -> Vec<(String, String)> {
        vec![("distance".into(), self.distance.to_string())]
    }
}

/// A function of the context giving the robot's speed (m/s).
pub type SpeedFn<C> = Box<dyn Fn(&C) -> f64 + Send>;

/// Nav2 `SpeedController`: a [`RateController`] whose rate follows the robot's speed,
/// linearly from `min_rate` at `min_speed` to `max_rate` at `max_speed` (clamped; below
/// `min_speed` it is `min_rate`). As in Nav2 (`speed_controller.cpp`,
/// ros-navigation/navigation2@a852208): the first period is at `max_rate`; each time the
/// period elapses it is re-read from the speed and the timer restarts (not on the child's
/// success). Nav2 also restarts when the blackboard's `goal` or `goals` change; here the
/// decorator has no goal, so restart it by halting it.
pub struct SpeedController<C> {
    rates: [f64; 2],
    speeds: [f64; 2],
    speed: SpeedFn<C>,
    period: f64,
    start: Duration,
    first: bool,
}

impl<C> SpeedController<C> {
    /// Nav2's ports `min_rate`, `max_rate` (Hz; defaults 0.1, 1.0), `min_speed`,
    /// `max_speed` (m/s; defaults 0.0, 0.5), and the robot's speed in `C`.
    pub fn new(rates: [f64; 2], speeds: [f64; 2], speed: SpeedFn<C>) -> Self {
        SpeedController {
            rates,
            speeds,
            speed,
            period: 1.0 / rates[1],
            start: Duration::ZERO,
            first: true,
        }
    }

    fn period_at(&self, speed: f64) -> f64 {
        let ([r0, r1], [s0, s1]) = (self.rates, self.speeds);
        if speed.is_nan() || speed < s0 || s1 == s0 {
            return 1.0 / r0;
        }
        let rate = ((speed - s0) / (s1 - s0) * (r1 - r0) + r0).clamp(r0.min(r1), r0.max(r1));
        1.0 / rate
    }
}

impl<C> ControlNode<C> for SpeedController<C> {
    fn tick(&mut self, ctx: &mut C, children: &mut Children<'_, C>) -> Status {
        let now = children.now();
        if starting(children) {
            self.period = 1.0 / self.rates[1];
            self.start = now;
            self.first = true;
        }
        let elapsed = now.saturating_sub(self.start).as_secs_f64();
        let expired = elapsed >= self.period;
        let due = std::mem::take(&mut self.first) || expired;
        if expired {
            // Nav2 re-reads the period and restarts the timer whenever it has elapsed
            // (the child is then due, so this is always a tick of the child).
            self.period = self.period_at((self.speed)(ctx));
            self.start = now;
        }
        gate(due, ctx, children).0
    }
    fn child_count(&self) -> RangeInclusive<usize> {
        1..=1
    }
    fn attributes(&self) -> Vec<(String, String)> {
        vec![
            ("min_rate".into(), self.rates[0].to_string()),
            ("max_rate".into(), self.rates[1].to_string()),
            ("min_speed".into(), self.speeds[0].to_string()),
            ("max_speed".into(), self.speeds[1].to_string()),
        ]
    }
}

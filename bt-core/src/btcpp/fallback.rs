//! BT.CPP's fallbacks: `Fallback` and `ReactiveFallback`.

use super::sequence::{memory_tick, reactive_tick};
use crate::{Children, ControlNode, Status};

/// BT.CPP `Fallback`: ticks its children in order, resuming at the running one, until
/// one succeeds or runs; success, or every child failing, makes all children idle.
/// A skipped child is passed over; if all were skipped the fallback is skipped.
#[derive(Debug, Default)]
pub struct Fallback {
    current: usize,
    all_skipped: bool,
}

impl<C> ControlNode<C> for Fallback {
    fn tick(&mut self, ctx: &mut C, children: &mut Children<'_, C>) -> Status {
        memory_tick(
            &mut self.current,
            &mut self.all_skipped,
            Status::Success,
            ctx,
            children,
        )
    }
    fn on_halted(&mut self, _ctx: &mut C) {
        self.current = 0;
    }
    fn child_count(&self) -> std::ops::RangeInclusive<usize> {
        1..=usize::MAX
    }
}

/// BT.CPP `ReactiveFallback`: every tick starts again at child 0; when a child runs,
/// every other child is made idle (a running one halted); a success makes all children
/// idle and succeeds.
#[derive(Debug, Default)]
pub struct ReactiveFallback;

impl<C> ControlNode<C> for ReactiveFallback {
    fn tick(&mut self, ctx: &mut C, children: &mut Children<'_, C>) -> Status {
        reactive_tick(Status::Success, ctx, children)
    }
    fn child_count(&self) -> std::ops::RangeInclusive<usize> {
        1..=usize::MAX
    }
}

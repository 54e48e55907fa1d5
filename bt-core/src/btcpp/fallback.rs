//! BT.CPP's fallbacks: `Fallback` and `ReactiveFallback`.

use super::sequence::skipped_or;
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
        if children.previous_status() != Some(Status::Running) {
            self.all_skipped = true;
        }
        while self.current < children.len() {
            let status = children.tick(self.current, ctx);
            self.all_skipped &= status == Status::Skipped;
            match status {
                Status::Running => return Status::Running,
                Status::Success => {
                    children.halt_all(ctx);
                    self.current = 0;
                    return Status::Success;
                }
                Status::Failure | Status::Skipped => self.current += 1,
            }
        }
        children.halt_all(ctx);
        self.current = 0;
        skipped_or(self.all_skipped, Status::Failure)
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
        let mut all_skipped = true;
        for k in 0..children.len() {
            let status = children.tick(k, ctx);
            all_skipped &= status == Status::Skipped;
            match status {
                Status::Running => {
                    for other in (0..children.len()).filter(|&o| o != k) {
                        children.halt(other, ctx);
                    }
                    return Status::Running;
                }
                Status::Success => {
                    children.halt_all(ctx);
                    return Status::Success;
                }
                Status::Failure => {}
                Status::Skipped => children.halt(k, ctx),
            }
        }
        children.halt_all(ctx);
        skipped_or(all_skipped, Status::Failure)
    }
    fn child_count(&self) -> std::ops::RangeInclusive<usize> {
        1..=usize::MAX
    }
}

use crate::{Children, ControlNode, Status};

/// Nav2 `RoundRobin`: ticks its children in turn, one tick resuming where the last
/// left off: a running child is ticked again; a failed one passes the turn to the next
/// (within the same tick) until one succeeds (the node succeeds, and the next turn
/// starts at the following child) or every child has failed in a row (the node fails).
/// Typical use: Nav2's recovery actions, a different one each time.
#[derive(Debug, Default)]
pub struct RoundRobin {
    current: usize,
    failed: usize,
}

impl<C> ControlNode<C> for RoundRobin {
    fn tick(&mut self, ctx: &mut C, children: &mut Children<'_, C>) -> Status {
        let n = children.len();
        let mut skipped = 0;
        while self.failed + skipped < n {
            let status = children.tick(self.current, ctx);
            if status != Status::Running {
                self.current = (self.current + 1) % n;
            }
            match status {
                Status::Success => {
                    self.failed = 0;
                    children.halt_all(ctx);
                    return Status::Success;
                }
                Status::Failure => self.failed += 1,
                Status::Skipped => skipped += 1,
                Status::Running => return Status::Running,
            }
        }
        children.halt_all(ctx);
        self.current = 0;
        self.failed = 0;
        if skipped == n {
            Status::Skipped
        } else {
            Status::Failure
        }
    }
    fn on_halted(&mut self, _ctx: &mut C) {
        self.current = 0;
        self.failed = 0;
    }
    fn child_count(&self) -> std::ops::RangeInclusive<usize> {
        1..=usize::MAX
    }
}

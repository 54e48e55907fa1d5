//! BT.CPP's `IfThenElse` and `WhileDoElse`: a condition child choosing a branch.

use crate::{Children, ControlNode, Status};

/// BT.CPP `IfThenElse` (2 or 3 children): ticks the first child until it completes;
/// on success the second child, on failure the third (or fails, with two children),
/// which is then ticked until it completes. The condition is not ticked again while
/// the branch runs.
#[derive(Debug, Default)]
pub struct IfThenElse {
    branch: usize,
}

impl<C> ControlNode<C> for IfThenElse {
    fn tick(&mut self, ctx: &mut C, children: &mut Children<'_, C>) -> Status {
        if self.branch == 0 {
            match children.tick(0, ctx) {
                Status::Running => return Status::Running,
                Status::Success => self.branch = 1,
                Status::Failure if children.len() == 3 => self.branch = 2,
                // BT.CPP throws on a skipped condition; here it counts as a failure.
                _ => return Status::Failure,
            }
        }
        let status = children.tick(self.branch, ctx);
        if status != Status::Running {
            children.halt_all(ctx);
            self.branch = 0;
        }
        status
    }
    fn on_halted(&mut self, _ctx: &mut C) {
        self.branch = 0;
    }
    fn child_count(&self) -> std::ops::RangeInclusive<usize> {
        2..=3
    }
}

/// BT.CPP `WhileDoElse` (2 or 3 children): the reactive `IfThenElse`. The first child
/// is ticked on every tick; while it runs so does the node; on success the second child
/// is ticked (the third made idle), on failure the third (the second made idle), or the
/// node fails with two children.
#[derive(Debug, Default)]
pub struct WhileDoElse;

impl<C> ControlNode<C> for WhileDoElse {
    fn tick(&mut self, ctx: &mut C, children: &mut Children<'_, C>) -> Status {
        let three = children.len() == 3;
        let status = match children.tick(0, ctx) {
            Status::Running => return Status::Running,
            Status::Success => {
                if three {
                    children.halt(2, ctx);
                }
                children.tick(1, ctx)
            }
            Status::Failure if three => {
                children.halt(1, ctx);
                children.tick(2, ctx)
            }
            // BT.CPP throws on a skipped condition; here it counts as a failure.
            _ => Status::Failure,
        };
        if status != Status::Running {
            children.halt_all(ctx);
        }
        status
    }
    fn child_count(&self) -> std::ops::RangeInclusive<usize> {
        2..=3
    }
}

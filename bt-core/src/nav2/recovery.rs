use crate::{Children, ControlNode, Status};

/// Nav2 `RecoveryNode number_of_retries=N` (two children: an action, its recovery):
/// ticks the first child; if it fails and fewer than N recoveries have been made, the
/// second child (the recovery) is ticked from the next tick until it completes: on
/// success the first child is tried again, on failure the node fails. It succeeds when
/// the first child does, and fails when the first child fails after N recoveries.
/// A skipped first child skips the node; a skipped recovery fails it (not counted).
#[derive(Debug)]
pub struct RecoveryNode {
    retries: u32,
    retry_count: u32,
    current: usize,
}

impl RecoveryNode {
    /// Nav2's port `number_of_retries` (default 1).
    pub fn new(number_of_retries: u32) -> Self {
        RecoveryNode {
            retries: number_of_retries,
            retry_count: 0,
            current: 0,
        }
    }

    fn reset<C>(&mut self, ctx: &mut C, children: &mut Children<'_, C>) {
        children.halt_all(ctx);
        self.retry_count = 0;
        self.current = 0;
    }
}

impl Default for RecoveryNode {
    fn default() -> Self {
        RecoveryNode::new(1)
    }
}

impl<C> ControlNode<C> for RecoveryNode {
    fn tick(&mut self, ctx: &mut C, children: &mut Children<'_, C>) -> Status {
        let status = children.tick(self.current, ctx);
        if self.current == 0 {
            match status {
                Status::Running => Status::Running,
                Status::Failure if self.retry_count < self.retries => {
                    children.halt(0, ctx);
                    self.current = 1;
                    Status::Running
                }
                done => {
                    self.reset(ctx, children);
                    done
                }
            }
        } else {
            match status {
                Status::Running => Status::Running,
                Status::Skipped => {
                    self.current = 0;
                    children.halt(1, ctx);
                    Status::Failure
                }
                Status::Success => {
                    children.halt(1, ctx);
                    self.retry_count += 1;
                    self.current = 0;
                    Status::Running
                }
                Status::Failure => {
                    self.reset(ctx, children);
                    Status::Failure
                }
            }
        }
    }
    fn on_halted(&mut self, _ctx: &mut C) {
        self.retry_count = 0;
        self.current = 0;
    }
    fn child_count(&self) -> std::ops::RangeInclusive<usize> {
        2..=2
    }
    fn attributes(&self) -> Vec<(String, String)> {
        vec![("number_of_retries".into(), self.retries.to_string())]
    }
}

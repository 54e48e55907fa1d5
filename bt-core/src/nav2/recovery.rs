use crate::{Children, ControlNode, Status};

/// Nav2 `RecoveryNode number_of_retries=N` (two children: an action, its recovery), as
/// Nav2 humble through main run it (`recovery_node.cpp`; its unit tests at
/// ros-navigation/navigation2@4074d04 are transcribed in `tests/nav2_upstream.rs`): ticks
/// the action; when it fails and fewer than N recoveries have been made, the recovery is
/// ticked **in the same tick**, and when the recovery succeeds the action is retried, again
/// in the same tick. The node succeeds when the action does, and fails when the action
/// fails after N recoveries or the recovery fails. A skipped action skips the node; a
/// skipped recovery fails it (not counted as a retry).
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
        loop {
            let status = children.tick(self.current, ctx);
            match (self.current, status) {
                (_, Status::Running) => return Status::Running,
                (0, Status::Failure) if self.retry_count < self.retries => {
                    children.halt(0, ctx);
                    self.current = 1;
                }
                (0, done) => {
                    self.reset(ctx, children);
                    return done;
                }
                (_, Status::Success) => {
                    children.halt(1, ctx);
                    self.retry_count += 1;
                    self.current = 0;
                }
                (_, Status::Skipped) => {
                    // No recovery is possible: fail, keeping the count of real retries.
                    self.current = 0;
                    children.halt(1, ctx);
                    return Status::Failure;
                }
                (_, Status::Failure) => {
                    self.reset(ctx, children);
                    return Status::Failure;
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

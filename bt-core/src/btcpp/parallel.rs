//! BT.CPP's `Parallel` (success and failure thresholds) and `ParallelAll`.

use crate::{Children, ControlNode, Status};

/// A BT.CPP threshold: a count, or counted from the number of children when negative
/// (−1: all of them, −2: all but one, …).
fn resolve(threshold: i64, children: usize) -> usize {
    if threshold < 0 {
        (children as i64 + threshold + 1).max(0) as usize
    } else {
        threshold as usize
    }
}

/// BT.CPP `Parallel success_count=M failure_count=K`: ticks every child that has not
/// completed yet, in order, and after each one checks: success once M children
/// succeeded, failure once K failed or M can no longer be reached; on either, all
/// children are made idle (running ones halted). Completed children are not ticked again
/// until then. Negative thresholds count from the number of children (−1: all).
///
/// ```
/// use bt_core::{btcpp, Node, Status, Tree};
/// let both = Node::control("Both", "Parallel", btcpp::Parallel::new(-1, 1), vec![
///     Node::action_fn("Drive!", |_: &mut ()| Status::Running),
///     Node::condition("Clear?", |_: &()| true),
/// ]);
/// assert_eq!(Tree::new(both)?.tick(&mut ()), Status::Running);
/// # Ok::<(), bt_core::Error>(())
/// ```
#[derive(Debug)]
pub struct Parallel {
    success_count: i64,
    failure_count: i64,
    completed: Vec<bool>,
    successes: usize,
    failures: usize,
}

impl Parallel {
    /// BT.CPP's ports `success_count` (default −1) and `failure_count` (default 1).
    pub fn new(success_count: i64, failure_count: i64) -> Self {
        Parallel {
            success_count,
            failure_count,
            completed: Vec::new(),
            successes: 0,
            failures: 0,
        }
    }

    fn clear(&mut self) {
        self.completed.fill(false);
        self.successes = 0;
        self.failures = 0;
    }
}

impl Default for Parallel {
    fn default() -> Self {
        Parallel::new(-1, 1)
    }
}

impl<C> ControlNode<C> for Parallel {
    fn prepare(&mut self, children: usize) {
        self.completed = vec![false; children];
    }
    fn tick(&mut self, ctx: &mut C, children: &mut Children<'_, C>) -> Status {
        let n = children.len();
        self.completed.resize(n, false);
        let required = resolve(self.success_count, n);
        let failure_threshold = resolve(self.failure_count, n);
        let mut skipped = 0;
        for k in 0..n {
            if !self.completed[k] {
                match children.tick(k, ctx) {
                    Status::Skipped => skipped += 1,
                    Status::Success => {
                        self.completed[k] = true;
                        self.successes += 1;
                    }
                    Status::Failure => {
                        self.completed[k] = true;
                        self.failures += 1;
                    }
                    Status::Running => {}
                }
            }
            if self.successes >= required
                || (self.success_count < 0 && self.successes + skipped >= required)
            {
                self.clear();
                children.halt_all(ctx);
                return Status::Success;
            }
            if n - self.failures < required || self.failures == failure_threshold {
                self.clear();
                children.halt_all(ctx);
                return Status::Failure;
            }
        }
        if skipped == n {
            Status::Skipped
        } else {
            Status::Running
        }
    }
    fn on_halted(&mut self, _ctx: &mut C) {
        self.clear();
    }
    fn child_count(&self) -> std::ops::RangeInclusive<usize> {
        let at_least = |t: i64| if t > 0 { t as usize } else { 0 };
        at_least(self.success_count)
            .max(at_least(self.failure_count))
            .max(1)..=usize::MAX
    }
    fn attributes(&self) -> Vec<(String, String)> {
        vec![
            ("success_count".into(), self.success_count.to_string()),
            ("failure_count".into(), self.failure_count.to_string()),
        ]
    }
}

/// BT.CPP `ParallelAll max_failures=K`: ticks every child until all have completed
/// (completed ones are not ticked again), then fails if at least K failed, else
/// succeeds, making all children idle. A negative K counts from the number of children.
#[derive(Debug)]
pub struct ParallelAll {
    max_failures: i64,
    completed: Vec<bool>,
    failures: usize,
}

impl ParallelAll {
    /// BT.CPP's port `max_failures` (default 1).
    pub fn new(max_failures: i64) -> Self {
        ParallelAll {
            max_failures,
            completed: Vec::new(),
            failures: 0,
        }
    }
}

impl Default for ParallelAll {
    fn default() -> Self {
        ParallelAll::new(1)
    }
}

impl<C> ControlNode<C> for ParallelAll {
    fn prepare(&mut self, children: usize) {
        self.completed = vec![false; children];
    }
    fn tick(&mut self, ctx: &mut C, children: &mut Children<'_, C>) -> Status {
        let n = children.len();
        self.completed.resize(n, false);
        let failure_threshold = resolve(self.max_failures, n);
        let mut skipped = 0;
        for k in 0..n {
            if self.completed[k] {
                continue;
            }
            match children.tick(k, ctx) {
                Status::Success => self.completed[k] = true,
                Status::Failure => {
                    self.completed[k] = true;
                    self.failures += 1;
                }
                Status::Skipped => skipped += 1,
                Status::Running => {}
            }
        }
        if skipped == n {
            return Status::Skipped;
        }
        let completed = self.completed.iter().filter(|&&c| c).count();
        if skipped + completed >= n {
            children.halt_all(ctx);
            self.completed.fill(false);
            let status = if self.failures >= failure_threshold {
                Status::Failure
            } else {
                Status::Success
            };
            self.failures = 0;
            return status;
        }
        Status::Running
    }
    fn on_halted(&mut self, _ctx: &mut C) {
        self.completed.fill(false);
        self.failures = 0;
    }
    fn child_count(&self) -> std::ops::RangeInclusive<usize> {
        (self.max_failures.max(0) as usize).max(1)..=usize::MAX
    }
    fn attributes(&self) -> Vec<(String, String)> {
        vec![("max_failures".into(), self.max_failures.to_string())]
    }
}

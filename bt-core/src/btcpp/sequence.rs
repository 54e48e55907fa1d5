//! BT.CPP's three sequences: `Sequence`, `ReactiveSequence`, `SequenceWithMemory`.

use crate::control::ChildAccess;
use crate::{Children, ControlNode, Status};

/// BT.CPP `Sequence`: ticks its children in order, resuming at the running one; a
/// failure makes every child idle and fails, so the next tick starts again at child 0.
/// A skipped child is passed over; if all were skipped the sequence is skipped.
///
/// ```
/// use bt_core::{btcpp, Node, Status, Tree};
/// let seq = Node::control("Seq", "Sequence", btcpp::Sequence::default(), vec![
///     Node::condition("Ok?", |_: &()| true),
///     Node::action_fn("Work!", |_: &mut ()| Status::Success),
/// ]);
/// assert_eq!(Tree::new(seq)?.tick(&mut ()), Status::Success);
/// # Ok::<(), bt_core::Error>(())
/// ```
#[derive(Debug, Default)]
pub struct Sequence {
    current: usize,
    all_skipped: bool,
}

impl<C> ControlNode<C> for Sequence {
    fn tick(&mut self, ctx: &mut C, children: &mut Children<'_, C>) -> Status {
        memory_tick(
            &mut self.current,
            &mut self.all_skipped,
            Status::Failure,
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

/// BT.CPP's `Sequence` and `Fallback`, which mirror each other: ticks from `current`
/// while children return the opposite of `decisive`; `decisive` (Failure for a sequence,
/// Success for a fallback) makes every child idle and is returned; running stops the tick.
pub(super) fn memory_tick<C, K: ChildAccess<C>>(
    current: &mut usize,
    all_skipped: &mut bool,
    decisive: Status,
    ctx: &mut C,
    children: &mut K,
) -> Status {
    if children.previous_status() != Some(Status::Running) {
        *all_skipped = true;
    }
    while *current < children.len() {
        let status = children.tick(*current, ctx);
        *all_skipped &= status == Status::Skipped;
        match status {
            Status::Running => return Status::Running,
            s if s == decisive => {
                children.halt_all(ctx);
                *current = 0;
                return s;
            }
            _ => *current += 1,
        }
    }
    children.halt_all(ctx);
    *current = 0;
    skipped_or(*all_skipped, decisive.inverted())
}

/// BT.CPP `SequenceWithMemory`: as [`Sequence`], except that a failure halts the
/// children from the failed one on and keeps its place: the next tick resumes at the
/// child that failed, not at child 0; and a child that succeeds on the tick it started
/// ends the tick (`Running`) unless it was the last (BT.CPP yields there with a wake-up
/// signal, which `tickExactlyOnce` does not follow).
#[derive(Debug, Default)]
pub struct SequenceWithMemory {
    current: usize,
    skipped: usize,
}

impl<C> ControlNode<C> for SequenceWithMemory {
    fn tick(&mut self, ctx: &mut C, children: &mut Children<'_, C>) -> Status {
        if children.previous_status() != Some(Status::Running) {
            self.skipped = 0;
        }
        while self.current < children.len() {
            let resumed = children.status(self.current) == Some(Status::Running);
            match children.tick(self.current, ctx) {
                Status::Running => return Status::Running,
                Status::Failure => {
                    for k in self.current..children.len() {
                        children.halt(k, ctx);
                    }
                    return Status::Failure;
                }
                Status::Success => {
                    self.current += 1;
                    if !resumed && self.current < children.len() {
                        return Status::Running;
                    }
                }
                Status::Skipped => {
                    self.current += 1;
                    self.skipped += 1;
                }
            }
        }
        children.halt_all(ctx);
        self.current = 0;
        skipped_or(self.skipped == children.len(), Status::Success)
    }
    fn child_count(&self) -> std::ops::RangeInclusive<usize> {
        1..=usize::MAX
    }
}

/// BT.CPP `ReactiveSequence`: every tick starts again at child 0; when a child runs,
/// every other child is made idle (a running one halted) and the sequence runs; a
/// failure makes all children idle and fails.
#[derive(Debug, Default)]
pub struct ReactiveSequence;

impl<C> ControlNode<C> for ReactiveSequence {
    fn tick(&mut self, ctx: &mut C, children: &mut Children<'_, C>) -> Status {
        reactive_tick(Status::Failure, ctx, children)
    }
    fn child_count(&self) -> std::ops::RangeInclusive<usize> {
        1..=usize::MAX
    }
}

/// BT.CPP's `ReactiveSequence` and `ReactiveFallback`: [`memory_tick`] restarted at child 0
/// on every tick; a running child makes every other child idle.
pub(super) fn reactive_tick<C, K: ChildAccess<C>>(
    decisive: Status,
    ctx: &mut C,
    children: &mut K,
) -> Status {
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
            Status::Skipped => children.halt(k, ctx),
            s if s == decisive => {
                children.halt_all(ctx);
                return s;
            }
            _ => {}
        }
    }
    children.halt_all(ctx);
    skipped_or(all_skipped, decisive.inverted())
}

pub(super) fn skipped_or(all_skipped: bool, status: Status) -> Status {
    if all_skipped {
        Status::Skipped
    } else {
        status
    }
}

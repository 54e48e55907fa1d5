use crate::{Children, ControlNode, Status};

/// Nav2 `PipelineSequence`: every tick re-ticks, from child 0, each child up to the
/// furthest one reached, so earlier stages (a path planner) keep running while later
/// ones (the controller) do. It runs when the furthest child runs, succeeds when the last
/// child succeeds, and fails (halting every child) as soon as any child fails.
///
/// ```
/// use bt_core::{nav2, Node, Status, Tree};
/// let root = Node::control("Navigate", "PipelineSequence", nav2::PipelineSequence::default(), vec![
///     Node::action_fn("ComputePath!", |_: &mut u32| Status::Running),
///     Node::action_fn("FollowPath!", |n: &mut u32| { *n += 1; Status::Running }),
/// ]);
/// let mut tree = Tree::new(root)?;
/// let mut follows = 0;
/// tree.tick(&mut follows); // the planner runs
/// tree.tick(&mut follows); // the planner still runs: it is re-ticked, the controller waits
/// assert_eq!(follows, 0);
/// # Ok::<(), bt_core::Error>(())
/// ```
#[derive(Debug, Default)]
pub struct PipelineSequence {
    last_ticked: usize,
}

impl<C> ControlNode<C> for PipelineSequence {
    fn tick(&mut self, ctx: &mut C, children: &mut Children<'_, C>) -> Status {
        for k in 0..children.len() {
            match children.tick(k, ctx) {
                Status::Failure => {
                    children.halt_all(ctx);
                    self.last_ticked = 0;
                    return Status::Failure;
                }
                Status::Running if k >= self.last_ticked => {
                    self.last_ticked = k;
                    return Status::Running;
                }
                // An earlier stage running again (pre-empted): go on to the later ones.
                Status::Running | Status::Success | Status::Skipped => {}
            }
        }
        children.halt_all(ctx);
        self.last_ticked = 0;
        Status::Success
    }
    fn on_halted(&mut self, _ctx: &mut C) {
        self.last_ticked = 0;
    }
    fn child_count(&self) -> std::ops::RangeInclusive<usize> {
        1..=usize::MAX
    }
}

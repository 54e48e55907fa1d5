//! BT.CPP's four everyday composites (`Sequence`, `Fallback`, `ReactiveSequence`,
//! `ReactiveFallback`) run by the engine itself when the XML loader builds them: the
//! same algorithm as their [`ControlNode`](crate::ControlNode)s
//! ([`memory_tick`], [`reactive_tick`], written once against [`ChildAccess`]), without
//! the boxed node, the erased observer and the after-tick sweep a custom node needs
//! (these four halt every child they leave running themselves). A loaded tree ticks
//! within 1.5× of the Rust-built one (BENCHMARKS.md).

use super::sequence::{memory_tick, reactive_tick};
use crate::control::ChildAccess;
use crate::observer::Observer;
use crate::{Status, Tree};

/// Which composite, and so which algorithm and decisive status.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(not(feature = "xml"), allow(dead_code))] // only the loader builds them
pub(crate) enum Composite {
    Sequence,
    Fallback,
    ReactiveSequence,
    ReactiveFallback,
}

impl Composite {
    /// The composite an element names, if it is one of the four.
    #[cfg(feature = "xml")]
    pub(crate) fn from_id(id: &str) -> Option<Self> {
        Some(match id {
            "Sequence" => Composite::Sequence,
            "Fallback" => Composite::Fallback,
            "ReactiveSequence" => Composite::ReactiveSequence,
            "ReactiveFallback" => Composite::ReactiveFallback,
            _ => return None,
        })
    }

    /// `Sequence` and `Fallback` keep state between ticks; the reactive ones do not.
    #[inline(always)]
    pub(crate) fn has_memory(self) -> bool {
        matches!(self, Composite::Sequence | Composite::Fallback)
    }

    /// One tick; `current` and `all_skipped` are the memory composites' state.
    #[inline]
    pub(crate) fn tick<C, K: ChildAccess<C>>(
        self,
        current: &mut usize,
        all_skipped: &mut bool,
        ctx: &mut C,
        children: &mut K,
    ) -> Status {
        match self {
            Composite::Sequence => {
                memory_tick(current, all_skipped, Status::Failure, ctx, children)
            }
            Composite::Fallback => {
                memory_tick(current, all_skipped, Status::Success, ctx, children)
            }
            Composite::ReactiveSequence => reactive_tick(Status::Failure, ctx, children),
            Composite::ReactiveFallback => reactive_tick(Status::Success, ctx, children),
        }
    }
}

/// A native composite's children: the tree itself, with the caller's observer type.
pub(crate) struct Native<'a, C, O: ?Sized> {
    pub(crate) tree: &'a mut Tree<C>,
    /// Where the node's children's ids start in the tree, and how many there are.
    pub(crate) first: usize,
    pub(crate) len: usize,
    pub(crate) previous: Option<Status>,
    pub(crate) observer: &'a mut O,
}

impl<C, O: Observer + ?Sized> ChildAccess<C> for Native<'_, C, O> {
    #[inline(always)]
    fn len(&self) -> usize {
        self.len
    }
    #[inline(always)]
    fn tick(&mut self, k: usize, ctx: &mut C) -> Status {
        let c = self.tree.child_at(self.first, k);
        self.tree.tick_child(c, ctx, self.observer)
    }
    #[inline(always)]
    fn halt(&mut self, k: usize, ctx: &mut C) {
        let c = self.tree.child_at(self.first, k);
        self.tree.halt_child(c, ctx, self.observer);
    }
    #[inline(always)]
    fn previous_status(&self) -> Option<Status> {
        self.previous
    }
}

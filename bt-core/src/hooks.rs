//! Per-node hooks around a node's tick: BehaviorTree.CPP 4's pre- and post-conditions
//! (`_skipIf`, `_while`, `_onSuccess`, ...), which the XML loader attaches.

use crate::Status;

/// What a node's pre-conditions decide before its tick.
#[cfg_attr(not(feature = "xml"), allow(dead_code))] // only the XML loader attaches hooks
pub(crate) enum Pre {
    /// Tick the node.
    Tick,
    /// Do not tick it: it returns this status.
    Return(Status),
    /// Halt the running node and skip it (`_while` turned false).
    HaltAndSkip,
}

/// Conditions and actions attached to one node.
pub(crate) trait NodeHooks<C>: Send {
    /// Before the tick; `previous` is the node's status (`None`: idle).
    fn before(&mut self, ctx: &mut C, previous: Option<Status>) -> Pre;
    /// After the tick (or the pre-condition's verdict).
    fn after(&mut self, ctx: &mut C, status: Status);
    /// The node was running and has been halted.
    fn halted(&mut self, ctx: &mut C);
    /// The hooks as XML attributes, for export.
    fn attributes(&self) -> Vec<(String, String)>;
}

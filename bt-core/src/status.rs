//! The result of ticking a node.

/// What a node reports when it is ticked.
///
/// A node that has not been ticked since it was created, halted or reset has no
/// status: the tree reports that as `None` (py_trees' `INVALID`, BehaviorTree.CPP's `IDLE`).
///
/// [`Status::Skipped`] is BehaviorTree.CPP 4's `SKIPPED`: the node chose not to run
/// (`RunOnce then_skip`, a control node whose children were all skipped). py_trees has no
/// such status; its nodes here treat a skipped child as BT.CPP's do (a Sequence moves past
/// it, a Fallback too, a Parallel counts it neither way, a decorator passes it up).
///
/// ```
/// use bt_core::Status;
/// assert_eq!(Status::from(true), Status::Success);
/// assert!(Status::Running.is_running());
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum Status {
    /// The node achieved its goal.
    Success,
    /// The node cannot achieve its goal.
    Failure,
    /// The node's work is under way; tick it again.
    Running,
    /// The node did not run this tick (BehaviorTree.CPP 4's `SKIPPED`).
    Skipped,
}

impl Status {
    /// `true` for [`Status::Running`].
    pub fn is_running(self) -> bool {
        self == Status::Running
    }

    /// `true` for [`Status::Success`] and [`Status::Failure`].
    pub fn is_completed(self) -> bool {
        matches!(self, Status::Success | Status::Failure)
    }

    /// Success and Failure swapped, Running and Skipped kept (py_trees `Inverter`).
    pub fn inverted(self) -> Status {
        match self {
            Status::Success => Status::Failure,
            Status::Failure => Status::Success,
            other => other,
        }
    }

    /// The upper-case name used by py_trees and BehaviorTree.CPP (`SUCCESS`, ...).
    pub fn as_str(self) -> &'static str {
        match self {
            Status::Success => "SUCCESS",
            Status::Failure => "FAILURE",
            Status::Running => "RUNNING",
            Status::Skipped => "SKIPPED",
        }
    }
}

impl From<bool> for Status {
    fn from(ok: bool) -> Self {
        if ok {
            Status::Success
        } else {
            Status::Failure
        }
    }
}

impl std::fmt::Display for Status {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.as_str())
    }
}

//! What the coordinator reports: events for logs and pictures.

use crate::safety::SafetyCause;
use serde::Serialize;

/// Something the coordinator noticed, for logs and pictures.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(tag = "event", rename_all = "snake_case")]
pub enum CoordinatorEvent {
    /// A plan is ready.
    PlanReady {
        /// Its version (1 for the first).
        version: u32,
        /// Pushing actions.
        actions: usize,
    },
    /// Planning started because there was no feasible plan.
    Replan {
        /// Version of the plan judged infeasible (0: none yet).
        previous: u32,
    },
    /// Planning failed.
    PlanFailed {
        /// Why, in words.
        reason: String,
        /// Why, as the planner's typed error: which layer failed and how far it got
        /// (serialised as `{"kind", "message", "detail"}`).
        error: push_planner::Error,
    },
    /// Proper contact was lost while pushing.
    ContactLost,
    /// A pushing action finished; the next one starts.
    ActionDone {
        /// Index of the finished action.
        action: usize,
    },
    /// The robot was stopped for safety (emitted when the cause appears or changes).
    SafetyStop {
        /// Why.
        #[serde(flatten)]
        cause: SafetyCause,
    },
    /// The cause of the last safety stop cleared: the coordinator acts again.
    Resumed,
}

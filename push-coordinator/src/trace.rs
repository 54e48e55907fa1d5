//! The coordinator's steps as `tracing` events (feature `tracing`).

use crate::{CoordinatorEvent, StepReport};
use std::time::Duration;

/// The step's decisions as `tracing` events: the leaf that took over, and every event with
/// its reason (replans, plans, contact loss, safety stops).
pub(crate) fn trace_step(now: Duration, before: &'static str, report: &StepReport) {
    let t = now.as_secs_f64();
    if report.active != before {
        tracing::debug!(t, from = before, to = report.active, "leaf");
    }
    for e in &report.events {
        match e {
            CoordinatorEvent::Replan { previous, reason } => {
                tracing::info!(t, previous, %reason, "replan")
            }
            CoordinatorEvent::PlanReady { version, actions } => {
                tracing::info!(t, version, actions, "plan ready")
            }
            CoordinatorEvent::PlanFailed { error, .. } => {
                tracing::warn!(t, kind = error.kind(), error = %error, "planning failed")
            }
            CoordinatorEvent::EscapePush { side, length } => {
                tracing::info!(t, side, length, "escape push")
            }
            CoordinatorEvent::ContactLost => tracing::info!(t, "contact lost: realign"),
            CoordinatorEvent::PushBlocked => {
                tracing::warn!(t, "push blocked by an obstacle ahead: realign or replan")
            }
            CoordinatorEvent::ActionDone { action } => tracing::debug!(t, action, "action done"),
            CoordinatorEvent::SafetyStop { cause } => {
                tracing::warn!(t, cause = %cause, "safety stop")
            }
            CoordinatorEvent::Resumed => tracing::info!(t, "resumed"),
            CoordinatorEvent::ObstaclesChanged {
                version,
                blocks_plan,
            } => tracing::info!(t, version, blocks_plan, "obstacles changed"),
            CoordinatorEvent::BoundReached {
                cause,
                best_to_go,
                recoveries,
            } => tracing::warn!(t, ?cause, ?best_to_go, ?recoveries, "task bound reached"),
            CoordinatorEvent::TaskFailed { leaf, reason } => {
                tracing::error!(t, leaf, reason = reason.as_str(), "task failed")
            }
        }
    }
    if let Some(status) = report.status.filter(|s| s.is_completed()) {
        tracing::info!(t, ?status, "task over");
    }
}

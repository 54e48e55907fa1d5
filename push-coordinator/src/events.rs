//! What the coordinator reports: events for logs and pictures.

use crate::safety::SafetyCause;
use serde::Serialize;

/// Why ReferenceFeasible? failed and a plan is computed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum ReplanReason {
    /// There is no plan yet (the task's start).
    NoPlan,
    /// Every action of the plan is done but the object is not at the target.
    PlanExhausted,
    /// Alg. 1 (the Dubins check, with the tube if configured) found no feasible rejoin.
    DubinsInfeasible,
    /// The MPC's prediction does not converge to the reference.
    PredictionDiverges,
    /// The obstacles changed and block the plan or the robot's way.
    ObstaclesChanged,
    /// The robot cannot reach the plan's side: MoveAway! finds no way out, or
    /// AlignWithSide! no free approach or no path to it.
    SideUnreachable,
    /// Pushing would take the robot or the object into an obstacle again after a
    /// realignment.
    PushBlocked,
    /// The object is not where the next sliding turn starts (`turn_start`).
    TurnStartMissed,
}

impl std::fmt::Display for ReplanReason {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            ReplanReason::NoPlan => "no plan yet",
            ReplanReason::PlanExhausted => "the plan is done but the object is not at the target",
            ReplanReason::DubinsInfeasible => "Alg. 1 finds the reference infeasible",
            ReplanReason::PredictionDiverges => "the MPC prediction does not converge",
            ReplanReason::ObstaclesChanged => "the obstacles changed across the plan",
            ReplanReason::SideUnreachable => "the robot cannot reach the plan's side",
            ReplanReason::PushBlocked => {
                "pushing would take the robot or the object into an obstacle"
            }
            ReplanReason::TurnStartMissed => "the object is not where the sliding turn starts",
        })
    }
}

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
        /// Why ReferenceFeasible? failed.
        reason: ReplanReason,
    },
    /// A planning attempt failed (the recovering tree retries ComputePlan! 3 times).
    PlanFailed {
        /// Which attempt (1: the first).
        attempt: u32,
        /// Why, in words.
        reason: String,
        /// Why, as the planner's typed error: which layer failed and how far it got
        /// (serialised as `{"kind", "message", "detail"}`).
        error: push_planner::Error,
    },
    /// The plan just delivered starts with an escape push (every attempt at a plan had
    /// failed): one straight push into more room, then a plan from there.
    EscapePush {
        /// The side pushed.
        side: usize,
        /// How far (m).
        length: f64,
    },
    /// Proper contact was lost while pushing.
    ContactLost,
    /// The push's next command would take the robot, or the object carried with it, within
    /// 5 mm of an obstacle (the box has slid along the bumper or turned, so neither is where
    /// the MPC's model puts it): the robot stops and realigns, or, the second time in one
    /// plan, the plan is replaced.
    PushBlocked,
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
    /// The obstacles changed (their `version` did): the world was rebuilt; `blocks_plan`
    /// if the change blocks the object, the robot, the rest of the plan or the robot's
    /// move (then the robot stops and the tree replans).
    ObstaclesChanged {
        /// The new version.
        version: u64,
        /// Whether it blocks what is under way.
        blocks_plan: bool,
    },
    /// The task's bound ended it ([`ProgressBound`](crate::ProgressBound)): it stopped
    /// getting nearer the target, or its time ran out. A `TaskFailed` follows.
    BoundReached {
        /// Which bound, and its figure.
        #[serde(flatten)]
        cause: crate::progress::BoundCause,
        /// The best distance to go along a plan (m), if a plan was ever delivered.
        best_to_go: Option<f64>,
        /// What the task tried meanwhile.
        recoveries: crate::progress::Recoveries,
    },
    /// The task ended in failure: the action leaf whose failure ended it, and why.
    TaskFailed {
        /// The leaf (its paper name; empty if no action failed).
        leaf: &'static str,
        /// Why it failed.
        reason: String,
    },
}

//! ComputePlan! and EscapePush!: the planner, from an object at rest.

use super::{names, ports};
use crate::blackboard::{Blackboard, Mode};
use crate::config::PlanningMode;
use crate::events::CoordinatorEvent;
use bt_core::{Action, PortMap, Status};
use push_planner::ManipulationPlan;
use std::sync::{mpsc, Arc};
use std::time::Duration;

/// ComputePlan! (and, with `escape`, EscapePush!): the planner from the object's current
/// pose once it has come to rest, inline or on a thread; one attempt per start. Planning
/// again after a failure is the tree's business (a `RetryUntilSuccessful` above it, see
/// [`recovery_tree`](crate::recovery_tree)): an attempt after a failure reseeds the
/// RRT* guide, when chosen (`planner.seed + failures`). EscapePush! seeks a plan that starts with an escape push
/// (`Planner::escape_push`), at most `escape_pushes` in a row before an ordinary plan
/// succeeds.
pub(crate) struct ComputePlan {
    /// Whether this is EscapePush!.
    pub escape: bool,
    /// Its ports: the plan is written to `plan`.
    pub ports: PortMap,
    pub pending: Option<mpsc::Receiver<Result<ManipulationPlan, push_planner::Error>>>,
    /// Since when it waits for the object to come to rest (`None`: not waiting).
    pub waiting: Option<Duration>,
}

impl ComputePlan {
    /// ComputePlan! (`escape` false) or EscapePush!, on its ports.
    pub(crate) fn new(escape: bool, ports: PortMap) -> Self {
        ComputePlan {
            escape,
            ports,
            pending: None,
            waiting: None,
        }
    }

    fn name(&self) -> &'static str {
        if self.escape {
            names::ESCAPE_PUSH
        } else {
            names::COMPUTE_PLAN
        }
    }

    /// Starts planning from the object's current pose.
    fn launch(&mut self, bb: &mut Blackboard) {
        let (tx, rx) = mpsc::channel();
        let failures = bb.recovery.failed_plans;
        let planner = if failures == 0 {
            bb.planner.clone()
        } else {
            let seed = bb.planner.config().seed.wrapping_add(u64::from(failures));
            bb.planner.reseeded(seed)
        };
        let (object, target, robot, escape) =
            (bb.resting_object(), bb.target, bb.robot, self.escape);
        let work = move || match escape {
            true => planner.escape_push_for_robot(object, target, robot),
            false => planner.plan_for_robot(object, target, robot),
        };
        match bb.config.planning {
            PlanningMode::Deterministic => {
                let _ = tx.send(work());
            }
            PlanningMode::Background => {
                std::thread::spawn(move || {
                    let _ = tx.send(work());
                });
            }
        }
        self.pending = Some(rx);
    }
}

impl Action<Blackboard> for ComputePlan {
    fn on_start(&mut self, bb: &mut Blackboard) -> Status {
        bb.mode = Mode::Idle;
        self.pending = None;
        let r = &bb.recovery;
        if self.escape {
            // A way out is sought only where no plan was found (a start the planner refuses,
            // or a target it cannot reach, has none), and not for ever.
            let why = if !r.last_was_no_plan {
                Some(String::new())
            } else if r.escapes >= bb.config.escape_pushes {
                Some(format!(
                    "; no more escape pushes ({} in a row)",
                    bb.config.escape_pushes
                ))
            } else {
                None
            };
            if let Some(why) = why {
                let reason = format!("{}{why}", r.last_failure);
                return bb.fail(names::ESCAPE_PUSH, reason);
            }
        } else if r.failed_plans == 0 {
            bb.events.push(CoordinatorEvent::Replan {
                previous: bb.plan_version,
                reason: bb
                    .infeasibility(&self.ports)
                    .unwrap_or(crate::events::ReplanReason::PlanExhausted),
            });
        }
        // A box still sliding (after a shove, in a hand) is planned from once it stops.
        self.waiting = Some(bb.now);
        self.on_running(bb)
    }

    fn on_running(&mut self, bb: &mut Blackboard) -> Status {
        if let Some(since) = self.waiting {
            if !bb.object_at_rest() && bb.now.saturating_sub(since) < bb.config.rest_wait {
                return Status::Running;
            }
            self.waiting = None;
            self.launch(bb);
            // Planning inline delivers on the next tick, as planning on a thread would.
            return Status::Running;
        }
        let Some(rx) = &self.pending else {
            return bb.fail(self.name(), "no planning under way");
        };
        match rx.try_recv() {
            Ok(Ok(plan)) => {
                self.pending = None;
                let plan = Arc::new(plan);
                let written = self.ports.set(&mut bb.entries, ports::PLAN, plan.clone());
                if let Err(e) = written {
                    return bb.fail(self.name(), e);
                }
                bb.adopt(plan.clone());
                bb.events.push(CoordinatorEvent::PlanReady {
                    version: bb.plan_version,
                    actions: plan.actions.len(),
                });
                let r = &mut bb.recovery;
                r.failed_plans = 0;
                if self.escape {
                    r.escapes += 1;
                    bb.events.push(CoordinatorEvent::EscapePush {
                        side: plan.actions[0].side,
                        length: escape_length(&plan),
                    });
                } else {
                    r.escapes = 0;
                }
                Status::Success
            }
            Ok(Err(e)) => {
                self.pending = None;
                let reason = e.to_string();
                let r = &mut bb.recovery;
                r.failed_plans += 1;
                let attempt = r.failed_plans;
                let reason = if self.escape {
                    format!("{}; {reason} (after {attempt} attempts)", r.last_failure)
                } else {
                    r.last_failure = reason.clone();
                    r.last_was_no_plan = matches!(e, push_planner::Error::NoPlan(_));
                    format!("{reason} (after {attempt} attempts)")
                };
                bb.events.push(CoordinatorEvent::PlanFailed {
                    attempt,
                    reason: reason.clone(),
                    error: e,
                });
                bb.fail(self.name(), reason)
            }
            Err(mpsc::TryRecvError::Empty) => Status::Running,
            Err(mpsc::TryRecvError::Disconnected) => {
                bb.fail(self.name(), "the planning thread ended without a result")
            }
        }
    }

    fn on_halted(&mut self, bb: &mut Blackboard) {
        // The planner cannot be interrupted; its thread ends within its iteration budget and
        // the result, arriving on a dropped channel, is discarded.
        self.pending = None;
        // Replanning was abandoned (the plan became feasible again): the next starts afresh.
        bb.recovery.failed_plans = 0;
    }
}

/// How far the first (straight, escape) push of `plan` moves the object (m).
fn escape_length(plan: &ManipulationPlan) -> f64 {
    let samples = plan.actions[0].trajectory.samples();
    match (samples.first(), samples.last()) {
        (Some(a), Some(b)) => (b.state.position() - a.state.position()).norm(),
        _ => 0.0,
    }
}

//! The task's bound: progress measured as the plan's distance still to go, and a verdict
//! when it stalls or the task's time runs out, so that no task runs forever.

use crate::events::CoordinatorEvent;
use push_mechanics::Validate;
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};
use smart_default::SmartDefault;
use std::time::Duration;

/// When a task that is not getting nearer its target ends (task time).
///
/// The distance to go is the plan's: from the object to the reference sample being
/// tracked, plus the rest of the current action and the later ones (m). It counts as
/// progress when it falls `min_progress` below the best so far; a realignment or a loop of
/// recoveries does not. A new plan longer than the best by more than `min_progress` (the
/// box shoved or put down further back) is a setback: the best and the stall's clock
/// start again from it, at most `max_setbacks` times in a task. Serde: any field may be
/// left out; durations as [`push_mechanics::seconds`] reads them.
///
/// ```
/// use push_coordinator::{ProgressBound, Validate};
/// use std::time::Duration;
/// let b = ProgressBound::default();
/// assert_eq!(b.stall, Some(Duration::from_secs(120)));
/// assert!(b.validate().is_ok());
/// assert!(ProgressBound { min_progress: -1.0, ..b }.validate().is_err());
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, JsonSchema, SmartDefault)]
#[serde(default, deny_unknown_fields)]
pub struct ProgressBound {
    /// The task fails when the distance to go has not shrunk by `min_progress` for this
    /// long: by default four times a repositioning move's timeout (a shove that costs a
    /// realignment and 0.5 m of pushing again needs about 40 s). Null: never.
    #[serde(with = "push_mechanics::seconds::option")]
    #[default(Some(Duration::from_secs(120)))]
    #[schemars(with = "Option<f64>", range(max = 1e7), extend("exclusiveMinimum" = 0.0, "unit" = "s"))]
    pub stall: Option<Duration>,
    /// What counts as progress: by default ten times the motion capture's noise.
    #[default(0.05)]
    #[schemars(range(max = 100.0), extend("exclusiveMinimum" = 0.0, "unit" = "m"))]
    pub min_progress: f64,
    /// Setbacks that restart the stall's clock, at most (a task shoved back that often
    /// still gets its full stall after each).
    #[default(3)]
    #[schemars(range(max = 1000))]
    pub max_setbacks: u32,
    /// The task fails when its time reaches this; null: never (a scenario sets its
    /// `time_limit` here, so that every driver of it, the bridge included, honours it).
    #[serde(with = "push_mechanics::seconds::option")]
    #[schemars(with = "Option<f64>", range(max = 1e7), extend("exclusiveMinimum" = 0.0, "unit" = "s"))]
    pub time_limit: Option<Duration>,
}

impl Validate for ProgressBound {
    type Error = crate::Error;
    /// Durations positive and at most 10⁷ s (as a scenario's `time_limit`),
    /// `min_progress` positive and at most 100 m.
    fn validate(&self) -> Result<(), crate::Error> {
        let most = Duration::from_secs(10_000_000);
        for (d, what) in [(self.stall, "stall"), (self.time_limit, "time_limit")] {
            if d.is_some_and(|d| d.is_zero() || d > most) {
                return Err(crate::Error::Config(format!(
                    "progress.{what} must be positive and at most 10⁷ s"
                )));
            }
        }
        if !(self.min_progress.is_finite() && self.min_progress > 0.0 && self.min_progress <= 100.0)
        {
            return Err(crate::Error::Config(
                "progress.min_progress must be in (0, 100] m".into(),
            ));
        }
        if self.max_setbacks > 1000 {
            return Err(crate::Error::Config(
                "progress.max_setbacks must be at most 1000".into(),
            ));
        }
        Ok(())
    }
}

/// Why a task was ended by its bound, with the evidence.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(tag = "cause", rename_all = "snake_case")]
pub enum BoundCause {
    /// The distance to go did not shrink by `min_progress` for `stall`.
    Stalled {
        /// Since when the best distance to go has stood (task time, s).
        since: f64,
    },
    /// The task's time reached `time_limit`.
    TimeLimit {
        /// The limit (s).
        limit: f64,
    },
}

/// What the task had done when its bound ended it.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize)]
pub struct Recoveries {
    /// Replans (ReferenceFeasible? failing, the first plan included).
    pub replans: u32,
    /// Proper contact lost while pushing (each a realignment).
    pub contact_losses: u32,
    /// Plans that started with an escape push.
    pub escape_pushes: u32,
    /// Pushes stopped before an obstacle.
    pub blocked_pushes: u32,
    /// New plans that set the task back (restarted the stall's clock).
    pub setbacks: u32,
}

/// The words of a [`CoordinatorEvent::BoundReached`] verdict, for its `TaskFailed`.
pub(crate) fn reason(verdict: &CoordinatorEvent) -> String {
    let CoordinatorEvent::BoundReached {
        cause,
        best_to_go,
        recoveries: r,
    } = verdict
    else {
        return String::new();
    };
    match cause {
        BoundCause::TimeLimit { limit } => format!("time limit of {limit} s reached"),
        BoundCause::Stalled { since } => format!(
            "no progress since {since:.1} s (best distance to go {}; {} replans, {} contact \
             losses, {} escape pushes, {} blocked pushes, {} setbacks)",
            best_to_go.map_or("none: no plan".to_string(), |d| format!("{d:.3} m")),
            r.replans,
            r.contact_losses,
            r.escape_pushes,
            r.blocked_pushes,
            r.setbacks
        ),
    }
}

/// The plan's distance still to go (m): from the object to the reference sample the push
/// tracks (the action's first while it is not pushing), the rest of that action, and the
/// later actions, at the planner's pushing speed; `None` without a plan. O(actions).
pub(crate) fn distance_to_go(bb: &crate::Blackboard) -> Option<f64> {
    let plan = bb.plan.as_ref()?;
    let action = plan.actions.get(bb.action)?;
    let samples = action.trajectory.samples();
    let at = samples.get(bb.tracked_index().unwrap_or(0))?;
    let last = action.trajectory.last();
    let speed = bb.planner.config().push_speed;
    let later: f64 = plan.actions[bb.action + 1..]
        .iter()
        .map(|a| a.trajectory.last().t - a.trajectory.samples()[0].t)
        .sum();
    let object = bb.filtered_object(bb.config.condition_window).position();
    Some((object - at.state.position()).norm() + speed * (last.t - at.t + later))
}

/// The task's bound as it runs: the best distance to go, since when, and the recoveries.
#[derive(Debug, Clone)]
pub(crate) struct ProgressWatch {
    bound: ProgressBound,
    best: f64,
    best_at: Duration,
    /// The plan version last judged.
    plan: u32,
    recoveries: Recoveries,
}

impl ProgressWatch {
    pub(crate) fn new(bound: ProgressBound) -> Self {
        ProgressWatch {
            bound,
            best: f64::INFINITY,
            best_at: Duration::ZERO,
            plan: 0,
            recoveries: Recoveries::default(),
        }
    }

    /// Counts the recoveries among `events`.
    pub(crate) fn count(&mut self, events: &[CoordinatorEvent]) {
        let r = &mut self.recoveries;
        for e in events {
            match e {
                CoordinatorEvent::Replan { .. } => r.replans += 1,
                CoordinatorEvent::ContactLost => r.contact_losses += 1,
                CoordinatorEvent::EscapePush { .. } => r.escape_pushes += 1,
                CoordinatorEvent::PushBlocked => r.blocked_pushes += 1,
                _ => {}
            }
        }
    }

    /// At task time `now`, with `to_go` the distance to go along plan version `plan`
    /// (`None` without a plan): the event that ends the task, if its bound does.
    pub(crate) fn judge(
        &mut self,
        now: Duration,
        plan: u32,
        to_go: Option<f64>,
    ) -> Option<CoordinatorEvent> {
        if let Some(d) = to_go.filter(|d| d.is_finite()) {
            let new_plan = plan != self.plan;
            self.plan = plan;
            let setback = new_plan
                && d > self.best + self.bound.min_progress
                && self.recoveries.setbacks < self.bound.max_setbacks;
            if setback {
                self.recoveries.setbacks += 1;
            }
            if setback || d < self.best - self.bound.min_progress || self.best.is_infinite() {
                self.best = d;
                self.best_at = now;
            }
        }
        let cause = match (self.bound.time_limit, self.bound.stall) {
            (Some(limit), _) if now >= limit => BoundCause::TimeLimit {
                limit: limit.as_secs_f64(),
            },
            (_, Some(stall)) if now >= self.best_at + stall => BoundCause::Stalled {
                since: self.best_at.as_secs_f64(),
            },
            _ => return None,
        };
        Some(CoordinatorEvent::BoundReached {
            cause,
            best_to_go: self.best.is_finite().then_some(self.best),
            recoveries: self.recoveries,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn s(t: f64) -> Duration {
        Duration::from_secs_f64(t)
    }

    #[test]
    fn a_task_that_keeps_getting_nearer_is_never_stopped() {
        let mut w = ProgressWatch::new(ProgressBound::default());
        // 5 cm/s for an hour: 180 m to go, all of it progress.
        for k in 0..18_000 {
            let t = k as f64 * 0.2;
            assert_eq!(w.judge(s(t), 1, Some(180.0 - 0.01 * k as f64)), None, "{t}");
        }
    }

    #[test]
    fn a_stall_ends_the_task_at_its_bound_naming_since_when_and_what_was_tried() {
        let mut w = ProgressWatch::new(ProgressBound::default());
        assert_eq!(w.judge(s(0.0), 1, Some(3.0)), None);
        assert_eq!(w.judge(s(10.0), 1, Some(2.0)), None);
        // Realign, replan from further back, a little pushing (less than 5 cm of progress).
        w.count(&[
            CoordinatorEvent::ContactLost,
            CoordinatorEvent::Replan {
                previous: 1,
                reason: crate::ReplanReason::DubinsInfeasible,
            },
        ]);
        for k in 0..600 {
            let t = 10.2 + 0.2 * k as f64;
            let to_go = 2.4 - 0.001 * (k % 100) as f64;
            let verdict = w.judge(s(t), 1, Some(to_go));
            if t < 130.0 - 1e-9 {
                assert_eq!(verdict, None, "{t}");
            } else {
                assert_eq!(
                    verdict,
                    Some(CoordinatorEvent::BoundReached {
                        cause: BoundCause::Stalled { since: 10.0 },
                        best_to_go: Some(2.0),
                        recoveries: Recoveries {
                            replans: 1,
                            contact_losses: 1,
                            ..Recoveries::default()
                        },
                    })
                );
                return;
            }
        }
        panic!("never stopped");
    }

    #[test]
    fn a_longer_new_plan_is_a_setback_that_restarts_the_clock_a_bounded_number_of_times() {
        let mut w = ProgressWatch::new(ProgressBound::default());
        assert_eq!(w.judge(s(0.0), 1, Some(2.0)), None);
        // Shoved back: plan 2 is 1 m longer. Its clock starts at 30 s.
        assert_eq!(w.judge(s(30.0), 2, Some(3.0)), None);
        assert_eq!(w.judge(s(149.0), 2, Some(3.0)), None);
        // The same plan growing (the box sliding back) is no setback.
        assert!(w.judge(s(150.0), 2, Some(3.5)).is_some());
        // Setbacks past the cap restart nothing.
        let mut w = ProgressWatch::new(ProgressBound::default());
        for (k, t) in [0.0, 10.0, 20.0, 30.0, 40.0].into_iter().enumerate() {
            assert_eq!(w.judge(s(t), k as u32 + 1, Some(1.0 + k as f64)), None);
        }
        // Setbacks at 10, 20 and 30 s; the one at 40 s came past the cap of 3.
        let end = w.judge(s(150.0), 5, Some(5.0)).unwrap();
        assert!(
            matches!(
                end,
                CoordinatorEvent::BoundReached {
                    cause: BoundCause::Stalled { since: 30.0 },
                    recoveries: Recoveries { setbacks: 3, .. },
                    ..
                }
            ),
            "{end:?}"
        );
    }

    #[test]
    fn no_plan_is_no_progress_and_the_time_limit_holds_whatever_the_progress() {
        let bound = ProgressBound {
            time_limit: Some(s(300.0)),
            ..ProgressBound::default()
        };
        let mut w = ProgressWatch::new(bound);
        assert_eq!(w.judge(s(0.0), 0, None), None);
        let stalled = w.judge(s(120.0), 0, None).unwrap();
        assert!(matches!(
            stalled,
            CoordinatorEvent::BoundReached {
                cause: BoundCause::Stalled { since: 0.0 },
                best_to_go: None,
                ..
            }
        ));
        let mut w = ProgressWatch::new(bound);
        let end = (0..)
            .map(|k| (k as f64 * 0.2, 100.0 - 0.01 * k as f64))
            .find_map(|(t, d)| w.judge(s(t), 1, Some(d)).map(|v| (t, v)))
            .unwrap();
        assert!((end.0 - 300.0).abs() < 1e-6, "{}", end.0);
        assert!(matches!(
            end.1,
            CoordinatorEvent::BoundReached {
                cause: BoundCause::TimeLimit { limit: 300.0 },
                ..
            }
        ));
    }
}

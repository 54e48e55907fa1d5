//! PushAlongTrajectory!: the MPC tracks the reference.

use super::names;
use crate::blackboard::{Blackboard, Mode, PushProgress};
use crate::events::CoordinatorEvent;
use bt_core::{Action, PortMap, Status};

/// PushAlongTrajectory!: the MPC tracks the current action's reference from the sample
/// nearest the object, by time; the action is done near its last pose, or once the
/// reference's time is overrun by `push_overrun`.
pub(crate) struct Push {
    /// Its ports: the plan it carries out is taken from `plan` when it starts.
    pub ports: PortMap,
}

impl Action<Blackboard> for Push {
    fn on_start(&mut self, bb: &mut Blackboard) -> Status {
        if let Err(why) = bb.take_up(&self.ports) {
            return bb.fail(names::PUSH, why);
        }
        let (Some(reference), Some(state)) = (bb.reference(), bb.pushing_state()) else {
            return bb.fail(names::PUSH, "no reference or pushing state");
        };
        // A sliding turn runs from its start; a sticking push from the sample nearest.
        let start = if bb.sliding_turn().is_some() {
            0
        } else {
            reference.nearest_index(state)
        };
        bb.push = Some(PushProgress {
            start,
            since: bb.now,
            heading: bb.robot.theta,
        });
        // The last MPC prediction is not this action's: no verdict until it runs again.
        if bb.sliding_turn().is_some() {
            bb.solution = None;
        }
        bb.mode = Mode::Push;
        bb.was_pushing_in_contact = true;
        bb.recovery.unreachable_sides = 0;
        self.on_running(bb)
    }

    fn on_running(&mut self, bb: &mut Blackboard) -> Status {
        if bb.push.is_none() {
            // The action just done is followed by one on the same side, still in proper
            // contact: the leaf goes on with it.
            return self.on_start(bb);
        }
        let (Some(reference), Some(p), Some(state)) = (bb.reference(), bb.push, bb.pushing_state())
        else {
            return bb.fail(names::PUSH, "no reference, push or pushing state");
        };
        let end = reference.last();
        let elapsed = bb.now.saturating_sub(p.since).as_secs_f64();
        let remaining = end.t - reference.samples()[p.start].t - elapsed;
        let (near_end, at_end) = match bb.sliding_turn() {
            // Done once it has turned its angle.
            Some((_, _, angle)) => (true, bb.turned() >= angle),
            None => (
                bb.config.push_done.holds(state, end.state),
                bb.tracked_index().is_some_and(|k| k + 1 >= reference.len()),
            ),
        };
        let overdue = -remaining > bb.config.push_overrun.as_secs_f64();
        if (at_end && near_end) || overdue {
            bb.events
                .push(CoordinatorEvent::ActionDone { action: bb.action });
            bb.mode = Mode::Idle;
            bb.push = None;
            let actions = bb.plan.as_ref().map_or(0, |p| p.actions.len());
            if bb.action + 1 < actions {
                bb.action += 1;
            } else {
                bb.plan_exhausted = true;
            }
            bb.was_pushing_in_contact = false;
        }
        Status::Running
    }

    fn on_halted(&mut self, bb: &mut Blackboard) {
        // Judged as the push was judged, before it ends (the hold's hysteresis applies).
        // (A blocked push is reported as such, not as lost contact.)
        let lost = bb.was_pushing_in_contact
            && !bb.realign
            && !bb.in_proper_contact()
            && !bb.plan_exhausted;
        if bb.mode == Mode::Push {
            bb.mode = Mode::Idle;
        }
        bb.push = None;
        if lost {
            bb.events.push(CoordinatorEvent::ContactLost);
        }
        bb.was_pushing_in_contact = false;
    }
}

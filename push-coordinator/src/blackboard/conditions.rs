//! The tree's conditions (ObjectAtTarget?, ReferenceFeasible?, ProperContact?,
//! FarFromObject?) and the contact break, read from the blackboard.

use super::*;

impl Blackboard {
    /// ObjectAtTarget?: the mean of the last `target_window` measurements within the
    /// tolerance less `target_margin` (while pushing, the mean trails the object: on the
    /// safe side).
    pub(crate) fn at_target(&self) -> bool {
        if self.recent_objects.len() < self.config.target_window {
            return false;
        }
        let mean = self.filtered_object(self.config.target_window);
        let t = self.config.target_tolerance;
        let within = PoseTolerance {
            distance: t.distance - self.config.target_margin,
            ..t
        };
        self.target.reached(mean, within)
    }

    /// Alg. 1 (with the tube, if configured) on the current action, from the filtered
    /// object pose.
    fn dubins_feasible(&self) -> bool {
        let (Some(reference), Some(mode)) = (self.reference(), self.mode()) else {
            return false;
        };
        let Some(checker) = self.checkers.get(mode) else {
            return false;
        };
        checker
            .check(
                reference,
                self.filtered_object(self.config.condition_window),
                &self.world,
            )
            .is_ok_and(|f| f.is_feasible())
    }

    /// The MPC-prediction condition on the latest fresh prediction, in proper contact.
    /// With no fresh prediction it holds: no verdict is no reason to replan (the Table I
    /// study takes a missing verdict the same way).
    fn mpc_feasible(&self) -> bool {
        match &self.solution {
            Some((t, s))
                if s.status.is_fresh()
                    && self.now.saturating_sub(*t) <= self.config.max_prediction_age =>
            {
                prediction_converges(&s.prediction, &s.reference, self.config.convergence)
            }
            _ => true,
        }
    }

    /// ReferenceFeasible? on the plan of its `plan` port.
    pub(crate) fn reference_feasible(&self, ports: &PortMap) -> bool {
        self.infeasibility(ports).is_none()
    }

    /// Why ReferenceFeasible? fails on the plan of `ports`' `plan`, or `None` if it holds.
    /// No plan there, or one not under way, is no plan.
    pub(crate) fn infeasibility(&self, ports: &PortMap) -> Option<ReplanReason> {
        if !self.executes(ports) {
            return Some(ReplanReason::NoPlan);
        }
        self.plan_infeasibility()
    }

    /// Why the plan under way is infeasible, or `None` if it is feasible.
    pub(crate) fn plan_infeasibility(&self) -> Option<ReplanReason> {
        if self.plan.is_none() {
            return Some(ReplanReason::NoPlan);
        }
        if self.way_blocked {
            return Some(ReplanReason::ObstaclesChanged);
        }
        if self.plan_exhausted || self.mode().is_none() {
            return Some(ReplanReason::PlanExhausted);
        }
        // A sliding turn is commanded, not tracked: neither Alg. 1 nor the MPC judges it
        // (their models stick). Before it starts the object must be where it starts from;
        // under way it runs to its angle, and the next action is judged from where it ends.
        let sliding = self.sliding_turn().is_some();
        if sliding && self.turn_start_missed() {
            return Some(ReplanReason::TurnStartMissed);
        }
        // Out of proper contact the MPC's prediction is no verdict on the push: Alg. 1
        // judges alone (documented on `FeasibilityCondition`).
        let in_contact = self.in_proper_contact();
        let (dubins, mpc) = match self.config.feasibility {
            _ if sliding => (false, false),
            FeasibilityCondition::Dubins => (true, false),
            FeasibilityCondition::MpcPrediction => (!in_contact, in_contact),
            FeasibilityCondition::Both => (true, in_contact),
        };
        if dubins && !self.dubins_feasible() {
            return Some(ReplanReason::DubinsInfeasible);
        }
        if mpc && !self.mpc_feasible() {
            return Some(ReplanReason::PredictionDiverges);
        }
        // The leaves' own verdicts, after the condition's (which names the cause when it
        // agrees, as after a displacement).
        if self.side_unreachable {
            return Some(ReplanReason::SideUnreachable);
        }
        if self.recovery.push_blocked {
            return Some(ReplanReason::PushBlocked);
        }
        None
    }

    /// Whether a sliding turn not yet under way finds the object (the filtered pose) off
    /// the pose it starts from by more than `turn_start`.
    fn turn_start_missed(&self) -> bool {
        let (Some(reference), Some(contact)) = (self.reference(), self.contact()) else {
            return true;
        };
        if self.push.is_some() {
            return false;
        }
        let first = reference.samples()[0].state;
        let start = Pose2 {
            theta: normalize_angle(first.theta - contact.heading_offset()),
            ..first
        };
        !self
            .config
            .turn_start
            .holds(self.filtered_object(self.config.condition_window), start)
    }

    /// ProperContact? on the plan of its `plan` port: false for a plan not under way (the
    /// robot repositions for it).
    pub(crate) fn proper_contact(&self, ports: &PortMap) -> bool {
        self.executes(ports) && self.in_proper_contact()
    }

    /// Proper contact (Fig. 5) on the current action's side (false while a blocked push
    /// waits for its realignment); while a push is underway, within `contact_hold`
    /// (hysteresis).
    pub(crate) fn in_proper_contact(&self) -> bool {
        if self.realign {
            return false;
        }
        let Some(c) = self.contact() else {
            return false;
        };
        // On the mean of the last measurements of the object in the robot's frame: one
        // noisy sample (0.02 rad of heading noise on each pose) must not end a push.
        let relative = mean_pose(self.recent_contacts.iter())
            .unwrap_or_else(|| self.robot.relative(self.object));
        let holding = self.mode == Mode::Push && self.was_pushing_in_contact;
        let tol = if holding {
            self.config.contact_hold
        } else {
            self.config.contact
        };
        matches!(
            proper_contact(
                self.robot,
                self.robot.compose(relative),
                c.shape(),
                c.side(),
                c.pusher(),
                tol,
            ),
            Ok(ProperContact::Yes)
        )
    }

    /// Whether the newest measurement alone shows the push's contact broken by more than
    /// noise (`contact_break`); also without a contact to push with.
    pub(crate) fn contact_broken(&self) -> bool {
        let Some(c) = self.contact() else {
            return true;
        };
        !matches!(
            proper_contact(
                self.robot,
                self.object,
                c.shape(),
                c.side(),
                c.pusher(),
                self.config.contact_break,
            ),
            Ok(ProperContact::Yes)
        )
    }

    /// FarFromObject?
    pub(crate) fn far_from_object(&self) -> bool {
        self.config
            .planner
            .reposition
            .far_from_object(self.robot, self.object)
    }
}

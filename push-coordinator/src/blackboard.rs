//! The tree's context: the measured poses, the plan and the modes the leaves read and
//! write, and the paper's conditions as one-line calls into the domain crates.

use crate::config::{CoordinatorConfig, FeasibilityCondition};
use crate::events::{CoordinatorEvent, ReplanReason};
use push_mechanics::{
    integrate_arc, proper_contact, ContactFault, ContactTolerance, ConvexPolygon, Pose2,
    ProperContact, ReferenceTrajectory, SideContact, Unicycle, Vector2,
};
use push_mpc::{prediction_converges, LtvMpc, MpcSolution};
use push_planner::{
    CollisionWorld, FeasibilityChecker, Footprint, ManipulationPlan, Planner, Target,
};
use std::time::Duration;

/// What the robot is doing between ticks; the control loop turns it into commands.
#[derive(Debug, Clone, PartialEq)]
pub(crate) enum Mode {
    Idle,
    /// A repositioning move owned by the leaf `owner`, through `goals` from `next`.
    Drive {
        owner: &'static str,
        goals: Vec<Pose2>,
        next: usize,
    },
    Push,
}

/// Where the current push is along its reference: the sample it started from and when.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct PushProgress {
    pub start: usize,
    pub since: Duration,
}

/// The tree's context: everything the leaves read and write. All poses in the world frame.
pub struct Blackboard {
    pub(crate) now: Duration,
    pub(crate) robot: Pose2,
    pub(crate) object: Pose2,
    /// The last `target_window` object measurements, for ObjectAtTarget?.
    pub(crate) recent_objects: std::collections::VecDeque<Pose2>,
    /// The last `condition_window` measurements of the object in the robot's frame, for
    /// ProperContact?.
    pub(crate) recent_contacts: std::collections::VecDeque<Pose2>,
    /// The object's measured positions of the last second, with their task times, for its
    /// speed.
    pub(crate) object_track: std::collections::VecDeque<(Duration, Vector2<f64>)>,
    pub(crate) target: Target,
    pub(crate) config: CoordinatorConfig,
    pub(crate) world: CollisionWorld,
    pub(crate) planner: Planner,
    /// Per side: the contact model, centred (`None`: side not pushable).
    pub(crate) contacts: Vec<Option<SideContact>>,
    /// Per contact mode (`Planner::contact_modes`): Alg. 1 and the MPC.
    pub(crate) checkers: Vec<FeasibilityChecker>,
    pub(crate) mpc: Vec<LtvMpc>,
    pub(crate) robot_footprint: Footprint,
    pub(crate) object_footprint: Footprint,
    pub(crate) plan: Option<ManipulationPlan>,
    pub(crate) plan_exhausted: bool,
    pub(crate) plan_version: u32,
    pub(crate) action: usize,
    pub(crate) push: Option<PushProgress>,
    pub(crate) mode: Mode,
    pub(crate) solution: Option<(Duration, MpcSolution)>,
    pub(crate) was_pushing_in_contact: bool,
    pub(crate) events: Vec<CoordinatorEvent>,
    /// The last action leaf that failed and why, for the task's end.
    pub(crate) failure: Option<(&'static str, String)>,
    /// Changed obstacles block the plan: ReferenceFeasible? fails until the next plan.
    pub(crate) way_blocked: bool,
    /// AlignWithSide! cannot reach the plan's side: ReferenceFeasible? fails until the next
    /// plan.
    pub(crate) side_unreachable: bool,
    /// A push was blocked: ProperContact? fails until AlignWithSide! starts, so that the
    /// robot realigns (centring the side on the bumper again).
    pub(crate) realign: bool,
    /// Where the recovery from failed plans stands.
    pub(crate) recovery: Recovery,
}

/// Where the recovery from failed plans stands (the recovery tree's counters).
#[derive(Debug, Clone, Default)]
pub(crate) struct Recovery {
    /// Plans failed since the last plan was delivered (reseeds the RRT* guide).
    pub failed_plans: u32,
    /// Escape pushes delivered since the last ordinary plan.
    pub escapes: u32,
    /// Why the last ordinary plan failed, and whether no plan was found (the only failure
    /// an escape push can help with).
    pub last_failure: String,
    pub last_was_no_plan: bool,
    /// Plans given up since the last push started because their side was unreachable.
    pub unreachable_sides: u32,
    /// Pushes blocked since the current plan was delivered.
    pub blocked_pushes: u32,
    /// The second blocked push of a plan: ReferenceFeasible? fails until the next plan.
    pub push_blocked: bool,
}

impl Blackboard {
    /// Records why `leaf` fails (reported if the failure ends the task) and returns Failure.
    pub(crate) fn fail(
        &mut self,
        leaf: &'static str,
        reason: impl Into<String>,
    ) -> bt_core::Status {
        self.failure = Some((leaf, reason.into()));
        bt_core::Status::Failure
    }

    /// The contact mode (`Planner::contact_modes`) the current action pushes with.
    pub(crate) fn mode(&self) -> Option<usize> {
        let action = self.plan.as_ref()?.actions.get(self.action)?;
        (action.contact < self.planner.contact_modes().len()).then_some(action.contact)
    }

    /// The current action's contact model.
    pub(crate) fn contact(&self) -> Option<&SideContact> {
        self.planner.contact_modes().get(self.mode()?)
    }

    /// The current action's reference.
    pub(crate) fn reference(&self) -> Option<&ReferenceTrajectory> {
        Some(&self.plan.as_ref()?.actions.get(self.action)?.trajectory)
    }

    /// The reference sample the MPC tracks now: by time since the push started, so the
    /// reference keeps its timing.
    pub(crate) fn tracked_index(&self) -> Option<usize> {
        let (reference, p) = (self.reference()?, self.push?);
        let t0 = reference.samples().get(p.start)?.t;
        Some(reference.index_at(t0 + self.now.saturating_sub(p.since).as_secs_f64()))
    }

    /// Records a measurement of the robot and the object, for ObjectAtTarget?'s and
    /// ProperContact?'s windows and the object's speed.
    pub(crate) fn measured(&mut self, robot: Pose2, object: Pose2) {
        self.robot = robot;
        self.object = object;
        if self.recent_contacts.len() >= self.config.condition_window {
            self.recent_contacts.pop_front();
        }
        self.recent_contacts.push_back(robot.relative(object));
        if self.recent_objects.len() == self.config.target_window {
            self.recent_objects.pop_front();
        }
        self.recent_objects.push_back(object);
        while self
            .object_track
            .front()
            .is_some_and(|(t, _)| self.now.saturating_sub(*t) > Duration::from_secs(1))
        {
            self.object_track.pop_front();
        }
        self.object_track.push_back((self.now, object.position()));
    }

    /// The object's speed (m/s) over the last second of measurements: the mean of the
    /// newest third against the mean of the oldest, over the time between them. `None`
    /// until the measurements span 0.3 s.
    pub(crate) fn object_speed(&self) -> Option<f64> {
        let n = self.object_track.len();
        let k = n / 3;
        if k == 0 {
            return None;
        }
        let mean = |part: &mut dyn Iterator<Item = &(Duration, Vector2<f64>)>| {
            let (mut t, mut p) = (0.0, Vector2::zeros());
            for (ti, pi) in part {
                t += ti.as_secs_f64();
                p += pi;
            }
            (t / k as f64, p / k as f64)
        };
        let (t0, p0) = mean(&mut self.object_track.iter().take(k));
        let (t1, p1) = mean(&mut self.object_track.iter().skip(n - k));
        (t1 - t0 >= 0.3).then(|| (p1 - p0).norm() / (t1 - t0))
    }

    /// Whether the object is at rest: slower than `rest_speed`, or not yet measured long
    /// enough to tell.
    pub(crate) fn object_at_rest(&self) -> bool {
        self.object_speed()
            .is_none_or(|v| v <= self.config.rest_speed)
    }

    /// ObjectAtTarget?: the mean of the last `target_window` measurements within the
    /// tolerance less `target_margin` (while pushing, the mean trails the object: on the
    /// safe side).
    pub(crate) fn at_target(&self) -> bool {
        if self.recent_objects.len() < self.config.target_window {
            return false;
        }
        let mean = self.filtered_object(self.config.target_window);
        self.target.reached(
            mean,
            self.config.target_tolerance - self.config.target_margin,
            self.config.target_heading_tolerance,
        )
    }

    /// The mean of the last `n` object measurements (the latest alone before there are
    /// any): what ObjectAtTarget? (`target_window`) and Alg. 1 (`condition_window`) judge,
    /// so that one noisy sample neither ends the task nor starts a replan.
    pub(crate) fn filtered_object(&self, n: usize) -> Pose2 {
        mean_pose(self.recent_objects.iter().rev().take(n)).unwrap_or(self.object)
    }

    /// The object's pose to plan and reposition from: at rest, the mean of the last
    /// `target_window` measurements (a side's approach pose 0.25 m behind it moves 5 mm
    /// with each 0.02 rad of heading noise, which beside a wall decides whether it is
    /// free); while it moves, the latest measurement, which the mean would trail.
    pub(crate) fn resting_object(&self) -> Pose2 {
        if self.object_at_rest() {
            self.filtered_object(self.config.target_window)
        } else {
            self.object
        }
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

    /// ReferenceFeasible?
    pub(crate) fn reference_feasible(&self) -> bool {
        self.infeasibility().is_none()
    }

    /// Why ReferenceFeasible? fails, or `None` if it holds.
    pub(crate) fn infeasibility(&self) -> Option<ReplanReason> {
        if self.plan.is_none() {
            return Some(ReplanReason::NoPlan);
        }
        if self.way_blocked {
            return Some(ReplanReason::ObstaclesChanged);
        }
        if self.plan_exhausted || self.mode().is_none() {
            return Some(ReplanReason::PlanExhausted);
        }
        // Out of proper contact the MPC's prediction is no verdict on the push: Alg. 1
        // judges alone (documented on `FeasibilityCondition`).
        let in_contact = self.proper_contact();
        let (dubins, mpc) = match self.config.feasibility {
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

    /// Whether the current world blocks what is under way: the object or the robot where
    /// they are, the rest of the plan (object and robot in contact along each remaining
    /// reference), or the robot's current move (its footprint along the straight legs
    /// through its goals, every 2 cm, facing along the leg and as it starts).
    pub(crate) fn blocked_by_obstacles(&self) -> bool {
        let w = &self.world;
        let object = self
            .contacts
            .iter()
            .flatten()
            .next()
            .and_then(|c| Footprint::object(c.shape()).ok());
        if object.is_some_and(|f| w.collides(&f, self.object))
            || w.collides(&self.robot_footprint, self.robot)
        {
            return true;
        }
        if let Some(plan) = &self.plan {
            for (k, action) in plan.actions.iter().enumerate().skip(self.action) {
                let Some(Ok(footprint)) = self
                    .planner
                    .contact_modes()
                    .get(action.contact)
                    .map(Footprint::in_contact)
                else {
                    continue;
                };
                let from = if k == self.action {
                    self.tracked_index().unwrap_or(0)
                } else {
                    0
                };
                let samples = action.trajectory.samples();
                if samples
                    .iter()
                    .skip(from)
                    .any(|s| w.collides(&footprint, s.state))
                {
                    return true;
                }
            }
        }
        if let Mode::Drive { goals, next, .. } = &self.mode {
            let mut at = self.robot;
            for g in goals.iter().skip(*next) {
                let leg = g.position() - at.position();
                let heading = leg.y.atan2(leg.x);
                let n = (leg.norm() / 0.02).ceil() as usize;
                for i in 0..=n {
                    let p = at.position() + leg * (i as f64 / n.max(1) as f64);
                    // Driving forward along the leg, or backing along it (MoveAway!).
                    for theta in [heading, at.theta] {
                        let pose = Pose2 {
                            x: p.x,
                            y: p.y,
                            theta,
                        };
                        if w.collides(&self.robot_footprint, pose) {
                            return true;
                        }
                    }
                }
                if w.collides(&self.robot_footprint, *g) {
                    return true;
                }
                at = *g;
            }
        }
        false
    }

    /// The object's outline where it is now (world frame), for the robot's moves to avoid.
    pub(crate) fn object_outline(&self) -> Option<ConvexPolygon> {
        let shape = self.contacts.iter().flatten().next()?.shape();
        shape.outline_at(self.resting_object()).ok()
    }

    /// Whether `u`, held for one control period, would take the robot (alone) within 5 mm of
    /// an obstacle, closer than it already is: its sweep checked at five poses. The guard on
    /// the repositioning moves, for what their paths did not foresee (tracking error, noise,
    /// an object moved since).
    pub(crate) fn drives_into_obstacle(&self, u: Unicycle) -> bool {
        self.sweeps_into_obstacle(u, &self.robot_footprint, Pose2::default())
    }

    /// Whether pushing with `u` for the next control period would bring the object (moved
    /// rigidly with the robot, as in sticking contact) within 5 mm of an obstacle.
    pub(crate) fn pushes_into_obstacle(&self, u: Unicycle) -> bool {
        let carried = self.robot.relative(self.object);
        self.sweeps_into_obstacle(u, &self.object_footprint, carried)
    }

    /// Whether `footprint`, at `offset` in the robot's frame, comes within 5 mm of an
    /// obstacle (and nearer than it is now) at any of 5 poses over the next control
    /// period with the robot driven by `u`, or where it comes to rest if it brakes after
    /// (at the robot's acceleration limits: 2.4 cm from 0.22 m/s at 1 m/s²), since any
    /// next step may stop it.
    fn sweeps_into_obstacle(&self, u: Unicycle, footprint: &Footprint, offset: Pose2) -> bool {
        const GUARD: f64 = push_planner::GUARD_CLEARANCE;
        let period = self.config.control_period.as_secs_f64();
        let now = self
            .world
            .separation(footprint, self.robot.compose(offset), GUARD);
        let near = |p: Pose2| {
            let after = self.world.separation(footprint, p.compose(offset), GUARD);
            after < GUARD && after < now
        };
        let end = integrate_arc(self.robot, u, period);
        let braking = match self.contacts.iter().flatten().next() {
            Some(c) => {
                let l = c.pusher().limits();
                (u.v.abs() / l.accel_max).max(u.omega.abs() / l.alpha_max)
            }
            None => 0.0,
        };
        let half = Unicycle::new(0.5 * u.v, 0.5 * u.omega);
        (1..=5).any(|k| near(integrate_arc(self.robot, u, period * k as f64 / 5.0)))
            || (1..=3).any(|k| near(integrate_arc(end, half, braking * k as f64 / 3.0)))
    }

    /// The push's command would take the robot into an obstacle: stop; realign the first
    /// time in a plan, replace the plan the second.
    pub(crate) fn push_blocked(&mut self) {
        self.events.push(CoordinatorEvent::PushBlocked);
        self.mode = Mode::Idle;
        let r = &mut self.recovery;
        r.blocked_pushes += 1;
        if r.blocked_pushes >= 2 {
            r.push_blocked = true;
        } else {
            self.realign = true;
        }
    }

    /// ProperContact? (Fig. 5) on the current action's side (false while a blocked push
    /// waits for its realignment).
    pub(crate) fn proper_contact(&self) -> bool {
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
        proper_contact(
            self.robot,
            self.robot.compose(relative),
            c.shape(),
            c.side(),
            c.pusher(),
            self.config.contact,
        )
        .is_ok_and(|c| c.is_proper())
    }

    /// Whether the newest measurement alone shows the push's contact broken by more than
    /// noise (`contact_break`); also without a contact to push with.
    pub(crate) fn contact_broken(&self) -> bool {
        let Some(c) = self.contact() else {
            return true;
        };
        let b = self.config.contact_break;
        let tol = ContactTolerance {
            along: b.along,
            heading: b.heading,
        };
        match proper_contact(
            self.robot,
            self.object,
            c.shape(),
            c.side(),
            c.pusher(),
            tol,
        ) {
            Ok(ProperContact::Yes) => false,
            Ok(ProperContact::No(
                ContactFault::OverhangLeft(o) | ContactFault::OverhangRight(o),
            )) => o > b.overhang,
            _ => true,
        }
    }

    /// FarFromObject?
    pub(crate) fn far_from_object(&self) -> bool {
        self.config
            .planner
            .reposition
            .far_from_object(self.robot, self.object)
    }

    /// The pushing state (object centre, robot heading) from the measured poses.
    pub(crate) fn pushing_state(&self) -> Option<Pose2> {
        Some(self.contact()?.pushing_state(self.robot, self.object))
    }
}

/// The mean of `poses` (headings averaged on the circle); `None` if there are none.
fn mean_pose<'a>(poses: impl Iterator<Item = &'a Pose2>) -> Option<Pose2> {
    let (mut n, mut x, mut y, mut s, mut c) = (0.0, 0.0, 0.0, 0.0, 0.0);
    for p in poses {
        n += 1.0;
        x += p.x;
        y += p.y;
        s += p.theta.sin();
        c += p.theta.cos();
    }
    (n > 0.0).then(|| Pose2 {
        x: x / n,
        y: y / n,
        theta: s.atan2(c),
    })
}

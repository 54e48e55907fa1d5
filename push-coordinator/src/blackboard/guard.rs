//! The guard: commands that would take the robot or the box into an obstacle, and
//! obstacle changes that block what is under way.

use super::*;

impl Blackboard {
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
}

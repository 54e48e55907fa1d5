//! The two-layer planner: a clearance-aware guide path for the object (a clearance-grid
//! search, or RRT* as in the paper), then A* over pushing trajectories tied to the object's
//! sides.
//!
//! One job per file: [`config`] the settings, [`plan`] what a plan is, [`guide`] the first
//! layer, [`primitives`] the ways of pushing, [`search`] the A* layer, [`sides`] whether a side can be taken up, [`escape`] the
//! escape pushes, [`placement`] the final placement push, [`timing`] the timed references.

mod config;
mod escape;
mod guide;
mod layers;
mod placement;
mod plan;
mod primitives;
mod search;
mod sides;
mod timing;

pub use config::PlannerConfig;
pub use escape::MAX_ESCAPE_PLANS;
pub use guide::{PathGuide, FINEST_GUIDE_CELL, MAX_GUIDE_CELLS, MAX_WAYPOINTS};
pub use placement::{MAX_PLACEMENT_PLANS, PLACEMENT_LENGTHS};
pub use plan::{ManipulationPlan, PushAction, PushMotion, Target};
pub use primitives::{Primitive, SidePush, SlidingTurnPush};
pub use timing::MAX_REFERENCE_SAMPLES;

use crate::{CollisionWorld, DubinsPath, Error, Footprint, Placement, Sampling};
use push_mechanics::Validate;
use push_mechanics::{ObjectShape, Pose2, PusherGeometry, ReferenceTrajectory, SideContact};
use std::time::{Duration, Instant};

/// The two-layer planner of the paper's framework.
///
/// 1. **A guide path** of the object's centre, cost = length + a clearance term, keeping
///    the clearance asked (the full [`PlannerConfig::clearance`] away from a tight start or
///    target, that end's own near it): by default an A\* search over a grid laid on the
///    map ([`PathGuide::ClearanceGrid`]: complete at its resolution, bounded by its cell
///    count, the same settings on any map), or the paper's RRT\* ([`PathGuide::RrtStar`],
///    seeded, within an iteration budget); the path is then shortcut.
/// 2. **A\*** over pushing states (object pose, contact): each edge is a
///    [`Primitive`]'s motion, checked for robot and object in contact: a join (the
///    shortest Dubins path at the pushing radius) to a waypoint pose ahead; a change of
///    contact costs a repositioning, allowed only where the robot alone has room to back
///    off by the standoff, go round the object and approach the new side. The contacts are
///    the sides centred on the bumper; where they give no plan, the search is run again
///    with the sides also placed off centre ([`PlannerConfig::lateral_contact`]), and then
///    again with the primitives' lattice steps from the states no join leaves (free end
///    poses, [`PlannerConfig::lattice_step`], within [`PlannerConfig::lattice_reach`]),
///    and last with sliding turns too ([`SlidingTurnPush`],
///    [`PlannerConfig::sliding_turn_radius`]): among the lattice's steps, and aimed at the
///    target from every state in a contact placed off centre.
///
/// ```
/// use push_planner::{CollisionWorld, Planner, PlannerConfig, Target};
/// use push_mechanics::*;
/// let contacts = SideContact::all_sides(&ObjectShape::square(0.09).unwrap(),
///     &PusherGeometry::turtlebot3_burger(), 0.2).unwrap();
/// let planner = Planner::new(&contacts, CollisionWorld::authors_arena(), PlannerConfig::default()).unwrap();
/// assert!((planner.radius() - 0.47).abs() < 1e-9);
/// let plan = planner.plan(Pose2::new(-0.35, -0.5, 0.0).unwrap(), Target::Position(Vector2::new(1.9, 1.0))).unwrap();
/// assert!(!plan.actions.is_empty());
/// ```
#[derive(Debug, Clone)]
pub struct Planner {
    contacts: Vec<Option<SideContact>>,
    world: CollisionWorld,
    config: PlannerConfig,
    radius: f64,
    /// The contacts the search pushes with: each pushable side centred, then off centre.
    modes: Vec<SideContact>,
    /// The primitives that start in each mode (same index): first the push that holds
    /// the mode's contact (joins, escape and placement pushes use it), then any that end
    /// in another mode.
    primitives: Vec<Vec<std::sync::Arc<dyn Primitive>>>,
    robot: Footprint,
    object: Footprint,
}

/// Wall-clock deadline of one plan, if the caller asked for one.
#[derive(Clone, Copy)]
struct Deadline(Option<(Instant, Duration)>);

impl Deadline {
    fn start(limit: Option<Duration>) -> Self {
        Deadline(limit.map(|d| (Instant::now(), d)))
    }
    fn passed(&self) -> bool {
        self.0.is_some_and(|(t0, d)| t0.elapsed() > d)
    }
}

impl Planner {
    /// A planner for the object and robot of `contacts` (one per side of the object,
    /// `None` for sides that cannot be pushed, as [`SideContact::all_sides`] gives) in
    /// `world`.
    pub fn new(
        contacts: &[Option<SideContact>],
        world: CollisionWorld,
        config: PlannerConfig,
    ) -> Result<Self, Error> {
        config.validate()?;
        let Some(any) = contacts.iter().flatten().next() else {
            return Err(Error::Config {
                field: "contacts",
                problem: "no side fits on the bumper",
            });
        };
        let (shape, pusher): (&ObjectShape, &PusherGeometry) = (any.shape(), any.pusher());
        if contacts.len() != shape.sides().len()
            || contacts.iter().enumerate().any(|(i, c)| {
                c.as_ref()
                    .is_some_and(|c| c.side() != i || c.shape() != shape || c.pusher() != pusher)
            })
        {
            return Err(Error::Config {
                field: "contacts",
                problem: "must be one per side, in order, of one object and one robot",
            });
        }
        let radius = config.pushing_radius(contacts)?;
        let mut modes: Vec<SideContact> = contacts.iter().flatten().cloned().collect();
        if config.lateral_contact > 0.0 {
            for c in contacts.iter().flatten() {
                let lateral = config.lateral_contact.min(c.lateral_room());
                // A placement whose cone turns tighter than the radius is left out.
                let placed = [lateral, -lateral].into_iter().filter(|&l| l != 0.0);
                modes.extend(placed.filter_map(|l| {
                    SideContact::with_lateral(shape, c.side(), pusher, c.mu_contact(), l)
                        .ok()
                        .filter(|m| m.min_radius() <= radius)
                }));
            }
        }
        let mut primitives = Vec::with_capacity(modes.len());
        for m in &modes {
            let mut here: Vec<std::sync::Arc<dyn Primitive>> = vec![std::sync::Arc::new(
                SidePush::new(m.clone(), radius, config.lattice_step)?,
            )];
            let centred = modes
                .iter()
                .position(|c| c.side() == m.side() && c.lateral() == 0.0);
            if let (Some(r), Some(centred), true) =
                (config.sliding_turn_radius, centred, m.lateral() != 0.0)
            {
                here.push(std::sync::Arc::new(SlidingTurnPush::new(
                    m.clone(),
                    centred,
                    r,
                )?));
            }
            primitives.push(here);
        }
        Ok(Planner {
            modes,
            robot: Footprint::robot(pusher)?,
            object: Footprint::object(shape)?,
            contacts: contacts.to_vec(),
            world,
            config,
            radius,
            primitives,
        })
    }

    /// The pushing radius in use (m): [`PlannerConfig::pushing_radius`].
    pub fn radius(&self) -> f64 {
        self.radius
    }
    /// The contact models, one per side.
    pub fn contacts(&self) -> &[Option<SideContact>] {
        &self.contacts
    }
    /// Every contact the planner may push with: each pushable side centred (in side order),
    /// then off centre ([`PlannerConfig::lateral_contact`]). A plan's actions name theirs by
    /// index ([`PushAction::contact`]).
    pub fn contact_modes(&self) -> &[SideContact] {
        &self.modes
    }
    /// The primitive that pushes with contact mode `m` (an index of
    /// [`Planner::contact_modes`]), if there is one.
    pub fn primitive(&self, m: usize) -> Option<&dyn Primitive> {
        self.primitives.get(m).map(|p| p[0].as_ref())
    }
    /// Every primitive that starts in contact mode `m`: [`Planner::primitive`]'s first,
    /// then those that end in another mode (the sliding turn).
    pub fn primitives(&self, m: usize) -> &[std::sync::Arc<dyn Primitive>] {
        self.primitives.get(m).map_or(&[], |p| p.as_slice())
    }
    /// The index in [`Planner::contact_modes`] of `side` placed `lateral` on the bumper, as
    /// a [`PushAction`] names it.
    pub fn contact_mode(&self, side: usize, lateral: f64) -> Option<usize> {
        self.modes
            .iter()
            .position(|m| m.side() == side && m.lateral() == lateral)
    }
    /// The distance from the object's centre to its nearest face (m).
    fn object_inradius(&self) -> f64 {
        let sides = self.modes[0].shape().sides();
        sides.iter().map(|s| s.offset).fold(f64::INFINITY, f64::min)
    }
    /// The robot's footprint alone (robot frame).
    pub fn robot_footprint(&self) -> &Footprint {
        &self.robot
    }

    /// The collision world.
    pub fn world(&self) -> &CollisionWorld {
        &self.world
    }
    /// The settings.
    pub fn config(&self) -> &PlannerConfig {
        &self.config
    }
    /// The same planner with the RRT* sampler seeded with `seed`: another attempt, another
    /// path (a retry after [`Error::NoPlan`] explores elsewhere, and stays reproducible).
    pub fn reseeded(&self, seed: u64) -> Planner {
        let mut planner = self.clone();
        planner.config.seed = seed;
        planner
    }
    /// The robot+object footprint in contact on `side`, centred (robot frame).
    pub fn contact_footprint(&self, side: usize) -> Option<&Footprint> {
        Some(self.primitives[self.contact_mode(side, 0.0)?][0].footprint())
    }

    /// The contact model of mode `m` (an index of [`Planner::contact_modes`]).
    fn contact(&self, m: usize) -> &SideContact {
        &self.modes[m]
    }

    /// The action that pushes with mode `m`'s primitive `k` along `trajectory`.
    fn action(&self, m: usize, k: usize, trajectory: ReferenceTrajectory) -> PushAction {
        PushAction {
            contact: m,
            side: self.modes[m].side(),
            lateral: self.modes[m].lateral(),
            trajectory,
            motion: self.primitives[m][k].motion(),
        }
    }

    /// Whether robot and object pushing with mode `m` along `path` collide, checked as
    /// [`PlannerConfig::sampling`] says; a push that starts within the guaranteed gap of
    /// an obstacle, or that puts the box down at the target (`at_target`) within it, is
    /// checked five times as densely, with a fifth of the gap, or no push could ever leave
    /// a box set down beside a wall, nor put one down there. (Between the ends of a plan
    /// the full gap is kept.)
    fn push_collides(&self, m: usize, path: &DubinsPath, at_target: bool) -> bool {
        self.motion_collides(self.primitives[m][0].footprint(), path, at_target)
    }

    /// [`Planner::push_collides`] for any footprint (a primitive's).
    fn motion_collides(&self, footprint: &Footprint, path: &DubinsPath, at_target: bool) -> bool {
        let sampling = self.config.sampling;
        match self.world.path_collision(footprint, path, sampling) {
            // Refused at its first pose, or at its last at the target: an end is within the
            // gap (or the path is too long to check, which the denser check refuses too).
            Some(s)
                if (s == 0.0 || (at_target && s >= path.length())) && sampling.guaranteed_gap =>
            {
                let dense = Sampling {
                    step: sampling.step / 5.0,
                    ..sampling
                };
                self.world.path_collision(footprint, path, dense).is_some()
            }
            hit => hit.is_some(),
        }
    }

    /// Refuses a target the object cannot be pushed to: not finite, outside the map, in an
    /// obstacle, or (a pose) with the object there overlapping one.
    pub fn check_target(&self, target: Target) -> Result<(), Error> {
        let goal = target.position();
        if !(goal.x.is_finite() && goal.y.is_finite()) {
            return Err(Error::TargetInvalid(Placement::NotFinite));
        }
        let b = self.world.bounds();
        let position = [goal.x, goal.y];
        if !(goal.x > b[0] && goal.x < b[2] && goal.y > b[1] && goal.y < b[3]) {
            return Err(Error::TargetInvalid(Placement::OutsideMap {
                position,
                bounds: b,
            }));
        }
        if let Some(blocker) = self.world.what_contains(goal) {
            return Err(Error::TargetInvalid(Placement::InCollision {
                position,
                blocker,
            }));
        }
        // The object fits at no heading where its centre is nearer an obstacle than the
        // centre is to its nearest face.
        let fits = self.object_inradius();
        let clearance = self.world.point_clearance_within(goal, fits);
        if clearance < fits {
            return Err(Error::TargetInvalid(Placement::TooLittleClearance {
                position,
                clearance,
                required: fits,
            }));
        }
        if let Target::Pose(p) = target {
            let p = p.validated()?;
            if let Some(blocker) = self.world.what_collides(&self.object, p) {
                return Err(Error::TargetInvalid(Placement::InCollision {
                    position,
                    blocker,
                }));
            }
        }
        Ok(())
    }

    /// Plans from the object at `object` (world frame) to `target`: from the start, or
    /// again from wherever the object is after a displacement.
    pub fn plan(&self, object: Pose2, target: Target) -> Result<ManipulationPlan, Error> {
        self.plan_with(object, target, None)
    }

    /// [`Planner::plan`] for a robot at `robot` (world frame): the first push is of a side
    /// the robot can reach, by a collision-free path of the robot alone to the side's
    /// approach pose ([`robot_path`](crate::robot_path), the object an obstacle): the model
    /// the coordinator's AlignWithSide! drives. ([`Planner::plan`] asks only that the
    /// approach pose be free.)
    ///
    /// ```
    /// use push_planner::{CollisionWorld, Planner, PlannerConfig, Target};
    /// use push_mechanics::*;
    /// let contacts = SideContact::all_sides(&ObjectShape::square(0.09).unwrap(),
    ///     &PusherGeometry::turtlebot3_burger(), 0.2).unwrap();
    /// let planner = Planner::new(&contacts, CollisionWorld::authors_arena(), PlannerConfig::default()).unwrap();
    /// let (object, target) = (Pose2::new(-0.35, -0.5, 0.0).unwrap(), Target::Position(Vector2::new(1.9, 1.0)));
    /// // The robot where the corridor example starts it: the first side is one it can reach.
    /// let robot = Pose2::new(-0.5, -0.7, 0.0).unwrap();
    /// let plan = planner.plan_for_robot(object, target, robot).unwrap();
    /// assert!(!plan.actions.is_empty());
    /// // A robot boxed in where no side can be reached gets no plan.
    /// assert!(planner.plan_for_robot(object, target, Pose2::new(9.0, 9.0, 0.0).unwrap()).is_err());
    /// ```
    pub fn plan_for_robot(
        &self,
        object: Pose2,
        target: Target,
        robot: Pose2,
    ) -> Result<ManipulationPlan, Error> {
        self.plan_with(object, target, Some(robot.validated()?))
    }

    fn plan_with(
        &self,
        object: Pose2,
        target: Target,
        robot: Option<Pose2>,
    ) -> Result<ManipulationPlan, Error> {
        #[cfg(feature = "tracing")]
        let _span = tracing::debug_span!("plan", x = object.x, y = object.y, theta = object.theta)
            .entered();
        let result = self.plan_or_place(object, target, robot);
        #[cfg(feature = "tracing")]
        match &result {
            Ok(p) => tracing::info!(
                actions = p.actions.len(),
                side_changes = p.side_changes,
                length = p.length,
                "plan ready"
            ),
            Err(e) => tracing::warn!(kind = e.kind(), error = %e, "no plan"),
        }
        result
    }
}

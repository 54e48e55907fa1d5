//! The two-layer planner: RRT* for a clearance-aware object path, then A* over pushing
//! trajectories tied to the object's sides.

use crate::kdtree::PointTree;
use crate::{
    Blocker, CollisionWorld, DubinsPath, Error, Footprint, NoPlan, Placement, RepositionConfig,
    Sampling,
};
use push_mechanics::{
    normalize_angle, ObjectShape, Pose2, PusherGeometry, ReferenceSample, ReferenceTrajectory,
    SideContact, SplitMix64, Unicycle, Vector2,
};
use serde::{Deserialize, Serialize};
use std::collections::{BinaryHeap, HashMap};
use std::time::{Duration, Instant};

/// Where the object must go (world frame).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Target {
    /// A position, any orientation (the authors' check).
    Position(Vector2<f64>),
    /// A full pose.
    Pose(Pose2),
}

impl Target {
    /// The target position.
    pub fn position(&self) -> Vector2<f64> {
        match self {
            Target::Position(p) => *p,
            Target::Pose(p) => p.position(),
        }
    }

    /// The paper's ObjectAtTarget?: the object's centre within `distance` (m) of the
    /// target and, for a pose target, its heading within `heading` (rad).
    pub fn reached(&self, object: Pose2, distance: f64, heading: f64) -> bool {
        let close = (object.position() - self.position()).norm() <= distance;
        match self {
            Target::Position(_) => close,
            Target::Pose(p) => close && normalize_angle(object.theta - p.theta).abs() <= heading,
        }
    }
}

/// One pushing action: push `side`, placed `lateral` along the bumper, along `trajectory`
/// (timed pushing states).
#[derive(Debug, Clone, PartialEq)]
pub struct PushAction {
    /// The side pushed.
    pub side: usize,
    /// Where the side's midpoint sits on the bumper (m, robot +y from its centre; 0 centred,
    /// see [`PlannerConfig::lateral_contact`]): with [`Planner::contact_mode`], the action's
    /// contact model.
    pub lateral: f64,
    /// The timed reference, a pose every `sample_time` at the pushing speed.
    pub trajectory: ReferenceTrajectory,
}

/// A manipulation plan: pushing actions in order, and how it was found.
#[derive(Debug, Clone, PartialEq)]
pub struct ManipulationPlan {
    /// The actions.
    pub actions: Vec<PushAction>,
    /// The RRT* path of the object's centre (world frame), start to target.
    pub object_path: Vec<Vector2<f64>>,
    /// The RRT* tree's edges, for pictures.
    pub tree: Vec<(Vector2<f64>, Vector2<f64>)>,
    /// Total pushing length (m).
    pub length: f64,
    /// Side changes (repositionings) between actions.
    pub side_changes: usize,
    /// RRT* iterations used.
    pub iterations: usize,
}

/// Planner settings (SI units); [`PlannerConfig::validate`] checks them, `Planner::new`
/// refuses what it rejects. Serde: any field may be left out (its default applies),
/// unknown fields are refused.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct PlannerConfig {
    /// Turning radius of pushing paths (m), for the planner and Alg. 1 alike. `None` (the
    /// default): the largest R_min of the pushable sides' motion cones times
    /// `1 + radius_margin` (the authors' 0.47 m for their box and robot). A radius below
    /// R_min is refused ([`Error::RadiusBelowMotionCone`]).
    pub radius: Option<f64>,
    /// Margin over R_min when `radius` is `None`: 0.175 (0.40 m × 1.175 = 0.47 m).
    pub radius_margin: f64,
    /// Pushing speed (m/s): 0.05.
    pub push_speed: f64,
    /// Reference sample time (s): 0.1.
    pub sample_time: f64,
    /// RRT* iterations.
    pub iterations: usize,
    /// RRT* steering step (m).
    pub step: f64,
    /// Probability of sampling the target.
    pub goal_bias: f64,
    /// Largest rewiring radius (m).
    pub rewire_radius: f64,
    /// Clearance the object's centre keeps in the RRT* layer (m).
    pub clearance: f64,
    /// A start closer to obstacles than `clearance` (a box shoved against a wall) may be
    /// planned from: near it the clearance asked is the start's own (less 1 cm), growing by
    /// this much per metre away from it up to `clearance`: `Some(0.5)`. `None`: the full
    /// clearance from the start on, as in the paper (no edge leaves a tight start). The
    /// A* layer still checks robot and object footprints along every push.
    pub start_clearance_ramp: Option<f64>,
    /// Weight of the clearance term: an edge costs `length · (1 + w / clearance)`.
    pub clearance_weight: f64,
    /// Cost of one repositioning (side change), in metres of pushing.
    pub side_change_cost: f64,
    /// Extra cost of turning where the robot has less than `narrow_room` of clearance:
    /// `weight · (1 − clearance/room)` per metre of arc, 1.0. Plans then straighten before
    /// a narrow passage instead of turning in its mouth, where a shove leaves a turned box
    /// no full-side push fits (mid-push shoves recovered: 195 of 200 at 0, 199 at 1.0).
    /// 0: the paper's cost, length and side changes only.
    pub narrow_turn_weight: f64,
    /// Clearance below which turning costs extra (m): 0.2.
    pub narrow_room: f64,
    /// Where no plan with every side centred on the bumper exists, the search also places
    /// sides this far off centre, either way (m): 0.04, capped where the side would overhang
    /// the bumper; placements whose motion cone needs a tighter turn than the pushing radius
    /// are left out. A 9 cm box 4 cm off centre on the 17.8 cm bumper leaves the robot 4 mm
    /// past the box on that side instead of 4.4 cm, so that it can push along a wall 5 cm
    /// off (boxes set down near a wall recovered: 148 of 200 centred only, 160 at 0.02, 172
    /// at 0.03, 175 at 0.04). 0: centred only, as in the paper.
    pub lateral_contact: f64,
    /// How the robot repositions between pushes (standoff 0.25 m, …).
    pub reposition: RepositionConfig,
    /// How A* edges and escape pushes are checked: every 5 cm, each checked pose clear by
    /// the guaranteed gap. A push that starts closer than that gap (a box set down beside
    /// a wall) is checked every 1 cm, with a fifth of the gap, so that it may leave.
    pub sampling: Sampling,
    /// How far ahead along the waypoints one A* edge may reach.
    pub lookahead: usize,
    /// Pushing headings tried at each waypoint: the path's direction and this many more,
    /// alternating ± multiples of `heading_spread`.
    pub extra_headings: usize,
    /// Spacing of the extra headings (rad).
    pub heading_spread: f64,
    /// Largest heading error at a `Target::Pose` (rad).
    pub heading_tolerance: f64,
    /// Most A* node expansions for one plan (the search's budget: a count, so that a
    /// seeded plan is the same on any machine under any load).
    pub max_expansions: usize,
    /// A wall-clock deadline for one plan, **for hardware only** (default `None`). With a
    /// deadline the result depends on the machine's speed and load; when it passes,
    /// `plan` fails with [`Error::NoPlan`] naming it.
    pub deadline: Option<Duration>,
    /// Seed of the RRT* sampler.
    pub seed: u64,
}

impl Default for PlannerConfig {
    fn default() -> Self {
        PlannerConfig {
            radius: None,
            radius_margin: 0.175,
            push_speed: 0.05,
            sample_time: 0.1,
            iterations: 1500,
            step: 0.15,
            goal_bias: 0.05,
            rewire_radius: 0.5,
            clearance: 0.12,
            start_clearance_ramp: Some(0.5),
            clearance_weight: 0.05,
            side_change_cost: 1.0,
            narrow_turn_weight: 1.0,
            narrow_room: 0.2,
            lateral_contact: 0.04,
            reposition: RepositionConfig::default(),
            sampling: Sampling {
                step: 0.05,
                guaranteed_gap: true,
            },
            lookahead: 5,
            extra_headings: 4,
            heading_spread: 0.35,
            heading_tolerance: 0.05,
            max_expansions: 200_000,
            deadline: None,
            seed: 1,
        }
    }
}

/// The two-layer planner of the paper's framework.
///
/// 1. **RRT\*** over the object's position, cost = length + a clearance term, seeded and
///    deterministic, within an iteration budget; the path is then shortcut.
/// 2. **A\*** over (waypoint, contact): each edge is the robot's shortest Dubins path at
///    the pushing radius between waypoint poses, checked for robot and object in contact; a
///    change of contact costs a repositioning, allowed only where the robot alone has room
///    to back off by the standoff, go round the object and approach the new side. The
///    contacts are the sides centred on the bumper; where they give no plan, the search is
///    run again with the sides also placed off centre ([`PlannerConfig::lateral_contact`]).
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
    /// Robot + object in contact, per mode.
    footprints: Vec<Footprint>,
    robot: Footprint,
    object: Footprint,
}

#[derive(Debug, Clone, Copy, PartialEq)]
struct State {
    cost: f64,
    priority: f64,
    id: usize,
}

impl Eq for State {}
impl PartialOrd for State {
    fn partial_cmp(&self, other: &Self) -> Option<std::cmp::Ordering> {
        Some(self.cmp(other))
    }
}
impl Ord for State {
    fn cmp(&self, other: &Self) -> std::cmp::Ordering {
        // Min-heap on priority, ties by id for determinism.
        other
            .priority
            .total_cmp(&self.priority)
            .then_with(|| other.id.cmp(&self.id))
    }
}

#[derive(Debug, Clone, Copy)]
struct SearchNode {
    waypoint: usize,
    mode: usize,
    heading: f64,
    parent: Option<usize>,
    path: Option<DubinsPath>,
    cost: f64,
}

/// The clearance RRT* asks of the object's centre at a point: the start's own near a tight
/// start, ramping up to the full clearance (see [`PlannerConfig::start_clearance_ramp`]).
#[derive(Debug, Clone, Copy)]
struct AskedClearance {
    start: Vector2<f64>,
    from: f64,
    ramp: f64,
    full: f64,
}

impl AskedClearance {
    fn at(&self, p: Vector2<f64>) -> f64 {
        (self.from + self.ramp * (p - self.start).norm()).min(self.full)
    }
}

/// Most plans [`Planner::escape_push`] tries from the ends of escape pushes.
pub const MAX_ESCAPE_PLANS: usize = 20;

/// Most samples one pushing reference may have (10⁶: a day of pushing at 10 Hz).
pub const MAX_REFERENCE_SAMPLES: usize = 1_000_000;

impl PlannerConfig {
    /// Checks every setting: finite, in range, and consistent with the others.
    pub fn validate(&self) -> Result<(), Error> {
        let c = self;
        let positive = |v: f64| v.is_finite() && v > 0.0;
        let non_negative = |v: f64| v.is_finite() && v >= 0.0;
        if let Some(r) = c.radius {
            if !positive(r) || r > 1e3 {
                return Err(Error::BadRadius(r));
            }
        }
        c.reposition.validate()?;
        for (ok, field, problem) in [
            (
                positive(c.push_speed) && c.push_speed <= 10.0,
                "push_speed",
                "must be in (0, 10] m/s",
            ),
            (
                positive(c.sample_time) && c.sample_time <= 10.0,
                "sample_time",
                "must be in (0, 10] s",
            ),
            (
                c.push_speed * c.sample_time >= 1e-4,
                "push_speed·sample_time",
                "must be at least 0.1 mm (a reference sample every 0.1 mm or more)",
            ),
            (
                positive(c.step) && c.step <= 1e3,
                "step",
                "must be in (0, 1000] m",
            ),
            (
                positive(c.rewire_radius) && c.rewire_radius <= 1e4,
                "rewire_radius",
                "must be positive and at most 10 km",
            ),
            (
                c.rewire_radius >= c.step,
                "rewire_radius",
                "must be at least step",
            ),
            (
                non_negative(c.clearance),
                "clearance",
                "must be ≥ 0 and finite",
            ),
            (
                non_negative(c.clearance_weight),
                "clearance_weight",
                "must be ≥ 0 and finite",
            ),
            (
                c.start_clearance_ramp
                    .is_none_or(|r| positive(r) && r <= 100.0),
                "start_clearance_ramp",
                "must be in (0, 100] or none",
            ),
            (
                non_negative(c.side_change_cost),
                "side_change_cost",
                "must be ≥ 0 and finite",
            ),
            (
                non_negative(c.narrow_turn_weight) && c.narrow_turn_weight <= 100.0,
                "narrow_turn_weight",
                "must be in [0, 100]",
            ),
            (
                positive(c.narrow_room) && c.narrow_room <= 10.0,
                "narrow_room",
                "must be in (0, 10] m",
            ),
            (
                non_negative(c.lateral_contact) && c.lateral_contact <= 10.0,
                "lateral_contact",
                "must be in [0, 10] m",
            ),
            (
                non_negative(c.radius_margin) && c.radius_margin <= 10.0,
                "radius_margin",
                "must be in [0, 10]",
            ),
            (
                positive(c.sampling.step) && c.sampling.step >= 1e-4,
                "sampling.step",
                "must be finite and at least 0.1 mm",
            ),
            (
                (0.0..1.0).contains(&c.goal_bias),
                "goal_bias",
                "must be in [0, 1)",
            ),
            (
                (1..=1_000_000).contains(&c.iterations),
                "iterations",
                "must be in 1..=1000000",
            ),
            (
                (1..=64).contains(&c.lookahead),
                "lookahead",
                "must be in 1..=64",
            ),
            (
                (1..=100_000_000).contains(&c.max_expansions),
                "max_expansions",
                "must be in 1..=100000000",
            ),
            (
                positive(c.heading_tolerance),
                "heading_tolerance",
                "must be positive and finite",
            ),
            (
                non_negative(c.heading_spread) && c.extra_headings <= 16,
                "headings",
                "heading_spread ≥ 0 and finite, at most 16 extra headings",
            ),
            (
                c.deadline.is_none_or(|d| !d.is_zero()),
                "deadline",
                "must be positive when given",
            ),
        ] {
            if !ok {
                return Err(Error::Config { field, problem });
            }
        }
        Ok(())
    }

    /// The pushing radius for these contact models (see [`PlannerConfig::radius`]).
    pub fn pushing_radius(&self, contacts: &[Option<SideContact>]) -> Result<f64, Error> {
        let min_radius = contacts
            .iter()
            .flatten()
            .map(SideContact::min_radius)
            .fold(0.0, f64::max);
        let radius = self
            .radius
            .unwrap_or(min_radius * (1.0 + self.radius_margin));
        if !(radius.is_finite() && radius > 0.0 && radius <= 1e3) {
            return Err(Error::BadRadius(radius));
        }
        if radius < min_radius {
            return Err(Error::RadiusBelowMotionCone { radius, min_radius });
        }
        Ok(radius)
    }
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
        let footprints = modes
            .iter()
            .map(Footprint::in_contact)
            .collect::<Result<_, _>>()?;
        Ok(Planner {
            modes,
            robot: Footprint::robot(pusher)?,
            object: Footprint::object(shape)?,
            contacts: contacts.to_vec(),
            world,
            config,
            radius,
            footprints,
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
    /// side and lateral placement ([`Planner::contact_mode`]).
    pub fn contact_modes(&self) -> &[SideContact] {
        &self.modes
    }
    /// The index in [`Planner::contact_modes`] of `side` placed `lateral` on the bumper, as
    /// a [`PushAction`] names it.
    pub fn contact_mode(&self, side: usize, lateral: f64) -> Option<usize> {
        self.modes
            .iter()
            .position(|m| m.side() == side && m.lateral() == lateral)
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
        self.footprints.get(self.contact_mode(side, 0.0)?)
    }

    /// The contact model of mode `m` (an index of [`Planner::contact_modes`]).
    fn contact(&self, m: usize) -> &SideContact {
        &self.modes[m]
    }

    /// The action that pushes with mode `m` along `trajectory`.
    fn action(&self, m: usize, trajectory: ReferenceTrajectory) -> PushAction {
        PushAction {
            side: self.modes[m].side(),
            lateral: self.modes[m].lateral(),
            trajectory,
        }
    }

    /// A plan that starts with an escape push, for a pose no plan leaves (a box shoved
    /// against a wall, or turned across a corridor, with no room to turn it at the pushing
    /// radius along the path): for each contact with a free approach, pushes of 50, 40, 30, 20
    /// and 10 cm, straight or turning either way at the pushing radius, whose robot and
    /// object stay free, taken in order of the room (clearance) they leave the object's
    /// centre; the first from whose end [`Planner::plan_for_robot`] succeeds, for the robot
    /// where the push leaves it (so that it can drive to the next push's side), is that push
    /// followed by the plan (at most [`MAX_ESCAPE_PLANS`] plans are tried).
    /// [`NoPlan::NoEscapePush`] if none leads on.
    pub fn escape_push(&self, object: Pose2, target: Target) -> Result<ManipulationPlan, Error> {
        self.escape_push_with(object, target, None)
    }

    /// [`Planner::escape_push`] for a robot at `robot` (world frame): only pushes of a side
    /// it can drive to from there.
    pub fn escape_push_for_robot(
        &self,
        object: Pose2,
        target: Target,
        robot: Pose2,
    ) -> Result<ManipulationPlan, Error> {
        self.escape_push_with(object, target, Some(robot.validated()?))
    }

    fn escape_push_with(
        &self,
        object: Pose2,
        target: Target,
        robot: Option<Pose2>,
    ) -> Result<ManipulationPlan, Error> {
        let object = object.validated()?;
        let mut candidates: Vec<(f64, usize, DubinsPath, ReferenceTrajectory, Pose2, Pose2)> =
            Vec::new();
        for s in 0..self.modes.len() {
            if !self.reaches_side(object, s, robot) {
                continue;
            }
            let offset = self.contact(s).heading_offset();
            let heading = object.theta + offset;
            let start = self.robot_at(object.position(), heading, s);
            for turn in [0.0, 1.0, -1.0] {
                for length in [0.5, 0.4, 0.3, 0.2, 0.1] {
                    // Along an arc of the pushing radius (or straight), in the robot's frame.
                    let phi = turn * length / self.radius;
                    let (ahead, aside) = if turn == 0.0 {
                        (length, 0.0)
                    } else {
                        (
                            self.radius * phi.abs().sin(),
                            turn * self.radius * (1.0 - phi.cos()),
                        )
                    };
                    let (sin, cos) = start.theta.sin_cos();
                    let end = Pose2 {
                        x: start.x + cos * ahead - sin * aside,
                        y: start.y + sin * ahead + cos * aside,
                        theta: normalize_angle(start.theta + phi),
                    };
                    let Ok(path) = DubinsPath::shortest(start, end, self.radius) else {
                        continue;
                    };
                    if self.push_collides(s, &path) {
                        continue;
                    }
                    let Ok(trajectory) = self.timed(&[path], s) else {
                        continue;
                    };
                    let last = trajectory.last().state;
                    let to = Pose2 {
                        theta: normalize_angle(last.theta - offset),
                        ..last
                    };
                    let room = self.world.point_clearance_within(to.position(), 1.0);
                    let robot = self.robot_at(last.position(), last.theta, s);
                    candidates.push((room, s, path, trajectory, to, robot));
                }
            }
        }
        // Most room first (a stable sort: ties keep the side, turn and length order).
        candidates.sort_by(|a, b| b.0.total_cmp(&a.0));
        for (_, mode, path, trajectory, to, robot) in candidates.into_iter().take(MAX_ESCAPE_PLANS)
        {
            // The rest starts with a side the robot can reach from where the push leaves it.
            let Ok(mut rest) = self.plan_layers(to, target, Some(robot)) else {
                continue;
            };
            rest.actions.insert(0, self.action(mode, trajectory));
            rest.object_path.insert(0, object.position());
            rest.length += path.length();
            rest.side_changes = rest.actions.len() - 1;
            return Ok(rest);
        }
        Err(NoPlan::NoEscapePush {
            clearance: self.world.point_clearance_within(object.position(), 1.0),
        }
        .into())
    }

    /// Whether robot and object pushing with mode `m` along `path` collide, checked as
    /// [`PlannerConfig::sampling`] says; a push that starts within the guaranteed gap of an
    /// obstacle is checked five times as densely, with a fifth of the gap, or no push could
    /// ever leave a box set down beside a wall.
    fn push_collides(&self, m: usize, path: &DubinsPath) -> bool {
        let footprint = &self.footprints[m];
        let sampling = self.config.sampling;
        match self.world.path_collision(footprint, path, sampling) {
            // Refused at its first pose: the start is within the gap (or the path is too
            // long to check, which the denser check refuses too).
            Some(s) if s == 0.0 && sampling.guaranteed_gap => {
                let dense = Sampling {
                    step: sampling.step / 5.0,
                    ..sampling
                };
                self.world.path_collision(footprint, path, dense).is_some()
            }
            hit => hit.is_some(),
        }
    }

    /// The extra cost of `path`'s turning where the robot has little room
    /// ([`PlannerConfig::narrow_turn_weight`]): every 5 cm of arc whose robot position is
    /// `c` from obstacles, `c` below `narrow_room`, costs `weight · (1 − c/room)` times its
    /// length.
    fn narrow_turning(&self, path: &DubinsPath) -> f64 {
        let (weight, room) = (self.config.narrow_turn_weight, self.config.narrow_room);
        if weight == 0.0 {
            return 0.0;
        }
        let n = (path.length() / 0.05)
            .ceil()
            .clamp(1.0, crate::MAX_PATH_CHECKS as f64) as usize;
        let ds = path.length() / n as f64;
        let mut sum = 0.0;
        for i in 0..n {
            let s = (i as f64 + 0.5) * ds;
            if path.curvature_at(s) != 0.0 {
                let c = self
                    .world
                    .point_clearance_bound(path.sample(s).position(), room);
                sum += ds * (1.0 - c / room).max(0.0);
            }
        }
        weight * sum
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
        let result = self.plan_layers(object, target, robot);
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

    fn plan_layers(
        &self,
        object: Pose2,
        target: Target,
        robot: Option<Pose2>,
    ) -> Result<ManipulationPlan, Error> {
        let began = Deadline::start(self.config.deadline);
        let object = object.validated()?;
        let b = self.world.bounds();
        let inside = |p: Vector2<f64>| p.x > b[0] && p.x < b[2] && p.y > b[1] && p.y < b[3];
        let position = [object.x, object.y];
        if !inside(object.position()) {
            return Err(Error::StartInvalid(Placement::OutsideMap {
                position,
                bounds: b,
            }));
        }
        if self.world.collides(&self.object, object) {
            let blocker = self
                .world
                .what_collides(&self.object, object)
                .unwrap_or(Blocker::MapEdge);
            return Err(Error::StartInvalid(Placement::InCollision {
                position,
                blocker,
            }));
        }
        self.check_target(target)?;
        let goal = target.position();
        #[cfg(feature = "tracing")]
        let timer = Instant::now(); // for the log only: never decides anything
        let asked = self.asked_from(object.position());
        let (path, tree, iterations) = self.rrt_star(object.position(), goal, &asked, began)?;
        let waypoints = self.shortcut(&path, &asked);
        #[cfg(feature = "tracing")]
        tracing::debug!(
            iterations,
            nodes = tree.len() + 1,
            waypoints = waypoints.len(),
            elapsed_us = timer.elapsed().as_micros() as u64,
            "RRT* path (layer 1)"
        );
        #[cfg(feature = "tracing")]
        let timer = Instant::now();
        // Centred contacts first; off-centre ones too where the centred search has no plan
        // (not where it ran out of budget or time: a larger search would too).
        let centred: Vec<usize> = (0..self.modes.len())
            .filter(|&m| self.modes[m].lateral() == 0.0)
            .collect();
        let all: Vec<usize> = (0..self.modes.len()).collect();
        let (actions, length, side_changes) =
            match self.search(object, target, &waypoints, robot, began, &centred) {
                Err(Error::NoPlan(NoPlan::NoSideSequence { .. } | NoPlan::NoStartingSide))
                    if all.len() > centred.len() =>
                {
                    self.search(object, target, &waypoints, robot, began, &all)?
                }
                result => result?,
            };
        #[cfg(feature = "tracing")]
        tracing::debug!(
            actions = actions.len(),
            sides = ?actions.iter().map(|a| a.side).collect::<Vec<_>>(),
            side_changes,
            elapsed_us = timer.elapsed().as_micros() as u64,
            "A* pushes (layer 2)"
        );
        Ok(ManipulationPlan {
            actions,
            object_path: waypoints,
            tree,
            length,
            side_changes,
            iterations,
        })
    }

    /// The clearance asked of the object's centre along its path from `start`.
    fn asked_from(&self, start: Vector2<f64>) -> AskedClearance {
        let full = self.config.clearance;
        let ramp = self.config.start_clearance_ramp;
        let from = match ramp {
            Some(_) => (self.world.point_clearance_within(start, full) - 0.01).clamp(0.0, full),
            None => full,
        };
        AskedClearance {
            start,
            from,
            ramp: ramp.unwrap_or(0.0),
            full,
        }
    }

    /// A lower bound on the clearance along the segment `a`–`b`, or `None` once it falls
    /// below what `asked` asks: clearance is 1-Lipschitz, so between samples `h` apart it
    /// can drop at most `h/2` below the smaller sampled value (and the asked clearance rise
    /// at most `ramp·h/2`). Samples are 5 cm apart, on the clearance field's fast lower
    /// bound; where less than the full clearance is asked (near a tight start, where a few
    /// centimetres matter) they are 1 cm apart, on exact distances.
    fn edge_clearance(
        &self,
        a: Vector2<f64>,
        b: Vector2<f64>,
        asked: &AskedClearance,
    ) -> Option<f64> {
        let d = (b - a).norm();
        let tight = asked.at(a).min(asked.at(b)) < asked.full;
        let spacing = if tight { 0.01 } else { 0.05 };
        let n = (d / spacing).ceil().max(1.0) as usize;
        let slack = 0.5 * d / n as f64;
        let mut lowest = f64::INFINITY;
        // The cost saturates at 1 m of clearance: no need to look farther.
        let cap = asked.full.max(1.0) + slack;
        for i in 0..=n {
            let p = a + (b - a) * (i as f64 / n as f64);
            let c = self.clearance_at(p, cap, tight) - slack;
            if c < asked.at(p) + asked.ramp * slack {
                return None;
            }
            lowest = lowest.min(c);
        }
        Some(lowest)
    }

    /// The clearance at `p` up to `cap`: exact where `tight`, else the field's lower bound.
    fn clearance_at(&self, p: Vector2<f64>, cap: f64, tight: bool) -> f64 {
        if tight {
            self.world.point_clearance_within(p, cap)
        } else {
            self.world.point_clearance_bound(p, cap)
        }
    }

    fn edge_cost(&self, a: Vector2<f64>, b: Vector2<f64>, asked: &AskedClearance) -> Option<f64> {
        // An edge with no clearance at all (a tight start) still has a finite cost.
        let clear = self.edge_clearance(a, b, asked)?.max(1e-3);
        Some((b - a).norm() * (1.0 + self.config.clearance_weight / clear.min(1.0)))
    }

    #[allow(clippy::type_complexity)]
    fn rrt_star(
        &self,
        start: Vector2<f64>,
        goal: Vector2<f64>,
        asked: &AskedClearance,
        deadline: Deadline,
    ) -> Result<(Vec<Vector2<f64>>, Vec<(Vector2<f64>, Vector2<f64>)>, usize), Error> {
        let c = &self.config;
        let clearance = self.world.point_clearance_within(goal, c.clearance);
        if clearance < c.clearance {
            return Err(Error::TargetInvalid(Placement::TooLittleClearance {
                position: [goal.x, goal.y],
                clearance,
                required: c.clearance,
            }));
        }
        let mut rng = SplitMix64::new(c.seed);
        let b = self.world.bounds();
        let mut nodes: Vec<Vector2<f64>> = vec![start];
        let mut parent: Vec<usize> = vec![0];
        let mut children: Vec<Vec<usize>> = vec![Vec::new()];
        let mut cost: Vec<f64> = vec![0.0];
        let mut grid = PointTree::default();
        grid.insert(start, 0);
        let mut iterations = 0;
        let mut near = Vec::new();
        for it in 0..c.iterations {
            iterations = it + 1;
            if deadline.passed() {
                return Err(Error::NoPlan(NoPlan::PathDeadline {
                    iterations: it,
                    nodes: nodes.len(),
                }));
            }
            let sample = if rng.uniform() < c.goal_bias {
                goal
            } else {
                Vector2::new(
                    b[0] + rng.uniform() * (b[2] - b[0]),
                    b[1] + rng.uniform() * (b[3] - b[1]),
                )
            };
            let Some(near_i) = grid.nearest(sample) else {
                continue;
            };
            let near_d = (nodes[near_i] - sample).norm();
            if near_d < 1e-9 {
                continue;
            }
            let new = if near_d > c.step {
                nodes[near_i] + (sample - nodes[near_i]) * (c.step / near_d)
            } else {
                sample
            };
            let here = asked.at(new);
            if self.clearance_at(new, here, here < asked.full) < here {
                continue;
            }
            let n = nodes.len() as f64;
            let radius =
                (c.rewire_radius * (n.ln() / n).sqrt() * 3.0).clamp(c.step, c.rewire_radius);
            grid.within(new, radius, &mut near);
            let mut best: Option<(usize, f64)> = None;
            for &i in &near {
                if let Some(e) = self.edge_cost(nodes[i], new, asked) {
                    let total = cost[i] + e;
                    if best.is_none_or(|b| total < b.1) {
                        best = Some((i, total));
                    }
                }
            }
            let Some((p, total)) = best else { continue };
            let id = nodes.len();
            nodes.push(new);
            parent.push(p);
            children.push(Vec::new());
            children[p].push(id);
            cost.push(total);
            grid.insert(new, id);
            for &i in &near {
                if i == p || i == 0 {
                    continue;
                }
                if let Some(e) = self.edge_cost(new, nodes[i], asked) {
                    if total + e < cost[i] - 1e-12 {
                        let delta = total + e - cost[i];
                        let old = parent[i];
                        children[old].retain(|&k| k != i);
                        parent[i] = id;
                        children[id].push(i);
                        // Propagate the improvement to i's subtree.
                        let mut stack = vec![i];
                        while let Some(k) = stack.pop() {
                            cost[k] += delta;
                            stack.extend_from_slice(&children[k]);
                        }
                    }
                }
            }
        }
        // Re-evaluate the goal connection with the rewired costs.
        let mut best: Option<(usize, f64)> = None;
        grid.within(goal, c.step, &mut near);
        for &i in &near {
            if let Some(e) = self.edge_cost(nodes[i], goal, asked) {
                if best.is_none_or(|b| cost[i] + e < b.1) {
                    best = Some((i, cost[i] + e));
                }
            }
        }
        let Some((last, _)) = best else {
            let best_distance = grid
                .nearest(goal)
                .map_or(f64::INFINITY, |i| (nodes[i] - goal).norm());
            return Err(Error::NoPlan(NoPlan::PathBudget {
                iterations,
                nodes: nodes.len(),
                best_distance,
            }));
        };
        let mut path = vec![goal];
        let mut k = last;
        let mut guard = 0;
        while k != 0 && guard <= nodes.len() {
            path.push(nodes[k]);
            k = parent[k];
            guard += 1;
        }
        path.push(start);
        path.reverse();
        let tree = (1..nodes.len())
            .map(|i| (nodes[parent[i]], nodes[i]))
            .collect();
        Ok((path, tree, iterations))
    }

    /// Greedy shortcutting, then waypoints at most `4·step` apart.
    fn shortcut(&self, path: &[Vector2<f64>], asked: &AskedClearance) -> Vec<Vector2<f64>> {
        let mut out = vec![path[0]];
        let mut i = 0;
        while i + 1 < path.len() {
            let mut j = path.len() - 1;
            while j > i + 1 && self.edge_clearance(path[i], path[j], asked).is_none() {
                j -= 1;
            }
            out.push(path[j]);
            i = j;
        }
        let spacing = 4.0 * self.config.step;
        let mut dense = vec![out[0]];
        for w in out.windows(2) {
            let d = (w[1] - w[0]).norm();
            let n = (d / spacing).ceil().max(1.0) as usize;
            for k in 1..=n {
                dense.push(w[0] + (w[1] - w[0]) * (k as f64 / n as f64));
            }
        }
        dense
    }

    fn robot_at(&self, object_position: Vector2<f64>, heading: f64, m: usize) -> Pose2 {
        self.contact(m).model().robot_pose(Pose2 {
            x: object_position.x,
            y: object_position.y,
            theta: normalize_angle(heading),
        })
    }

    /// Can the robot alone reach full contact in mode `to` with the object at `object`?
    /// The tree's AlignWithSide! drives to the same approach pose.
    fn can_reposition(&self, object: Pose2, to: usize) -> bool {
        self.config
            .reposition
            .approach_pose(self.contact(to), object, &self.world, &self.robot)
            .is_some()
    }

    /// Whether mode `to` can be taken up: by a robot at `robot` driving there, or, with no
    /// robot given, from a free approach pose (a robot's path to one implies it is free).
    fn reaches_side(&self, object: Pose2, to: usize, robot: Option<Pose2>) -> bool {
        match robot {
            Some(r) => self.robot_reaches(object, to, r),
            None => self.can_reposition(object, to),
        }
    }

    /// Whether a robot at `robot` can drive alone to the approach pose of mode `to`.
    fn robot_reaches(&self, object: Pose2, to: usize, robot: Pose2) -> bool {
        let r = &self.config.reposition;
        let Ok(outline) = self.contact(to).shape().outline_at(object) else {
            return false;
        };
        r.approach_poses(self.contact(to), object, &self.world, &self.robot)
            .into_iter()
            .any(|approach| {
                crate::robot_path(
                    &self.world,
                    &self.robot,
                    Some(&outline),
                    robot,
                    crate::RobotGoal::Pose(approach),
                    &r.motion,
                )
                .is_ok()
            })
    }

    #[allow(clippy::type_complexity)]
    fn search(
        &self,
        object: Pose2,
        target: Target,
        waypoints: &[Vector2<f64>],
        robot: Option<Pose2>,
        deadline: Deadline,
        modes: &[usize],
    ) -> Result<(Vec<PushAction>, f64, usize), Error> {
        let c = &self.config;
        let last = waypoints.len() - 1;
        let goal = waypoints[last];
        let direction = |i: usize| -> f64 {
            let (a, b) = if i == 0 {
                (waypoints[0], waypoints[1.min(last)])
            } else if i == last {
                (waypoints[last - 1], waypoints[last])
            } else {
                (waypoints[i - 1], waypoints[i + 1])
            };
            (b.y - a.y).atan2(b.x - a.x)
        };
        let side_angle = |s: usize| self.contact(s).heading_offset();
        let mut nodes: Vec<SearchNode> = Vec::new();
        let mut heap = BinaryHeap::new();
        let mut best: HashMap<(usize, usize, i64), f64> = HashMap::new();
        let key = |w: usize, s: usize, h: f64| (w, s, (normalize_angle(h) * 1e4).round() as i64);
        let h = |w: usize| (waypoints[w] - goal).norm();
        // 0, +s, −s, +2s, −2s, …
        let offset = |k: usize| {
            let m = k.div_ceil(2) as f64 * c.heading_spread;
            if k % 2 == 1 {
                m
            } else {
                -m
            }
        };
        for &s in modes {
            let heading = object.theta + side_angle(s);
            if !self.reaches_side(object, s, robot) {
                continue;
            }
            let id = nodes.len();
            nodes.push(SearchNode {
                waypoint: 0,
                mode: s,
                heading,
                parent: None,
                path: None,
                cost: c.side_change_cost,
            });
            best.insert(key(0, s, heading), c.side_change_cost);
            heap.push(State {
                cost: c.side_change_cost,
                priority: c.side_change_cost + h(0),
                id,
            });
        }
        if heap.is_empty() {
            return Err(Error::NoPlan(NoPlan::NoStartingSide));
        }
        let mut found = None;
        let mut expansions = 0usize;
        let mut furthest = 0usize;
        while let Some(State { cost, id, .. }) = heap.pop() {
            expansions += 1;
            if expansions > c.max_expansions {
                return Err(Error::NoPlan(NoPlan::SearchBudget {
                    expansions: c.max_expansions,
                    reached_waypoint: furthest,
                    waypoints: waypoints.len(),
                    reached: [waypoints[furthest].x, waypoints[furthest].y],
                }));
            }
            if deadline.passed() {
                return Err(Error::NoPlan(NoPlan::SearchDeadline { expansions }));
            }
            let node = nodes[id];
            if cost > node.cost + 1e-12 {
                continue;
            }
            furthest = furthest.max(node.waypoint);
            if node.waypoint == last {
                found = Some(id);
                break;
            }
            let start_pose = self.robot_at(waypoints[node.waypoint], node.heading, node.mode);
            // Push along the same side to a later waypoint.
            #[allow(clippy::needless_range_loop)] // j is also the new node's waypoint
            for j in node.waypoint + 1..=(node.waypoint + c.lookahead).min(last) {
                // At a position target any heading will do: also try arriving along the
                // chord from here and with the heading we have (short final hops).
                let here = waypoints[node.waypoint];
                let chord = (waypoints[j].y - here.y).atan2(waypoints[j].x - here.x);
                let free_end = j == last && matches!(target, Target::Position(_));
                let candidates = c.extra_headings + 1 + if free_end { 2 } else { 0 };
                for extra in 0..candidates {
                    let end_heading = match (j == last, target) {
                        (true, Target::Pose(_)) if extra > 0 => continue,
                        (true, Target::Pose(p)) => p.theta + side_angle(node.mode),
                        _ if extra == c.extra_headings + 1 => chord,
                        _ if extra == c.extra_headings + 2 => node.heading,
                        _ => direction(j) + offset(extra),
                    };
                    let end_pose = self.robot_at(waypoints[j], end_heading, node.mode);
                    let Ok(path) = DubinsPath::shortest(start_pose, end_pose, self.radius) else {
                        continue;
                    };
                    // The turning cost is never negative: a state already reached for
                    // less than the length alone needs no look at the clearance.
                    let k = key(j, node.mode, end_heading);
                    let beaten = |total: f64| best.get(&k).is_some_and(|&b| b <= total);
                    if beaten(cost + path.length()) {
                        continue;
                    }
                    let total = cost + path.length() + self.narrow_turning(&path);
                    if beaten(total) {
                        continue;
                    }
                    if self.push_collides(node.mode, &path) {
                        continue;
                    }
                    best.insert(k, total);
                    let nid = nodes.len();
                    nodes.push(SearchNode {
                        waypoint: j,
                        mode: node.mode,
                        heading: end_heading,
                        parent: Some(id),
                        path: Some(path),
                        cost: total,
                    });
                    heap.push(State {
                        cost: total,
                        priority: total + h(j),
                        id: nid,
                    });
                }
            }
            // Change sides here: the object keeps its orientation, the robot repositions.
            if node.path.is_some() {
                let object_heading = node.heading - side_angle(node.mode);
                let here = waypoints[node.waypoint];
                let object_pose = Pose2 {
                    x: here.x,
                    y: here.y,
                    theta: normalize_angle(object_heading),
                };
                for &s in modes {
                    if s == node.mode {
                        continue;
                    }
                    let heading = object_heading + side_angle(s);
                    let total = cost + c.side_change_cost;
                    let k = key(node.waypoint, s, heading);
                    if best.get(&k).is_some_and(|&b| b <= total) {
                        continue;
                    }
                    if !self.can_reposition(object_pose, s) {
                        continue;
                    }
                    best.insert(k, total);
                    let nid = nodes.len();
                    nodes.push(SearchNode {
                        waypoint: node.waypoint,
                        mode: s,
                        heading,
                        parent: Some(id),
                        path: None,
                        cost: total,
                    });
                    heap.push(State {
                        cost: total,
                        priority: total + h(node.waypoint),
                        id: nid,
                    });
                }
            }
        }
        let Some(end) = found else {
            return Err(Error::NoPlan(NoPlan::NoSideSequence {
                radius: self.radius,
                min_radius: self
                    .contacts
                    .iter()
                    .flatten()
                    .map(SideContact::min_radius)
                    .fold(0.0, f64::max),
                reached_waypoint: furthest,
                waypoints: waypoints.len(),
                reached: [waypoints[furthest].x, waypoints[furthest].y],
            }));
        };
        // Walk back: (mode, path) segments in order.
        let mut segments: Vec<(usize, DubinsPath)> = Vec::new();
        let mut k = Some(end);
        while let Some(i) = k {
            if let Some(p) = nodes[i].path {
                segments.push((nodes[i].mode, p));
            }
            k = nodes[i].parent;
        }
        segments.reverse();
        let mut actions: Vec<PushAction> = Vec::new();
        let mut length = 0.0;
        let mut i = 0;
        while i < segments.len() {
            let mode = segments[i].0;
            let mut run = vec![segments[i].1];
            while i + 1 < segments.len() && segments[i + 1].0 == mode {
                i += 1;
                run.push(segments[i].1);
            }
            i += 1;
            length += run.iter().map(|p| p.length()).sum::<f64>();
            actions.push(self.action(mode, self.timed(&run, mode)?));
        }
        let changes = actions.len().saturating_sub(1);
        Ok((actions, length, changes))
    }

    /// Samples robot paths at the pushing speed into a timed reference of pushing states.
    fn timed(&self, paths: &[DubinsPath], m: usize) -> Result<ReferenceTrajectory, Error> {
        let c = &self.config;
        let ds = c.push_speed * c.sample_time;
        let model = self.contact(m).model();
        let total: f64 = paths.iter().map(|p| p.length() / ds + 2.0).sum();
        if total.is_nan() || total > MAX_REFERENCE_SAMPLES as f64 {
            return Err(Error::TooLarge {
                what: "pushing reference (samples)",
                size: total,
                limit: MAX_REFERENCE_SAMPLES,
            });
        }
        let mut samples = Vec::with_capacity(total as usize);
        let mut t = 0.0;
        for (n, path) in paths.iter().enumerate() {
            let length = path.length();
            let steps = (length / ds).floor() as usize;
            let first = if n == 0 { 0 } else { 1 };
            for k in first..=steps {
                let s = k as f64 * ds;
                let robot = path.sample(s);
                let kappa = path.curvature_at(s);
                samples.push(ReferenceSample {
                    t,
                    state: model.object_state(robot),
                    u: Unicycle::new(c.push_speed, c.push_speed * kappa),
                });
                t += c.sample_time;
            }
            if length - steps as f64 * ds > 1e-9 {
                let robot = path.end();
                samples.push(ReferenceSample {
                    t: t - c.sample_time + (length - steps as f64 * ds) / c.push_speed,
                    state: model.object_state(robot),
                    u: Unicycle::new(c.push_speed, 0.0),
                });
                t = samples.last().map_or(t, |s| s.t) + c.sample_time;
            }
        }
        if let Some(last) = samples.last_mut() {
            last.u = Unicycle::STOP;
        }
        Ok(ReferenceTrajectory::new(samples, self.contact(m).side())?)
    }
}

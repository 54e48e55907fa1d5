//! Robot-alone motion among obstacles: the paths of the repositioning moves (move away,
//! align with a side), with the object treated as one more obstacle.
//!
//! A differential-drive robot turns in place, so a lattice over (x, y, θ) with straight
//! moves and turns in place covers everything it can do: A* over a lattice anchored at the
//! start pose (so that driving straight on or backing straight off is a lattice move),
//! cells `resolution` apart, eight headings 45° apart, each move's footprint checked every
//! `check_step` along it (not only at its ends). Eight headings suffice because the turns
//! are in place: the heading set shapes the path, not what it can reach. A goal pose is
//! joined from a nearby lattice node by a turn, a straight leg and a final turn, each
//! checked the same way.
//!
//! The clearance kept is `margin`, for the tracking error of the pose controller. A robot
//! that starts (or must end) closer than that, in contact with the object or beside a
//! wall, may stay as close near there: the clearance asked of a pose is the start's (and
//! the goal's) within `hold` of it, then ramps up at `ramp` metres per metre farther away,
//! so the robot must leave the tight spot rather than slide along it. The hold lets a robot
//! parked parallel to a wall, whose turns in place would sweep nearer, drive out along it.

use crate::open_list::Open;
use crate::{CollisionWorld, Error, Footprint, NoPlan};
use push_mechanics::{normalize_angle, ConvexPolygon, Pose2, Vector2};
use serde::{Deserialize, Serialize};
use std::collections::{BinaryHeap, HashMap};
use std::f64::consts::FRAC_PI_4;

/// Settings of the robot-alone motion planner (SI units).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct RobotMotionConfig {
    /// Lattice spacing (m): 0.05.
    pub resolution: f64,
    /// Clearance from obstacles and the object (m): 0.02, about the pose controller's
    /// tracking error off a leg (under 2.5 cm in push-mpc's tests; a larger margin leaves
    /// a robot parked near a wall no way out).
    pub margin: f64,
    /// Near a start or goal closer than `margin`, the clearance asked is its own within
    /// this distance of it (m): 0.05, one lattice step.
    pub hold: f64,
    /// …and beyond, grows by this much per metre farther away: 0.5.
    pub ramp: f64,
    /// Backing up costs this many times driving forwards: 1.5 (the robot sees less behind).
    pub reverse_cost: f64,
    /// A turn in place costs this many metres per radian: 0.1.
    pub turn_cost: f64,
    /// Footprint checks along a move, every this many metres (a turn: this much at the
    /// footprint's radius): 0.01.
    pub check_step: f64,
    /// Most A* expansions for one path (a count: a seeded run is the same on any machine):
    /// 40,000.
    pub max_expansions: usize,
}

impl Default for RobotMotionConfig {
    fn default() -> Self {
        RobotMotionConfig {
            resolution: 0.05,
            margin: 0.02,
            hold: 0.05,
            ramp: 0.5,
            reverse_cost: 1.5,
            turn_cost: 0.1,
            check_step: 0.01,
            max_expansions: 40_000,
        }
    }
}

impl RobotMotionConfig {
    /// Checks every setting.
    pub fn validate(&self) -> Result<(), Error> {
        let bad = |field, problem| Err(Error::Config { field, problem });
        let within = |v: f64, lo: f64, hi: f64| v.is_finite() && v >= lo && v <= hi;
        if !within(self.resolution, 1e-3, 10.0) {
            return bad("reposition.motion.resolution", "must be in [0.001, 10] m");
        }
        if !within(self.margin, 0.0, 1.0) {
            return bad("reposition.motion.margin", "must be in [0, 1] m");
        }
        if !within(self.hold, 0.0, 10.0) {
            return bad("reposition.motion.hold", "must be in [0, 10] m");
        }
        if !within(self.ramp, 0.0, 10.0) {
            return bad("reposition.motion.ramp", "must be in [0, 10]");
        }
        if !within(self.reverse_cost, 1.0, 100.0) {
            return bad("reposition.motion.reverse_cost", "must be in [1, 100]");
        }
        if !within(self.turn_cost, 0.0, 100.0) {
            return bad("reposition.motion.turn_cost", "must be in [0, 100] m/rad");
        }
        // At most 100 checks per move, so that a search's effort is bounded by its budget:
        // max_expansions × 8 moves × 100 footprint checks.
        if !within(self.check_step, self.resolution / 100.0, self.resolution) {
            return bad(
                "reposition.motion.check_step",
                "must be in [resolution / 100, resolution]",
            );
        }
        if !(1..=10_000_000).contains(&self.max_expansions) {
            return bad("reposition.motion.max_expansions", "must be in 1..=10⁷");
        }
        Ok(())
    }
}

/// Where a robot-alone path goes (world frame).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum RobotGoal {
    /// This pose.
    Pose(Pose2),
    /// Anywhere at least `distance` from `point` (MoveAway!: clear of the object).
    AwayFrom {
        /// The point to get away from.
        point: Vector2<f64>,
        /// How far (m).
        distance: f64,
    },
}

/// A lattice node: cell (i, j) in the start's frame, heading index k (start heading + k·45°).
type Node = (i32, i32, u8);

/// One motion of the robot: a turn in place or a straight leg (forwards or backwards).
#[derive(Debug, Clone, Copy)]
enum Motion {
    Turn { at: Pose2, to: f64 },
    Straight { from: Pose2, to: Vector2<f64> },
}

/// The robot-alone motion planner for one query: `world` with the object (if any) added as
/// an obstacle, the robot's footprint, and the clearance asked along the way.
struct Query<'a> {
    world: CollisionWorld,
    robot: &'a Footprint,
    config: &'a RobotMotionConfig,
    /// Where the clearance may be less than `margin`, with the clearance there.
    tight: Vec<(Vector2<f64>, f64)>,
}

impl Query<'_> {
    /// The clearance asked of `pose`.
    fn asked(&self, p: Vector2<f64>) -> f64 {
        self.tight
            .iter()
            .map(|(at, c)| c + self.config.ramp * ((p - at).norm() - self.config.hold).max(0.0))
            .fold(self.config.margin, f64::min)
            // Never deeper than 1 mm into what the robot already touches.
            - 1e-3
    }

    fn free(&self, pose: Pose2) -> bool {
        let asked = self.asked(pose.position());
        self.world.separation(self.robot, pose, asked) >= asked
    }

    /// Whether `m` is free all along, checked every `check_step`.
    fn motion_free(&self, m: Motion) -> bool {
        let step = self.config.check_step;
        match m {
            Motion::Turn { at, to } => {
                let sweep = normalize_angle(to - at.theta);
                let n = (sweep.abs() * self.robot.radius() / step).ceil().max(1.0) as usize;
                (1..=n).all(|i| {
                    let theta = at.theta + sweep * i as f64 / n as f64;
                    self.free(Pose2 { theta, ..at })
                })
            }
            Motion::Straight { from, to } => {
                let d = to - from.position();
                let n = (d.norm() / step).ceil().max(1.0) as usize;
                (1..=n).all(|i| {
                    let p = from.position() + d * (i as f64 / n as f64);
                    self.free(Pose2 {
                        x: p.x,
                        y: p.y,
                        theta: from.theta,
                    })
                })
            }
        }
    }

    fn cost(&self, m: Motion) -> f64 {
        let c = self.config;
        match m {
            Motion::Turn { at, to } => c.turn_cost * normalize_angle(to - at.theta).abs(),
            Motion::Straight { from, to } => {
                let d = to - from.position();
                let forwards = d.x * from.theta.cos() + d.y * from.theta.sin() >= 0.0;
                d.norm() * if forwards { 1.0 } else { c.reverse_cost }
            }
        }
    }

    /// Joining `goal` from `at`: turn to face it (forwards or backwards, the cheaper that
    /// is free), drive there, turn to its heading; its cost and motions. `None` if neither
    /// is free.
    fn join(&self, at: Pose2, goal: Pose2) -> Option<(f64, Vec<Motion>)> {
        let d = goal.position() - at.position();
        let mut best: Option<(f64, Vec<Motion>)> = None;
        let bearing = d.y.atan2(d.x);
        let headings: &[f64] = if d.norm() < 1e-9 {
            &[]
        } else {
            &[bearing, bearing + std::f64::consts::PI]
        };
        let mut candidates: Vec<Vec<Motion>> = headings
            .iter()
            .map(|&h| {
                let h = normalize_angle(h);
                let turned = Pose2 { theta: h, ..at };
                vec![
                    Motion::Turn { at, to: h },
                    Motion::Straight {
                        from: turned,
                        to: goal.position(),
                    },
                    Motion::Turn {
                        at: Pose2 { theta: h, ..goal },
                        to: goal.theta,
                    },
                ]
            })
            .collect();
        if headings.is_empty() {
            candidates.push(vec![Motion::Turn { at, to: goal.theta }]);
        }
        for motions in candidates {
            let cost: f64 = motions.iter().map(|m| self.cost(*m)).sum();
            if best.as_ref().is_some_and(|(b, _)| *b <= cost) {
                continue;
            }
            if motions.iter().all(|m| self.motion_free(*m)) {
                best = Some((cost, motions));
            }
        }
        best
    }
}

/// A collision-free path for the robot alone (footprint `robot`, from `start`, world frame)
/// to `goal`, among `world`'s obstacles and `object` (world frame; `None`: no object), as
/// the poses that end each straight leg or turn: each pose's heading is the robot's while
/// it drives to that pose (forwards if the pose lies ahead, backwards if behind), so that a
/// follower that turns in place to each pose's heading before driving to it stays on the
/// checked path. The last pose is the goal (or, away from a point, the first lattice pose
/// far enough). Fails with [`NoPlan::RobotPath`] when no path exists within
/// `max_expansions` (with 0 expansions: the goal pose itself is not free).
///
/// ```
/// use push_planner::{robot_path, CollisionWorld, Footprint, RobotGoal, RobotMotionConfig};
/// use push_mechanics::{ConvexPolygon, Pose2, PusherGeometry};
/// let mut world = CollisionWorld::new(-2.0, -2.0, 2.0, 2.0).unwrap();
/// // A wall between start and goal, open at its top end.
/// world.add_obstacle(ConvexPolygon::rectangle(-0.05, -2.0, 0.05, 0.8).unwrap()).unwrap();
/// let robot = Footprint::robot(&PusherGeometry::turtlebot3_burger()).unwrap();
/// let start = Pose2::new(-0.6, 0.0, 0.0).unwrap();
/// let goal = Pose2::new(0.6, 0.0, 0.0).unwrap();
/// let path = robot_path(&world, &robot, None, start, RobotGoal::Pose(goal), &RobotMotionConfig::default()).unwrap();
/// assert_eq!(*path.last().unwrap(), goal);
/// assert!(path.iter().any(|p| p.y > 0.8), "round the wall's end");
/// ```
pub fn robot_path(
    world: &CollisionWorld,
    robot: &Footprint,
    object: Option<&ConvexPolygon>,
    start: Pose2,
    goal: RobotGoal,
    config: &RobotMotionConfig,
) -> Result<Vec<Pose2>, Error> {
    config.validate()?;
    let start = start.validated()?;
    let goal = match goal {
        RobotGoal::Pose(p) => RobotGoal::Pose(p.validated()?),
        RobotGoal::AwayFrom { point, distance } => {
            if !(point.iter().all(|v| v.is_finite()) && distance.is_finite() && distance >= 0.0) {
                return Err(Error::Config {
                    field: "robot goal",
                    problem: "point must be finite and distance ≥ 0",
                });
            }
            goal
        }
    };
    let mut with_object = world.clone();
    if let Some(o) = object {
        with_object.add_obstacle(o.clone())?;
    }
    let mut query = Query {
        world: with_object,
        robot,
        config,
        tight: Vec::new(),
    };
    let c = query.world.separation(robot, start, config.margin);
    if c < config.margin {
        query.tight.push((start.position(), c));
    }
    if let RobotGoal::Pose(g) = goal {
        // A goal in collision is no goal: the start may be stuck, the end may not.
        let c = query.world.separation(robot, g, config.margin);
        if c <= 0.0 {
            return Err(NoPlan::RobotPath {
                expansions: 0,
                closest: start.distance(g),
            }
            .into());
        }
        if c < config.margin {
            query.tight.push((g.position(), c));
        }
    }
    let r = config.resolution;
    let (s, c) = start.theta.sin_cos();
    let pose_of = |(i, j, k): Node| {
        let (x, y) = (r * i as f64, r * j as f64);
        Pose2 {
            x: start.x + c * x - s * y,
            y: start.y + s * x + c * y,
            theta: normalize_angle(start.theta + FRAC_PI_4 * k as f64),
        }
    };
    let heuristic = |p: Pose2| match goal {
        RobotGoal::Pose(g) => (g.position() - p.position()).norm(),
        RobotGoal::AwayFrom { point, distance } => {
            (distance - (p.position() - point).norm()).max(0.0)
        }
    };
    // A node within this of a goal pose tries to join it directly.
    let join_within = 2.5 * r;
    let mut came_from: HashMap<Node, (Node, Motion)> = HashMap::new();
    let mut best_cost: HashMap<Node, f64> = HashMap::new();
    let mut open = BinaryHeap::new();
    let origin: Node = (0, 0, 0);
    best_cost.insert(origin, 0.0);
    open.push(Open {
        priority: heuristic(start),
        cost: 0.0,
        key: origin,
    });
    let mut expansions = 0;
    let mut closest = heuristic(start);
    // The cheapest complete path found so far: its cost, last lattice node and the motions
    // that join the goal from there.
    let mut done: Option<(f64, Node, Vec<Motion>)> = None;
    while let Some(Open {
        cost,
        key: node,
        priority,
    }) = open.pop()
    {
        if done.as_ref().is_some_and(|(c, _, _)| *c <= priority) {
            break;
        }
        if best_cost.get(&node).is_some_and(|&b| b < cost) {
            continue;
        }
        if expansions >= config.max_expansions {
            break;
        }
        expansions += 1;
        let at = pose_of(node);
        closest = closest.min(heuristic(at));
        match goal {
            RobotGoal::AwayFrom { point, distance } => {
                if (at.position() - point).norm() >= distance {
                    done = Some((cost, node, Vec::new()));
                    break;
                }
            }
            RobotGoal::Pose(g) => {
                if (g.position() - at.position()).norm() <= join_within {
                    if let Some((extra, join)) = query.join(at, g) {
                        if done.as_ref().is_none_or(|(c, _, _)| cost + extra < *c) {
                            done = Some((cost + extra, node, join));
                        }
                    }
                }
            }
        }
        let (i, j, k) = node;
        // Step along heading k on the lattice: axis steps for even k, diagonals for odd.
        const STEPS: [(i32, i32); 8] = [
            (1, 0),
            (1, 1),
            (0, 1),
            (-1, 1),
            (-1, 0),
            (-1, -1),
            (0, -1),
            (1, -1),
        ];
        let (di, dj) = STEPS[k as usize];
        let mut successors = vec![
            (i + di, j + dj, k),
            (i - di, j - dj, k),
            (i, j, (k + 1) % 8),
            (i, j, (k + 7) % 8),
        ];
        successors.retain(|n| n.0.abs() < 1 << 20 && n.1.abs() < 1 << 20);
        for next in successors {
            let to = pose_of(next);
            let motion = if next.2 == k {
                Motion::Straight {
                    from: at,
                    to: to.position(),
                }
            } else {
                Motion::Turn { at, to: to.theta }
            };
            let c = cost + query.cost(motion);
            if best_cost.get(&next).is_some_and(|&b| b <= c) {
                continue;
            }
            if !query.motion_free(motion) {
                continue;
            }
            best_cost.insert(next, c);
            came_from.insert(next, (node, motion));
            open.push(Open {
                priority: c + heuristic(to),
                cost: c,
                key: next,
            });
        }
    }
    let Some((_, last, join)) = done else {
        return Err(NoPlan::RobotPath {
            expansions,
            closest,
        }
        .into());
    };
    let mut motions = Vec::new();
    let mut n = last;
    while let Some(&(parent, m)) = came_from.get(&n) {
        motions.push(m);
        n = parent;
    }
    motions.reverse();
    motions.extend(join);
    Ok(waypoints(start, &motions, goal))
}

/// The poses ending each leg or turn of `motions`, runs of one kind merged: turns in
/// place, or straight legs with one heading driven one way.
fn waypoints(start: Pose2, motions: &[Motion], goal: RobotGoal) -> Vec<Pose2> {
    let mut out: Vec<Pose2> = Vec::new();
    // The kind of the motion that ended the last waypoint: (straight, forwards).
    let mut previous: Option<(bool, bool)> = None;
    for m in motions {
        let (end, kind) = match *m {
            Motion::Turn { at, to } => (Pose2 { theta: to, ..at }, (false, true)),
            Motion::Straight { from, to } => {
                let d = to - from.position();
                let forwards = d.x * from.theta.cos() + d.y * from.theta.sin() >= 0.0;
                (
                    Pose2 {
                        x: to.x,
                        y: to.y,
                        theta: from.theta,
                    },
                    (true, forwards),
                )
            }
        };
        let same_run = previous == Some(kind)
            && out
                .last()
                .is_some_and(|last| !kind.0 || last.theta == end.theta);
        match out.last_mut() {
            Some(last) if same_run => *last = end,
            _ => out.push(end),
        }
        previous = Some(kind);
    }
    // The goal exactly (the join ends on it, up to rounding).
    if let RobotGoal::Pose(g) = goal {
        match out.last_mut() {
            Some(last) if last.distance(g) < 1e-9 => *last = g,
            _ => out.push(g),
        }
    }
    if out.is_empty() {
        out.push(start);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use push_mechanics::PusherGeometry;

    fn robot() -> Footprint {
        Footprint::robot(&PusherGeometry::turtlebot3_burger()).unwrap()
    }

    /// Every leg of `path` from `start`, driven as a follower would (turn in place to the
    /// waypoint's heading, then straight to it), keeps `clear` from `world` and `object`.
    fn swept_clear(
        world: &CollisionWorld,
        object: Option<&ConvexPolygon>,
        start: Pose2,
        path: &[Pose2],
        clear: f64,
    ) -> bool {
        let mut w = world.clone();
        if let Some(o) = object {
            w.add_obstacle(o.clone()).unwrap();
        }
        let fp = robot();
        let mut at = start;
        for g in path {
            for i in 0..=50 {
                let f = i as f64 / 50.0;
                let turning = Pose2 {
                    theta: at.theta + normalize_angle(g.theta - at.theta) * f,
                    ..at
                };
                let p = at.position() + (g.position() - at.position()) * f;
                let driving = Pose2 {
                    x: p.x,
                    y: p.y,
                    theta: g.theta,
                };
                if w.separation(&fp, turning, clear) < clear
                    || w.separation(&fp, driving, clear) < clear
                {
                    return false;
                }
            }
            at = *g;
        }
        true
    }

    #[test]
    fn in_the_open_the_path_is_a_turn_a_leg_and_a_turn() {
        let world = CollisionWorld::new(-2.0, -2.0, 2.0, 2.0).unwrap();
        let start = Pose2::new(0.0, 0.0, 0.3).unwrap();
        let goal = Pose2::new(1.0, 0.5, -1.0).unwrap();
        let c = RobotMotionConfig::default();
        let path = robot_path(&world, &robot(), None, start, RobotGoal::Pose(goal), &c).unwrap();
        assert_eq!(*path.last().unwrap(), goal);
        assert!(path.len() <= 6, "{path:?}");
        let length: f64 = std::iter::once(start)
            .chain(path.iter().copied())
            .collect::<Vec<_>>()
            .windows(2)
            .map(|w| w[0].distance(w[1]))
            .sum();
        assert!(length < 1.0_f64.hypot(0.5) * 1.1, "{length}");
        assert!(swept_clear(&world, None, start, &path, 0.019));
    }

    #[test]
    fn regression_the_goal_join_is_waypoints_a_follower_drives_as_checked() {
        // The join from the last lattice node to an off-lattice goal used to be one waypoint,
        // the goal, left to the pose law: it swerved off the checked turn-leg-turn (in
        // MuJoCo, far enough to dither beside the goal). Now each waypoint is reached by a
        // turn in place or a straight leg along its own heading.
        let world = CollisionWorld::new(-2.0, -2.0, 2.0, 2.0).unwrap();
        let start = Pose2::new(0.0, 0.0, 0.3).unwrap();
        let c = RobotMotionConfig::default();
        for goal in [
            Pose2::new(1.0, 0.5, -1.0).unwrap(),
            Pose2::new(-0.43, 0.21, 2.5).unwrap(),
            Pose2::new(0.07, -0.61, 0.0).unwrap(),
        ] {
            let path =
                robot_path(&world, &robot(), None, start, RobotGoal::Pose(goal), &c).unwrap();
            assert_eq!(*path.last().unwrap(), goal);
            let mut at = start;
            for p in &path {
                let d = p.position() - at.position();
                let across = d.y * p.theta.cos() - d.x * p.theta.sin();
                assert!(
                    across.abs() < 1e-9,
                    "{at:?} → {p:?} is no leg along its heading"
                );
                at = *p;
            }
        }
    }

    #[test]
    fn regression_a_straight_run_is_one_leg_not_a_waypoint_per_cell() {
        // The merge of straight moves compared each move's direction with a zero-length
        // one (the sign of ±0): runs split at every 5 cm cell, and the follower, aiming at
        // the next waypoint, crawled at 4 cm/s.
        let world = CollisionWorld::new(-2.0, -2.0, 2.0, 2.0).unwrap();
        let c = RobotMotionConfig::default();
        for (start, goal) in [
            ((0.234, 0.445, 0.63), (-0.75, -0.6, 3.0)),
            ((0.0, 0.0, 0.0), (1.2, 0.0, 0.0)),
            ((0.0, 0.0, 0.3), (-1.0, 0.4, -1.0)),
        ] {
            let start = Pose2::new(start.0, start.1, start.2).unwrap();
            let goal = Pose2::new(goal.0, goal.1, goal.2).unwrap();
            let path =
                robot_path(&world, &robot(), None, start, RobotGoal::Pose(goal), &c).unwrap();
            let mut at = start;
            let mut previous_leg: Option<f64> = None;
            for p in &path {
                let moved = p.distance(at) > 1e-9;
                if moved {
                    assert!(previous_leg != Some(p.theta), "split leg: {path:?}");
                }
                previous_leg = moved.then_some(p.theta);
                at = *p;
            }
            assert!(path.len() <= 8, "{path:?}");
        }
    }

    #[test]
    fn round_the_object_never_through_it() {
        // The robot faces the object's side and must reach the opposite side.
        let world = CollisionWorld::new(-2.0, -2.0, 2.0, 2.0).unwrap();
        let object = ConvexPolygon::rectangle(-0.045, -0.045, 0.045, 0.045).unwrap();
        let start = Pose2::new(-0.35, 0.0, 0.0).unwrap();
        let goal = Pose2::new(0.35, 0.0, std::f64::consts::PI).unwrap();
        let c = RobotMotionConfig::default();
        let path = robot_path(
            &world,
            &robot(),
            Some(&object),
            start,
            RobotGoal::Pose(goal),
            &c,
        )
        .unwrap();
        assert!(
            swept_clear(&world, Some(&object), start, &path, 0.019),
            "{path:?}"
        );
        // Straight through would be 0.7 m; round it is longer.
        assert!(path.iter().any(|p| p.y.abs() > 0.15), "{path:?}");
    }

    #[test]
    fn from_contact_it_backs_straight_off_clear_of_the_wall_behind() {
        // In contact with the object (bumper touching it), a wall 0.25 m behind the axle:
        // it backs straight off, keeping clear of the wall.
        let mut world = CollisionWorld::new(-2.0, -2.0, 2.0, 2.0).unwrap();
        world
            .add_obstacle(ConvexPolygon::rectangle(-1.0, -1.0, -0.40, 1.0).unwrap())
            .unwrap();
        let object = ConvexPolygon::rectangle(0.0, -0.045, 0.09, 0.045).unwrap();
        let bumper = PusherGeometry::turtlebot3_burger().bumper_x();
        let start = Pose2::new(-bumper, 0.0, 0.0).unwrap();
        let c = RobotMotionConfig::default();
        let away = RobotGoal::AwayFrom {
            point: Vector2::new(0.045, 0.0),
            distance: 0.30,
        };
        let path = robot_path(&world, &robot(), Some(&object), start, away, &c).unwrap();
        let end = path.last().unwrap();
        assert!((end.position() - Vector2::new(0.045, 0.0)).norm() >= 0.30);
        // The first leg backs straight off (no turn while touching the object).
        assert_eq!(path[0].theta, start.theta, "{path:?}");
        assert!(path[0].x < start.x && path[0].y.abs() < 1e-9);
        assert!(swept_clear(&world, None, start, &path, 0.0), "{path:?}");
    }

    #[test]
    fn regression_a_robot_parked_parallel_in_a_slot_drives_out_along_it() {
        // Near-wall seed 27: AlignWithSide! left the robot 9 mm from a block's face, parallel
        // to it, where any turn in place swings its rear corners nearer. The clearance asked
        // grew as soon as it moved, so no first move was free and no side was reachable.
        // Here its rear half lies in a slot 9 mm wider than it on each side; driving 4.5 cm
        // forwards, at 9 mm, leaves the slot.
        let mut world = CollisionWorld::new(-2.0, -2.0, 2.0, 2.0).unwrap();
        for (y0, y1) in [(-1.0, -0.098), (0.098, 1.0)] {
            world
                .add_obstacle(ConvexPolygon::rectangle(-1.0, y0, -0.06, y1).unwrap())
                .unwrap();
        }
        let start = Pose2::new(0.0, 0.0, 0.0).unwrap();
        let goal = RobotGoal::Pose(Pose2::new(0.5, 0.4, 1.0).unwrap());
        let c = RobotMotionConfig::default();
        let path = robot_path(&world, &robot(), None, start, goal, &c).unwrap();
        assert!(path[0].theta == 0.0 && path[0].x > 0.04, "{path:?}");
        assert!(swept_clear(&world, None, start, &path, 0.008), "{path:?}");
        // Without the hold (the clearance asked grows from the first millimetre) it is stuck.
        let no_hold = RobotMotionConfig { hold: 0.0, ..c };
        assert!(robot_path(&world, &robot(), None, start, goal, &no_hold).is_err());
    }

    #[test]
    fn a_walled_in_goal_is_a_typed_failure_within_the_budget() {
        let mut world = CollisionWorld::new(-2.0, -2.0, 2.0, 2.0).unwrap();
        // A closed box round the goal.
        for r in [
            [0.5, 0.5, 1.5, 0.55],
            [0.5, 1.45, 1.5, 1.5],
            [0.5, 0.5, 0.55, 1.5],
            [1.45, 0.5, 1.5, 1.5],
        ] {
            world
                .add_obstacle(ConvexPolygon::rectangle(r[0], r[1], r[2], r[3]).unwrap())
                .unwrap();
        }
        let c = RobotMotionConfig {
            max_expansions: 2000,
            ..RobotMotionConfig::default()
        };
        let start = Pose2::new(-1.0, -1.0, 0.0).unwrap();
        let goal = RobotGoal::Pose(Pose2::new(1.0, 1.0, 0.0).unwrap());
        let e = robot_path(&world, &robot(), None, start, goal, &c).unwrap_err();
        assert!(
            matches!(e, Error::NoPlan(NoPlan::RobotPath { expansions: 2000, closest }) if closest > 0.3),
            "{e}"
        );
    }

    #[test]
    fn bad_settings_and_inputs_are_refused() {
        let world = CollisionWorld::new(-2.0, -2.0, 2.0, 2.0).unwrap();
        let start = Pose2::new(0.0, 0.0, 0.0).unwrap();
        let goal = RobotGoal::Pose(Pose2::new(1.0, 0.0, 0.0).unwrap());
        for bad in [
            RobotMotionConfig {
                resolution: 0.0,
                ..Default::default()
            },
            RobotMotionConfig {
                check_step: 1.0,
                ..Default::default()
            },
            RobotMotionConfig {
                margin: f64::NAN,
                ..Default::default()
            },
            RobotMotionConfig {
                max_expansions: 0,
                ..Default::default()
            },
            RobotMotionConfig {
                hold: -0.01,
                ..Default::default()
            },
        ] {
            assert!(robot_path(&world, &robot(), None, start, goal, &bad).is_err());
        }
        let away = RobotGoal::AwayFrom {
            point: Vector2::new(f64::NAN, 0.0),
            distance: 1.0,
        };
        let c = RobotMotionConfig::default();
        assert!(robot_path(&world, &robot(), None, start, away, &c).is_err());
        let nan = Pose2 {
            x: f64::NAN,
            ..start
        };
        assert!(robot_path(&world, &robot(), None, nan, goal, &c).is_err());
    }
}

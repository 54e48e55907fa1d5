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

mod config;

pub use config::RobotMotionConfig;

use crate::open_list::Open;
use crate::{CollisionWorld, Error, Footprint, NoPlan};
use push_mechanics::Validate;
use push_mechanics::{normalize_angle, ConvexPolygon, Pose2, Vector2};
use std::collections::{BinaryHeap, HashMap};
use std::f64::consts::FRAC_PI_4;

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
mod tests;

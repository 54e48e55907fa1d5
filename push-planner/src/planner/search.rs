//! The A* layer: pushes along the guide's waypoints, one contact per action.

use super::{Deadline, Planner, PushAction, Target};
use crate::open_list::Open;
use crate::{DubinsPath, Error, NoPlan};
use push_mechanics::{normalize_angle, Pose2, SideContact, Vector2};
use std::collections::{BinaryHeap, HashMap};

#[derive(Debug, Clone, Copy)]
struct SearchNode {
    waypoint: usize,
    mode: usize,
    heading: f64,
    parent: Option<usize>,
    path: Option<DubinsPath>,
    cost: f64,
}

impl Planner {
    /// The extra cost of `path`'s turning where the robot has little room
    /// ([`PlannerConfig::narrow_turn_weight`]): every 5 cm of arc whose robot position is
    /// `c` from obstacles, `c` below `narrow_room`, costs `weight · (1 − c/room)` times its
    /// length.
    /// The direction in which the clearance at `p` grows (rad), where `p` is nearer an
    /// obstacle than the path's clearance: the normal of the wall beside it, or the
    /// bisector of the corner.
    pub(super) fn away_from_obstacles(&self, p: Vector2<f64>) -> Option<f64> {
        let cap = self.config.clearance;
        let at = |dx: f64, dy: f64| {
            self.world
                .point_clearance_within(p + Vector2::new(dx, dy), 2.0 * cap)
        };
        if at(0.0, 0.0) >= cap {
            return None;
        }
        let e = 0.005;
        let g = Vector2::new(at(e, 0.0) - at(-e, 0.0), at(0.0, e) - at(0.0, -e));
        (g.norm() > 1e-6).then(|| g.y.atan2(g.x))
    }

    pub(super) fn narrow_turning(&self, path: &DubinsPath) -> f64 {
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

    #[allow(clippy::type_complexity)]
    pub(super) fn search(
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
        // At a position target the object may arrive at any heading: besides those along
        // the path, every eighth of a turn and, beside an obstacle, square to it.
        let free_ends: Vec<f64> = match target {
            Target::Position(_) => (0..8)
                .map(|k| k as f64 * std::f64::consts::FRAC_PI_4)
                .chain(self.square_to_obstacles(goal))
                .collect(),
            Target::Pose(_) => Vec::new(),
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
            heap.push(Open {
                priority: c.side_change_cost + h(0),
                cost: c.side_change_cost,
                key: id,
            });
        }
        if heap.is_empty() {
            return Err(Error::NoPlan(NoPlan::NoStartingSide));
        }
        let mut found = None;
        let mut expansions = 0usize;
        let mut furthest = 0usize;
        while let Some(Open { cost, key: id, .. }) = heap.pop() {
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
            for j in node.waypoint + 1..=(node.waypoint + c.lookahead_waypoints).min(last) {
                // At a position target any heading will do: also try arriving along the
                // chord from here and with the heading we have (short final hops).
                let here = waypoints[node.waypoint];
                let chord = (waypoints[j].y - here.y).atan2(waypoints[j].x - here.x);
                let free_end = j == last && matches!(target, Target::Position(_));
                let candidates =
                    c.extra_headings + 1 + if free_end { 2 + free_ends.len() } else { 0 };
                for extra in 0..candidates {
                    let end_heading = match (j == last, target) {
                        (true, Target::Pose(_)) if extra > 0 => continue,
                        (true, Target::Pose(p)) => p.theta + side_angle(node.mode),
                        _ if extra == c.extra_headings + 1 => chord,
                        _ if extra == c.extra_headings + 2 => node.heading,
                        _ if extra > c.extra_headings + 2 => {
                            free_ends[extra - c.extra_headings - 3]
                        }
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
                    if self.push_collides(node.mode, &path, j == last) {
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
                    heap.push(Open {
                        priority: total + h(j),
                        cost: total,
                        key: nid,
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
                    heap.push(Open {
                        priority: total + h(node.waypoint),
                        cost: total,
                        key: nid,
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
}

//! The A* layer: pushing states joined along the guide's waypoints, and off it by the
//! primitives' lattice steps where no join leaves; one contact and primitive per action.

use super::{Deadline, Planner, PushAction, Target};
use crate::open_list::Open;
use crate::{DubinsPath, Error, Footprint, NoPlan, PushMotion};
use push_mechanics::{normalize_angle, Pose2, SideContact, Vector2};
use std::collections::{BinaryHeap, HashMap};

/// A pushing state of the search: the object at a guide waypoint, or off the guide where a
/// lattice push ended, pushed in one contact mode.
#[derive(Debug, Clone, Copy)]
struct SearchNode {
    /// The guide waypoint the object stands on; `None` off the guide.
    waypoint: Option<usize>,
    /// The last waypoint reached: joins go to the ones after it.
    progress: usize,
    /// The object's centre (world frame).
    position: Vector2<f64>,
    mode: usize,
    /// The robot's heading (rad).
    heading: f64,
    /// Lattice pushing since the guide was left (m).
    off_guide: f64,
    parent: Option<usize>,
    path: Option<DubinsPath>,
    /// The mode and the index of its primitive that `path` pushed with (the mode is the
    /// parent's: a sliding turn ends in another).
    pushed: (usize, usize),
    cost: f64,
}

/// The closed set's cells: a waypoint, mode and heading (to 0.1 mrad), or off the guide a
/// cell of the lattice (half a step wide, half a step's turn in heading) and a mode.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
enum Cell {
    Waypoint(usize, usize, i64),
    Free(usize, i64, i64, i64),
}

impl Planner {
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

    /// Whether a lattice step of `footprint` along `path` collides: checked as a join is,
    /// except that a step starting within the guaranteed gap of an obstacle (a box beside
    /// a wall) is checked densely only if it ends farther from obstacles than it starts.
    /// A join from a tight start is one push that leaves it; lattice steps chain, and
    /// without this a plan could run along a wall inside the gap for the lattice's whole
    /// reach, closer than the controller tracks.
    fn lattice_step_collides(&self, footprint: &Footprint, path: &DubinsPath) -> bool {
        let sampling = self.config.sampling;
        match self.world.path_collision(footprint, path, sampling) {
            None => false,
            Some(s) if s == 0.0 && sampling.guaranteed_gap => {
                let gap = sampling.gap(footprint, path);
                let room = |q| self.world.separation(footprint, q, gap);
                room(path.end()) <= room(path.start())
                    || self.motion_collides(footprint, path, false)
            }
            Some(_) => true,
        }
    }

    /// The extra cost of `path`'s turning where the robot has little room
    /// (`PlannerConfig::narrow_turn_weight`): every 5 cm of arc whose robot position is `c`
    /// from obstacles, `c` below `narrow_room`, costs `weight · (1 − c/room)` times its
    /// length.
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

    /// The heading at which the robot, pushing in mode `m` from `from`, brings the object
    /// to `object_position` by one turn at the pushing radius and then a straight push:
    /// the free-heading end that leaves a tracker room to rejoin before the target (an
    /// end reached turning leaves none). Found by fixed-point steps, since where
    /// the robot must end depends on the heading it ends with; `None` where no turn and
    /// straight reach it.
    pub(super) fn straight_in(
        &self,
        from: Pose2,
        object_position: Vector2<f64>,
        m: usize,
    ) -> Option<f64> {
        let mut heading = (object_position.y - from.y).atan2(object_position.x - from.x);
        // Each step moves the heading by about b/d of the last (b: the contact's offset, d:
        // the distance to go), so a dozen settle it far below a sample's turn.
        for _ in 0..12 {
            let end = self.robot_at(object_position, heading, m).position();
            let next = DubinsPath::heading_to_point(from, end, self.radius)?;
            let settled = normalize_angle(next - heading).abs() < 1e-12;
            heading = next;
            if settled {
                break;
            }
        }
        Some(heading)
    }

    /// A* over pushing states from `object` to the guide's last waypoint, pushing with
    /// `modes`. Edges join a state to the waypoints ahead of it (each primitive's join, at
    /// a few headings), or change the contact where the robot can reposition. With
    /// `lattice`, a state no join leaves (and every state off the guide) also takes each
    /// primitive's lattice steps, with free end poses, up to
    /// [`PlannerConfig::lattice_reach`](super::PlannerConfig::lattice_reach) from where it
    /// left the guide: pushes along a wall before turning away from it; with `turns` also
    /// the primitives that end in another mode (sliding turns). The heuristic is the
    /// straight line to the target, or with `lattice` the guide's length still to go.
    #[allow(clippy::type_complexity, clippy::too_many_arguments)]
    pub(super) fn search(
        &self,
        object: Pose2,
        target: Target,
        waypoints: &[Vector2<f64>],
        robot: Option<Pose2>,
        deadline: Deadline,
        modes: &[usize],
        lattice: bool,
        turns: bool,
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
        // The guide's length from each waypoint to the last.
        let mut to_go = vec![0.0; waypoints.len()];
        for i in (0..last).rev() {
            to_go[i] = to_go[i + 1] + (waypoints[i + 1] - waypoints[i]).norm();
        }
        let h = |n: &SearchNode| -> f64 {
            match (lattice, n.waypoint) {
                (false, _) => (n.position - goal).norm(),
                (true, Some(w)) => to_go[w],
                (true, None) => {
                    let next = (n.progress + 1).min(last);
                    (n.position - waypoints[next]).norm() + to_go[next]
                }
            }
        };
        let side_angle = |s: usize| self.contact(s).heading_offset();
        let (cell_size, cell_turn) = (0.5 * c.lattice_step, 0.5 * c.lattice_step / self.radius);
        let cell = |n: &SearchNode| match n.waypoint {
            Some(w) => Cell::Waypoint(w, n.mode, (normalize_angle(n.heading) * 1e4).round() as i64),
            None => Cell::Free(
                n.mode,
                (n.position.x / cell_size).round() as i64,
                (n.position.y / cell_size).round() as i64,
                (normalize_angle(n.heading) / cell_turn).round() as i64,
            ),
        };
        let mut nodes: Vec<SearchNode> = Vec::new();
        let mut heap = BinaryHeap::new();
        let mut best: HashMap<Cell, f64> = HashMap::new();
        // Keeps `node` if it is the cheapest way to its cell so far.
        let open = |node: SearchNode,
                    nodes: &mut Vec<SearchNode>,
                    heap: &mut BinaryHeap<Open<usize>>,
                    best: &mut HashMap<Cell, f64>| {
            best.insert(cell(&node), node.cost);
            heap.push(Open {
                priority: node.cost + h(&node),
                cost: node.cost,
                key: nodes.len(),
            });
            nodes.push(node);
        };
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
            if !self.reaches_side(object, s, robot) {
                continue;
            }
            let node = SearchNode {
                waypoint: Some(0),
                progress: 0,
                position: object.position(),
                mode: s,
                heading: object.theta + side_angle(s),
                off_guide: 0.0,
                parent: None,
                path: None,
                pushed: (s, 0),
                cost: c.side_change_cost,
            };
            open(node, &mut nodes, &mut heap, &mut best);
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
            furthest = furthest.max(node.progress);
            if node.waypoint == Some(last) {
                found = Some(id);
                break;
            }
            let primitive = self.primitives[node.mode][0].as_ref();
            let start_pose = self.robot_at(node.position, node.heading, node.mode);
            let mut joined = false;
            // Push with the same contact to a later waypoint.
            #[allow(clippy::needless_range_loop)] // j is also the new node's waypoint
            for j in node.progress + 1..=(node.progress + c.lookahead_waypoints).min(last) {
                let mut ends: Vec<f64> = (0..=c.extra_headings)
                    .map(|extra| direction(j) + offset(extra))
                    .collect();
                match (j == last, target) {
                    (true, Target::Pose(p)) => ends = vec![p.theta + side_angle(node.mode)],
                    // At a position target any heading will do: also try arriving along
                    // the chord from here, with the heading we have (short final hops),
                    // the free ends, and straight in after one turn.
                    (true, Target::Position(_)) => {
                        let here = node.position;
                        ends.push((waypoints[j].y - here.y).atan2(waypoints[j].x - here.x));
                        ends.push(node.heading);
                        ends.extend(&free_ends);
                        ends.extend(self.straight_in(start_pose, waypoints[j], node.mode));
                    }
                    (false, _) => {}
                }
                for end_heading in ends {
                    let end_pose = self.robot_at(waypoints[j], end_heading, node.mode);
                    let Some(path) = primitive.join(start_pose, end_pose) else {
                        continue;
                    };
                    let child = SearchNode {
                        waypoint: Some(j),
                        progress: j,
                        position: waypoints[j],
                        heading: end_heading,
                        off_guide: 0.0,
                        parent: Some(id),
                        path: Some(path),
                        pushed: (node.mode, 0),
                        cost: cost + path.length(),
                        ..node
                    };
                    // The turning cost is never negative: a state already reached for
                    // less than the length alone needs no look at the clearance.
                    let k = cell(&child);
                    let beaten = |total: f64| best.get(&k).is_some_and(|&b| b <= total);
                    if beaten(child.cost) {
                        joined = true;
                        continue;
                    }
                    let total = child.cost + self.narrow_turning(&path);
                    if beaten(total) {
                        joined = true;
                        continue;
                    }
                    if self.push_collides(node.mode, &path, j == last) {
                        continue;
                    }
                    joined = true;
                    let child = SearchNode {
                        cost: total,
                        ..child
                    };
                    open(child, &mut nodes, &mut heap, &mut best);
                }
            }
            // With sliding turns: each aimed at the target, after a join to where it starts.
            if turns {
                for (k, turn) in self.primitives[node.mode].iter().enumerate().skip(1) {
                    let PushMotion::SlidingTurn { ends_in, .. } = turn.motion() else {
                        continue;
                    };
                    let headings: Vec<f64> = match target {
                        Target::Pose(p) => vec![p.theta],
                        Target::Position(_) => free_ends.clone(),
                    };
                    for object_heading in headings {
                        let end =
                            self.robot_at(goal, object_heading + side_angle(ends_in), ends_in);
                        let Some(arc) = turn.ending_at(end) else {
                            continue;
                        };
                        let Some(path) = primitive.join(start_pose, arc.start()) else {
                            continue;
                        };
                        let before = SearchNode {
                            waypoint: None,
                            position: primitive.pushing_state(&path, path.length()).position(),
                            heading: arc.start().theta,
                            off_guide: node.off_guide + path.length(),
                            parent: Some(id),
                            path: Some(path),
                            pushed: (node.mode, 0),
                            cost: cost + path.length() + self.narrow_turning(&path),
                            ..node
                        };
                        let at = SearchNode {
                            waypoint: Some(last),
                            progress: last,
                            position: goal,
                            mode: ends_in,
                            heading: end.theta,
                            parent: Some(nodes.len()),
                            path: Some(arc),
                            pushed: (node.mode, k),
                            cost: before.cost + arc.length(),
                            ..before
                        };
                        if best.get(&cell(&at)).is_some_and(|&b| b <= at.cost)
                            || self.push_collides(node.mode, &path, false)
                            || self.motion_collides(turn.footprint(), &arc, true)
                        {
                            continue;
                        }
                        open(before, &mut nodes, &mut heap, &mut best);
                        open(at, &mut nodes, &mut heap, &mut best);
                    }
                }
            }
            // Off the guide: the primitives' lattice steps, where no join leaves.
            let here = &self.primitives[node.mode];
            let usable = if turns { here.len() } else { 1 };
            for (k, primitive) in here.iter().enumerate().take(usable) {
                if !(lattice && (node.waypoint.is_none() || !joined)) {
                    break;
                }
                let mode = match primitive.motion() {
                    PushMotion::Sticking => node.mode,
                    PushMotion::SlidingTurn { ends_in, .. } => ends_in,
                };
                for path in primitive.steps(start_pose) {
                    let off_guide = node.off_guide + path.length();
                    if off_guide > c.lattice_reach + 1e-9 {
                        continue;
                    }
                    let child = SearchNode {
                        waypoint: None,
                        position: primitive.pushing_state(&path, path.length()).position(),
                        heading: path.end().theta,
                        mode,
                        off_guide,
                        parent: Some(id),
                        path: Some(path),
                        pushed: (node.mode, k),
                        cost: cost + path.length() + self.narrow_turning(&path),
                        ..node
                    };
                    let cell = cell(&child);
                    if best.get(&cell).is_some_and(|&b| b <= child.cost) {
                        continue;
                    }
                    if self.lattice_step_collides(primitive.footprint(), &path) {
                        continue;
                    }
                    open(child, &mut nodes, &mut heap, &mut best);
                }
            }
            // Change contact here: the object keeps its orientation, the robot repositions.
            if node.path.is_some() {
                let object_heading = node.heading - side_angle(node.mode);
                let object_pose = Pose2 {
                    x: node.position.x,
                    y: node.position.y,
                    theta: normalize_angle(object_heading),
                };
                for &s in modes {
                    if s == node.mode {
                        continue;
                    }
                    let child = SearchNode {
                        mode: s,
                        heading: object_heading + side_angle(s),
                        parent: Some(id),
                        path: None,
                        cost: cost + c.side_change_cost,
                        ..node
                    };
                    let k = cell(&child);
                    if best.get(&k).is_some_and(|&b| b <= child.cost) {
                        continue;
                    }
                    if !self.can_change_contact(object_pose, node.mode, s) {
                        continue;
                    }
                    open(child, &mut nodes, &mut heap, &mut best);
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
        // Walk back: ((mode, primitive), path) segments in order.
        let mut segments: Vec<((usize, usize), DubinsPath)> = Vec::new();
        let mut k = Some(end);
        while let Some(i) = k {
            if let Some(p) = nodes[i].path {
                segments.push((nodes[i].pushed, p));
            }
            k = nodes[i].parent;
        }
        segments.reverse();
        // One action per run of sticking pushes in one mode, and per sliding turn.
        let mut actions: Vec<PushAction> = Vec::new();
        let mut length = 0.0;
        let mut i = 0;
        while i < segments.len() {
            let (mode, primitive) = segments[i].0;
            let mut run = vec![segments[i].1];
            while primitive == 0 && i + 1 < segments.len() && segments[i + 1].0 == (mode, 0) {
                i += 1;
                run.push(segments[i].1);
            }
            i += 1;
            length += run.iter().map(|p| p.length()).sum::<f64>();
            actions.push(self.action(mode, primitive, self.timed(&run, mode, primitive)?));
        }
        // Repositionings: an action that starts in another contact than the last ended in.
        let changes = actions
            .windows(2)
            .filter(|w| {
                let ended_in = match w[0].motion {
                    PushMotion::SlidingTurn { ends_in, .. } => ends_in,
                    PushMotion::Sticking => w[0].contact,
                };
                w[1].contact != ended_in
            })
            .count();
        Ok((actions, length, changes))
    }
}

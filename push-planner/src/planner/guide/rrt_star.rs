//! RRT\*, the paper's first layer: seeded samples over the map, steps of
//! `PlannerConfig::step`, rewired within a shrinking radius, within an iteration budget.

use super::{AskedClearance, GuidePath};
use crate::index::kdtree::PointTree;
use crate::planner::{Deadline, Planner};
use crate::{Error, NoPlan};
use push_mechanics::{SplitMix64, Vector2};

impl Planner {
    pub(super) fn rrt_star(
        &self,
        start: Vector2<f64>,
        goal: Vector2<f64>,
        asked: &AskedClearance,
        deadline: Deadline,
    ) -> Result<GuidePath, Error> {
        let c = &self.config;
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
            if self.clearance_at(new, here, here) < here {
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
        Ok(GuidePath {
            path,
            tree,
            iterations,
        })
    }
}

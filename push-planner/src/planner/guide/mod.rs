//! The first layer: a clearance-aware path of the object's centre, which the A* layer's
//! pushes follow. Two guides share one clearance rule ([`AskedClearance`]) and one edge cost
//! (`length · (1 + w / clearance)`): a search over the clearance field's grid
//! ([`clearance_grid`], the default: complete at its resolution on any map), and the paper's
//! RRT\* ([`rrt_star`]).

mod clearance_grid;
mod rrt_star;

pub use clearance_grid::FINEST_GUIDE_CELL;

use super::{Deadline, Planner};
use crate::{Error, Placement};
use push_mechanics::Vector2;
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};
use smart_default::SmartDefault;

/// Which first layer finds the object's path (see [`PlannerConfig::guide`](super::PlannerConfig::guide)).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, JsonSchema, SmartDefault)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum PathGuide {
    /// A* over the cells of a grid laid on the map, `cells` of them at most (the resolution
    /// follows the map's area, never finer than 2.5 cm), each step kept clear as the path
    /// asks: complete at that resolution, deterministic, and bounded by the cell count on
    /// any map, with no setting to tune per map.
    #[default]
    ClearanceGrid {
        /// Most cells of the grid: the default 250 000 are 2.5 cm on the authors' arena,
        /// 4.3 cm on Nav2's depot, 7.7 cm on a 50 × 30 m building.
        #[default(250_000)]
        #[schemars(range(min = 1000, max = 4_194_304))]
        cells: usize,
    },
    /// The paper's RRT\*: [`PlannerConfig::iterations`](super::PlannerConfig::iterations)
    /// samples, steps of [`PlannerConfig::step`](super::PlannerConfig::step), seeded.
    RrtStar,
}

/// Most waypoints of one plan's path (10⁴: 6 km at the default spacing, past the 5 km a
/// pushing reference of [`MAX_REFERENCE_SAMPLES`](super::MAX_REFERENCE_SAMPLES) holds).
pub const MAX_WAYPOINTS: usize = 10_000;

/// Most cells a [`PathGuide::ClearanceGrid`] may have (4 Mi: at most ≈ 140 MB of search
/// state, 34 bytes a cell; the default 250 000 take ≈ 8.5 MB).
pub const MAX_GUIDE_CELLS: usize = 1 << 22;

/// The clearance the guide asks of the object's centre at a point: near a tight end (a
/// start or a target closer to obstacles than the full clearance, as a box against a wall
/// is) that end's own, less 1 cm, growing with the distance from it at `ramp` per metre up
/// to the full clearance (see [`PlannerConfig::tight_end_ramp`](super::PlannerConfig::tight_end_ramp)).
/// One rule for both ends.
#[derive(Debug, Clone, Copy)]
pub(super) struct AskedClearance {
    start: Vector2<f64>,
    from: f64,
    goal: Vector2<f64>,
    to: f64,
    ramp: f64,
    full: f64,
}

impl AskedClearance {
    /// Whether `p` is within the ramp's reach (`full / ramp`) of a tight end.
    pub(super) fn near_tight_end(&self, p: Vector2<f64>) -> bool {
        let reach = if self.ramp > 0.0 {
            self.full / self.ramp
        } else {
            0.0
        };
        (self.from < self.full && (p - self.start).norm() <= reach)
            || (self.to < self.full && (p - self.goal).norm() <= reach)
    }

    pub(super) fn at(&self, p: Vector2<f64>) -> f64 {
        let near_start = self.from + self.ramp * (p - self.start).norm();
        let near_goal = self.to + self.ramp * (p - self.goal).norm();
        near_start.min(near_goal).min(self.full)
    }
}

/// The guide's path and what it cost: nodes of the RRT\* tree or cells of the grid.
pub(super) struct GuidePath {
    pub(super) path: Vec<Vector2<f64>>,
    pub(super) tree: Vec<(Vector2<f64>, Vector2<f64>)>,
    pub(super) iterations: usize,
}

impl Planner {
    /// The clearance asked of the object's centre on its way from `start` to `goal`; with
    /// no ramp (the paper's rule) the full clearance everywhere, and a target with less is
    /// refused.
    pub(super) fn asked_between(
        &self,
        start: Vector2<f64>,
        goal: Vector2<f64>,
    ) -> Result<AskedClearance, Error> {
        let full = self.config.clearance;
        let own = |p| (self.world.point_clearance_within(p, full) - 0.01).clamp(0.0, full);
        let (from, to) = match self.config.tight_end_ramp {
            Some(_) => (own(start), own(goal)),
            None => {
                let clearance = self.world.point_clearance_within(goal, full);
                if clearance < full {
                    return Err(Error::TargetInvalid(Placement::TooLittleClearance {
                        position: [goal.x, goal.y],
                        clearance,
                        required: full,
                    }));
                }
                (full, full)
            }
        };
        Ok(AskedClearance {
            start,
            from,
            goal,
            to,
            ramp: self.config.tight_end_ramp.unwrap_or(0.0),
            full,
        })
    }

    /// The guide's path from `start` to `goal`, as [`PlannerConfig::guide`](super::PlannerConfig::guide) says.
    pub(super) fn guide_path(
        &self,
        start: Vector2<f64>,
        goal: Vector2<f64>,
        asked: &AskedClearance,
        deadline: Deadline,
    ) -> Result<GuidePath, Error> {
        match self.config.guide {
            PathGuide::ClearanceGrid { cells } => {
                self.clearance_grid(start, goal, asked, cells, deadline)
            }
            PathGuide::RrtStar => self.rrt_star(start, goal, asked, deadline),
        }
    }

    /// A lower bound on the clearance along the segment `a`–`b`, or `None` once it falls
    /// below what `asked` asks: clearance is 1-Lipschitz, so between samples `h` apart it
    /// can drop at most `h/2` below the smaller sampled value (and the asked clearance rise
    /// at most `ramp·h/2`). Samples are 5 cm apart; where an end is within the ramp's reach
    /// of a tight start or target (where a few centimetres matter) 1 cm apart, along the
    /// half (halved again down to 0.5 m) nearer that end. Each sample is
    /// read as [`Planner::clearance_at`] reads it; near a tight end, where the clearance is
    /// close to what is asked, sampled more densely (`sampled_clearance`).
    pub(super) fn edge_clearance(
        &self,
        a: Vector2<f64>,
        b: Vector2<f64>,
        asked: &AskedClearance,
    ) -> Option<f64> {
        let d = (b - a).norm();
        let tight = asked.near_tight_end(a) || asked.near_tight_end(b);
        if tight && d > 0.5 {
            // Only the part near the tight end needs the dense samples.
            let m = (a + b) * 0.5;
            let first = self.edge_clearance(a, m, asked)?;
            return Some(first.min(self.edge_clearance(m, b, asked)?));
        }
        if tight {
            self.sampled_clearance(a, b, asked, 0.01)
        } else {
            // Away from tight ends a sample that cannot vouch for its neighbourhood refuses
            // the edge: the path keeps that much more room, where the robot beside the box
            // needs it.
            self.sampled_clearance(a, b, asked, 0.05)
        }
    }

    /// The segment `a`–`b` sampled every `spacing` at most: a sample `c` from obstacles
    /// vouches for the points within half a spacing of it (clearance ≥ c − h/2 there).
    /// A sample below what is asked there refuses the edge; one that is not, but cannot
    /// vouch for its neighbourhood, has it sampled four times as densely, down to 1 mm, near
    /// a tight end; elsewhere (`spacing` 5 cm) it refuses the edge too.
    fn sampled_clearance(
        &self,
        a: Vector2<f64>,
        b: Vector2<f64>,
        asked: &AskedClearance,
        spacing: f64,
    ) -> Option<f64> {
        let d = (b - a).norm();
        let n = (d / spacing).ceil().max(1.0);
        // An edge too long to sample is refused, as a path too long to check is.
        if n.is_nan() || n > crate::MAX_PATH_CHECKS as f64 {
            return None;
        }
        let n = n as usize;
        let slack = 0.5 * d / n as f64;
        let mut lowest = f64::INFINITY;
        // The cost saturates at 1 m of clearance: no need to look farther.
        let cap = asked.full.max(1.0) + slack;
        for i in 0..=n {
            let at = |k: f64| a + (b - a) * (k / n as f64);
            let p = at(i as f64);
            let here = asked.at(p);
            let need = here + (1.0 + asked.ramp) * slack;
            let c = self.clearance_at(p, cap, need);
            if c >= need {
                lowest = lowest.min(c - slack);
            } else if c < here || slack < 5e-4 || spacing >= 0.05 {
                return None;
            } else {
                let (lo, hi) = (
                    at((i as f64 - 0.5).max(0.0)),
                    at((i as f64 + 0.5).min(n as f64)),
                );
                lowest = lowest.min(self.sampled_clearance(lo, hi, asked, spacing / 4.0)?);
            }
        }
        Some(lowest)
    }

    /// A lower bound on the clearance at `p` up to `cap`, for a test against `need`: the
    /// clearance field's O(1) bound where that already reaches `need`, else the exact
    /// distance up to `need` (the bound is up to a few centimetres low, and a start or a
    /// passage that has `need` must not be refused for it; looking no farther than `need`
    /// keeps the exact query near `p` however cluttered the map).
    pub(super) fn clearance_at(&self, p: Vector2<f64>, cap: f64, need: f64) -> f64 {
        let bound = self.world.point_clearance_bound(p, cap);
        if bound >= need {
            bound
        } else {
            self.world
                .point_clearance_within(p, need.min(cap))
                .max(bound)
        }
    }

    pub(super) fn edge_cost(
        &self,
        a: Vector2<f64>,
        b: Vector2<f64>,
        asked: &AskedClearance,
    ) -> Option<f64> {
        // An edge with no clearance at all (a tight start) still has a finite cost.
        let clear = self.edge_clearance(a, b, asked)?.max(1e-3);
        Some((b - a).norm() * (1.0 + self.config.clearance_weight / clear.min(1.0)))
    }

    /// Greedy shortcutting, then waypoints at most `waypoint_spacing` apart, at most
    /// [`MAX_WAYPOINTS`] of them.
    pub(super) fn shortcut(
        &self,
        path: &[Vector2<f64>],
        asked: &AskedClearance,
    ) -> Result<Vec<Vector2<f64>>, Error> {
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
        let spacing = self.config.waypoint_spacing;
        let count: f64 = out
            .windows(2)
            .map(|w| ((w[1] - w[0]).norm() / spacing).ceil().max(1.0))
            .sum();
        if count > MAX_WAYPOINTS as f64 {
            return Err(Error::TooLarge {
                what: "pushing path (waypoints)",
                size: count,
                limit: MAX_WAYPOINTS,
            });
        }
        let mut dense = vec![out[0]];
        for w in out.windows(2) {
            let d = (w[1] - w[0]).norm();
            let n = (d / spacing).ceil().max(1.0) as usize;
            for k in 1..=n {
                dense.push(w[0] + (w[1] - w[0]) * (k as f64 / n as f64));
            }
        }
        Ok(dense)
    }
}

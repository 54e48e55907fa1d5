//! The collision world: convex obstacles in a bounded map and the queries of footprints
//! (`crate::footprint`) placed in it.

use crate::footprint::{place, Footprint, MAX_PART_VERTICES};
use crate::index::clearance_field::ClearanceField;
use crate::index::obstacle_grid::ObstacleGrid;
use crate::index::occupied_cells::OccupiedCells;
use crate::Error;
use parry2d_f64::math::{Pose as ParryPose, Vector as ParryVector};
use parry2d_f64::shape::ConvexPolygon as ParryPolygon;
use push_mechanics::{polygon_distance, separation, ConvexPolygon, Pose2, Vector2};
use std::sync::{Arc, Mutex, OnceLock};

/// Up to this many obstacles a query scans them all (faster than the grid for a
/// hand-written arena: measured in BENCHMARKS.md); beyond, it asks the obstacle grid.
pub const LINEAR_SCAN_LIMIT: usize = 32;

fn to_parry(v: &Vector2<f64>) -> ParryVector {
    ParryVector::new(v.x, v.y)
}

pub(crate) fn parry_polygon(vertices: &[Vector2<f64>]) -> Result<ParryPolygon, Error> {
    // `from_convex_polyline` returns None for degenerate input; ours is validated convex.
    ParryPolygon::from_convex_polyline(vertices.iter().map(to_parry).collect()).ok_or(
        Error::Mechanics(push_mechanics::Error::Degenerate(
            "parry rejected the polygon",
        )),
    )
}

/// How far apart two boxes `[x0, y0, x1, y1]` are along the worse axis (negative when
/// they overlap): a lower bound on the distance between anything inside them.
fn aabb_gap(a: [f64; 4], b: [f64; 4]) -> f64 {
    (a[0] - b[2])
        .max(b[0] - a[2])
        .max(a[1] - b[3])
        .max(b[1] - a[3])
}

/// The squared distance from `p` to the box `[x0, y0, x1, y1]` (0 inside it).
fn box_distance_squared(aabb: [f64; 4], p: Vector2<f64>) -> f64 {
    let dx = (aabb[0] - p.x).max(p.x - aabb[2]).max(0.0);
    let dy = (aabb[1] - p.y).max(p.y - aabb[3]).max(0.0);
    dx * dx + dy * dy
}

/// The box `aabb` grown by `margin` (none if negative) on every side.
fn grown(aabb: [f64; 4], margin: f64) -> [f64; 4] {
    let m = margin.max(0.0);
    [aabb[0] - m, aabb[1] - m, aabb[2] + m, aabb[3] + m]
}

#[derive(Debug, Clone)]
struct Obstacle {
    polygon: ConvexPolygon,
    shape: ParryPolygon,
    aabb: [f64; 4],
}

/// Longest side a map may have (m): 10 km, a campus. Every grid the planner lays on the
/// map has a bounded cell count, so its cells grow with the map; past this they would be
/// too coarse (the guide's 250 k cells are 20 m wide here) to plan a pushing path through.
pub const MAX_MAP_EXTENT: f64 = 10_000.0;

/// Convex obstacles (world frame) inside rectangular map bounds; leaving the bounds counts
/// as a collision.
///
/// Point tests and the hot path of path checking use separating axes on the placed
/// polygons behind an AABB cull (about 20 ns a pair, against parry's 160 ns for the same
/// intersection test); exact distances ([`CollisionWorld::clearance`]) use parry2d-f64.
/// Past [`LINEAR_SCAN_LIMIT`] obstacles, queries visit only those listed in a bucket grid
/// near the query, so their cost follows what is near, not what exists. Clones share the
/// obstacles (a clone per plan costs nothing).
///
/// ```
/// use push_planner::{CollisionWorld, Footprint};
/// use push_mechanics::{ObjectShape, Pose2};
/// let world = CollisionWorld::authors_arena();
/// let object = Footprint::object(&ObjectShape::square(0.09).unwrap()).unwrap();
/// assert!(!world.collides(&object, Pose2::new(-0.35, -0.5, 0.0).unwrap()));
/// assert!(world.collides(&object, Pose2::new(0.75, 0.0, 0.0).unwrap())); // inside a block
/// ```
#[derive(Debug, Clone)]
pub struct CollisionWorld {
    bounds: [f64; 4],
    obstacles: Arc<Vec<Obstacle>>,
    /// Built once the obstacles pass [`LINEAR_SCAN_LIMIT`], rebuilt (cells resized for the
    /// density) each time their number doubles.
    grid: Option<Arc<ObstacleGrid>>,
    /// The obstacle count the grid was last built for.
    grid_built_for: usize,
    /// The clearance field, built at the first bound asked for.
    field: Arc<OnceLock<ClearanceField>>,
    /// The authors' occupancy cells, built at the first query of their rule (at the
    /// resolution it asked for; another resolution rebuilds them).
    cells: Arc<Mutex<Option<Arc<OccupiedCells>>>>,
}

impl CollisionWorld {
    /// An empty map `x ∈ [x0, x1]`, `y ∈ [y0, y1]` (world frame, m): finite, each side at
    /// most [`MAX_MAP_EXTENT`], within ±[`MAX_COORDINATE`](push_mechanics::MAX_COORDINATE).
    pub fn new(x0: f64, y0: f64, x1: f64, y1: f64) -> Result<Self, Error> {
        let c = push_mechanics::MAX_COORDINATE;
        if !([x0, y0, x1, y1]
            .iter()
            .all(|v| v.is_finite() && v.abs() <= c)
            && x0 < x1
            && y0 < y1)
        {
            return Err(Error::Config {
                field: "map bounds",
                problem: "must be finite, within ±1e9 m, with x0 < x1 and y0 < y1",
            });
        }
        if x1 - x0 > MAX_MAP_EXTENT || y1 - y0 > MAX_MAP_EXTENT {
            return Err(Error::TooLarge {
                what: "map side (m)",
                size: (x1 - x0).max(y1 - y0),
                limit: MAX_MAP_EXTENT as usize,
            });
        }
        Ok(CollisionWorld {
            bounds: [x0, y0, x1, y1],
            obstacles: Arc::new(Vec::new()),
            grid: None,
            grid_built_for: 0,
            field: Arc::new(OnceLock::new()),
            cells: Arc::default(),
        })
    }

    /// The authors' arena (docs/ARCHITECTURE.md, V-A): 3.0 × 2.5 m from (−0.75, −1.0), 5 cm walls
    /// around, and two blocks at x ∈ [0.25, 1.25] leaving a 0.5 m corridor at
    /// y ∈ [0.25, 0.75].
    pub fn authors_arena() -> Self {
        let mut w = CollisionWorld {
            bounds: [-0.75, -1.0, 2.25, 1.5],
            obstacles: Arc::new(Vec::new()),
            grid: None,
            grid_built_for: 0,
            field: Arc::new(OnceLock::new()),
            cells: Arc::default(),
        };
        for r in AUTHORS_ARENA_RECTANGLES {
            if let Ok(p) = ConvexPolygon::rectangle(r[0], r[1], r[2], r[3]) {
                let _ = w.add_obstacle(p);
            }
        }
        w
    }

    /// Adds a convex obstacle (world frame).
    pub fn add_obstacle(&mut self, polygon: ConvexPolygon) -> Result<(), Error> {
        let shape = parry_polygon(polygon.vertices())?;
        let v = polygon.vertices();
        let aabb = v
            .iter()
            .fold([f64::MAX, f64::MAX, f64::MIN, f64::MIN], |a, p| {
                [a[0].min(p.x), a[1].min(p.y), a[2].max(p.x), a[3].max(p.y)]
            });
        let id = u32::try_from(self.obstacles.len()).map_err(|_| Error::TooLarge {
            what: "obstacles in one world",
            size: self.obstacles.len() as f64,
            limit: u32::MAX as usize,
        })?;
        Arc::make_mut(&mut self.obstacles).push(Obstacle {
            polygon,
            shape,
            aabb,
        });
        let n = self.obstacles.len();
        self.field = Arc::new(OnceLock::new());
        self.cells = Arc::default();
        match &mut self.grid {
            Some(grid) if n < 2 * self.grid_built_for => Arc::make_mut(grid).insert(id, aabb),
            _ if n > LINEAR_SCAN_LIMIT => {
                // Amortised O(1) per obstacle: a rebuild at every doubling.
                let mut grid = ObstacleGrid::new(self.bounds, n);
                for (i, o) in self.obstacles.iter().enumerate() {
                    grid.insert(i as u32, o.aabb);
                }
                self.grid = Some(Arc::new(grid));
                self.grid_built_for = n;
            }
            _ => {}
        }
        Ok(())
    }

    /// The obstacles whose bounding boxes come within `margin` of the box `aabb`
    /// `[x0, y0, x1, y1]`, each once, in the order they were added.
    pub fn obstacles_near(&self, aabb: [f64; 4], margin: f64) -> Vec<&ConvexPolygon> {
        let m = margin.max(0.0);
        let near = |o: &Obstacle| aabb_gap(o.aabb, aabb) <= m;
        match &self.grid {
            None => self
                .obstacles
                .iter()
                .filter(|o| near(o))
                .map(|o| &o.polygon)
                .collect(),
            Some(grid) => {
                let mut ids = Vec::new();
                grid.visit_box([aabb[0] - m, aabb[1] - m, aabb[2] + m, aabb[3] + m], |id| {
                    ids.push(id);
                    true
                });
                ids.sort_unstable();
                ids.dedup();
                ids.into_iter()
                    .map(|id| &self.obstacles[id as usize])
                    .filter(|o| near(o))
                    .map(|o| &o.polygon)
                    .collect()
            }
        }
    }

    /// How many obstacles there are.
    pub fn obstacle_count(&self) -> usize {
        self.obstacles.len()
    }

    /// Calls `visit` with the obstacles that may lie within `aabb` (all of them below the
    /// grid's threshold; possibly some twice), until it returns `false`.
    fn near_box(&self, aabb: [f64; 4], mut visit: impl FnMut(&Obstacle) -> bool) {
        match &self.grid {
            Some(grid) => grid.visit_box(aabb, |id| visit(&self.obstacles[id as usize])),
            None => {
                for o in self.obstacles.iter() {
                    if !visit(o) {
                        return;
                    }
                }
            }
        }
    }

    /// The map bounds `[x0, y0, x1, y1]`.
    pub fn bounds(&self) -> [f64; 4] {
        self.bounds
    }

    /// The obstacles.
    pub fn obstacles(&self) -> impl Iterator<Item = &ConvexPolygon> + '_ {
        self.obstacles.iter().map(|o| &o.polygon)
    }

    /// `true` if `p` (world frame) is inside the bounds and no obstacle.
    pub fn point_free(&self, p: Vector2<f64>) -> bool {
        let b = self.bounds;
        if !(p.x > b[0] && p.x < b[2] && p.y > b[1] && p.y < b[3]) {
            return false;
        }
        let mut free = true;
        self.near_box([p.x, p.y, p.x, p.y], |o| {
            free = o.polygon.distance(p) > 0.0;
            free
        });
        free
    }

    /// Distance from `p` to the nearest obstacle or map edge (m); negative inside one.
    pub fn point_clearance(&self, p: Vector2<f64>) -> f64 {
        self.point_clearance_within(p, f64::INFINITY)
    }

    /// [`CollisionWorld::point_clearance`], or `cap` if that is smaller: a query that
    /// needs only to know whether the clearance reaches `cap` looks no farther.
    pub fn point_clearance_within(&self, p: Vector2<f64>, cap: f64) -> f64 {
        self.obstacle_distance_within(p, self.edge_distance(p).min(cap))
    }

    /// Distance from `p` to the nearest obstacle, the map's edge aside (m), or `cap` if
    /// that is smaller.
    pub(crate) fn obstacle_distance_within(&self, p: Vector2<f64>, cap: f64) -> f64 {
        let edge = cap;
        let point = [p.x, p.y, p.x, p.y];
        // A box no nearer than the best so far holds no nearer obstacle: no exact distance.
        let distance = |o: &Obstacle, best: f64| {
            if aabb_gap(o.aabb, point) >= best {
                best
            } else {
                o.polygon.distance(p)
            }
        };
        match &self.grid {
            Some(grid) => grid.nearest_within([p.x, p.y], edge, |id, best| {
                distance(&self.obstacles[id as usize], best)
            }),
            None => self
                .obstacles
                .iter()
                .fold(edge, |best, o| best.min(distance(o, best))),
        }
    }

    /// A lower bound on [`CollisionWorld::point_clearance_within`]`(p, cap)`, never above
    /// it, in O(1): a clearance field at 2.5 cm (coarser only past 4 M cells), built at the
    /// first call, conservative by at most about two cells (measured: ≤ 7.5 cm, typically
    /// under 3.5 cm). For searches that only need to know a clearance is at least some
    /// value; even on the authors' six-obstacle arena it makes a plan 2–3× faster than
    /// exact queries (BENCHMARKS.md).
    pub fn point_clearance_bound(&self, p: Vector2<f64>, cap: f64) -> f64 {
        if self.obstacles.is_empty() {
            return self.point_clearance_within(p, cap);
        }
        let field = self.field.get_or_init(|| {
            ClearanceField::new(
                self.bounds,
                self.obstacles.iter().map(|o| (&o.polygon, o.aabb)),
            )
        });
        field.lower_bound(p).min(self.edge_distance(p)).min(cap)
    }

    /// The world as occupancy cells of side `resolution` (m), built once per resolution
    /// asked for in a row (the authors' collision rule, [`crate::OccupiedCellRule`]).
    pub(crate) fn occupied_cells(&self, resolution: f64) -> Result<Arc<OccupiedCells>, Error> {
        // A poisoned lock only means another thread panicked while building: rebuild.
        let mut slot = self.cells.lock().unwrap_or_else(|e| e.into_inner());
        if let Some(cells) = slot.as_ref().filter(|c| c.resolution() == resolution) {
            return Ok(cells.clone());
        }
        let cells = Arc::new(OccupiedCells::new(self, resolution)?);
        *slot = Some(cells.clone());
        Ok(cells)
    }

    /// Distance from `p` to the nearest map edge (m); negative outside the map.
    fn edge_distance(&self, p: Vector2<f64>) -> f64 {
        self.edge_gap([p.x, p.y, p.x, p.y])
    }

    /// `true` if `footprint` at `pose` (world frame) overlaps an obstacle or leaves the map.
    pub fn collides(&self, footprint: &Footprint, pose: Pose2) -> bool {
        self.within(footprint, pose, 0.0)
    }

    /// `true` if `footprint` at `pose` (world frame) comes within `margin` (m) of an
    /// obstacle or the map's edge (touching and overlapping included): the same answer as
    /// `separation(footprint, pose, margin) <= margin`, in less work. It returns at the
    /// first obstacle found within `margin`, and where the clearance field is already built
    /// ([`CollisionWorld::point_clearance_bound`]) and vouches that every obstacle is
    /// farther, it tests none: a path's checks cost what lies within its margin, not what
    /// exists.
    ///
    /// ```
    /// use push_planner::{CollisionWorld, Footprint};
    /// use push_mechanics::{Pose2, PusherGeometry};
    /// let world = CollisionWorld::authors_arena();
    /// let robot = Footprint::robot(&PusherGeometry::turtlebot3_burger()).unwrap();
    /// let pose = Pose2::new(0.0, -0.5, 0.0).unwrap();
    /// let gap = world.separation(&robot, pose, 1.0);
    /// assert!(world.within(&robot, pose, gap) && !world.within(&robot, pose, gap - 1e-6));
    /// ```
    pub fn within(&self, footprint: &Footprint, pose: Pose2, margin: f64) -> bool {
        let field = self.field.get();
        // The field bounds the clearance at the origin; less the footprint's (or a part's)
        // reach, it bounds every point's (it covers obstacles, not the map's edges).
        let vouched =
            |p: Vector2<f64>, reach: f64| field.is_some_and(|f| f.lower_bound(p) - reach > margin);
        let whole = vouched(pose.position(), footprint.radius());
        let (sin, cos) = pose.theta.sin_cos();
        let mut placed = [Vector2::zeros(); MAX_PART_VERTICES];
        footprint.parts.iter().any(|part| {
            let (body, aabb) = place(part, pose, (sin, cos), &mut placed);
            if self.edge_gap(aabb) <= margin {
                return true;
            }
            let c = part.centre;
            let centre = Vector2::new(
                pose.x + cos * c.x - sin * c.y,
                pose.y + sin * c.x + cos * c.y,
            );
            if whole || vouched(centre, part.reach) {
                return false;
            }
            // Three cheap lower bounds on the distance (the boxes', the part's circle's to
            // the obstacle's box, the separating axes') before the exact one.
            let reach = part.reach + margin.max(0.0);
            let near = |o: &Obstacle| {
                aabb_gap(o.aabb, aabb) <= margin
                    && box_distance_squared(o.aabb, centre) <= reach * reach
                    && separation(body, o.polygon.vertices()) <= margin
                    && polygon_distance(body, o.polygon.vertices()) <= margin
            };
            match &self.grid {
                None => self.obstacles.iter().any(near),
                Some(grid) => {
                    let mut hit = false;
                    grid.visit_box(grown(aabb, margin), |id| {
                        hit = near(&self.obstacles[id as usize]);
                        !hit
                    });
                    hit
                }
            }
        })
    }

    /// The distance from `footprint` at `pose` (world frame) to the nearest obstacle or map
    /// edge, exact where it is at most `margin` (m; [`push_mechanics::polygon_distance`]),
    /// negative when overlapping. Where it is more than `margin`, only that: some value
    /// above `margin` (obstacles farther than `margin` are not measured).
    /// [`CollisionWorld::within`] answers "is it at most `margin`?" in less work.
    ///
    /// ```
    /// use push_planner::{CollisionWorld, Footprint};
    /// use push_mechanics::{ConvexPolygon, Pose2, PusherGeometry};
    /// let mut world = CollisionWorld::new(-1.0, -1.0, 1.0, 1.0).unwrap();
    /// world.add_obstacle(ConvexPolygon::rectangle(0.2, -1.0, 0.3, 1.0).unwrap()).unwrap();
    /// world.add_obstacle(ConvexPolygon::rectangle(0.19, -1.0, 0.3, -0.5).unwrap()).unwrap();
    /// let robot = Footprint::robot(&PusherGeometry::turtlebot3_burger()).unwrap();
    /// // Its front (0.035 m ahead of its centre) is 0.165 m from the first block; the
    /// // second, added later, is 1 cm nearer: the value is the nearest's.
    /// let pose = Pose2::new(0.0, -0.5, 0.0).unwrap();
    /// assert!((world.separation(&robot, pose, 0.2) - 0.155).abs() < 1e-9);
    /// assert!(world.separation(&robot, pose, 0.1) > 0.1);
    /// ```
    pub fn separation(&self, footprint: &Footprint, pose: Pose2, margin: f64) -> f64 {
        let sin_cos = pose.theta.sin_cos();
        let mut placed = [Vector2::zeros(); MAX_PART_VERTICES];
        let mut worst = f64::INFINITY;
        for part in &footprint.parts {
            let (body, aabb) = place(part, pose, sin_cos, &mut placed);
            worst = worst.min(self.edge_gap(aabb));
            // An obstacle whose AABB is farther than the margin, or than the nearest found
            // so far, cannot be the nearest one within the margin: no exact test.
            let mut measure = |o: &Obstacle| {
                if aabb_gap(o.aabb, aabb) <= margin.min(worst) {
                    worst = worst.min(polygon_distance(body, o.polygon.vertices()));
                }
            };
            match &self.grid {
                // The hot path of small worlds: a plain loop.
                None => self.obstacles.iter().for_each(&mut measure),
                Some(grid) => grid.visit_box(grown(aabb, margin), |id| {
                    measure(&self.obstacles[id as usize]);
                    true
                }),
            }
        }
        worst
    }

    /// The distance from a box `[x0, y0, x1, y1]` inside the map to the map's edges (exact:
    /// both are axis-aligned), negative where it leaves the map.
    fn edge_gap(&self, aabb: [f64; 4]) -> f64 {
        let b = self.bounds;
        (aabb[0] - b[0])
            .min(b[2] - aabb[2])
            .min(aabb[1] - b[1])
            .min(b[3] - aabb[3])
    }

    /// What `footprint` at `pose` hits, for diagnostics: the first obstacle it overlaps
    /// (its index in the order obstacles were added), or the map's edge; `None` if it is
    /// free. Linear in the obstacles; [`CollisionWorld::collides`] is the fast test.
    pub fn what_collides(&self, footprint: &Footprint, pose: Pose2) -> Option<Blocker> {
        let (s, c) = pose.theta.sin_cos();
        let b = self.bounds;
        let mut hit = None;
        for part in &footprint.parts {
            let body: Vec<Vector2<f64>> = part
                .local
                .iter()
                .map(|p| Vector2::new(pose.x + c * p.x - s * p.y, pose.y + s * p.x + c * p.y))
                .collect();
            if let Some(i) = self
                .obstacles
                .iter()
                .position(|o| separation(&body, o.polygon.vertices()) <= 0.0)
            {
                hit = Some(hit.map_or(i, |h: usize| h.min(i)));
            }
            if hit.is_none()
                && body
                    .iter()
                    .any(|p| !(p.x > b[0] && p.x < b[2] && p.y > b[1] && p.y < b[3]))
            {
                return Some(Blocker::MapEdge);
            }
        }
        hit.map(|index| Blocker::Obstacle { index })
    }

    /// What the point `p` lies in: an obstacle (the first by index), the outside of the
    /// map, or `None` if it is free. Past [`LINEAR_SCAN_LIMIT`] obstacles it asks only
    /// those whose bucket holds `p` (every plan checks its target with it).
    pub fn what_contains(&self, p: Vector2<f64>) -> Option<Blocker> {
        let b = self.bounds;
        let holds = |o: &Obstacle| {
            let a = o.aabb;
            a[0] <= p.x && p.x <= a[2] && a[1] <= p.y && p.y <= a[3] && o.polygon.distance(p) <= 0.0
        };
        let first = match &self.grid {
            None => self.obstacles.iter().position(holds),
            Some(grid) => {
                let mut first: Option<usize> = None;
                grid.visit_box([p.x, p.y, p.x, p.y], |id| {
                    let i = id as usize;
                    if first.is_none_or(|f| i < f) && holds(&self.obstacles[i]) {
                        first = Some(i);
                    }
                    true
                });
                first
            }
        };
        if let Some(index) = first {
            return Some(Blocker::Obstacle { index });
        }
        (!(p.x > b[0] && p.x < b[2] && p.y > b[1] && p.y < b[3])).then_some(Blocker::MapEdge)
    }

    /// Exact distance from `footprint` at `pose` to the nearest obstacle or map edge (m),
    /// by parry2d-f64; 0 when touching or overlapping.
    pub fn clearance(&self, footprint: &Footprint, pose: Pose2) -> f64 {
        let p = ParryPose::new(ParryVector::new(pose.x, pose.y), pose.theta);
        let id = ParryPose::new(ParryVector::new(0.0, 0.0), 0.0);
        let (s, c) = pose.theta.sin_cos();
        let b = self.bounds;
        let mut best = f64::INFINITY;
        for part in &footprint.parts {
            for v in &part.local {
                let w = Vector2::new(pose.x + c * v.x - s * v.y, pose.y + s * v.x + c * v.y);
                best = best.min(
                    (w.x - b[0])
                        .min(b[2] - w.x)
                        .min(w.y - b[1])
                        .min(b[3] - w.y)
                        .max(0.0),
                );
            }
            for o in self.obstacles.iter() {
                let d = parry2d_f64::query::distance(&p, &part.shape, &id, &o.shape)
                    .map(|d| d.distance)
                    .unwrap_or(0.0);
                best = best.min(d);
            }
        }
        best
    }
}

/// The authors' arena as rectangles `[x0, y0, x1, y1]`: four walls and two blocks.
pub const AUTHORS_ARENA_RECTANGLES: [[f64; 4]; 6] = [
    [-0.75, -1.0, 2.25, -0.95],
    [-0.75, 1.45, 2.25, 1.5],
    [-0.75, -1.0, -0.7, 1.5],
    [2.2, -1.0, 2.25, 1.5],
    [0.25, -0.95, 1.25, 0.25],
    [0.25, 0.75, 1.25, 1.45],
];
/// What a footprint or point runs into (see [`CollisionWorld::what_collides`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Blocker {
    /// An obstacle, by its index in the order obstacles were added to the world.
    Obstacle {
        /// Index of the obstacle.
        index: usize,
    },
    /// The map's boundary.
    MapEdge,
}

impl std::fmt::Display for Blocker {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Blocker::Obstacle { index } => write!(f, "obstacle {index}"),
            Blocker::MapEdge => write!(f, "the map's edge"),
        }
    }
}

//! Scenario files: a simulated pushing task written by hand, and an episode driver.
//!
//! A scenario (JSON, or YAML for a `.yaml`/`.yml` file) describes the arena, the object and robot, friction (the models' and
//! the plant's), the target, motion-capture noise and disturbances. Field by field:
//!
//! | field | meaning | default |
//! |---|---|---|
//! | `bounds` | map `[x0, y0, x1, y1]` (m, world frame; each side at most `MAX_MAP_EXTENT`) | the authors' arena |
//! | `obstacles` | convex polygons, each a list of `[x, y]` (m) | the authors' walls and blocks |
//! | `map` | a ROS `map_server` YAML (path relative to the scenario file): with it, the bounds and obstacles come from the map (unknown cells occupied) | — |
//! | `grid` | optional occupancy grid instead: `{ "rows": ["#..", …] (top row first, `#` occupied), "resolution": m, "origin": [x, y] }` | — |
//! | `shape` | the object: `{"square": a}`, `{"rectangle": [x, y]}`, `{"regular": {"sides", "circumradius"}}` or `{"vertices": [[x, y], …]}` (m, its frame; see `ObjectShape`) | — |
//! | `object_side` | or: side of the square box (m) | 0.09 |
//! | `object_vertices` | or: a convex object by its vertices `[[x, y], …]` (m, its frame) | — |
//! | `pusher` | the robot: `"turtlebot3_burger"` or `{ "bumper_x": m, "bumper_width": m, "footprint": [[x, y], …], "limits": { "v_max", "omega_max", "accel_max", "alpha_max" } }` (robot frame: axle centre, x forward; see `PusherGeometry`) | the TurtleBot3 Burger |
//! | `coordinator` | any of the coordinator's settings (`CoordinatorConfig`, fields as its docs, durations in seconds or `"200 ms"`), except those the scenario sets itself: `mu_contact` (`model_mu_contact`), `feasibility`, `planner.seed` (`seed`), `progress.time_limit` (`time_limit`) and `planning` (always deterministic in simulation) are refused there; `tree_file` (a BehaviorTree.CPP tree to run) is relative to the scenario file | its defaults |
//! | `object` / `robot` | start poses `{x, y, theta}` | (−0.35, −0.5, 0) / (−0.5, −0.7, 0) (the authors' (−0.65, −0.6) overlaps the 5 cm wall) |
//! | `target` | `{x, y}` or `{x, y, theta}` | (1.9, 1.0) |
//! | `model_mu_contact` | pusher–object friction the planner and MPC assume | 0.2 |
//! | `plant_mu_contact`, `plant_mu_ground` | the simulated physics | 0.2, 0.35 |
//! | `noise` | motion-capture σ `{position (m), heading (rad)}` | 0.002, 0.02 |
//! | `seed` | noise and planner seed | 1 |
//! | `feasibility` | `"dubins"`, `"mpc"` or `"both"` | `"dubins"` |
//! | `disturbances` | list of `{"kind": "displace", "at": s, "pose": {…}}`, `{"kind": "shove", "at": s, "duration": s, "velocity": [vx, vy], "omega": w}` or `{"kind": "wall", "at": s, "vertices": [[x, y], …]}` (a convex obstacle appears, known from then on) | none |
//! | `dropouts` | localization dropouts `[[from, to], …]` (s) | none |
//! | `mismatch` | how the simulated robot and box differ from the models: `"ideal"`, `"paper"` (`ModelMismatch::paper`, a documented guess at the authors' robot), or the fields `{ "delay": s, "v_gain", "omega_gain", "wheel_slip", "mu_contact_factor", "mu_ground_factor", "limit_surface_factor", "noise": {position, heading} }` (missing fields: no mismatch) | `"ideal"` |
//! | `time_limit` | give up after (s): the coordinator's `progress.time_limit`, so that the task ends with its verdict (`BoundReached`) in every driver | 300 |
//!
//! ```
//! use push_coordinator::Scenario;
//! let yaml = "
//! pusher: turtlebot3_burger
//! shape: {square: 0.09}
//! object: {x: -0.35, y: -0.5, theta: 0}
//! target: {x: 1.9, y: 1.0}
//! coordinator: {tick_period: 200 ms}
//! ";
//! let scenario = Scenario::from_yaml(yaml).unwrap();
//! assert_eq!(scenario.shape().unwrap().sides().len(), 4);
//! // A setting the scenario sets itself is refused where it would be overwritten.
//! assert!(Scenario::from_yaml("coordinator: {mu_contact: 0.5}").is_err());
//! ```

mod episode;
mod specs;

pub use episode::Episode;
pub use specs::{GridSpec, MismatchSpec};

use crate::{CoordinatorConfig, Disturbance, Error, FeasibilityCondition, PlanningMode};
use push_mechanics::Validate;
use push_mechanics::{
    ConvexPolygon, ObjectShape, Pose2, PoseNoise, PusherGeometry, Vector2, MAX_SETTINGS_BYTES,
};
use push_planner::{CollisionWorld, MapOptions, OccupancyGrid, Target, AUTHORS_ARENA_RECTANGLES};
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// A scenario, as read from a file (see the module docs for the fields).
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Scenario {
    /// Map bounds `[x0, y0, x1, y1]` (m, world frame).
    pub bounds: [f64; 4],
    /// Obstacles (world frame).
    pub obstacles: Vec<Vec<[f64; 2]>>,
    /// Optional ROS map file (relative to the scenario file's folder).
    pub map: Option<String>,
    /// Optional occupancy grid.
    pub grid: Option<GridSpec>,
    /// The folder `map` is relative to (the scenario file's; the working folder if the
    /// scenario came from text).
    #[serde(skip)]
    pub base_dir: Option<PathBuf>,
    /// The object.
    pub shape: Option<ObjectShape>,
    /// Or: the side of a square box (m).
    pub object_side: Option<f64>,
    /// Or: an object by its vertices (its frame, m).
    pub object_vertices: Option<Vec<[f64; 2]>>,
    /// The robot (default: the TurtleBot3 Burger).
    pub pusher: Option<PusherGeometry>,
    /// The coordinator's settings.
    pub coordinator: CoordinatorConfig,
    /// Object start (world frame).
    pub object: Pose2,
    /// Robot start (world frame).
    pub robot: Pose2,
    /// Target (world frame).
    pub target: Target,
    /// Friction the models assume.
    pub model_mu_contact: f64,
    /// Plant friction at the bumper.
    pub plant_mu_contact: f64,
    /// Plant floor friction.
    pub plant_mu_ground: f64,
    /// Motion-capture noise.
    pub noise: PoseNoise,
    /// Seed.
    pub seed: u64,
    /// Feasibility condition.
    pub feasibility: String,
    /// Disturbances.
    pub disturbances: Vec<Disturbance>,
    /// Localization dropouts `(from, to)` (s).
    pub dropouts: Vec<(f64, f64)>,
    /// Model mismatch of the simulated robot and object.
    pub mismatch: MismatchSpec,
    /// Time limit (s).
    pub time_limit: f64,
}

impl Default for Scenario {
    /// The paper's corridor task in the authors' arena.
    fn default() -> Self {
        Scenario {
            bounds: [-0.75, -1.0, 2.25, 1.5],
            obstacles: AUTHORS_ARENA_RECTANGLES
                .iter()
                .map(|r| vec![[r[0], r[1]], [r[2], r[1]], [r[2], r[3]], [r[0], r[3]]])
                .collect(),
            map: None,
            grid: None,
            base_dir: None,
            shape: None,
            object_side: None,
            object_vertices: None,
            pusher: None,
            coordinator: CoordinatorConfig::default(),
            object: Pose2 {
                x: -0.35,
                y: -0.5,
                theta: 0.0,
            },
            // The authors start the robot at (−0.65, −0.6); with the map's 5 cm walls its
            // footprint would overlap the left wall, so it starts where it has room to turn.
            robot: Pose2 {
                x: -0.5,
                y: -0.7,
                theta: 0.0,
            },
            target: Target::Position(Vector2::new(1.9, 1.0)),
            model_mu_contact: 0.2,
            plant_mu_contact: 0.2,
            plant_mu_ground: 0.35,
            noise: PoseNoise {
                position: 0.002,
                heading: 0.02,
            },
            seed: 1,
            feasibility: "dubins".into(),
            disturbances: Vec::new(),
            dropouts: Vec::new(),
            mismatch: MismatchSpec::default(),
            time_limit: 300.0,
        }
    }
}

/// The coordinator settings a scenario sets itself, refused in its `coordinator` section
/// (they would be overwritten): the field there, and the scenario's field that sets it.
const SET_BY_THE_SCENARIO: [(&str, &str); 3] = [
    ("mu_contact", "use model_mu_contact"),
    ("feasibility", "use feasibility"),
    ("planning", "simulation always plans deterministically"),
];

/// What the file wrote, as written: to refuse settings that would be overwritten or
/// ignored (a default cannot tell whether a field was given).
#[derive(Deserialize)]
struct Section {
    #[serde(default)]
    coordinator: serde_json::Map<String, serde_json::Value>,
    #[serde(default)]
    bounds: Option<serde::de::IgnoredAny>,
    #[serde(default)]
    obstacles: Option<serde::de::IgnoredAny>,
}

/// RRT*'s settings, read only when the guide is RRT*.
const RRT_STAR_ONLY: [&str; 4] = ["iterations", "step", "rewire_radius", "goal_bias"];

impl Scenario {
    /// Reads a scenario file: YAML if its name ends in `.yaml` or `.yml`, else JSON
    /// (a regular file, at most [`MAX_SETTINGS_BYTES`]).
    pub fn from_file(path: impl AsRef<Path>) -> Result<Self, Error> {
        let path = path.as_ref();
        let text = push_mechanics::read_user_text(path, MAX_SETTINGS_BYTES, None)?;
        let yaml = matches!(
            path.extension().and_then(|e| e.to_str()),
            Some("yaml" | "yml")
        );
        let named = |e: Error| match e {
            Error::Config(m) => Error::Config(format!("{}: {m}", path.display())),
            other => other,
        };
        let mut s = if yaml {
            Self::from_yaml(&text)
        } else {
            Self::from_json(&text)
        }
        .map_err(named)?;
        s.base_dir = path.parent().map(Path::to_path_buf);
        Ok(s)
    }

    /// Reads a scenario from JSON text.
    pub fn from_json(text: &str) -> Result<Self, Error> {
        Self::checked_text(text)?;
        let parse = |e: serde_json::Error| Error::Config(format!("scenario: {e}"));
        let s: Self = serde_json::from_str(text).map_err(parse)?;
        s.checked(&serde_json::from_str(text).map_err(parse)?)
    }

    /// Reads a scenario from YAML text (the same fields as JSON).
    pub fn from_yaml(text: &str) -> Result<Self, Error> {
        Self::checked_text(text)?;
        let parse =
            |e: serde_saphyr::Error| Error::Config(format!("scenario: {}", e.without_snippet()));
        let s: Self = serde_saphyr::from_str(text).map_err(parse)?;
        s.checked(&serde_saphyr::from_str(text).map_err(parse)?)
    }

    fn checked_text(text: &str) -> Result<(), Error> {
        if text.len() as u64 > MAX_SETTINGS_BYTES {
            return Err(Error::Config(format!(
                "scenario: {} bytes, more than {MAX_SETTINGS_BYTES}",
                text.len()
            )));
        }
        Ok(())
    }

    /// Refuses what would be overwritten or cannot run: settings the scenario sets itself
    /// given in `coordinator`, more than one object, a bad mismatch profile, bounds.
    fn checked(self, section: &Section) -> Result<Self, Error> {
        let given = &section.coordinator;
        for (field, instead) in SET_BY_THE_SCENARIO {
            if given.contains_key(field) {
                return Err(Error::Config(format!(
                    "scenario: coordinator.{field} is set by the scenario ({instead})"
                )));
            }
        }
        let progress = given.get("progress").and_then(|p| p.as_object());
        if progress.is_some_and(|p| p.contains_key("time_limit")) {
            return Err(Error::Config(
                "scenario: coordinator.progress.time_limit is set by the scenario (use time_limit)"
                    .into(),
            ));
        }
        let planner = given.get("planner").and_then(|p| p.as_object());
        if planner.is_some_and(|p| p.contains_key("seed")) {
            return Err(Error::Config(
                "scenario: coordinator.planner.seed is set by the scenario (use seed)".into(),
            ));
        }
        // Settings that would be accepted and then ignored are refused.
        let rrt_star = self.coordinator.planner.guide == push_planner::PathGuide::RrtStar;
        if let Some(field) = RRT_STAR_ONLY
            .iter()
            .find(|f| !rrt_star && planner.is_some_and(|p| p.contains_key(**f)))
        {
            return Err(Error::Config(format!(
                "scenario: coordinator.planner.{field} is read by RRT* only, and the guide is the clearance grid (set guide: rrt_star)"
            )));
        }
        if self.map.is_some() && self.grid.is_some() {
            return Err(Error::Config(
                "scenario: give the arena once (map or grid)".into(),
            ));
        }
        if (self.map.is_some() || self.grid.is_some())
            && (section.bounds.is_some() || section.obstacles.is_some())
        {
            return Err(Error::Config(
                "scenario: bounds and obstacles come from the map or grid; give one or the other"
                    .into(),
            ));
        }
        let objects = [
            self.shape.is_some(),
            self.object_side.is_some(),
            self.object_vertices.is_some(),
        ];
        if objects.iter().filter(|&&o| o).count() > 1 {
            return Err(Error::Config(
                "scenario: give the object once (shape, object_side or object_vertices)".into(),
            ));
        }
        // A bad profile, bounds or setting is a bad file, refused when it is read.
        self.mismatch.resolve()?;
        let b = self.bounds;
        CollisionWorld::new(b[0], b[1], b[2], b[3])?;
        self.coordinator_config()?.validate()?;
        Ok(self)
    }

    /// The object: `shape`, `object_vertices` or `object_side`, else the 9 cm box.
    pub fn shape(&self) -> Result<ObjectShape, Error> {
        Ok(
            match (&self.shape, &self.object_vertices, self.object_side) {
                (Some(s), _, _) => s.clone(),
                (_, Some(v), _) => ObjectShape::from_vertices(v)?,
                (_, _, side) => ObjectShape::square(side.unwrap_or(0.09))?,
            },
        )
    }

    /// The robot: `pusher` if given, else the TurtleBot3 Burger.
    pub fn pusher_geometry(&self) -> PusherGeometry {
        self.pusher
            .clone()
            .unwrap_or_else(PusherGeometry::turtlebot3_burger)
    }

    /// The obstacles as polygons and the map bounds (from the map or grid if one is given).
    pub fn obstacle_polygons(&self) -> Result<(Vec<ConvexPolygon>, [f64; 4]), Error> {
        if let Some(map) = &self.map {
            let path = match &self.base_dir {
                Some(dir) => dir.join(map),
                None => PathBuf::from(map),
            };
            let grid = OccupancyGrid::from_ros_yaml(&path, MapOptions::default())
                .map_err(|e| Error::InvalidTask(format!("field `map`: {e}")))?;
            let world = grid
                .to_world()
                .map_err(|e| Error::InvalidTask(format!("field `map`: {e}")))?;
            return Ok((world.obstacles().cloned().collect(), world.bounds()));
        }
        if let Some(g) = &self.grid {
            let rows: Vec<Vec<bool>> = g
                .rows
                .iter()
                .map(|r| r.chars().map(|c| c == '#').collect())
                .collect();
            let grid = OccupancyGrid::from_rows(&rows, g.resolution, (g.origin[0], g.origin[1]))?;
            let world = grid.to_world()?;
            return Ok((world.obstacles().cloned().collect(), world.bounds()));
        }
        let polys = self
            .obstacles
            .iter()
            .map(|p| ConvexPolygon::new(p))
            .collect::<Result<Vec<_>, _>>()?;
        Ok((polys, self.bounds))
    }

    /// The coordinator's settings for this scenario (deterministic planning).
    pub fn coordinator_config(&self) -> Result<CoordinatorConfig, Error> {
        if !(self.time_limit.is_finite() && self.time_limit > 0.0 && self.time_limit <= 1e7) {
            return Err(Error::Config(format!(
                "time_limit must be in (0, 1e7] s, got {}",
                self.time_limit
            )));
        }
        let mut c = CoordinatorConfig {
            mu_contact: self.model_mu_contact,
            planning: PlanningMode::Deterministic,
            ..self.coordinator.clone()
        };
        c.planner.seed = self.seed;
        // A tree file is named as the map is: relative to the scenario file.
        if let (Some(file), Some(dir)) = (&c.tree_file, &self.base_dir) {
            if file.is_relative() {
                c.tree_file = Some(dir.join(file));
            }
        }
        // Every driver of the scenario (SimWorld, the examples, the bridge) gets the same
        // verdict at its time limit, from the coordinator itself.
        c.progress.time_limit = Some(std::time::Duration::from_secs_f64(self.time_limit));
        c.feasibility = match self.feasibility.as_str() {
            "dubins" => FeasibilityCondition::Dubins,
            "mpc" => FeasibilityCondition::MpcPrediction,
            "both" => FeasibilityCondition::Both,
            other => {
                return Err(Error::Config(format!(
                    "unknown feasibility condition '{other}' (dubins, mpc, both)"
                )))
            }
        };
        Ok(c)
    }
}

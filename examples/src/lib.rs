//! Scenario files and an episode driver shared by the examples and their tests.
//!
//! A scenario (JSON) describes the arena, the object and robot, friction (the models' and
//! the plant's), the target, motion-capture noise and disturbances. Field by field:
//!
//! | field | meaning | default |
//! |---|---|---|
//! | `bounds` | map `[x0, y0, x1, y1]` (m, world frame) | the authors' arena |
//! | `obstacles` | convex polygons, each a list of `[x, y]` (m) | the authors' walls and blocks |
//! | `map` | a ROS `map_server` YAML (path relative to the scenario file): with it, the bounds and obstacles come from the map (unknown cells occupied) | — |
//! | `grid` | optional occupancy grid instead: `{ "rows": ["#..", …] (top row first, `#` occupied), "resolution": m, "origin": [x, y] }` | — |
//! | `object_side` | side of the square box (m) | 0.09 |
//! | `object_vertices` | another (convex) object instead: `[[x, y], …]` in its frame (m) | — |
//! | `pusher` | another robot: `{ "bumper_x": m, "bumper_width": m, "footprint": [[x, y], …], "limits": { "v_max", "omega_max", "accel_max", "alpha_max" } }` (robot frame: axle centre, x forward) | the TurtleBot3 Burger |
//! | `coordinator` | any of the coordinator's settings (`CoordinatorConfig`, fields as its docs; the seed, `model_mu_contact` and `feasibility` below override theirs) | its defaults |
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
//! | `time_limit` | give up after (s) | 300 |
#![forbid(unsafe_code)]
#![deny(missing_docs)]

/// The repository README's examples, compiled and run as doctests (this crate is not
/// published, so it may reach outside its folder).
#[doc = include_str!("../../README.md")]
#[cfg(doctest)]
pub struct ReadmeDoctests;

pub mod bridge;
pub mod cli;
pub mod families;

use push_coordinator::{
    Coordinator, CoordinatorConfig, CoordinatorEvent, Disturbance, Error, FeasibilityCondition,
    PlanningMode, PushingTask, RunLog, RunRecord, SimConfig, SimWorld,
};
use push_mechanics::{
    ConvexPolygon, ModelMismatch, ObjectShape, PlantParams, Pose2, PoseNoise, PusherGeometry,
    Vector2, VelocityLimits, MAX_SETTINGS_BYTES,
};
use push_planner::{CollisionWorld, OccupancyGrid, Target, AUTHORS_ARENA_RECTANGLES};
use serde::{Deserialize, Serialize};
use std::time::Duration;

/// A scenario, as read from a file (see the crate docs for the fields).
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Scenario {
    /// Map bounds.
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
    pub base_dir: Option<std::path::PathBuf>,
    /// Box side (m).
    pub object_side: f64,
    /// Another object, by its vertices (its frame, m).
    pub object_vertices: Option<Vec<[f64; 2]>>,
    /// Another robot.
    pub pusher: Option<PusherSpec>,
    /// The coordinator's settings.
    pub coordinator: CoordinatorConfig,
    /// Object start.
    pub object: Pose2,
    /// Robot start.
    pub robot: Pose2,
    /// Target.
    pub target: TargetSpec,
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
    /// Localization dropouts.
    pub dropouts: Vec<(f64, f64)>,
    /// Model mismatch of the simulated robot and object.
    pub mismatch: MismatchSpec,
    /// Time limit (s).
    pub time_limit: f64,
}

/// A model mismatch in a scenario file: a profile's name, or its fields.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum MismatchSpec {
    /// `"ideal"` or `"paper"`.
    Named(String),
    /// The fields of a `ModelMismatch`.
    Profile(ModelMismatch),
}

impl Default for MismatchSpec {
    fn default() -> Self {
        MismatchSpec::Named("ideal".into())
    }
}

impl MismatchSpec {
    /// From a command line: a profile's name, or a JSON file of its fields.
    pub fn from_arg(arg: &str) -> Result<Self, String> {
        if ModelMismatch::named(arg).is_some() {
            return Ok(MismatchSpec::Named(arg.into()));
        }
        let text = push_mechanics::read_user_text(arg.as_ref(), MAX_SETTINGS_BYTES, None)
            .map_err(|e| format!("mismatch '{arg}': not ideal, paper or a readable file ({e})"))?;
        let m: ModelMismatch =
            serde_json::from_str(&text).map_err(|e| format!("mismatch file {arg}: {e}"))?;
        let spec = MismatchSpec::Profile(m);
        spec.resolve()?;
        Ok(spec)
    }

    /// The profile with its departure from ideal scaled by `level` (see
    /// `ModelMismatch::scaled`).
    pub fn scaled(&self, level: f64) -> Result<Self, String> {
        let m = self.resolve()?.scaled(level).map_err(|e| e.to_string())?;
        Ok(MismatchSpec::Profile(m))
    }

    /// The profile, checked.
    pub fn resolve(&self) -> Result<ModelMismatch, String> {
        match self {
            MismatchSpec::Named(name) => ModelMismatch::named(name)
                .ok_or_else(|| format!("unknown mismatch profile '{name}' (ideal, paper)")),
            MismatchSpec::Profile(m) => m.validated().map_err(|e| e.to_string()),
        }
    }
}

/// A robot in a scenario file (robot frame: axle centre, x forward; SI units).
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PusherSpec {
    /// Axle centre to bumper face (m).
    pub bumper_x: f64,
    /// Bumper width (m).
    pub bumper_width: f64,
    /// Convex footprint, not reaching past the bumper.
    pub footprint: Vec<[f64; 2]>,
    /// Velocity and acceleration limits.
    pub limits: VelocityLimits,
}

/// An occupancy grid in a scenario file.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct GridSpec {
    /// Rows, top first; `#` is occupied.
    pub rows: Vec<String>,
    /// Metres per cell.
    pub resolution: f64,
    /// World position of the bottom-left cell's corner.
    pub origin: [f64; 2],
}

/// A target in a scenario file: a position, or a pose with `theta`.
#[derive(Debug, Clone, Copy, Serialize, Deserialize)]
pub struct TargetSpec {
    /// x (m).
    pub x: f64,
    /// y (m).
    pub y: f64,
    /// Orientation (rad), if the target is a pose.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub theta: Option<f64>,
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
            object_side: 0.09,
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
            target: TargetSpec {
                x: 1.9,
                y: 1.0,
                theta: None,
            },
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

/// How an episode ended.
#[derive(Debug)]
pub struct Episode {
    /// The object reached the target.
    pub success: bool,
    /// Why it ended.
    pub reason: String,
    /// Simulated time (s).
    pub time: f64,
    /// Obstacle collisions the plant refused.
    pub collisions: usize,
    /// Each refused move: time, robot and object poses, robot (true) or object.
    pub collision_log: Vec<(f64, Pose2, Pose2, bool)>,
    /// The run's record.
    pub log: RunLog,
    /// The collision world (for pictures).
    pub world: CollisionWorld,
    /// The object's true pose at the end (world frame), not the measured one.
    pub final_object: Pose2,
}

impl Scenario {
    /// Reads a scenario file (JSON).
    pub fn from_file(path: &str) -> Result<Self, String> {
        let text = push_mechanics::read_user_text(path.as_ref(), MAX_SETTINGS_BYTES, None)
            .map_err(|e| e.to_string())?;
        let mut s = Self::from_json(&text).map_err(|e| format!("{path}: {e}"))?;
        s.base_dir = std::path::Path::new(path).parent().map(|p| p.to_path_buf());
        Ok(s)
    }

    /// Reads a scenario from JSON text.
    pub fn from_json(text: &str) -> Result<Self, String> {
        let s: Self = serde_json::from_str(text).map_err(|e| format!("scenario: {e}"))?;
        // A bad profile is a bad file, refused when it is read.
        s.mismatch.resolve().map_err(|e| format!("scenario: {e}"))?;
        Ok(s)
    }

    /// The object: `object_vertices` if given, else the square box.
    pub fn shape(&self) -> Result<ObjectShape, push_mechanics::Error> {
        match &self.object_vertices {
            Some(v) => ObjectShape::from_vertices(v),
            None => ObjectShape::square(self.object_side),
        }
    }

    /// The robot: `pusher` if given, else the TurtleBot3 Burger.
    pub fn pusher_geometry(&self) -> Result<PusherGeometry, push_mechanics::Error> {
        match &self.pusher {
            Some(p) => PusherGeometry::new(p.bumper_x, p.bumper_width, &p.footprint, p.limits),
            None => Ok(PusherGeometry::turtlebot3_burger()),
        }
    }

    /// The obstacles as polygons (from the grid if one is given).
    pub fn obstacle_polygons(&self) -> Result<(Vec<ConvexPolygon>, [f64; 4]), String> {
        if let Some(map) = &self.map {
            let path = match &self.base_dir {
                Some(dir) => dir.join(map),
                None => std::path::PathBuf::from(map),
            };
            let grid = OccupancyGrid::from_ros_yaml(&path, push_planner::MapOptions::default())
                .map_err(|e| format!("field `map`: {e}"))?;
            let world = grid.to_world().map_err(|e| format!("field `map`: {e}"))?;
            return Ok((world.obstacles().cloned().collect(), world.bounds()));
        }
        if let Some(g) = &self.grid {
            let rows: Vec<Vec<bool>> = g
                .rows
                .iter()
                .map(|r| r.chars().map(|c| c == '#').collect())
                .collect();
            let grid = OccupancyGrid::from_rows(&rows, g.resolution, (g.origin[0], g.origin[1]))
                .map_err(|e| e.to_string())?;
            let world = grid.to_world().map_err(|e| e.to_string())?;
            return Ok((world.obstacles().cloned().collect(), world.bounds()));
        }
        let polys = self
            .obstacles
            .iter()
            .map(|p| ConvexPolygon::new(p).map_err(|e| e.to_string()))
            .collect::<Result<Vec<_>, _>>()?;
        Ok((polys, self.bounds))
    }

    /// The coordinator's settings for this scenario (deterministic planning).
    pub fn coordinator_config(&self) -> Result<CoordinatorConfig, String> {
        if !(self.time_limit.is_finite() && self.time_limit > 0.0 && self.time_limit <= 1e7) {
            return Err(format!(
                "time_limit must be in (0, 1e7] s, got {}",
                self.time_limit
            ));
        }
        let mut c = CoordinatorConfig {
            mu_contact: self.model_mu_contact,
            planning: PlanningMode::Deterministic,
            ..self.coordinator.clone()
        };
        c.planner.seed = self.seed;
        c.feasibility = match self.feasibility.as_str() {
            "dubins" => FeasibilityCondition::Dubins,
            "mpc" => FeasibilityCondition::MpcPrediction,
            "both" => FeasibilityCondition::Both,
            other => return Err(format!("unknown feasibility condition '{other}'")),
        };
        Ok(c)
    }

    /// Runs the scenario to the end; `progress` is called every simulated second.
    pub fn run(&self, progress: impl FnMut(f64, &str, f64)) -> Result<Episode, Error> {
        self.run_with(progress, |_, _, _, _| {})
    }

    /// The task's target (world frame).
    pub fn target(&self) -> Result<Target, push_mechanics::Error> {
        Ok(match self.target.theta {
            Some(theta) => Target::Pose(Pose2::new(self.target.x, self.target.y, theta)?),
            None => Target::Position(Vector2::new(self.target.x, self.target.y)),
        })
    }

    /// The simulated world and the coordinator for this scenario, before the first step.
    pub fn build(&self) -> Result<(SimWorld, Coordinator), Error> {
        let shape = self.shape()?;
        let pusher = self.pusher_geometry()?;
        let (obstacles, bounds) = self.obstacle_polygons().map_err(Error::InvalidTask)?;
        let plant = PlantParams {
            mu_contact: self.plant_mu_contact,
            mu_ground: self.plant_mu_ground,
            noise: self.noise,
            seed: self.seed,
            ..PlantParams::default()
        };
        let sim = SimWorld::new(SimConfig {
            shape: shape.clone(),
            pusher,
            plant,
            bounds,
            obstacles,
            robot: self.robot,
            object: self.object,
            disturbances: self.disturbances.clone(),
            dropouts: self.dropouts.clone(),
            mismatch: self.mismatch.resolve().map_err(Error::Config)?,
        })?;
        let target = self.target()?;
        let h = sim.handles();
        let coordinator = Coordinator::new(
            PushingTask { shape, target },
            self.coordinator_config().map_err(Error::Config)?,
            h.robot,
            h.localization,
            h.obstacles,
        )?;
        Ok((sim, coordinator))
    }

    /// [`Scenario::run`], calling `hook` after every tree tick with the time, the coordinator,
    /// the simulated world and the tick's events (for studies that look over its shoulder).
    pub fn run_with(
        &self,
        mut progress: impl FnMut(f64, &str, f64),
        mut hook: impl FnMut(f64, &Coordinator, &SimWorld, &[CoordinatorEvent]),
    ) -> Result<Episode, Error> {
        let (mut sim, mut coordinator) = self.build()?;
        let tolerance = self
            .coordinator_config()
            .map_err(Error::Config)?
            .target_tolerance;
        let mut log = RunLog {
            target: Some((Vector2::new(self.target.x, self.target.y), tolerance)),
            ..RunLog::default()
        };
        let dt = 0.1;
        let mut step = 0u64;
        let mut pending_events: Vec<CoordinatorEvent> = Vec::new();
        let goal = Vector2::new(self.target.x, self.target.y);
        loop {
            let t = step as f64 * dt;
            let report = coordinator.step(Duration::from_secs_f64(t))?;
            pending_events.extend(report.events);
            if log.plans.last().map(|p| p.0) != Some(coordinator.plan_version()) {
                if let Some(plan) = coordinator.plan() {
                    log.plans.push((coordinator.plan_version(), plan.clone()));
                }
            }
            if let Some(status) = report.status {
                hook(t, &coordinator, &sim, &pending_events);
                let (robot, object) = coordinator.poses();
                let u = sim.command();
                log.records.push(RunRecord {
                    t,
                    status: status.as_str().to_string(),
                    active: report.active.to_string(),
                    command: [u.v, u.omega],
                    plan_version: coordinator.plan_version(),
                    action: coordinator.action(),
                    contact: coordinator.in_proper_contact(),
                    robot,
                    object,
                    events: std::mem::take(&mut pending_events),
                });
            }
            if step.is_multiple_of(10) {
                let (_, object) = sim.true_poses();
                progress(t, report.active, (object.position() - goal).norm());
            }
            if let Some(status) = coordinator.finished() {
                let success = status == bt_core::Status::Success;
                let reason = if success {
                    "object at target".to_string()
                } else {
                    log.events()
                        .iter()
                        .rev()
                        .find_map(|(_, e)| match e {
                            CoordinatorEvent::TaskFailed { leaf, reason } => {
                                Some(format!("{leaf}: {reason}"))
                            }
                            _ => None,
                        })
                        .unwrap_or_else(|| "the tree failed".into())
                };
                return Ok(Episode {
                    success,
                    reason,
                    time: t,
                    collisions: sim.collisions(),
                    collision_log: sim.collision_log(),
                    log,
                    world: coordinator.world().clone(),
                    final_object: sim.true_poses().1,
                });
            }
            if t > self.time_limit {
                return Ok(Episode {
                    success: false,
                    reason: format!("time limit of {} s reached", self.time_limit),
                    time: t,
                    collisions: sim.collisions(),
                    collision_log: sim.collision_log(),
                    log,
                    world: coordinator.world().clone(),
                    final_object: sim.true_poses().1,
                });
            }
            for _ in sim.advance(dt)? {
                let (_, object) = sim.true_poses();
                log.disturbances.push((sim.time(), object));
            }
            step += 1;
        }
    }
}

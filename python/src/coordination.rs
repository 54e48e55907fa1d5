//! Scenarios, SimWorld episodes, and the coordinator on a robot stack written in Python.

use crate::convert::{from_python, path_of, pose_array, poses, to_python, PosePair};
use crate::errors::{ConfigError, OrRaise, TreeError};
use crate::geometry::PyCollisionWorld;
use crate::leaves::tick_from_python;
use crate::planning::{shape, target, PyPlan, PyPlanner};
use crate::stack::{PyLocalization, PyObstacles, PyRobot};
use bt_core::Tree;
use numpy::{PyArray1, PyArray2};
use push_coordinator::{
    leaf_names, tree_registry, Blackboard, Coordinator, CoordinatorConfig, PushingTask, RosBag,
    Scenario, SimWorld, Status, StepReport,
};
use push_mechanics::{ConvexPolygon, Pose2, PusherGeometry};
use push_planner::CollisionWorld;
use pyo3::prelude::*;
use pyo3::types::PyList;
use std::sync::{Arc, Mutex, PoisonError};
use std::time::Duration;

/// A tree status as py_trees spells it.
pub(crate) fn status_name(s: Status) -> &'static str {
    match s {
        Status::Success => "SUCCESS",
        Status::Failure => "FAILURE",
        Status::Running => "RUNNING",
        Status::Skipped => "SKIPPED",
    }
}

/// A pushing task in its simulated world: the scenario files' schema (README, "Scenario
/// files"), from a dict, a JSON/YAML file or text.
///
/// >>> s = Scenario({"object": {"x": -0.35, "y": -0.5, "theta": 0.0}, "target": {"x": 1.9, "y": 1.0}})
/// >>> s.run().success
/// True
#[pyclass(name = "Scenario", module = "pushing", frozen)]
#[derive(Clone)]
pub(crate) struct PyScenario(pub(crate) Scenario);

#[pymethods]
impl PyScenario {
    /// A scenario from a dict (the file schema) or the path of a scenario file.
    #[new]
    fn new(spec: &Bound<'_, PyAny>) -> PyResult<Self> {
        if let Some(path) = path_of(spec)? {
            return Scenario::from_file(path).map(Self).or_raise();
        }
        let text: String = spec
            .py()
            .import("json")?
            .call_method1("dumps", (spec,))?
            .extract()?;
        Scenario::from_json(&text).map(Self).or_raise()
    }

    /// A scenario from JSON text.
    #[staticmethod]
    fn from_json(text: &str) -> PyResult<Self> {
        Scenario::from_json(text).map(Self).or_raise()
    }

    /// A scenario from YAML text.
    #[staticmethod]
    fn from_yaml(text: &str) -> PyResult<Self> {
        Scenario::from_yaml(text).map(Self).or_raise()
    }

    /// The same scenario with another seed (noise and planner).
    fn with_seed(&self, seed: u64) -> Self {
        let mut s = self.0.clone();
        s.seed = seed;
        Self(s)
    }

    /// The scenario as a dict (the file schema, every field).
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        to_python(py, &self.0)
    }

    /// The object's start pose (world frame).
    #[getter]
    fn object<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        pose_array(py, self.0.object)
    }

    /// The robot's start pose (world frame).
    #[getter]
    fn robot<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        pose_array(py, self.0.robot)
    }

    /// The target `(x, y)` or `(x, y, theta)`.
    #[getter]
    fn target(&self) -> Vec<f64> {
        match self.0.target {
            push_planner::Target::Position(p) => vec![p.x, p.y],
            push_planner::Target::Pose(p) => vec![p.x, p.y, p.theta],
        }
    }

    /// The known obstacles and bounds (polygons, a ROS map or a grid).
    fn world(&self, py: Python<'_>) -> PyResult<PyCollisionWorld> {
        let (obstacles, b) = py.detach(|| self.0.obstacle_polygons()).or_raise()?;
        world_of(obstacles, b).map(PyCollisionWorld)
    }

    /// The planner the coordinator would use, with the scenario's settings.
    fn planner(&self, py: Python<'_>) -> PyResult<PyPlanner> {
        let config = self.0.coordinator_config().or_raise()?;
        let world = self.world(py)?.0;
        PyPlanner::build(
            world,
            &self.0.shape().or_raise()?,
            &self.0.pusher_geometry(),
            config.mu_contact,
            config.planner,
            config.dubins,
            config.mpc,
        )
    }

    /// Runs the episode in SimWorld to its verdict or time limit (deterministic: the same
    /// scenario gives the same episode). With `bag`, records it as a ROS 2 bag (a folder
    /// that must not exist or be empty). Runs without the interpreter lock.
    #[pyo3(signature = (bag = None))]
    fn run(&self, py: Python<'_>, bag: Option<std::path::PathBuf>) -> PyResult<PyEpisode> {
        let episode = py
            .detach(|| {
                let mut recorder = bag.as_deref().map(RosBag::create).transpose()?;
                let episode = self.0.run_with_steps(
                    |_, _, _| {},
                    |_, _, _, _| {},
                    |t, c, r| recorder.as_mut().map_or(Ok(()), |b| b.record(t, c, r)),
                )?;
                if let Some(b) = recorder {
                    b.finish()?;
                }
                Ok::<_, push_coordinator::Error>(episode)
            })
            .or_raise()?;
        Ok(PyEpisode(episode))
    }

    /// The simulated world and its coordinator before the first step, to drive by hand:
    /// `coordinator.step(t)` then `sim.advance(dt)`.
    fn build(&self, py: Python<'_>) -> PyResult<(PySimWorld, PyCoordinator)> {
        let (sim, coordinator) = py.detach(|| self.0.build()).or_raise()?;
        Ok((PySimWorld(sim), PyCoordinator::of(coordinator)?))
    }

    /// The coordinator for this scenario's task and settings on a robot stack of Python
    /// objects (see `Coordinator`).
    fn coordinator(
        &self,
        robot: Py<PyAny>,
        localization: Py<PyAny>,
        obstacles: Py<PyAny>,
    ) -> PyResult<PyCoordinator> {
        let task = PushingTask {
            shape: self.0.shape().or_raise()?,
            target: self.0.target,
        };
        let config = self.0.coordinator_config().or_raise()?;
        PyCoordinator::on(task, config, robot, localization, obstacles)
    }

    fn __repr__(&self) -> String {
        format!(
            "Scenario(object={:?}, target={:?}, seed={})",
            self.0.object, self.0.target, self.0.seed
        )
    }
}

fn world_of(obstacles: Vec<ConvexPolygon>, b: [f64; 4]) -> PyResult<CollisionWorld> {
    let mut world = CollisionWorld::new(b[0], b[1], b[2], b[3]).or_raise()?;
    for o in obstacles {
        world.add_obstacle(o).or_raise()?;
    }
    Ok(world)
}

/// How an episode ended, and its record.
#[pyclass(name = "Episode", module = "pushing", frozen)]
pub(crate) struct PyEpisode(push_coordinator::Episode);

#[pymethods]
impl PyEpisode {
    /// The object reached the target.
    #[getter]
    fn success(&self) -> bool {
        self.0.success
    }

    /// Why it ended.
    #[getter]
    fn reason(&self) -> &str {
        &self.0.reason
    }

    /// Simulated time (s).
    #[getter]
    fn time(&self) -> f64 {
        self.0.time
    }

    /// Obstacle collisions the plant refused.
    #[getter]
    fn collisions(&self) -> usize {
        self.0.collisions
    }

    /// The object's true final pose (world frame).
    #[getter]
    fn final_object<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        pose_array(py, self.0.final_object)
    }

    /// Tick times (s), one per tree tick.
    #[getter]
    fn times<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        let t: Vec<f64> = self.0.log.records.iter().map(|r| r.t).collect();
        PyArray1::from_vec(py, t)
    }

    /// Measured robot poses at each tick, `(n, 3)`.
    #[getter]
    fn robot<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        let p: Vec<Pose2> = self.0.log.records.iter().map(|r| r.robot).collect();
        poses(py, &p)
    }

    /// Measured object poses at each tick, `(n, 3)`.
    #[getter]
    fn object<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        let p: Vec<Pose2> = self.0.log.records.iter().map(|r| r.object).collect();
        poses(py, &p)
    }

    /// The run log's records (dicts, as the JSON-lines log has them).
    #[getter]
    fn records<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        to_python(py, &self.0.log.records)
    }

    /// The plans, in order.
    #[getter]
    fn plans(&self) -> Vec<PyPlan> {
        self.0
            .log
            .plans
            .iter()
            .map(|(_, p)| PyPlan(Arc::new(p.clone())))
            .collect()
    }

    /// The run log as JSON lines (the examples' `--log` format).
    fn log_jsonl(&self) -> PyResult<String> {
        let mut out = Vec::new();
        self.0
            .log
            .write_jsonl(&mut out)
            .map_err(|e| ConfigError::new_err(e.to_string()))?;
        Ok(String::from_utf8_lossy(&out).into_owned())
    }

    fn __repr__(&self) -> String {
        format!(
            "Episode(success={}, time={:.1}, reason={:?})",
            self.0.success, self.0.time, self.0.reason
        )
    }
}

/// The simulated world of a scenario: the plant, motion capture with noise and
/// dropouts, disturbances.
#[pyclass(name = "SimWorld", module = "pushing")]
pub(crate) struct PySimWorld(SimWorld);

#[pymethods]
impl PySimWorld {
    /// Advances `dt` seconds; returns the disturbances applied (dicts).
    fn advance<'py>(&mut self, py: Python<'py>, dt: f64) -> PyResult<Bound<'py, PyAny>> {
        let applied = self.0.advance(dt).or_raise()?;
        to_python(py, &applied)
    }

    /// Simulated time (s).
    #[getter]
    fn time(&self) -> f64 {
        self.0.time()
    }

    /// True `(robot, object)` poses (world frame).
    #[getter]
    fn true_poses<'py>(&self, py: Python<'py>) -> PosePair<'py> {
        let (r, o) = self.0.true_poses();
        (pose_array(py, r), pose_array(py, o))
    }

    /// Obstacle collisions the plant refused.
    #[getter]
    fn collisions(&self) -> usize {
        self.0.collisions()
    }

    /// The command the robot executes, `(v, omega)`.
    #[getter]
    fn command(&self) -> (f64, f64) {
        let u = self.0.command();
        (u.v, u.omega)
    }
}

/// The paper's coordinator: the behavior tree every 200 ms and the MPC every 100 ms,
/// commanding a robot through Python objects:
///
/// * `robot.send_velocity(v, omega)`, `robot.stop()` (optional), `robot.geometry` (optional
///   dict, the scenario's `pusher` form; a TurtleBot3 Burger without it);
/// * `localization.robot_pose()`, `localization.object_pose()`: `(stamp_s, (x, y, theta))`
///   or `None`;
/// * `obstacles.obstacles()`, `obstacles.bounds()`, `obstacles.version()` (optional).
///
/// An exception in a callback is a hardware fault: a safety stop naming it, then a
/// resume when the calls succeed again.
#[pyclass(name = "Coordinator", module = "pushing", frozen)]
pub(crate) struct PyCoordinator {
    coordinator: Mutex<Coordinator>,
    /// The paper's leaves, each a tree of one, for trees ticked from Python (`step_with`).
    leaves: Mutex<Vec<(&'static str, Tree<Blackboard>)>>,
}

impl PyCoordinator {
    fn on(
        task: PushingTask,
        config: CoordinatorConfig,
        robot: Py<PyAny>,
        localization: Py<PyAny>,
        obstacles: Py<PyAny>,
    ) -> PyResult<Self> {
        let (geometry, first) = Python::attach(|py| -> PyResult<_> {
            let r = robot.bind(py);
            let geometry = match r.getattr("geometry") {
                Ok(g) if !g.is_none() => {
                    let g = if g.is_callable() { g.call0()? } else { g };
                    from_python(&g, "robot.geometry")?
                }
                _ => PusherGeometry::turtlebot3_burger(),
            };
            Ok((geometry, PyObstacles::fetch(py, obstacles.bind(py))?))
        })?;
        let robot = PyRobot {
            obj: robot,
            geometry,
        };
        let obstacles = PyObstacles {
            obj: obstacles,
            last: Mutex::new(first),
        };
        Coordinator::new(
            task,
            config,
            Box::new(robot),
            Box::new(PyLocalization(localization)),
            Box::new(obstacles),
        )
        .or_raise()
        .and_then(Self::of)
    }

    fn of(coordinator: Coordinator) -> PyResult<Self> {
        let registry = tree_registry();
        let leaves = leaf_names::ALL
            .iter()
            .map(|name| {
                let id = name.trim_end_matches(['?', '!']);
                let xml = format!(
                    r#"<root BTCPP_format="4"><BehaviorTree ID="Leaf"><{id} name="{name}"/></BehaviorTree></root>"#
                );
                let tree = registry.load_tree(&xml).map_err(|e| TreeError::new_err(e.to_string()))?;
                Ok((*name, tree))
            })
            .collect::<PyResult<_>>()?;
        Ok(Self {
            coordinator: Mutex::new(coordinator),
            leaves: Mutex::new(leaves),
        })
    }

    /// The coordinator, or an error while a step holds it (a tree's tick reading it
    /// during `step_with`, another thread stepping): never a wait that could deadlock.
    fn lock(&self) -> PyResult<std::sync::MutexGuard<'_, Coordinator>> {
        match self.coordinator.try_lock() {
            Ok(c) => Ok(c),
            Err(std::sync::TryLockError::Poisoned(p)) => Ok(p.into_inner()),
            Err(std::sync::TryLockError::WouldBlock) => Err(TreeError::new_err(
                "the coordinator is in a step: read it before or after step/step_with",
            )),
        }
    }
}

#[pymethods]
impl PyCoordinator {
    /// A coordinator pushing `object` (a square's side in m, or `(n, 2)` vertices) to
    /// `target` with `settings` (a dict or a settings file; docs/SETTINGS.md).
    #[new]
    #[pyo3(signature = (robot, localization, obstacles, target, object = None, settings = None))]
    fn new(
        robot: Py<PyAny>,
        localization: Py<PyAny>,
        obstacles: Py<PyAny>,
        target: &Bound<'_, PyAny>,
        object: Option<&Bound<'_, PyAny>>,
        settings: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Self> {
        let shape = match object {
            Some(o) => shape(o)?,
            None => push_mechanics::ObjectShape::square(0.09).or_raise()?,
        };
        let config: CoordinatorConfig = crate::convert::settings(settings, "coordinator settings")?;
        let task = PushingTask {
            shape,
            target: self::target(target)?,
        };
        Self::on(task, config, robot, localization, obstacles)
    }

    /// Does what is due at `now` (s, the clock of the pose stamps): read poses, tick the
    /// tree, run the MPC, command the robot. Runs without the interpreter lock (the
    /// callbacks take it).
    fn step(&self, py: Python<'_>, now: f64) -> PyResult<PyStepReport> {
        let now = step_time(now)?;
        let mut coordinator = self.lock()?;
        let coordinator: &mut Coordinator = &mut coordinator;
        let report = py.detach(|| coordinator.step(now)).or_raise()?;
        PyStepReport::of(py, report)
    }

    /// `step` with the tree ticked from Python: when a tick is due, `tick(leaves)` is
    /// called and returns the root's status (as `BehaviorTree` leaves do); `leaves.tick(name)`
    /// ticks one of the paper's leaves (`"ComputePlan!"`, ...) on the coordinator's
    /// blackboard and `leaves.halt(name)` cancels it. `pushing.pytrees` builds py_trees
    /// behaviours on this. An exception in `tick` fails the tick, ending the task, and is
    /// raised as `LeafError` with it as the cause.
    fn step_with(&self, py: Python<'_>, now: f64, tick: Py<PyAny>) -> PyResult<PyStepReport> {
        let now = step_time(now)?;
        let mut raised: Option<PyErr> = None;
        let mut coordinator = self.lock()?;
        let coordinator: &mut Coordinator = &mut coordinator;
        let report = py.detach(|| {
            let mut leaves = self.leaves.lock().unwrap_or_else(PoisonError::into_inner);
            coordinator.step_with_tree(now, &mut |bb| {
                let (status, err) = tick_from_python(&tick, bb, &mut leaves);
                raised = raised.take().or(err);
                status
            })
        });
        if let Some(e) = raised {
            return Err(e);
        }
        PyStepReport::of(py, report.or_raise()?)
    }

    /// The plan under way, if any.
    #[getter]
    fn plan(&self) -> PyResult<Option<PyPlan>> {
        Ok(self.lock()?.plan().map(|p| PyPlan(Arc::new(p.clone()))))
    }

    /// How many plans were made.
    #[getter]
    fn plan_version(&self) -> PyResult<u32> {
        Ok(self.lock()?.plan_version())
    }

    /// The last measured `(robot, object)` poses (world frame).
    #[getter]
    fn poses<'py>(&self, py: Python<'py>) -> PyResult<PosePair<'py>> {
        let (r, o) = self.lock()?.poses();
        Ok((pose_array(py, r), pose_array(py, o)))
    }

    /// `None` while running, else `"SUCCESS"` or `"FAILURE"`.
    #[getter]
    fn finished(&self) -> PyResult<Option<&'static str>> {
        Ok(self.lock()?.finished().map(status_name))
    }

    /// The leaf that last ran.
    #[getter]
    fn active(&self) -> PyResult<&'static str> {
        Ok(self.lock()?.active())
    }

    /// The last MPC prediction, an `(N + 1, 3)` array of pushing states, if any.
    #[getter]
    fn mpc_prediction<'py>(&self, py: Python<'py>) -> PyResult<Option<Bound<'py, PyArray2<f64>>>> {
        Ok(self
            .lock()?
            .mpc_solution()
            .map(|s| poses(py, &s.prediction)))
    }

    /// The safety stop in force, as text, if any.
    #[getter]
    fn safety_fault(&self) -> PyResult<Option<String>> {
        Ok(self.lock()?.safety_fault().map(|c| c.to_string()))
    }

    /// Task time (s).
    #[getter]
    fn task_time(&self) -> PyResult<f64> {
        Ok(self.lock()?.task_time().as_secs_f64())
    }

    /// The tree as text.
    fn render_tree(&self) -> PyResult<String> {
        Ok(self.lock()?.tree().render_text(bt_core::Symbols::Ascii))
    }
}

fn step_time(now: f64) -> PyResult<Duration> {
    if !(now.is_finite() && (0.0..1e12).contains(&now)) {
        return Err(crate::errors::InvalidInputError::new_err(format!(
            "now must be a time in seconds in [0, 1e12), got {now}"
        )));
    }
    Ok(Duration::from_secs_f64(now))
}

/// What one coordinator step did.
#[pyclass(name = "StepReport", module = "pushing", frozen, get_all)]
pub(crate) struct PyStepReport {
    /// The root's status after this step's tick, `None` if no tick was due.
    status: Option<&'static str>,
    /// The command sent `(v, omega)`, `None` if no control update was due.
    command: Option<(f64, f64)>,
    /// The leaf that last ran.
    active: &'static str,
    /// Events since the last step (dicts with an `event` key).
    events: Py<PyList>,
    /// The robot was stopped for safety, or the task is over.
    stopped: bool,
}

impl PyStepReport {
    fn of(py: Python<'_>, r: StepReport) -> PyResult<Self> {
        let events = to_python(py, &r.events)?.cast_into::<PyList>()?.unbind();
        Ok(Self {
            status: r.status.map(status_name),
            command: r.command.map(|u| (u.v, u.omega)),
            active: r.active,
            events,
            stopped: r.stopped,
        })
    }
}

#[pymethods]
impl PyStepReport {
    fn __repr__(&self, py: Python<'_>) -> String {
        format!(
            "StepReport(status={:?}, command={:?}, active={:?}, events={}, stopped={})",
            self.status,
            self.command,
            self.active,
            self.events.bind(py).len(),
            self.stopped
        )
    }
}

pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyScenario>()?;
    m.add_class::<PyEpisode>()?;
    m.add_class::<PySimWorld>()?;
    m.add_class::<PyCoordinator>()?;
    m.add_class::<PyStepReport>()?;
    m.add_class::<crate::leaves::PyLeaves>()?;
    Ok(())
}

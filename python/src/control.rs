//! One MPC solve and its prediction; the quasi-static plant the simulator pushes with.

use crate::convert::{from_python, pose, pose_array, poses, PosePair};
use crate::errors::OrRaise;
use crate::planning::{reference_of, shape};
use numpy::{PyArray1, PyArray2};
use push_mechanics::{
    ContactMode, ConvexPolygon, PlantParams, PusherGeometry, QuasiStaticPlant, SideContact,
    Unicycle,
};
use push_mpc::{LtvMpc, MpcConfig, MpcSettings, MpcSolution};
use push_planner::CollisionWorld;
use pyo3::prelude::*;
use std::sync::Mutex;

/// The LTV-MPC for one contact mode: from the pushing state and a reference window, the
/// command and the predicted states. It keeps its solver between calls (warm starts and
/// the miss policy), as on the robot. Made by `Planner.mpc(contact)`.
#[pyclass(name = "Mpc", module = "pushing", frozen)]
pub(crate) struct PyMpc {
    mpc: Mutex<LtvMpc>,
    side: usize,
    world: CollisionWorld,
}

impl PyMpc {
    pub(crate) fn build(
        contact: &SideContact,
        settings: &MpcSettings,
        world: &CollisionWorld,
    ) -> PyResult<Self> {
        let mpc = MpcConfig::builder()
            .settings(settings.clone())
            .pushing(contact)
            .build()
            .and_then(LtvMpc::new)
            .or_raise()?;
        Ok(Self {
            mpc: Mutex::new(mpc),
            side: contact.side(),
            world: world.clone(),
        })
    }

    fn lock(&self) -> std::sync::MutexGuard<'_, LtvMpc> {
        self.mpc
            .lock()
            .unwrap_or_else(std::sync::PoisonError::into_inner)
    }
}

#[pymethods]
impl PyMpc {
    /// Solves at pushing state `state` (object centre, robot heading; world frame),
    /// tracking `reference` (a `PushAction` or its array) from sample `start`, clear of the
    /// world's obstacles near the window. Runs without the interpreter lock.
    #[pyo3(signature = (state, reference, start = 0))]
    fn solve(
        &self,
        py: Python<'_>,
        state: &Bound<'_, PyAny>,
        reference: &Bound<'_, PyAny>,
        start: usize,
    ) -> PyResult<PyMpcSolution> {
        let state = pose(state)?;
        let reference = reference_of(reference, self.side)?;
        let mut guard = self.lock();
        let mpc: &mut LtvMpc = &mut guard;
        let window = mpc.window_bounds(state, &reference, start);
        let obstacles: Vec<ConvexPolygon> = self
            .world
            .obstacles_near(window, mpc.obstacle_reach())
            .into_iter()
            .cloned()
            .collect();
        let solution = py
            .detach(|| mpc.solve(state, &reference, start, &obstacles))
            .or_raise()?;
        Ok(PyMpcSolution(solution))
    }

    /// The prediction horizon N (steps).
    #[getter]
    fn horizon(&self) -> usize {
        self.lock().config().horizon()
    }

    /// The sample time (s).
    #[getter]
    fn sample_time(&self) -> f64 {
        self.lock().config().sample_time()
    }

    /// Forgets the previous solutions (a new reference, a new start).
    fn reset(&self) {
        self.lock().reset()
    }
}

/// One MPC solution.
#[pyclass(name = "MpcSolution", module = "pushing", frozen)]
pub(crate) struct PyMpcSolution(pub(crate) MpcSolution);

#[pymethods]
impl PyMpcSolution {
    /// The command to apply now, `(v, omega)` (m/s, rad/s).
    #[getter]
    fn command(&self) -> (f64, f64) {
        (self.0.command.v, self.0.command.omega)
    }

    /// The optimal inputs, an `(N, 2)` array of `[v, omega]`.
    #[getter]
    fn inputs<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        crate::convert::rows(py, self.0.inputs.iter().map(|u| [u.v, u.omega]))
    }

    /// The predicted pushing states, an `(N + 1, 3)` array (world frame).
    #[getter]
    fn prediction<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        poses(py, &self.0.prediction)
    }

    /// The predicted robot poses, an `(N + 1, 3)` array (world frame).
    #[getter]
    fn robot_prediction<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        poses(py, &self.0.robot_prediction)
    }

    /// The reference window compared with, an `(N + 1, 3)` array.
    #[getter]
    fn reference<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        poses(py, &self.0.reference)
    }

    /// The QP objective.
    #[getter]
    fn cost(&self) -> f64 {
        self.0.cost
    }

    /// `"Solved"`, `"AlmostSolved"`, `"LastIterate"` or `"Shifted"`.
    #[getter]
    fn status(&self) -> String {
        format!("{:?}", self.0.status)
    }

    /// Interior-point iterations.
    #[getter]
    fn iterations(&self) -> u32 {
        self.0.iterations
    }

    /// Largest obstacle slack used (m).
    #[getter]
    fn max_slack(&self) -> f64 {
        self.0.max_slack
    }

    fn __repr__(&self) -> String {
        format!(
            "MpcSolution(command=({:.4}, {:.4}), status={:?}, cost={:.4})",
            self.0.command.v, self.0.command.omega, self.0.status, self.0.cost
        )
    }
}

/// The quasi-static plant: a differential-drive robot with a flat bumper pushing a
/// polygonal object on a floor with friction (limit surface, Coulomb contact), as
/// `SimWorld` steps it.
///
/// >>> plant = Plant(0.09, robot=(-0.2, 0.0, 0.0), object=(0.0, 0.0, 0.0))
/// >>> outcome = plant.step(0.1, 0.05, 0.0)
#[pyclass(name = "Plant", module = "pushing")]
pub(crate) struct PyPlant(QuasiStaticPlant);

#[pymethods]
impl PyPlant {
    /// A plant with a box of side `object_shape` (m; or `(n, 2)` vertices), a TurtleBot3
    /// Burger at `robot` and the object at `object` (world frame). `params`: a dict of
    /// plant parameters (`mu_contact`, `mu_ground`, `noise`, `seed`, ...).
    #[new]
    #[pyo3(signature = (object_shape, robot, object, params = None))]
    fn new(
        object_shape: &Bound<'_, PyAny>,
        robot: &Bound<'_, PyAny>,
        object: &Bound<'_, PyAny>,
        params: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Self> {
        let params: PlantParams = match params {
            Some(p) => from_python(p, "plant params")?,
            None => PlantParams::default(),
        };
        QuasiStaticPlant::new(
            shape(object_shape)?,
            PusherGeometry::turtlebot3_burger(),
            params,
            pose(robot)?,
            pose(object)?,
        )
        .map(Self)
        .or_raise()
    }

    /// Advances `dt` seconds under the command `(v, omega)`; returns what the contact did.
    fn step<'py>(
        &mut self,
        py: Python<'py>,
        dt: f64,
        v: f64,
        omega: f64,
    ) -> PyResult<Bound<'py, PyAny>> {
        let outcome = self.0.step(dt, Unicycle::new(v, omega)).or_raise()?;
        let modes: Vec<Option<&str>> = outcome
            .contact
            .modes
            .iter()
            .map(|m| {
                m.map(|m| match m {
                    ContactMode::Sticking => "sticking",
                    ContactMode::SlidingPositive => "sliding_positive",
                    ContactMode::SlidingNegative => "sliding_negative",
                    ContactMode::Separating => "separating",
                })
            })
            .collect();
        let d = pyo3::types::PyDict::new(py);
        d.set_item("pushing", outcome.contact.pushing())?;
        d.set_item("sticking", outcome.contact.sticking())?;
        d.set_item("modes", modes)?;
        d.set_item("normal_force", outcome.contact.normal_force)?;
        d.set_item("robot_collision", outcome.robot_collision)?;
        d.set_item("object_collision", outcome.object_collision)?;
        Ok(d.into_any())
    }

    /// Places robot and object (world frame); raises if they overlap.
    fn place(&mut self, robot: &Bound<'_, PyAny>, object: &Bound<'_, PyAny>) -> PyResult<()> {
        self.0.place(pose(robot)?, pose(object)?).or_raise()
    }

    /// Adds a convex obstacle; returns its index.
    fn add_obstacle(&mut self, vertices: &Bound<'_, PyAny>) -> PyResult<usize> {
        self.0
            .add_obstacle(&crate::convert::vertices(vertices)?)
            .or_raise()
    }

    /// The robot's true pose `[x, y, theta]`.
    #[getter]
    fn robot<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        pose_array(py, self.0.robot())
    }

    /// The object's true pose `[x, y, theta]`.
    #[getter]
    fn object<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        pose_array(py, self.0.object())
    }

    /// Simulated time (s).
    #[getter]
    fn time(&self) -> f64 {
        self.0.time()
    }

    /// Noisy measurements of `(robot, object)`, as motion capture gives them.
    fn measure<'py>(&mut self, py: Python<'py>) -> PosePair<'py> {
        let (r, o) = self.0.measure();
        (pose_array(py, r), pose_array(py, o))
    }
}

pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyMpc>()?;
    m.add_class::<PyMpcSolution>()?;
    m.add_class::<PyPlant>()?;
    Ok(())
}

//! The two-layer planner, its plans, and Alg. 1 (the Dubins feasibility check).

use crate::convert::{pose, pose_array, poses, rows};
use crate::errors::{InvalidInputError, OrRaise};
use crate::geometry::{footprint_parts, PyCollisionWorld, PyDubinsPath};
use numpy::{PyArray1, PyArray2, PyReadonlyArray2};
use push_mechanics::{
    ObjectShape, Pose2, PusherGeometry, ReferenceSample, ReferenceTrajectory, SideContact,
    Unicycle, Vector2,
};
use push_mpc::MpcSettings;
use push_planner::{
    Feasibility, FeasibilityChecker, FeasibilityConfig, ManipulationPlan, Planner, PlannerConfig,
    PushAction, Target,
};
use pyo3::prelude::*;
use std::sync::Arc;

/// A target from Python: `(x, y)` (any heading) or `(x, y, theta)` (world frame).
pub(crate) fn target(obj: &Bound<'_, PyAny>) -> PyResult<Target> {
    if let Ok([x, y]) = obj.extract::<[f64; 2]>() {
        Pose2::new(x, y, 0.0).or_raise()?;
        return Ok(Target::Position(Vector2::new(x, y)));
    }
    Ok(Target::Pose(pose(obj).map_err(|_| {
        InvalidInputError::new_err("a target is (x, y) or (x, y, theta)")
    })?))
}

/// The object's shape from Python: a side length (a square, m) or an `(n, 2)` array of
/// vertices (object frame, convex).
pub(crate) fn shape(obj: &Bound<'_, PyAny>) -> PyResult<ObjectShape> {
    if let Ok(side) = obj.extract::<f64>() {
        return ObjectShape::square(side).or_raise();
    }
    ObjectShape::from_vertices(&crate::convert::vertices(obj)?).or_raise()
}

/// The two-layer planner (the guide's path, then A* over pushing actions), with the Alg. 1
/// and MPC settings of the same task.
///
/// >>> planner = Planner(CollisionWorld.authors_arena())
/// >>> plan = planner.plan((-0.35, -0.5, 0.0), (1.9, 1.0))
/// >>> plan.length > 2.0
/// True
#[pyclass(name = "Planner", module = "pushing", frozen)]
pub(crate) struct PyPlanner {
    pub(crate) planner: Planner,
    pub(crate) dubins: FeasibilityConfig,
    pub(crate) mpc: MpcSettings,
}

impl PyPlanner {
    pub(crate) fn build(
        world: push_planner::CollisionWorld,
        shape: &ObjectShape,
        pusher: &PusherGeometry,
        mu_contact: f64,
        config: PlannerConfig,
        dubins: FeasibilityConfig,
        mpc: MpcSettings,
    ) -> PyResult<Self> {
        let contacts = SideContact::all_sides(shape, pusher, mu_contact).or_raise()?;
        let planner = Planner::new(&contacts, world, config).or_raise()?;
        Ok(Self {
            planner,
            dubins,
            mpc,
        })
    }

    fn contact(&self, contact: usize) -> PyResult<&SideContact> {
        self.planner.contact_modes().get(contact).ok_or_else(|| {
            InvalidInputError::new_err(format!(
                "no contact {contact}: the planner has {} (PushAction.contact)",
                self.planner.contact_modes().len()
            ))
        })
    }
}

#[pymethods]
impl PyPlanner {
    /// A planner for a box of side `object` (m; or an `(n, 2)` array of vertices) pushed
    /// by a TurtleBot3 Burger in `world`. `settings` is a dict or a JSON/YAML file of the
    /// planner's settings (docs/SETTINGS.md, group `planner`).
    #[new]
    #[pyo3(signature = (world, object = None, mu_contact = 0.2, settings = None))]
    fn new(
        world: &PyCollisionWorld,
        object: Option<&Bound<'_, PyAny>>,
        mu_contact: f64,
        settings: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Self> {
        let shape = match object {
            Some(o) => shape(o)?,
            None => ObjectShape::square(0.09).or_raise()?,
        };
        let config: PlannerConfig = crate::convert::settings(settings, "planner settings")?;
        Self::build(
            world.0.clone(),
            &shape,
            &PusherGeometry::turtlebot3_burger(),
            mu_contact,
            config,
            FeasibilityConfig::default(),
            MpcSettings::default(),
        )
    }

    /// A manipulation plan from the object's pose to `target` (`(x, y)` or `(x, y, theta)`,
    /// world frame). Raises `NoPlanError` (its `kind` names the cause) when the bounded
    /// search finds none. Runs without the interpreter lock.
    fn plan(
        &self,
        py: Python<'_>,
        object: &Bound<'_, PyAny>,
        target: &Bound<'_, PyAny>,
    ) -> PyResult<PyPlan> {
        let (object, target) = (pose(object)?, self::target(target)?);
        let plan = py.detach(|| self.planner.plan(object, target)).or_raise()?;
        Ok(PyPlan(Arc::new(plan)))
    }

    /// Raises if `target` cannot hold the object (in an obstacle, off the map).
    fn check_target(&self, target: &Bound<'_, PyAny>) -> PyResult<()> {
        self.planner.check_target(self::target(target)?).or_raise()
    }

    /// The planner's world.
    #[getter]
    fn world(&self) -> PyCollisionWorld {
        PyCollisionWorld(self.planner.world().clone())
    }

    /// The turning radius of the pushing paths (m).
    #[getter]
    fn radius(&self) -> f64 {
        self.planner.radius()
    }

    /// The contact modes plans use, as `(side, lateral offset)` pairs; a
    /// `PushAction.contact` indexes this list.
    #[getter]
    fn contact_modes(&self) -> Vec<(usize, f64)> {
        self.planner
            .contact_modes()
            .iter()
            .map(|c| (c.side(), c.lateral()))
            .collect()
    }

    /// Alg. 1 for pushing with contact mode `contact` (the task's Alg. 1 settings).
    #[pyo3(signature = (contact = 0))]
    fn feasibility_checker(&self, contact: usize) -> PyResult<PyFeasibilityChecker> {
        let c = self.contact(contact)?;
        let checker = FeasibilityChecker::new(c, self.planner.radius(), self.dubins).or_raise()?;
        Ok(PyFeasibilityChecker {
            checker,
            contact: c.clone(),
            world: self.planner.world().clone(),
        })
    }

    /// The LTV-MPC for pushing with contact mode `contact` (the task's MPC settings).
    #[pyo3(signature = (contact = 0))]
    fn mpc(&self, contact: usize) -> PyResult<crate::control::PyMpc> {
        crate::control::PyMpc::build(self.contact(contact)?, &self.mpc, self.planner.world())
    }
}

/// A manipulation plan: pushing actions in order.
#[pyclass(name = "ManipulationPlan", module = "pushing", frozen)]
pub(crate) struct PyPlan(pub(crate) Arc<ManipulationPlan>);

#[pymethods]
impl PyPlan {
    /// The pushing actions.
    #[getter]
    fn actions(&self) -> Vec<PyPushAction> {
        (0..self.0.actions.len())
            .map(|i| PyPushAction {
                plan: self.0.clone(),
                index: i,
            })
            .collect()
    }

    /// Total pushing length (m).
    #[getter]
    fn length(&self) -> f64 {
        self.0.length
    }

    /// Repositionings between actions.
    #[getter]
    fn side_changes(&self) -> usize {
        self.0.side_changes
    }

    /// The guide's path of the object's centre, an `(n, 2)` array (world frame).
    #[getter]
    fn object_path<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        rows(py, self.0.object_path.iter().map(|p| [p.x, p.y]))
    }

    fn __len__(&self) -> usize {
        self.0.actions.len()
    }

    fn __repr__(&self) -> String {
        format!(
            "ManipulationPlan(actions={}, length={:.3}, side_changes={})",
            self.0.actions.len(),
            self.0.length,
            self.0.side_changes
        )
    }
}

/// One pushing action: a contact mode and its timed reference.
#[pyclass(name = "PushAction", module = "pushing", frozen)]
#[derive(Clone)]
pub(crate) struct PyPushAction {
    plan: Arc<ManipulationPlan>,
    index: usize,
}

impl PyPushAction {
    pub(crate) fn action(&self) -> &PushAction {
        &self.plan.actions[self.index]
    }
}

#[pymethods]
impl PyPushAction {
    /// The contact mode (an index into `Planner.contact_modes`).
    #[getter]
    fn contact(&self) -> usize {
        self.action().contact
    }

    /// The object's side pushed.
    #[getter]
    fn side(&self) -> usize {
        self.action().side
    }

    /// Where the side's midpoint sits on the bumper (m, robot +y).
    #[getter]
    fn lateral(&self) -> f64 {
        self.action().lateral
    }

    /// How the action moves the object: `"sticking"` (the MPC tracks the reference) or
    /// `"sliding_turn"` (the robot turns as the reference's commands say while the side
    /// slides along the bumper; the next action starts in the contact it ends in).
    #[getter]
    fn motion(&self) -> &'static str {
        match self.action().motion {
            push_planner::PushMotion::Sticking => "sticking",
            push_planner::PushMotion::SlidingTurn { .. } => "sliding_turn",
        }
    }

    /// The reference: an `(n, 6)` array of `[t, x, y, theta, v, omega]`, pushing states
    /// (object centre, robot heading; world frame) and nominal commands.
    #[getter]
    fn reference<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        reference_rows(py, &self.action().trajectory)
    }

    fn __repr__(&self) -> String {
        let a = self.action();
        format!(
            "PushAction(side={}, lateral={:.3}, motion={}, samples={})",
            a.side,
            a.lateral,
            self.motion(),
            a.trajectory.len()
        )
    }
}

pub(crate) fn reference_rows<'py>(
    py: Python<'py>,
    r: &ReferenceTrajectory,
) -> Bound<'py, PyArray2<f64>> {
    rows(
        py,
        r.samples()
            .iter()
            .map(|s| [s.t, s.state.x, s.state.y, s.state.theta, s.u.v, s.u.omega]),
    )
}

/// A reference from a `PushAction` or an `(n, 6)` array as `PushAction.reference` gives.
pub(crate) fn reference_of(obj: &Bound<'_, PyAny>, side: usize) -> PyResult<ReferenceTrajectory> {
    if let Ok(a) = obj.cast::<PyPushAction>() {
        return Ok(a.get().action().trajectory.clone());
    }
    let a: PyReadonlyArray2<'_, f64> = obj.extract().map_err(|_| {
        InvalidInputError::new_err("a reference is a PushAction or an (n, 6) array")
    })?;
    let a = a.as_array();
    if a.ncols() != 6 {
        return Err(InvalidInputError::new_err(format!(
            "a reference array has 6 columns [t, x, y, theta, v, omega], got {}",
            a.ncols()
        )));
    }
    let samples = a
        .rows()
        .into_iter()
        .map(|r| {
            Ok(ReferenceSample {
                t: r[0],
                state: Pose2::new(r[1], r[2], r[3]).or_raise()?,
                u: Unicycle::new(r[4], r[5]),
            })
        })
        .collect::<PyResult<Vec<_>>>()?;
    ReferenceTrajectory::new(samples, side).or_raise()
}

/// Alg. 1: is the reference still reachable from the object's pose by a collision-free
/// Dubins path of the robot and object in contact?
#[pyclass(name = "FeasibilityChecker", module = "pushing", frozen)]
pub(crate) struct PyFeasibilityChecker {
    checker: FeasibilityChecker,
    contact: SideContact,
    world: push_planner::CollisionWorld,
}

#[pymethods]
impl PyFeasibilityChecker {
    /// Alg. 1 for the object at `object` (world frame) and `reference` (a `PushAction`
    /// or its `(n, 6)` array), in `world` (the planner's by default).
    #[pyo3(signature = (reference, object, world = None))]
    fn check(
        &self,
        py: Python<'_>,
        reference: &Bound<'_, PyAny>,
        object: &Bound<'_, PyAny>,
        world: Option<&PyCollisionWorld>,
    ) -> PyResult<PyFeasibility> {
        let reference = reference_of(reference, self.contact.side())?;
        let object = pose(object)?;
        let world = world.map_or(&self.world, |w| &w.0);
        let verdict = py
            .detach(|| self.checker.check(&reference, object, world))
            .or_raise()?;
        Ok(PyFeasibility(verdict))
    }

    /// The robot's pose (world frame) in ideal contact with the object at `object`.
    fn robot_pose<'py>(
        &self,
        py: Python<'py>,
        object: &Bound<'_, PyAny>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        Ok(pose_array(py, self.contact.robot_pose(pose(object)?)))
    }

    /// The robot poses (world frame) that push along each sample of `reference`: the
    /// goals of Alg. 1's Dubins paths, an `(n, 3)` array.
    fn robot_goals<'py>(
        &self,
        py: Python<'py>,
        reference: &Bound<'_, PyAny>,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let r = reference_of(reference, self.contact.side())?;
        let model = self.contact.model();
        let goals: Vec<Pose2> = r
            .samples()
            .iter()
            .map(|s| model.robot_pose(s.state))
            .collect();
        Ok(poses(py, &goals))
    }

    /// The pushing state (object centre, robot heading) of the robot at `robot`.
    fn pushing_state<'py>(
        &self,
        py: Python<'py>,
        robot: &Bound<'_, PyAny>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        Ok(pose_array(
            py,
            self.contact.model().object_state(pose(robot)?),
        ))
    }

    /// The robot+object footprint checked along the paths: convex parts, each an `(n, 2)`
    /// array in the robot's frame.
    #[getter]
    fn footprint<'py>(&self, py: Python<'py>) -> Vec<Bound<'py, PyArray2<f64>>> {
        footprint_parts(py, self.checker.footprint())
    }

    /// The paths' turning radius (m).
    #[getter]
    fn radius(&self) -> f64 {
        self.checker.radius()
    }

    /// The settings in force (a dict: sampling, lookahead, tube, clearance).
    #[getter]
    fn settings<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        crate::convert::to_python(py, self.checker.config())
    }
}

/// Alg. 1's verdict.
#[pyclass(name = "Feasibility", module = "pushing", frozen)]
pub(crate) struct PyFeasibility(Feasibility);

#[pymethods]
impl PyFeasibility {
    /// Whether the reference is reachable.
    #[getter]
    fn feasible(&self) -> bool {
        self.0.is_feasible()
    }

    /// The reference sample reached (`None` when infeasible).
    #[getter]
    fn index(&self) -> Option<usize> {
        match self.0 {
            Feasibility::Feasible { index, .. } | Feasibility::OnReference { index } => Some(index),
            Feasibility::Infeasible { .. } => None,
        }
    }

    /// Dubins paths examined.
    #[getter]
    fn examined(&self) -> usize {
        match self.0 {
            Feasibility::Feasible { examined, .. } | Feasibility::Infeasible { examined, .. } => {
                examined
            }
            Feasibility::OnReference { .. } => 0,
        }
    }

    /// The collision-free path found, if one was needed.
    #[getter]
    fn path(&self) -> Option<PyDubinsPath> {
        match &self.0 {
            Feasibility::Feasible { path, .. } => Some(PyDubinsPath(*path)),
            _ => None,
        }
    }

    /// Why it is infeasible (`"StartInCollision"`, `"EveryPathCollides"`), or `None`.
    #[getter]
    fn reason(&self) -> Option<String> {
        match &self.0 {
            Feasibility::Infeasible { reason, .. } => Some(format!("{reason:?}")),
            _ => None,
        }
    }

    fn __bool__(&self) -> bool {
        self.0.is_feasible()
    }

    fn __repr__(&self) -> String {
        format!("Feasibility({:?})", self.0)
    }
}

pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyPlanner>()?;
    m.add_class::<PyPlan>()?;
    m.add_class::<PyPushAction>()?;
    m.add_class::<PyFeasibilityChecker>()?;
    m.add_class::<PyFeasibility>()?;
    Ok(())
}

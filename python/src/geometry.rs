//! Dubins paths and the collision world (world frame, metres, radians).

use crate::convert::{pose, pose_array, rows, vertices};
use crate::errors::OrRaise;
use numpy::{PyArray1, PyArray2};
use push_mechanics::ConvexPolygon;
use push_planner::{CollisionWorld, DubinsPath, Footprint, MapOptions, OccupancyGrid};
use pyo3::prelude::*;

/// The shortest path of bounded curvature between two poses (Walker's six words).
///
/// >>> p = DubinsPath.shortest((0, 0, 0), (1, 1, 1.57), 0.47)
/// >>> round(p.length, 3) > 1.0
/// True
#[pyclass(name = "DubinsPath", module = "pushing", frozen)]
#[derive(Clone)]
pub(crate) struct PyDubinsPath(pub(crate) DubinsPath);

#[pymethods]
impl PyDubinsPath {
    /// The shortest path from `start` to `end` (poses, world frame) with turning radius
    /// `rho` (m).
    #[staticmethod]
    fn shortest(start: &Bound<'_, PyAny>, end: &Bound<'_, PyAny>, rho: f64) -> PyResult<Self> {
        DubinsPath::shortest(pose(start)?, pose(end)?, rho)
            .map(Self)
            .or_raise()
    }

    /// Path length (m).
    #[getter]
    fn length(&self) -> f64 {
        self.0.length()
    }

    /// The word, e.g. `"LSR"`.
    #[getter]
    fn word(&self) -> String {
        format!("{:?}", self.0.word()).to_uppercase()
    }

    /// Turning radius (m).
    #[getter]
    fn rho(&self) -> f64 {
        self.0.rho()
    }

    /// The three segments' lengths (m).
    #[getter]
    fn segment_lengths(&self) -> [f64; 3] {
        self.0.segment_lengths()
    }

    /// The pose `s` metres along the path, `[x, y, theta]`.
    fn sample<'py>(&self, py: Python<'py>, s: f64) -> Bound<'py, PyArray1<f64>> {
        pose_array(py, self.0.sample(s))
    }

    /// A pose every `step` metres and the end: an `(n, 4)` array of `[s, x, y, theta]`.
    fn sample_every<'py>(&self, py: Python<'py>, step: f64) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let samples = self.0.sample_every(step).or_raise()?;
        Ok(rows(
            py,
            samples.into_iter().map(|(s, p)| [s, p.x, p.y, p.theta]),
        ))
    }

    fn __repr__(&self) -> String {
        format!(
            "DubinsPath(word={:?}, length={:.4})",
            self.0.word(),
            self.0.length()
        )
    }
}

/// Known obstacles (convex polygons) inside rectangular bounds, as the planner, Alg. 1 and
/// the MPC see them.
#[pyclass(name = "CollisionWorld", module = "pushing", frozen)]
#[derive(Clone)]
pub(crate) struct PyCollisionWorld(pub(crate) CollisionWorld);

#[pymethods]
impl PyCollisionWorld {
    /// A world of `bounds` `(x0, y0, x1, y1)` and `obstacles`, each an `(n, 2)` array or
    /// list of vertices (convex, any order).
    #[new]
    #[pyo3(signature = (bounds, obstacles = Vec::new()))]
    fn new(bounds: [f64; 4], obstacles: Vec<Bound<'_, PyAny>>) -> PyResult<Self> {
        let mut world =
            CollisionWorld::new(bounds[0], bounds[1], bounds[2], bounds[3]).or_raise()?;
        for o in &obstacles {
            world
                .add_obstacle(ConvexPolygon::new(&vertices(o)?).or_raise()?)
                .or_raise()?;
        }
        Ok(Self(world))
    }

    /// The authors' arena (the paper's experiments).
    #[staticmethod]
    fn authors_arena() -> Self {
        Self(CollisionWorld::authors_arena())
    }

    /// A ROS map_server map (its YAML file and the image it names) as obstacles.
    #[staticmethod]
    #[pyo3(signature = (yaml_path, unknown_is_occupied = true))]
    fn from_ros_map(
        py: Python<'_>,
        yaml_path: std::path::PathBuf,
        unknown_is_occupied: bool,
    ) -> PyResult<Self> {
        let options = MapOptions {
            unknown_is_occupied,
            ..MapOptions::default()
        };
        py.detach(|| OccupancyGrid::from_ros_yaml(&yaml_path, options).and_then(|g| g.to_world()))
            .map(Self)
            .or_raise()
    }

    /// `(x0, y0, x1, y1)`.
    #[getter]
    fn bounds(&self) -> [f64; 4] {
        self.0.bounds()
    }

    /// The obstacles, each an `(n, 2)` array of vertices.
    #[getter]
    fn obstacles<'py>(&self, py: Python<'py>) -> Vec<Bound<'py, PyArray2<f64>>> {
        self.0.obstacles().map(|o| polygon(py, o)).collect()
    }

    /// Whether the point `(x, y)` lies in free space.
    fn point_free(&self, x: f64, y: f64) -> bool {
        self.0.point_free(push_mechanics::Vector2::new(x, y))
    }

    /// Distance from `(x, y)` to the nearest obstacle (m).
    fn point_clearance(&self, x: f64, y: f64) -> f64 {
        self.0.point_clearance(push_mechanics::Vector2::new(x, y))
    }

    fn __len__(&self) -> usize {
        self.0.obstacle_count()
    }

    fn __repr__(&self) -> String {
        format!(
            "CollisionWorld(bounds={:?}, obstacles={})",
            self.0.bounds(),
            self.0.obstacle_count()
        )
    }
}

/// A polygon's vertices as an `(n, 2)` array.
pub(crate) fn polygon<'py>(py: Python<'py>, p: &ConvexPolygon) -> Bound<'py, PyArray2<f64>> {
    rows(py, p.vertices().iter().map(|v| [v.x, v.y]))
}

/// A footprint's convex parts, each an `(n, 2)` array (its own frame).
pub(crate) fn footprint_parts<'py>(
    py: Python<'py>,
    f: &Footprint,
) -> Vec<Bound<'py, PyArray2<f64>>> {
    f.parts()
        .map(|p| rows(py, p.iter().map(|v| [v.x, v.y])))
        .collect()
}

pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyDubinsPath>()?;
    m.add_class::<PyCollisionWorld>()?;
    Ok(())
}

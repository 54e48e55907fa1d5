//! Values across the boundary: poses as `(x, y, theta)` (any sequence or numpy array of
//! three numbers, world frame), pose lists as `(n, 3)` numpy arrays, settings and events
//! as plain dicts (through their serde form, the same as the files').

use crate::errors::{InvalidInputError, OrRaise};
use numpy::ndarray::Array2;
use numpy::{IntoPyArray, PyArray1, PyArray2, PyReadonlyArray2};
use push_mechanics::Pose2;
use pyo3::prelude::*;
use pyo3::types::PyString;
use serde::de::DeserializeOwned;
use serde::Serialize;

/// A pose from Python: three finite numbers, the angle normalised into (−π, π].
pub(crate) fn pose(obj: &Bound<'_, PyAny>) -> PyResult<Pose2> {
    let [x, y, theta]: [f64; 3] = obj.extract().map_err(|_| {
        InvalidInputError::new_err(format!(
            "a pose is three numbers (x, y, theta), got {}",
            obj.repr().map(|r| r.to_string()).unwrap_or_default()
        ))
    })?;
    Pose2::new(x, y, theta).or_raise()
}

/// `(robot, object)` poses as numpy arrays.
pub(crate) type PosePair<'py> = (Bound<'py, PyArray1<f64>>, Bound<'py, PyArray1<f64>>);

/// A pose as a numpy array `[x, y, theta]`.
pub(crate) fn pose_array<'py>(py: Python<'py>, p: Pose2) -> Bound<'py, PyArray1<f64>> {
    PyArray1::from_slice(py, &[p.x, p.y, p.theta])
}

/// Rows of `width` numbers as an `(n, width)` numpy array.
pub(crate) fn rows<'py, const W: usize>(
    py: Python<'py>,
    rows: impl IntoIterator<Item = [f64; W]>,
) -> Bound<'py, PyArray2<f64>> {
    let flat: Vec<f64> = rows.into_iter().flatten().collect();
    let n = flat.len() / W;
    Array2::from_shape_vec((n, W), flat)
        .expect("n rows of W numbers")
        .into_pyarray(py)
}

/// Poses as an `(n, 3)` array.
pub(crate) fn poses<'py>(py: Python<'py>, poses: &[Pose2]) -> Bound<'py, PyArray2<f64>> {
    rows(py, poses.iter().map(|p| [p.x, p.y, p.theta]))
}

/// A polygon's vertices from an `(n, 2)` array or a sequence of pairs.
pub(crate) fn vertices(obj: &Bound<'_, PyAny>) -> PyResult<Vec<[f64; 2]>> {
    if let Ok(a) = obj.extract::<PyReadonlyArray2<'_, f64>>() {
        let a = a.as_array();
        if a.ncols() != 2 {
            return Err(InvalidInputError::new_err(format!(
                "a polygon is an (n, 2) array, got {} columns",
                a.ncols()
            )));
        }
        return Ok(a.rows().into_iter().map(|r| [r[0], r[1]]).collect());
    }
    obj.extract().map_err(|_| {
        InvalidInputError::new_err("a polygon is an (n, 2) array or a list of (x, y) pairs")
    })
}

/// A serde value as a plain Python value (dicts, lists, numbers, strings).
pub(crate) fn to_python<'py>(
    py: Python<'py>,
    value: &impl Serialize,
) -> PyResult<Bound<'py, PyAny>> {
    let text = serde_json::to_string(value)
        .map_err(|e| InvalidInputError::new_err(format!("not representable: {e}")))?;
    py.import("json")?.call_method1("loads", (text,))
}

/// A plain Python value (a dict of settings, ...) as a serde type, refused with the field
/// that is wrong, as the settings files are.
pub(crate) fn from_python<T: DeserializeOwned>(obj: &Bound<'_, PyAny>, what: &str) -> PyResult<T> {
    let py = obj.py();
    let text: String = py
        .import("json")?
        .call_method1("dumps", (obj,))
        .map_err(|e| InvalidInputError::new_err(format!("{what}: not JSON-like: {e}")))?
        .extract()?;
    serde_json::from_str(&text)
        .map_err(|e| crate::errors::ConfigError::new_err(format!("{what}: {e}")))
}

/// A path argument (`str` or `os.PathLike`), or `None` for anything else.
pub(crate) fn path_of(obj: &Bound<'_, PyAny>) -> PyResult<Option<std::path::PathBuf>> {
    if obj.is_instance_of::<PyString>() || obj.hasattr("__fspath__")? {
        return Ok(Some(obj.extract()?));
    }
    Ok(None)
}

/// Settings from `None` (the defaults), a dict, or the path of a JSON/YAML file (read
/// with the settings files' size limit).
pub(crate) fn settings<T: DeserializeOwned + Default>(
    obj: Option<&Bound<'_, PyAny>>,
    what: &str,
) -> PyResult<T> {
    let Some(obj) = obj else {
        return Ok(T::default());
    };
    let Some(path) = path_of(obj)? else {
        return from_python(obj, what);
    };
    let text = push_mechanics::read_user_text(&path, push_mechanics::MAX_SETTINGS_BYTES, None)
        .map_err(|e| crate::errors::ConfigError::new_err(e.to_string()))?;
    serde_saphyr::from_str(&text)
        .map_err(|e| crate::errors::ConfigError::new_err(format!("{}: {e}", path.display())))
}

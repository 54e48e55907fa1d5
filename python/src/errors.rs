//! The crates' typed errors as Python exceptions: one class per family, each instance
//! carrying `kind`, the error's variant path (e.g. `"Planner.NoPlan.Cornered"`).

use pyo3::create_exception;
use pyo3::exceptions::PyException;
use pyo3::prelude::*;

create_exception!(
    pushing,
    PushingError,
    PyException,
    "Every error of the pushing crates."
);
create_exception!(
    pushing,
    InvalidInputError,
    PushingError,
    "A number, pose, shape or polygon the crates refuse."
);
create_exception!(
    pushing,
    ConfigError,
    PushingError,
    "A setting or task that cannot be used."
);
create_exception!(
    pushing,
    PlannerError,
    PushingError,
    "The planner refused its input or its map."
);
create_exception!(
    pushing,
    NoPlanError,
    PlannerError,
    "The planner found no plan within its bounded effort."
);
create_exception!(
    pushing,
    MpcError,
    PushingError,
    "The MPC could not be built or solved."
);
create_exception!(
    pushing,
    TreeError,
    PushingError,
    "A behavior tree that cannot be loaded or run."
);
create_exception!(
    pushing,
    LeafError,
    TreeError,
    "A Python leaf raised while the tree ticked it (the cause is chained)."
);
create_exception!(
    pushing,
    HardwareError,
    PushingError,
    "The robot stack reported a fault."
);
create_exception!(
    pushing,
    RecordError,
    PushingError,
    "A run could not be recorded."
);

pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("PushingError", py.get_type::<PushingError>())?;
    m.add("InvalidInputError", py.get_type::<InvalidInputError>())?;
    m.add("ConfigError", py.get_type::<ConfigError>())?;
    m.add("PlannerError", py.get_type::<PlannerError>())?;
    m.add("NoPlanError", py.get_type::<NoPlanError>())?;
    m.add("MpcError", py.get_type::<MpcError>())?;
    m.add("TreeError", py.get_type::<TreeError>())?;
    m.add("LeafError", py.get_type::<LeafError>())?;
    m.add("HardwareError", py.get_type::<HardwareError>())?;
    m.add("RecordError", py.get_type::<RecordError>())?;
    Ok(())
}

/// The variant path of an error from its `Debug` form: the chain of variant names down
/// to the first one with fields or no payload.
pub(crate) fn kind_of(debug: &str) -> String {
    let mut parts = Vec::new();
    let mut rest = debug;
    loop {
        let end = rest
            .find(|c: char| !(c.is_alphanumeric() || c == '_'))
            .unwrap_or(rest.len());
        let ident = &rest[..end];
        if ident.is_empty() || !ident.starts_with(|c: char| c.is_ascii_uppercase()) {
            break;
        }
        parts.push(ident);
        match rest[end..].strip_prefix('(') {
            Some(inner) => rest = inner,
            None => break,
        }
    }
    parts.join(".")
}

/// A Python exception of `class` with `message` and the error's `kind`.
fn raise<E: std::fmt::Debug + std::fmt::Display>(class: fn(String) -> PyErr, error: &E) -> PyErr {
    let err = class(error.to_string());
    let kind = kind_of(&format!("{error:?}"));
    Python::attach(|py| {
        let _ = err.value(py).setattr("kind", kind);
    });
    err
}

/// Any crate's error, through the coordinator's error (which wraps them all).
pub(crate) fn to_py(error: impl Into<push_coordinator::Error>) -> PyErr {
    use push_coordinator::Error as E;
    let error = error.into();
    let class: fn(String) -> PyErr = match &error {
        E::Mechanics(_) | E::Planner(push_planner::Error::Mechanics(_)) => {
            InvalidInputError::new_err
        }
        E::Planner(push_planner::Error::NoPlan(_)) => NoPlanError::new_err,
        E::Planner(_) => PlannerError::new_err,
        E::Mpc(_) => MpcError::new_err,
        E::Tree(_) => TreeError::new_err,
        E::Robot(_) => HardwareError::new_err,
        E::Record(_) => RecordError::new_err,
        _ => ConfigError::new_err,
    };
    raise(class, &error)
}

/// A typed-error result as a Python result.
pub(crate) trait OrRaise<T> {
    /// The value, or the error as its Python exception.
    fn or_raise(self) -> PyResult<T>;
}

impl<T, E: Into<push_coordinator::Error>> OrRaise<T> for Result<T, E> {
    fn or_raise(self) -> PyResult<T> {
        self.map_err(to_py)
    }
}

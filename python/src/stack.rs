//! A robot stack written in Python, as the coordinator's traits: a robot, a localization and
//! the obstacles, each any Python object with the methods named on its type. An exception in a
//! callback is a hardware fault (the coordinator's safety stop names it).

use crate::convert::pose;
use crate::errors::OrRaise;
use push_coordinator::{HardwareError, Localization, Obstacles, Robot, Stamped};
use push_mechanics::{ConvexPolygon, Pose2, PusherGeometry, Unicycle};
use pyo3::prelude::*;
use std::sync::{Mutex, PoisonError};
use std::time::Duration;

/// A Python robot: `send_velocity(v, omega)`, optional `stop()`, optional `geometry`
/// (a dict in the scenario's `pusher` form).
pub(crate) struct PyRobot {
    pub(crate) obj: Py<PyAny>,
    pub(crate) geometry: PusherGeometry,
}

fn hardware(e: PyErr) -> HardwareError {
    HardwareError::Other(Python::attach(|py| {
        let name = e
            .get_type(py)
            .name()
            .map(|n| n.to_string())
            .unwrap_or_default();
        format!("{name}: {}", e.value(py))
    }))
}

impl Robot for PyRobot {
    fn send_velocity(&mut self, u: Unicycle) -> Result<(), HardwareError> {
        Python::attach(|py| {
            self.obj
                .call_method1(py, "send_velocity", (u.v, u.omega))
                .map(drop)
        })
        .map_err(hardware)
    }
    fn stop(&mut self) -> Result<(), HardwareError> {
        Python::attach(|py| {
            let obj = self.obj.bind(py);
            if obj.hasattr("stop")? {
                obj.call_method0("stop").map(drop)
            } else {
                obj.call_method1("send_velocity", (0.0, 0.0)).map(drop)
            }
        })
        .map_err(hardware)
    }
    fn geometry(&self) -> PusherGeometry {
        self.geometry.clone()
    }
}

/// A Python localization: `robot_pose()` and `object_pose()`, each `(stamp, (x, y,
/// theta))` with the stamp in seconds on the clock given to `step`, or `None` for no data.
pub(crate) struct PyLocalization(pub(crate) Py<PyAny>);

impl PyLocalization {
    fn read(&self, method: &str) -> Result<Stamped<Pose2>, HardwareError> {
        Python::attach(|py| {
            let got = self.0.call_method0(py, method).map_err(hardware)?;
            let got = got.bind(py);
            if got.is_none() {
                return Err(HardwareError::NoData(format!("{method}() returned None")));
            }
            let (stamp, p): (f64, Bound<'_, PyAny>) = got.extract().map_err(|_| {
                HardwareError::Other(format!("{method}() must return (stamp, (x, y, theta))"))
            })?;
            if !(0.0..1e12).contains(&stamp) {
                return Err(HardwareError::Other(format!(
                    "{method}(): stamp {stamp} s is not a time"
                )));
            }
            let value = pose(&p).map_err(|e| HardwareError::Other(format!("{method}(): {e}")))?;
            Ok(Stamped {
                stamp: Duration::from_secs_f64(stamp),
                value,
            })
        })
    }
}

impl Localization for PyLocalization {
    fn robot_pose(&mut self) -> Result<Stamped<Pose2>, HardwareError> {
        self.read("robot_pose")
    }
    fn object_pose(&mut self) -> Result<Stamped<Pose2>, HardwareError> {
        self.read("object_pose")
    }
}

/// Python obstacles: `obstacles()` (a list of `(n, 2)` vertex arrays), `bounds()`
/// (`(x0, y0, x1, y1)`) and optional `version()`. Read when the version changes; a set that
/// cannot be read keeps the last good one and warns (Python's `warnings`).
pub(crate) struct PyObstacles {
    pub(crate) obj: Py<PyAny>,
    pub(crate) last: Mutex<(Vec<ConvexPolygon>, [f64; 4])>,
}

impl PyObstacles {
    pub(crate) fn fetch(
        py: Python<'_>,
        obj: &Bound<'_, PyAny>,
    ) -> PyResult<(Vec<ConvexPolygon>, [f64; 4])> {
        let bounds: [f64; 4] = obj.call_method0("bounds")?.extract()?;
        let list = obj.call_method0("obstacles")?;
        let mut polys = Vec::new();
        for o in list.try_iter()? {
            polys.push(ConvexPolygon::new(&crate::convert::vertices(&o?)?).or_raise()?);
        }
        let _ = py;
        Ok((polys, bounds))
    }

    fn current(&self) -> (Vec<ConvexPolygon>, [f64; 4]) {
        Python::attach(|py| {
            let mut last = self.last.lock().unwrap_or_else(PoisonError::into_inner);
            match Self::fetch(py, self.obj.bind(py)) {
                Ok(now) => *last = now,
                Err(e) => {
                    let msg = format!("obstacles kept from the last good read: {e}");
                    let _ = py
                        .import("warnings")
                        .and_then(|w| w.call_method1("warn", (msg,)));
                }
            }
            last.clone()
        })
    }
}

impl Obstacles for PyObstacles {
    fn obstacles(&self) -> Vec<ConvexPolygon> {
        self.current().0
    }
    fn bounds(&self) -> [f64; 4] {
        self.current().1
    }
    fn version(&self) -> u64 {
        Python::attach(|py| {
            let obj = self.obj.bind(py);
            match obj.hasattr("version") {
                Ok(true) => obj
                    .call_method0("version")
                    .and_then(|v| v.extract())
                    .unwrap_or(0),
                _ => 0,
            }
        })
    }
}

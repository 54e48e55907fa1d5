//! A tree ticked from Python during a coordinator step: the paper's leaves, each a tree of
//! one on the coordinator's blackboard, ticked on request while the Python tree runs.

use crate::coordination::status_name;
use crate::errors::{LeafError, TreeError};
use bt_core::Tree;
use push_coordinator::{leaf_names, Blackboard, Status};
use pyo3::prelude::*;
use std::sync::{mpsc, Arc, Mutex, PoisonError};

/// What a Python tree asks of the paper's leaves during a tick.
pub(crate) enum Request {
    Tick(String, mpsc::Sender<Result<Status, String>>),
    Halt(String, mpsc::Sender<Result<(), String>>),
    Done,
}

/// The paper's leaves as a Python tree sees them during one tick.
#[pyclass(name = "Leaves", module = "pushing", frozen)]
pub(crate) struct PyLeaves(Arc<Mutex<Option<mpsc::Sender<Request>>>>);

impl PyLeaves {
    fn ask<T: Send>(
        &self,
        py: Python<'_>,
        request: impl FnOnce(mpsc::Sender<Result<T, String>>) -> Request,
    ) -> PyResult<T> {
        let sender = self
            .0
            .lock()
            .unwrap_or_else(PoisonError::into_inner)
            .clone();
        let Some(sender) = sender else {
            return Err(TreeError::new_err(
                "the leaves can be ticked only during step_with's tick",
            ));
        };
        let (reply, answer) = mpsc::channel();
        sender
            .send(request(reply))
            .map_err(|_| TreeError::new_err("the tick has ended"))?;
        py.detach(move || answer.recv())
            .map_err(|_| TreeError::new_err("the tick has ended"))?
            .map_err(TreeError::new_err)
    }
}

#[pymethods]
impl PyLeaves {
    /// Ticks the paper's leaf `name` (e.g. `"ReferenceFeasible?"`); returns its status.
    fn tick(&self, py: Python<'_>, name: String) -> PyResult<&'static str> {
        self.ask(py, |reply| Request::Tick(name, reply))
            .map(status_name)
    }

    /// Halts the leaf `name` if it is running (its cancellation, as a preempted py_trees
    /// behaviour's `terminate(INVALID)`).
    fn halt(&self, py: Python<'_>, name: String) -> PyResult<()> {
        self.ask(py, |reply| Request::Halt(name, reply))
    }

    /// The leaves' names, in the paper's order.
    #[staticmethod]
    fn names() -> Vec<&'static str> {
        leaf_names::ALL.to_vec()
    }
}

/// One tick of a Python tree: `tick` runs on a Python thread of its own while this thread,
/// which holds the blackboard, ticks the leaves it asks for (so no borrow crosses into
/// Python). Returns the root's status and the exception `tick` raised, if any.
pub(crate) fn tick_from_python(
    tick: &Py<PyAny>,
    bb: &mut Blackboard,
    leaves: &mut [(&'static str, Tree<Blackboard>)],
) -> (Status, Option<PyErr>) {
    let (sender, requests) = mpsc::channel();
    let handle = Arc::new(Mutex::new(Some(sender.clone())));
    std::thread::scope(|scope| {
        let worker = {
            let handle = handle.clone();
            scope.spawn(move || {
                let result = Python::attach(|py| {
                    let leaves = Py::new(py, PyLeaves(handle.clone()))?;
                    let got = tick.call1(py, (leaves,))?;
                    crate::tree::status_of(got.bind(py))
                });
                *handle.lock().unwrap_or_else(PoisonError::into_inner) = None;
                let _ = sender.send(Request::Done);
                result
            })
        };
        for request in &requests {
            match request {
                Request::Tick(name, reply) => {
                    let answer = match leaves.iter_mut().find(|(n, _)| *n == name) {
                        Some((_, tree)) => Ok(tree.tick(bb)),
                        None => Err(format!("no leaf '{name}' (Leaves.names())")),
                    };
                    let _ = reply.send(answer);
                }
                Request::Halt(name, reply) => {
                    let answer = match leaves.iter_mut().find(|(n, _)| *n == name) {
                        Some((_, tree)) => {
                            tree.halt(bb);
                            Ok(())
                        }
                        None => Err(format!("no leaf '{name}' (Leaves.names())")),
                    };
                    let _ = reply.send(answer);
                }
                Request::Done => break,
            }
        }
        match worker.join() {
            Ok(Ok(status)) => (status, None),
            Ok(Err(e)) => {
                let err = Python::attach(|py| {
                    let err = LeafError::new_err(format!(
                        "the Python tree's tick raised {}",
                        e.value(py)
                    ));
                    err.set_cause(py, Some(e));
                    err
                });
                (Status::Failure, Some(err))
            }
            Err(_) => (
                Status::Failure,
                Some(LeafError::new_err("the Python tree's tick panicked")),
            ),
        }
    })
}

//! Behavior trees from BehaviorTree.CPP 4 XML, ticked by bt-core, with leaves written in
//! Python.
//!
//! A condition is a callable `f(inputs) -> bool`; an action is either a callable
//! `f(inputs)` called on every tick, or an object with `on_start(inputs)`,
//! `on_running(inputs)` and optional `on_halted()` (a long-running action that can be
//! cancelled). `inputs` is a dict of the node's input ports; an action returns a status
//! (`"SUCCESS"`, `"FAILURE"`, `"RUNNING"`, py_trees' `Status`, or a bool) or
//! `(status, outputs)` with a dict for its output ports. Blackboard entries are the
//! script types (bool, int, float, str) or any Python object.

use crate::errors::{LeafError, TreeError};
use bt_core::xml::FromPort;
use bt_core::{Action, Blackboard, Port, PortMap, Registry, Status, Tree, Value};
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyFloat, PyInt, PyString};
use std::collections::HashMap;
use std::sync::{Arc, Mutex, PoisonError};

/// A blackboard value as a port reads it: whatever the entry holds, literal text as text.
struct AnyValue(Value);

impl FromPort for AnyValue {
    fn from_port(text: &str) -> Result<Self, String> {
        Ok(AnyValue(Value::Str(text.to_string())))
    }
    fn type_name() -> &'static str {
        "AnyTypeAllowed"
    }
    fn from_value(value: &Value) -> Result<Self, String> {
        Ok(AnyValue(value.clone()))
    }
}

/// A Python object kept on the blackboard (not a script type).
#[derive(Clone)]
struct PyEntry(Arc<Py<PyAny>>);

fn value_to_py<'py>(py: Python<'py>, v: &Value) -> Bound<'py, PyAny> {
    match v {
        Value::Bool(b) => PyBool::new(py, *b).to_owned().into_any(),
        Value::Int(i) => PyInt::new(py, *i).into_any(),
        Value::Double(d) => PyFloat::new(py, *d).into_any(),
        Value::Str(s) => PyString::new(py, s).into_any(),
    }
}

/// A script type stays one (scripts and BT.CPP nodes can read it); anything else is kept
/// as the Python object.
fn py_to_value(obj: &Bound<'_, PyAny>) -> Result<Value, PyEntry> {
    if let Ok(b) = obj.cast::<PyBool>() {
        return Ok(Value::Bool(b.is_true()));
    }
    if obj.is_instance_of::<PyInt>() {
        if let Ok(i) = obj.extract::<i64>() {
            return Ok(Value::Int(i));
        }
    }
    if let Ok(f) = obj.cast::<PyFloat>() {
        return Ok(Value::Double(f.value()));
    }
    if let Ok(s) = obj.cast::<PyString>() {
        return Ok(Value::Str(s.to_string()));
    }
    Err(PyEntry(Arc::new(obj.clone().unbind())))
}

/// The first exception a leaf raised during a tick, re-raised by `tick()`.
type Raised = Arc<Mutex<Option<PyErr>>>;

#[derive(Clone)]
struct Leaf {
    name: String,
    obj: Arc<Py<PyAny>>,
    inputs: Arc<Vec<String>>,
    outputs: Arc<Vec<String>>,
    raised: Raised,
}

impl Leaf {
    fn inputs<'py>(
        &self,
        py: Python<'py>,
        bb: &Blackboard,
        ports: &PortMap,
    ) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        for name in self.inputs.iter() {
            if let Some(PyEntry(obj)) = ports.get_any::<PyEntry>(bb, name) {
                d.set_item(name, obj.bind(py))?;
                continue;
            }
            match ports.get::<AnyValue>(bb, name) {
                Ok(Some(AnyValue(v))) => d.set_item(name, value_to_py(py, &v))?,
                Ok(None) => d.set_item(name, py.None())?,
                Err(e) => return Err(TreeError::new_err(format!("{}: {e}", self.name))),
            }
        }
        Ok(d)
    }

    fn fail(&self, py: Python<'_>, e: PyErr) -> Status {
        let mut raised = self.raised.lock().unwrap_or_else(PoisonError::into_inner);
        if raised.is_none() {
            let err = LeafError::new_err(format!("leaf '{}' raised {}", self.name, e.value(py)));
            err.set_cause(py, Some(e));
            *raised = Some(err);
        }
        Status::Failure
    }

    /// Calls `method` (or the object itself) with the inputs: the status and outputs.
    fn invoke<'py>(
        &self,
        py: Python<'py>,
        bb: &Blackboard,
        ports: &PortMap,
        method: Option<&str>,
    ) -> PyResult<(Bound<'py, PyAny>, Option<Bound<'py, PyDict>>)> {
        let inputs = self.inputs(py, bb, ports)?;
        let obj = self.obj.bind(py);
        let got = match method {
            Some(m) => obj.call_method1(m, (inputs,))?,
            None => obj.call1((inputs,))?,
        };
        Ok(
            match got.extract::<(Bound<'_, PyAny>, Bound<'_, PyDict>)>() {
                Ok((s, o)) => (s, Some(o)),
                Err(_) => (got, None),
            },
        )
    }

    /// A condition's verdict.
    fn test(&self, bb: &Blackboard, ports: &PortMap) -> bool {
        Python::attach(|py| {
            let run = || -> PyResult<Status> {
                let (status, _) = self.invoke(py, bb, ports, None)?;
                status_of(&status)
            };
            run().unwrap_or_else(|e| self.fail(py, e)) == Status::Success
        })
    }

    /// An action's tick: calls it, writes its outputs back.
    fn call(&self, bb: &mut Blackboard, ports: &PortMap, method: Option<&str>) -> Status {
        Python::attach(|py| {
            let mut run = || -> PyResult<Status> {
                let (status, outputs) = self.invoke(py, bb, ports, method)?;
                for (k, v) in outputs.iter().flat_map(|o| o.iter()) {
                    let k: String = k.extract()?;
                    if !self.outputs.contains(&k) {
                        return Err(TreeError::new_err(format!(
                            "{}: '{k}' is not one of its output ports {:?}",
                            self.name, self.outputs
                        )));
                    }
                    let written = match py_to_value(&v) {
                        Ok(value) => ports.set_value(bb, &k, value),
                        Err(entry) => ports.set(bb, &k, entry),
                    };
                    written.map_err(|e| TreeError::new_err(format!("{}: {e}", self.name)))?;
                }
                status_of(&status)
            };
            run().unwrap_or_else(|e| self.fail(py, e))
        })
    }
}

/// A status from Python: a name (any case), an object with `.name` (py_trees' `Status`),
/// or a bool.
pub(crate) fn status_of(obj: &Bound<'_, PyAny>) -> PyResult<Status> {
    if let Ok(b) = obj.cast::<PyBool>() {
        return Ok(if b.is_true() {
            Status::Success
        } else {
            Status::Failure
        });
    }
    let name: String = match obj.extract::<String>() {
        Ok(s) => s,
        Err(_) => obj.getattr("name")?.extract()?,
    };
    match name.to_ascii_uppercase().as_str() {
        "SUCCESS" => Ok(Status::Success),
        "FAILURE" => Ok(Status::Failure),
        "RUNNING" => Ok(Status::Running),
        other => Err(TreeError::new_err(format!(
            "a leaf returns SUCCESS, FAILURE or RUNNING, got '{other}'"
        ))),
    }
}

/// A stateful Python action (`on_start`, `on_running`, `on_halted`).
struct PyAction {
    leaf: Leaf,
    ports: PortMap,
    stateful: bool,
}

impl Action<Blackboard> for PyAction {
    fn on_start(&mut self, bb: &mut Blackboard) -> Status {
        let m = self.stateful.then_some("on_start");
        self.leaf.call(bb, &self.ports, m)
    }
    fn on_running(&mut self, bb: &mut Blackboard) -> Status {
        let m = self.stateful.then_some("on_running");
        self.leaf.call(bb, &self.ports, m)
    }
    fn on_halted(&mut self, _bb: &mut Blackboard) {
        if !self.stateful {
            return;
        }
        Python::attach(|py| {
            let obj = self.leaf.obj.bind(py);
            if obj.hasattr("on_halted").unwrap_or(false) {
                if let Err(e) = obj.call_method0("on_halted") {
                    self.leaf.fail(py, e);
                }
            }
        });
    }
}

fn port_names(spec: Option<&Bound<'_, PyAny>>, which: &str) -> PyResult<Vec<String>> {
    match spec {
        None => Ok(Vec::new()),
        Some(s) => match s.get_item(which) {
            Ok(v) => v.extract(),
            Err(_) => Ok(Vec::new()),
        },
    }
}

/// A behavior tree loaded from BehaviorTree.CPP 4 XML, with Python leaves, ticked by
/// bt-core (BT.CPP's semantics for its control nodes, decorators and scripts).
///
/// >>> xml = '<root BTCPP_format="4"><BehaviorTree ID="Main"><Sequence>'\
/// ...       '<Script code="n := 2"/><Double x="{n}" y="{m}"/></Sequence></BehaviorTree></root>'
/// >>> tree = BehaviorTree(xml, actions={"Double": lambda p: ("SUCCESS", {"y": 2 * p["x"]})},
/// ...                     ports={"Double": {"inputs": ["x"], "outputs": ["y"]}})
/// >>> tree.tick(), tree["m"]
/// ('SUCCESS', 4)
#[pyclass(name = "BehaviorTree", module = "pushing", frozen)]
pub(crate) struct PyBehaviorTree {
    inner: Mutex<(Tree<Blackboard>, Blackboard)>,
    raised: Raised,
}

#[pymethods]
impl PyBehaviorTree {
    /// Loads `xml` (its `main_tree_to_execute`, or `tree_id`) with `conditions` and
    /// `actions` by node ID; `ports[ID] = {"inputs": [...], "outputs": [...]}` declares a
    /// leaf's ports.
    #[new]
    #[pyo3(signature = (xml, conditions = None, actions = None, ports = None, tree_id = None))]
    fn new(
        xml: &str,
        conditions: Option<HashMap<String, Py<PyAny>>>,
        actions: Option<HashMap<String, Py<PyAny>>>,
        ports: Option<&Bound<'_, PyDict>>,
        tree_id: Option<&str>,
    ) -> PyResult<Self> {
        let raised: Raised = Arc::default();
        let mut registry = Registry::<Blackboard>::new();
        registry.with_blackboard();
        let leaf = |name: &str, obj: Py<PyAny>| -> PyResult<(Leaf, Vec<Port>)> {
            let spec = match ports {
                Some(p) => p.get_item(name)?,
                None => None,
            };
            let inputs = port_names(spec.as_ref(), "inputs")?;
            let outputs = port_names(spec.as_ref(), "outputs")?;
            let declared: Vec<Port> = inputs
                .iter()
                .map(|n| Port::input::<AnyValue>(leak(n)))
                .chain(outputs.iter().map(|n| Port::output(leak(n))))
                .collect();
            Ok((
                Leaf {
                    name: name.to_string(),
                    obj: Arc::new(obj),
                    inputs: Arc::new(inputs),
                    outputs: Arc::new(outputs),
                    raised: raised.clone(),
                },
                declared,
            ))
        };
        for (name, obj) in conditions.unwrap_or_default() {
            let (leaf, declared) = leaf(&name, obj)?;
            registry.register_condition_with_ports(
                name,
                &declared,
                move |bb: &Blackboard, ports: &PortMap| leaf.test(bb, ports),
            );
        }
        for (name, obj) in actions.unwrap_or_default() {
            let (leaf, declared) = leaf(&name, obj)?;
            let stateful = Python::attach(|py| leaf.obj.bind(py).hasattr("on_start"))?;
            registry.register_action_with_ports(name, &declared, move |ports| PyAction {
                leaf: leaf.clone(),
                ports,
                stateful,
            });
        }
        let root = match tree_id {
            Some(id) => registry.load_id(xml, id),
            None => registry.load(xml),
        }
        .map_err(|e| TreeError::new_err(e.to_string()))?;
        let tree = Tree::new(root).map_err(|e| TreeError::new_err(e.to_string()))?;
        Ok(Self {
            inner: Mutex::new((tree, Blackboard::new())),
            raised,
        })
    }

    /// One tick; returns `"SUCCESS"`, `"FAILURE"` or `"RUNNING"`. A leaf that raised makes
    /// it raise `LeafError` (the leaf failed; its exception is the cause).
    fn tick(&self) -> PyResult<&'static str> {
        let status = {
            let mut inner = self.inner.lock().unwrap_or_else(PoisonError::into_inner);
            let (tree, bb) = &mut *inner;
            tree.tick(bb)
        };
        if let Some(e) = self
            .raised
            .lock()
            .unwrap_or_else(PoisonError::into_inner)
            .take()
        {
            return Err(e);
        }
        Ok(crate::coordination::status_name(status))
    }

    /// Halts every running node (their `on_halted`).
    fn halt(&self) -> PyResult<()> {
        {
            let mut inner = self.inner.lock().unwrap_or_else(PoisonError::into_inner);
            let (tree, bb) = &mut *inner;
            tree.halt(bb);
        }
        match self
            .raised
            .lock()
            .unwrap_or_else(PoisonError::into_inner)
            .take()
        {
            Some(e) => Err(e),
            None => Ok(()),
        }
    }

    /// The blackboard entry `key` (root scope).
    fn __getitem__<'py>(&self, py: Python<'py>, key: &str) -> PyResult<Bound<'py, PyAny>> {
        let inner = self.inner.lock().unwrap_or_else(PoisonError::into_inner);
        if let Some(PyEntry(obj)) = inner.1.get::<PyEntry>(key) {
            return Ok(obj.bind(py).clone());
        }
        match inner.1.value(key) {
            Some(v) => Ok(value_to_py(py, &v)),
            None => Err(pyo3::exceptions::PyKeyError::new_err(key.to_string())),
        }
    }

    /// Sets the blackboard entry `key` (root scope).
    fn __setitem__(&self, key: &str, value: &Bound<'_, PyAny>) -> PyResult<()> {
        let mut inner = self.inner.lock().unwrap_or_else(PoisonError::into_inner);
        match py_to_value(value) {
            Ok(v) => inner
                .1
                .set_value(key, v)
                .map_err(|e| TreeError::new_err(format!("blackboard entry '{key}': {e}"))),
            Err(entry) => {
                inner.1.set(key, entry);
                Ok(())
            }
        }
    }

    fn __contains__(&self, key: &str) -> bool {
        self.inner
            .lock()
            .unwrap_or_else(PoisonError::into_inner)
            .1
            .contains(key)
    }

    /// The blackboard's keys (root scope).
    fn keys(&self) -> Vec<String> {
        self.inner
            .lock()
            .unwrap_or_else(PoisonError::into_inner)
            .1
            .keys()
    }

    /// The tree as text, with each node's last status.
    fn render(&self) -> String {
        let inner = self.inner.lock().unwrap_or_else(PoisonError::into_inner);
        inner.0.render_text(bt_core::Symbols::Ascii)
    }
}

/// Port names live as long as the process (bt-core's ports are named by `&'static str`);
/// one allocation per declared port, once.
fn leak(name: &str) -> &'static str {
    static NAMES: Mutex<Vec<&'static str>> = Mutex::new(Vec::new());
    let mut names = NAMES.lock().unwrap_or_else(PoisonError::into_inner);
    if let Some(n) = names.iter().find(|n| **n == name) {
        return n;
    }
    let n: &'static str = Box::leak(name.to_string().into_boxed_str());
    names.push(n);
    n
}

pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyBehaviorTree>()?;
    Ok(())
}

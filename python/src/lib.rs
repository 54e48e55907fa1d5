//! `pushing`: the object-pushing crates from Python (pyo3).
//!
//! One file per part of the paper, as in the Rust crates: [`geometry`] (Dubins paths and the
//! collision world), [`planning`] (the two-layer planner, Alg. 1), [`control`] (the LTV-MPC
//! and the quasi-static plant), [`coordination`] (scenarios, SimWorld episodes and the
//! coordinator), [`stack`] (a robot stack written in Python), [`leaves`] (a Python tree
//! ticking the paper's leaves), [`tree`] (BehaviorTree.CPP XML with Python leaves).
//! Long calls run with the interpreter detached, so other Python threads go on.
#![forbid(unsafe_code)]

mod control;
mod convert;
mod coordination;
mod errors;
mod geometry;
mod leaves;
mod planning;
mod stack;
mod tree;

use pyo3::prelude::*;

#[pymodule]
fn _pushing(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    errors::register(m)?;
    geometry::register(m)?;
    planning::register(m)?;
    control::register(m)?;
    coordination::register(m)?;
    tree::register(m)?;
    Ok(())
}

//! The `humdyn` Python package's native module (`humdyn._humdyn`): the
//! model, the algorithms on float64 numpy arrays, their batch forms over
//! whole trials (computed without the GIL), and scenario runs.
//!
//! Every array argument is checked before use: a wrong shape, dtype or
//! non-finite value raises `ValueError` naming the argument, what was
//! expected (nq or nv, with their values) and what was found; engine
//! errors become `ValueError` (bad input) or `OSError` (files) with the
//! engine's message. Nothing panics across the boundary. Returned arrays
//! are owned copies.
//!
//! Its modules: `model` (the `Model` class, its algorithms, pickling and
//! the `human` constructor), `layout` (Pinocchio's and MuJoCo's state
//! layouts), `arrays` (array arguments checked, arrays returned, errors),
//! `scenario` (scenario runs and simulations) and `inverse` (inverse
//! dynamics of recorded trials).

mod arrays;
mod inverse;
mod layout;
mod model;
mod scenario;

use pyo3::prelude::*;

/// The native module.
#[pymodule]
fn _humdyn(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<model::Model>()?;
    m.add_function(wrap_pyfunction!(model::human, m)?)?;
    m.add_function(wrap_pyfunction!(model::_model_from_toml, m)?)?;
    m.add_function(wrap_pyfunction!(scenario::_run_scenario, m)?)?;
    m.add_function(wrap_pyfunction!(inverse::_inverse_dynamics, m)?)?;
    m.add_function(wrap_pyfunction!(scenario::_simulate, m)?)?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}

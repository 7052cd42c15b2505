//! Scenario runs and simulations from Python: `_run_scenario` (a forward
//! scenario file, with dotted-key overrides applied to its TOML) and
//! `_simulate` (a model under its joint forces), each run without the GIL
//! and returned as `(columns, samples)`.

use crate::arrays::{choice, recording_out, value_error};
use crate::model::{Model, Size};
use numpy::PyArray2;
use pyo3::exceptions::{PyOSError, PyValueError};
use pyo3::prelude::*;
use std::path::PathBuf;

/// A scenario file's text with `overrides` applied: each dotted key
/// (`body.human.mass`, `simulation.duration`, `check` excluded) set to its
/// value; the tables on the way are made where missing.
fn overridden(text: &str, overrides: &[(String, toml::Value)]) -> Result<String, String> {
    let mut doc: toml::Table = text.parse().map_err(|e: toml::de::Error| e.to_string())?;
    for (key, value) in overrides {
        if key == "check" || key.starts_with("check.") {
            return Err(format!(
                "override `{key}`: the checks ([[check]]) are the scenario's stated outcome, not a parameter"
            ));
        }
        let parts: Vec<&str> = key.split('.').collect();
        let (last, path) = parts.split_last().ok_or_else(|| format!("override `{key}`: an empty key"))?;
        let mut table = &mut doc;
        for p in path {
            let entry = table.entry(p.to_string()).or_insert_with(|| toml::Value::Table(toml::Table::new()));
            table = entry.as_table_mut().ok_or_else(|| {
                format!("override `{key}`: `{p}` is not a table in the scenario (arrays of tables such as environment.ball cannot be overridden by key)")
            })?;
        }
        table.insert(last.to_string(), value.clone());
    }
    toml::to_string(&doc).map_err(|e| e.to_string())
}

/// A Python value as a TOML value (numbers, booleans, strings, lists).
fn to_toml_value(key: &str, x: &Bound<'_, PyAny>) -> PyResult<toml::Value> {
    if let Ok(b) = x.extract::<bool>() {
        return Ok(toml::Value::Boolean(b));
    }
    if x.is_instance_of::<pyo3::types::PyInt>() {
        return Ok(toml::Value::Integer(x.extract()?));
    }
    if let Ok(f) = x.extract::<f64>() {
        return Ok(toml::Value::Float(f));
    }
    if let Ok(s) = x.extract::<String>() {
        return Ok(toml::Value::String(s));
    }
    if let Ok(items) = x.extract::<Vec<Bound<'_, PyAny>>>() {
        return items.iter().map(|i| to_toml_value(key, i)).collect::<PyResult<Vec<_>>>().map(toml::Value::Array);
    }
    Err(PyValueError::new_err(format!(
        "overrides[{key:?}]: expected a number, a boolean, a string or a list, got {}",
        x.get_type().name()?
    )))
}

/// Runs a forward scenario file, with `overrides` (dotted keys of the
/// file, e.g. `{"body.human.mass": 80.0}`) applied; returns `(columns,
/// samples)`: the column names and a T × len(columns) array (the `humdyn
/// run` time series). The simulation runs without the GIL.
#[pyfunction]
#[pyo3(signature = (path, overrides = None))]
pub(crate) fn _run_scenario<'py>(
    py: Python<'py>,
    path: PathBuf,
    overrides: Option<&Bound<'py, pyo3::types::PyDict>>,
) -> PyResult<(Vec<String>, Bound<'py, PyArray2<f64>>)> {
    let file = path.display().to_string();
    let text = std::fs::read_to_string(&path).map_err(|e| PyOSError::new_err(format!("{file}: {e}")))?;
    let mut changes = vec![];
    if let Some(o) = overrides {
        for (k, v) in o.iter() {
            let key: String = k.extract().map_err(|_| PyValueError::new_err("overrides: keys are dotted strings"))?;
            changes.push((key.clone(), to_toml_value(&key, &v)?));
        }
    }
    let scenario = if changes.is_empty() {
        humdyn::scenario::Scenario::from_file(&path).map_err(value_error)?
    } else {
        let text = overridden(&text, &changes).map_err(|e| PyValueError::new_err(format!("{file}: {e}")))?;
        let base = path.parent().unwrap_or(std::path::Path::new(""));
        humdyn::scenario::Scenario::from_text(&text, base)
            .map_err(|e| PyValueError::new_err(format!("{file} (overridden): {e}")))?
    };
    if scenario.motion.is_some() {
        return Err(PyValueError::new_err(format!(
            "{file}: a prescribed motion ([motion]) runs through `humdyn run`; run_scenario simulates forward scenarios"
        )));
    }
    let out = py.detach(move || {
        let humdyn::scenario::Scenario { model, q0, v0, forces, settings, .. } = scenario;
        humdyn::sim::simulate(&model, forces, &settings, &q0, &v0, &mut |_| {})
    });
    let out = out.map_err(|e| PyValueError::new_err(format!("{file}: {e}")))?;
    recording_out(py, &out.recording)
}

/// Simulates `model` from `(q0, v0)` under its joint springs, `damping`
/// and `limits`, without contacts or actuation, for `duration` s sampled
/// at `rate` per s; `formulation` `reduced` or `body`, `integrator` `bdf`,
/// `rk45` or `semi-implicit`. Returns `(columns, samples)`.
#[pyfunction]
#[pyo3(signature = (model, q0, v0, duration = 1.0, rate = 100.0, formulation = "reduced", integrator = "bdf",
                    rtol = 1e-6, atol = 1e-8, damping = true, limits = true))]
#[allow(clippy::too_many_arguments)]
pub(crate) fn _simulate<'py>(
    py: Python<'py>,
    model: &Model,
    q0: &Bound<'py, PyAny>,
    v0: &Bound<'py, PyAny>,
    duration: f64,
    rate: f64,
    formulation: &str,
    integrator: &str,
    rtol: f64,
    atol: f64,
    damping: bool,
    limits: bool,
) -> PyResult<(Vec<String>, Bound<'py, PyArray2<f64>>)> {
    use humdyn::sim::{Formulation, IntegratorKind, JointForces, Settings};
    let (q0, v0) = (model.vector("q0", q0, Size::Q)?, model.vector("v0", v0, Size::V)?);
    model.check_q(&q0)?;
    let formulation: Formulation = choice("formulation", formulation)?;
    let integrator: IntegratorKind = choice("integrator", integrator)?;
    let settings = Settings { duration, rate, formulation, integrator, rtol, atol, ..Settings::default() };
    settings.check().map_err(value_error)?;
    let mut forces = JointForces::new(&model.inner);
    if !damping {
        forces = forces.conservative();
    }
    if !limits {
        forces.limits = None;
    }
    let engine = &model.inner;
    let out =
        py.detach(|| humdyn::sim::simulate(engine, forces, &settings, &q0, &v0, &mut |_| {})).map_err(value_error)?;
    recording_out(py, &out.recording)
}

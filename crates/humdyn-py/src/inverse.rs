//! Inverse dynamics of a recorded trial from Python (`_inverse_dynamics`):
//! the engine's [`TrialRequest`], the one `humdyn inverse` builds from its
//! flags, built from keyword arguments; its [`Trial`] returned as labelled
//! tables, residuals, notes and the comparison.

use crate::arrays::{choice, table_out, value_error};
use humdyn::inverse::{Filter, FilterKind, GroundKind, Subject, Trial, TrialError, TrialRequest};
use numpy::PyArray2;
use pyo3::exceptions::{PyOSError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::path::PathBuf;

/// A table as `(columns, samples)`.
type Columns<'py> = (Vec<String>, Bound<'py, PyArray2<f64>>);

/// The result tables of a trial (by name), its residuals' sizes, the notes,
/// and a dict of the body, its mass, where the ground reactions came from
/// and the comparison.
type InverseOut<'py> = (Vec<(String, Columns<'py>)>, Vec<(String, f64)>, Vec<String>, Bound<'py, PyDict>);

/// Inverse dynamics of a recorded trial, as `humdyn inverse`: `motion` an
/// OpenSim coordinate file (`.mot`/`.sto`) or a BVH file (retargeted onto
/// the human body), `grf` its force-plate file (with `loads`, its
/// ExternalLoads `.xml`; by default the `.xml` beside it, else two plates
/// on `calcn_r` and `calcn_l`; `grf_cutoff` Hz low-passes them), and
/// either `model` (an `.osim` or a humdyn human `.toml` file) or the
/// generic human of `height`, `mass` and `sex`, scaled to the segment
/// lengths of `scale_to` (an `.osim` model or a `.trc` marker trial);
/// ground reactions estimated on the human without `grf`. `filter`:
/// `butterworth` (with `cutoff` Hz and `order`), `opensim` or `none`.
/// `compare`: another tool's generalized forces (`.sto`). Runs without the
/// GIL.
#[pyfunction]
#[pyo3(signature = (motion, grf = None, loads = None, model = None, height = None, mass = None, sex = "male",
                    filter = "butterworth", cutoff = 6.0, order = 2, scale_to = None, grf_cutoff = None,
                    compare = None))]
#[allow(clippy::too_many_arguments)]
pub(crate) fn _inverse_dynamics<'py>(
    py: Python<'py>,
    motion: PathBuf,
    grf: Option<PathBuf>,
    loads: Option<PathBuf>,
    model: Option<PathBuf>,
    height: Option<f64>,
    mass: Option<f64>,
    sex: &str,
    filter: &str,
    cutoff: f64,
    order: usize,
    scale_to: Option<PathBuf>,
    grf_cutoff: Option<f64>,
    compare: Option<PathBuf>,
) -> PyResult<InverseOut<'py>> {
    for p in [Some(&motion), grf.as_ref(), loads.as_ref(), model.as_ref(), scale_to.as_ref(), compare.as_ref()]
        .into_iter()
        .flatten()
    {
        if !p.is_file() {
            return Err(PyOSError::new_err(format!("{}: no such file", p.display())));
        }
    }
    let kind: FilterKind = choice("filter", filter)?;
    let filter = Filter::new(kind, cutoff, order).map_err(|e| PyValueError::new_err(format!("cutoff: {e}")))?;
    let subject = match (model, height, mass) {
        (Some(m), None, None) if scale_to.is_none() => Subject::Model(m),
        (None, Some(height), Some(mass)) => Subject::Human { height, mass, sex: choice("sex", sex)?, scale_to },
        _ => {
            return Err(PyValueError::new_err(
                "give either model (an .osim or human .toml file) or height and mass (the generic human body, which scale_to scales)",
            ));
        }
    };
    let request = TrialRequest { motion, grf, loads, subject, filter, grf_cutoff, compare };
    let trial = py.detach(|| request.run(None)).map_err(|e| match e {
        TrialError::Request(r) => PyValueError::new_err(format!("{}: {r}", r.field())),
        e => value_error(e),
    })?;
    outputs(py, &trial)
}

/// What Python gets of a trial.
fn outputs<'py>(py: Python<'py>, trial: &Trial) -> PyResult<InverseOut<'py>> {
    let s = &trial.solution;
    let tables = vec![
        ("generalized".to_string(), table_out(py, &s.generalized)?),
        ("kinematics".to_string(), table_out(py, &s.kinematics)?),
        ("reactions".to_string(), table_out(py, &s.reactions)?),
        ("kinetics".to_string(), table_out(py, &s.kinetics)?),
    ];
    let r = &s.residuals;
    let residuals = vec![
        ("body_weight_n".to_string(), r.body_weight),
        ("force_rms_n".to_string(), r.force_rms),
        ("force_peak_n".to_string(), r.force_peak),
        ("moment_rms_nm".to_string(), r.moment_rms),
        ("moment_peak_nm".to_string(), r.moment_peak),
    ];
    let info = PyDict::new(py);
    info.set_item("model", &trial.model)?;
    info.set_item("mass_kg", trial.mass)?;
    let ground = match trial.ground {
        GroundKind::Measured => "measured",
        GroundKind::Estimated => "estimated",
        GroundKind::None => "none",
    };
    info.set_item("grf", ground)?;
    if let Some(c) = &trial.comparison {
        let columns = PyDict::new(py);
        for col in &c.columns {
            let d = PyDict::new(py);
            d.set_item("max_abs_difference", col.max_abs_difference)?;
            d.set_item("rms_difference", col.rms_difference)?;
            d.set_item("rms_percent_of_range", col.rms_percent_of_range)?;
            d.set_item("correlation", col.correlation)?;
            columns.set_item(&col.label, d)?;
        }
        info.set_item("comparison", columns)?;
    }
    Ok((tables, residuals, trial.notes.clone(), info))
}

//! Inverse dynamics of a recorded trial from Python (`_inverse_dynamics`,
//! as `humdyn inverse`): an OpenSim motion with its force plates on an
//! `.osim` model or the generic human body, returned as labelled tables,
//! residuals and notes.

use crate::arrays::{choice, table_out, value_error};
use numpy::PyArray2;
use pyo3::exceptions::{PyOSError, PyValueError};
use pyo3::prelude::*;
use std::path::PathBuf;

/// The result tables of an inverse-dynamics solution and its residuals.
type InverseOut<'py> = (Vec<(String, (Vec<String>, Bound<'py, PyArray2<f64>>))>, Vec<(String, f64)>, Vec<String>);

/// Inverse dynamics of a recorded trial, as `humdyn inverse`: `motion` an
/// OpenSim coordinate file (`.mot`/`.sto`), `grf` its force-plate file
/// (with `loads`, its ExternalLoads `.xml`; by default the `.xml` beside it,
/// else two plates on `calcn_r` and `calcn_l`), and either `model` (an
/// `.osim` file) or the generic human of `height` and `mass` (ground
/// reactions estimated without `grf`). `filter`: `butterworth` (with
/// `cutoff` Hz and `order`), `opensim` or `none`. Returns the tables
/// `generalized`, `kinematics`, `reactions`, `kinetics` (each `(columns,
/// samples)`), the residuals' sizes and the notes.
#[pyfunction]
#[pyo3(signature = (motion, grf = None, loads = None, model = None, height = None, mass = None, sex = "male",
                    filter = "butterworth", cutoff = 6.0, order = 2))]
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
) -> PyResult<InverseOut<'py>> {
    use humdyn::inverse::Filter;
    use humdyn::inverse::trial::{Ground, HumanFit, Plates, human_trial, osim_trial};
    use humdyn::io::{loads as xml, osim, sto};
    if !(cutoff.is_finite() && cutoff > 0.0) {
        return Err(PyValueError::new_err(format!("cutoff: expected a positive frequency in Hz, got {cutoff}")));
    }
    let filter = match filter {
        "butterworth" => Filter::Butterworth { cutoff, order },
        "opensim" => Filter::OpenSim { cutoff },
        "none" => Filter::None,
        other => {
            return Err(PyValueError::new_err(format!(
                "filter: expected \"butterworth\", \"opensim\" or \"none\", got \"{other}\""
            )));
        }
    };
    for p in [Some(&motion), grf.as_ref(), loads.as_ref(), model.as_ref()].into_iter().flatten() {
        if !p.is_file() {
            return Err(PyOSError::new_err(format!("{}: no such file", p.display())));
        }
    }
    let mut notes = vec![];
    let table = sto::parse_file(&motion).map_err(value_error)?;
    let plate_data = match &grf {
        Some(g) => {
            let xml_path = loads.clone().or_else(|| Some(g.with_extension("xml")).filter(|p| p.exists()));
            let l = match xml_path {
                Some(x) => xml::parse_file(&x).map_err(value_error)?,
                None => {
                    notes.push("no ExternalLoads .xml: plates on calcn_r and calcn_l, in ground".to_string());
                    xml::default_two_plates("calcn_r", "calcn_l")
                }
            };
            Some((sto::parse_file(g).map_err(value_error)?, l))
        }
        None => None,
    };
    let plates = plate_data.as_ref().map(|(t, l)| Plates { table: t, loads: l, lowpass: None });
    let header = vec![format!("humdyn_motion={}", motion.display())];
    let solution = match (&model, height, mass) {
        (Some(m), None, None) => {
            let imp = osim::parse_file(m).map_err(value_error)?;
            let (sol, more) =
                py.detach(|| osim_trial(&imp, &table, plates.as_ref(), filter, header, None)).map_err(value_error)?;
            notes.extend(more);
            sol
        }
        (None, Some(h), Some(w)) => {
            let sex = choice("sex", sex)?;
            let mut o = humdyn::human::HumanOptions::new(h, w, sex);
            o.three_dof = humdyn::human::ThreeDof::Euler;
            o.rigid_spine = true;
            let body = humdyn::human::human(&o).map_err(value_error)?;
            let fit = HumanFit::generic(h);
            let ground = match &plates {
                Some(p) => Ground::Plates(p),
                None => Ground::Estimated(None),
            };
            let (sol, ignored) =
                py.detach(|| human_trial(&body, &fit, &table, ground, filter, header, None)).map_err(value_error)?;
            if !ignored.is_empty() {
                notes.push(format!("motion columns the human model does not have, ignored: {}", ignored.join(", ")));
            }
            sol
        }
        _ => {
            return Err(PyValueError::new_err(
                "give either model (an .osim file) or height and mass (the generic human body)",
            ));
        }
    };
    let tables = vec![
        ("generalized".to_string(), table_out(py, &solution.generalized)?),
        ("kinematics".to_string(), table_out(py, &solution.kinematics)?),
        ("reactions".to_string(), table_out(py, &solution.reactions)?),
        ("kinetics".to_string(), table_out(py, &solution.kinetics)?),
    ];
    let r = &solution.residuals;
    let residuals = vec![
        ("body_weight_n".to_string(), r.body_weight),
        ("force_rms_n".to_string(), r.force_rms),
        ("force_peak_n".to_string(), r.force_peak),
        ("moment_rms_nm".to_string(), r.moment_rms),
        ("moment_peak_nm".to_string(), r.moment_peak),
    ];
    Ok((tables, residuals, notes))
}

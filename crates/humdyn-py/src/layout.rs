//! The layout converters: a model's states (q, and v, a, tau where given)
//! into or out of Pinocchio's and MuJoCo's layouts (quaternion order, a
//! free joint's velocity frame, an unbounded revolute joint's two numbers
//! in Pinocchio), behind the `Model.to_*`/`from_*` methods.

use crate::arrays::{Converted, float_array, shape_text, value_error};
use crate::model::{Model, Size};
use numpy::{PyArray1, PyReadonlyArray1, PyUntypedArrayMethods};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

impl Model {
    /// The states in (`to`) or out of `layout`.
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn convert<'py>(
        &self,
        py: Python<'py>,
        layout: humdyn::model::Layout,
        to: bool,
        q: &Bound<'py, PyAny>,
        v: Option<&Bound<'py, PyAny>>,
        a: Option<&Bound<'py, PyAny>>,
        tau: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Converted<'py>> {
        use humdyn::model::Quantity;
        let m = &self.inner;
        // q in the layout's own size (an unbounded revolute joint is two numbers in Pinocchio)
        let q_in = if to {
            let q = self.vector("q", q, Size::Q)?;
            self.check_q(&q)?;
            q
        } else {
            let n = m.layout_nq(layout);
            let x = float_array("q", q)?;
            let shape = x.shape().to_vec();
            if shape != [n] {
                return Err(PyValueError::new_err(format!(
                    "q: expected shape ({n},) (the layout's nq = {n}), got {}",
                    shape_text(&shape)
                )));
            }
            let r: PyReadonlyArray1<'_, f64> = x.as_any().extract()?;
            r.as_array().to_vec()
        };
        let (q_native, q_out) = if to {
            let out = m.q_to_layout(layout, &q_in).map_err(value_error)?;
            (q_in, out.as_slice().to_vec())
        } else {
            let native = m.q_from_layout(layout, &q_in).map_err(value_error)?.as_slice().to_vec();
            (native.clone(), native)
        };
        let v_native: Option<Vec<f64>> = match v {
            Some(v) => {
                let x = self.vector("v", v, Size::V)?;
                Some(if to {
                    x
                } else {
                    m.vector_from_layout(layout, Quantity::Velocity, &q_native, None, &x)
                        .map_err(value_error)?
                        .as_slice()
                        .to_vec()
                })
            }
            None => None,
        };
        let one = |name: &str, x: Option<&Bound<'py, PyAny>>, quantity: Quantity| -> PyResult<Option<Vec<f64>>> {
            let Some(x) = x else { return Ok(None) };
            let x = self.vector(name, x, Size::V)?;
            if quantity == Quantity::Acceleration && layout == humdyn::model::Layout::Mujoco && v_native.is_none() {
                return Err(PyValueError::new_err("a: MuJoCo's free-joint accelerations need v as well"));
            }
            let vn = v_native.as_deref();
            let out = if to {
                m.vector_to_layout(layout, quantity, &q_native, vn, &x)
            } else {
                m.vector_from_layout(layout, quantity, &q_native, vn, &x)
            };
            Ok(Some(out.map_err(value_error)?.as_slice().to_vec()))
        };
        let a_out = one("a", a, Quantity::Acceleration)?;
        let tau_out = one("tau", tau, Quantity::Force)?;
        let v_out = match (&v_native, to) {
            (Some(vn), true) => Some(
                m.vector_to_layout(layout, Quantity::Velocity, &q_native, None, vn)
                    .map_err(value_error)?
                    .as_slice()
                    .to_vec(),
            ),
            (Some(vn), false) => Some(vn.clone()),
            (None, _) => None,
        };
        let arr = |x: Option<Vec<f64>>| x.map(|x| PyArray1::from_vec(py, x));
        Ok((PyArray1::from_vec(py, q_out), arr(v_out), arr(a_out), arr(tau_out)))
    }
}

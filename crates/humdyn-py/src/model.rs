//! The `Model` class: a humdyn model behind Python, its loaders and
//! properties, its algorithms on float64 numpy arrays (one state, or every
//! row of a trial without the GIL), the layout converters' entry points
//! (the conversions are in `layout`), TOML and pickling; and the
//! constructors `human` and `_model_from_toml` (the unpickler).

use crate::arrays::Converted;
use crate::arrays::{
    self, choice, dmatrix_out, finite, float_array, matrix, rows_of, shape_text, value_error, vector_out,
};
use humdyn::algorithms as alg;
use humdyn::model::Model as Engine;
use numpy::{PyArray1, PyArray2, PyArrayMethods, PyReadonlyArray1, PyUntypedArrayMethods};
use pyo3::exceptions::{PyOSError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyBytes;
use std::path::PathBuf;

/// A rigid-body model (`humdyn::model::Model`): immutable, shareable, picklable.
#[pyclass(module = "humdyn", name = "Model", frozen)]
pub(crate) struct Model {
    pub(crate) inner: Engine,
    /// The work space of the single calls (the batch forms make their own).
    data: std::sync::Mutex<humdyn::Data>,
}

impl Model {
    fn new(inner: Engine) -> Self {
        let data = std::sync::Mutex::new(inner.data());
        Model { inner, data }
    }

    /// The work space, locked (a poisoned lock is taken over: every
    /// algorithm rewrites what it reads).
    fn work(&self) -> std::sync::MutexGuard<'_, humdyn::Data> {
        self.data.lock().unwrap_or_else(|e| e.into_inner())
    }
}

/// The length a vector argument must have: nq or nv.
#[derive(Clone, Copy)]
pub(crate) enum Size {
    Q,
    V,
}

impl Model {
    fn expected(&self, size: Size) -> (usize, &'static str) {
        match size {
            Size::Q => (self.inner.nq(), "nq"),
            Size::V => (self.inner.nv(), "nv"),
        }
    }

    /// `x` as a vector of `size` finite float64 values.
    pub(crate) fn vector(&self, name: &str, x: &Bound<'_, PyAny>, size: Size) -> PyResult<Vec<f64>> {
        arrays::vector(name, x, self.expected(size))
    }

    /// The batch form of `f` (an algorithm of `(q, v, x)` giving nv
    /// values) over the rows of `q` (T × nq), `v` and `x` (T × nv): the
    /// inputs borrowed where C-contiguous, the output written in place,
    /// without the GIL — the caller must not write to the inputs from
    /// another thread meanwhile (documented in the stubs and docs).
    #[allow(clippy::type_complexity)]
    fn batch<'py>(
        &self,
        py: Python<'py>,
        (q, v, x): (&Bound<'py, PyAny>, &Bound<'py, PyAny>, &Bound<'py, PyAny>),
        x_name: &str,
        f: for<'d> fn(
            &Engine,
            &'d mut humdyn::Data,
            &[f64],
            &[f64],
            &[f64],
        ) -> Result<&'d nalgebra::DVector<f64>, humdyn::Error>,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let (t, q) = matrix("q", q, self.expected(Size::Q), None)?;
        let (_, v) = matrix("v", v, self.expected(Size::V), Some(t))?;
        let (_, x) = matrix(x_name, x, self.expected(Size::V), Some(t))?;
        let mut keep = [vec![], vec![], vec![]];
        let [kq, kv, kx] = &mut keep;
        let (q, v, x) = (rows_of("q", &q, kq)?, rows_of("v", &v, kv)?, rows_of(x_name, &x, kx)?);
        let (nq, nv) = (self.inner.nq(), self.inner.nv());
        for r in 0..t {
            self.check_q(&q[r * nq..(r + 1) * nq]).map_err(|e| PyValueError::new_err(format!("row {r}: {e}")))?;
        }
        let out = PyArray2::<f64>::zeros(py, [t, nv], false);
        // SAFETY: the array was just made here, C-contiguous, and nothing
        // else holds it while it is written
        let buf = unsafe { out.as_slice_mut() }.map_err(value_error)?;
        let model = &self.inner;
        py.detach(|| -> Result<(), humdyn::Error> {
            let mut d = model.data();
            for r in 0..t {
                let y = f(model, &mut d, &q[r * nq..(r + 1) * nq], &v[r * nv..(r + 1) * nv], &x[r * nv..(r + 1) * nv])?;
                buf[r * nv..(r + 1) * nv].copy_from_slice(y.as_slice());
            }
            Ok(())
        })
        .map_err(value_error)?;
        Ok(out)
    }

    pub(crate) fn check_q(&self, q: &[f64]) -> PyResult<()> {
        self.inner.check_configuration("q", q, humdyn::model::QUATERNION_TOLERANCE).map_err(value_error)
    }
}

/// `nle` in the batch form's signature (its third input unused).
fn nle_of<'d>(
    model: &Engine,
    data: &'d mut humdyn::Data,
    q: &[f64],
    v: &[f64],
    _: &[f64],
) -> Result<&'d nalgebra::DVector<f64>, humdyn::Error> {
    alg::nle(model, data, q, v)
}

// `from_pinocchio` and `from_mujoco` convert states of this model: they
// need `self` (its joints), unlike constructors
#[allow(clippy::wrong_self_convention)]
#[pymethods]
impl Model {
    /// Loads a URDF file (`floating=True` adds a free root joint).
    #[staticmethod]
    #[pyo3(signature = (path, floating = false))]
    fn from_urdf(path: PathBuf, floating: bool) -> PyResult<Model> {
        load(&path, floating)
    }

    /// Loads a model file by its extension: `.urdf`, `.osim` or humdyn's
    /// `.toml`.
    #[staticmethod]
    fn from_file(path: PathBuf) -> PyResult<Model> {
        load(&path, false)
    }

    /// Configuration size.
    #[getter]
    fn nq(&self) -> usize {
        self.inner.nq()
    }

    /// Velocity size.
    #[getter]
    fn nv(&self) -> usize {
        self.inner.nv()
    }

    /// Number of bodies, the world included.
    #[getter]
    fn nbodies(&self) -> usize {
        self.inner.nbodies()
    }

    /// The model's name.
    #[getter]
    fn name(&self) -> String {
        self.inner.name().to_string()
    }

    /// Total mass, kg.
    #[getter]
    fn total_mass(&self) -> f64 {
        self.inner.total_mass()
    }

    /// Names of the configuration coordinates (nq).
    #[getter]
    fn q_names(&self) -> Vec<String> {
        self.inner.q_names()
    }

    /// Names of the velocity coordinates (nv).
    #[getter]
    fn v_names(&self) -> Vec<String> {
        self.inner.v_names()
    }

    /// Names of the bodies, the world first.
    #[getter]
    fn body_names(&self) -> Vec<String> {
        self.inner.body_names().to_vec()
    }

    /// Names of the joints of bodies 1.. (one per body).
    #[getter]
    fn joint_names(&self) -> Vec<String> {
        (1..self.inner.nbodies()).map(|b| self.inner.joint(b).name().to_string()).collect()
    }

    /// Names of the frames (sites).
    #[getter]
    fn frame_names(&self) -> Vec<String> {
        self.inner.frames().iter().map(|f| f.name.clone()).collect()
    }

    /// A joint's type, degrees of freedom and indices: a dict with `name`,
    /// `type`, `nq`, `nv`, `idx_q`, `idx_v`, `body`.
    fn joint<'py>(&self, py: Python<'py>, name: &str) -> PyResult<Bound<'py, pyo3::types::PyDict>> {
        let b = self.inner.joint_index(name).ok_or_else(|| {
            PyValueError::new_err(format!("no joint `{name}` (joints: {})", self.joint_names().join(", ")))
        })?;
        let j = self.inner.joint(b);
        let d = pyo3::types::PyDict::new(py);
        d.set_item("name", j.name())?;
        d.set_item("type", j.kind().type_name())?;
        d.set_item("nq", j.kind().nq())?;
        d.set_item("nv", j.kind().nv())?;
        d.set_item("idx_q", self.inner.idx_q(b))?;
        d.set_item("idx_v", self.inner.idx_v(b))?;
        d.set_item("body", self.inner.body_names()[b].clone())?;
        Ok(d)
    }

    /// The neutral configuration (nq).
    fn neutral<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        vector_out(py, self.inner.neutral().as_slice())
    }

    /// A named pose of the model (`standing` for the human body), nq.
    fn pose<'py>(&self, py: Python<'py>, name: &str) -> PyResult<Bound<'py, PyArray1<f64>>> {
        self.inner.pose(name).map(|q| vector_out(py, q)).ok_or_else(|| {
            let known: Vec<&str> = self.inner.spec().poses.iter().map(|p| p.name.as_str()).collect();
            PyValueError::new_err(format!("no pose `{name}` (poses: {})", known.join(", ")))
        })
    }

    /// Inverse dynamics `τ = RNEA(q, v, a)` (nv), N·m or N.
    fn rnea<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        v: &Bound<'py, PyAny>,
        a: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let (q, v, a) = (self.vector("q", q, Size::Q)?, self.vector("v", v, Size::V)?, self.vector("a", a, Size::V)?);
        self.check_q(&q)?;
        let mut d = self.work();
        let tau = alg::rnea(&self.inner, &mut d, &q, &v, &a).map_err(value_error)?;
        Ok(vector_out(py, tau.as_slice()))
    }

    /// Bias forces and gravity `h(q, v) = RNEA(q, v, 0)` (nv).
    fn nle<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        v: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let (q, v) = (self.vector("q", q, Size::Q)?, self.vector("v", v, Size::V)?);
        self.check_q(&q)?;
        let mut d = self.work();
        let h = alg::nle(&self.inner, &mut d, &q, &v).map_err(value_error)?;
        Ok(vector_out(py, h.as_slice()))
    }

    /// Gravity torques `g(q)` (nv).
    fn gravity<'py>(&self, py: Python<'py>, q: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let q = self.vector("q", q, Size::Q)?;
        self.check_q(&q)?;
        let mut d = self.work();
        let g = alg::gravity_torques(&self.inner, &mut d, &q).map_err(value_error)?;
        Ok(vector_out(py, g.as_slice()))
    }

    /// The joint-space inertia matrix `H(q)` (nv × nv), symmetric.
    fn crba<'py>(&self, py: Python<'py>, q: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let q = self.vector("q", q, Size::Q)?;
        self.check_q(&q)?;
        let mut d = self.work();
        let h = alg::crba(&self.inner, &mut d, &q).map_err(value_error)?;
        dmatrix_out(py, h)
    }

    /// Forward dynamics `a = ABA(q, v, τ)` (nv).
    fn aba<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        v: &Bound<'py, PyAny>,
        tau: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let (q, v, t) =
            (self.vector("q", q, Size::Q)?, self.vector("v", v, Size::V)?, self.vector("tau", tau, Size::V)?);
        self.check_q(&q)?;
        let mut d = self.work();
        let a = alg::aba(&self.inner, &mut d, &q, &v, &t).map_err(value_error)?;
        Ok(vector_out(py, a.as_slice()))
    }

    /// The whole body's mass centre at `q`, world, m (3,).
    fn com<'py>(&self, py: Python<'py>, q: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let q = self.vector("q", q, Size::Q)?;
        self.check_q(&q)?;
        let mut d = self.work();
        let c = alg::center_of_mass(&self.inner, &mut d, &q).map_err(value_error)?;
        Ok(vector_out(py, c.as_slice()))
    }

    /// Kinetic energy at `(q, v)`, J.
    fn kinetic_energy(&self, q: &Bound<'_, PyAny>, v: &Bound<'_, PyAny>) -> PyResult<f64> {
        let (q, v) = (self.vector("q", q, Size::Q)?, self.vector("v", v, Size::V)?);
        self.check_q(&q)?;
        alg::kinetic_energy(&self.inner, &mut self.work(), &q, &v).map_err(value_error)
    }

    /// Potential energy at `q` (gravity and joint springs), J.
    fn potential_energy(&self, q: &Bound<'_, PyAny>) -> PyResult<f64> {
        let q = self.vector("q", q, Size::Q)?;
        self.check_q(&q)?;
        alg::potential_energy(&self.inner, &mut self.work(), &q).map_err(value_error)
    }

    /// The 6 × nv Jacobian of frame `frame` (a site's name) at `q`, rows
    /// angular then linear, in `reference`: `world`, `local` (the frame's
    /// axes at its origin) or `local_world_aligned`.
    #[pyo3(signature = (q, frame, reference = "local_world_aligned"))]
    fn jacobian<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        frame: &str,
        reference: &str,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let q = self.vector("q", q, Size::Q)?;
        self.check_q(&q)?;
        let reference = match reference {
            "world" => alg::Reference::World,
            "local" => alg::Reference::Local,
            "local_world_aligned" => alg::Reference::LocalWorldAligned,
            other => {
                return Err(PyValueError::new_err(format!(
                    "reference: expected \"world\", \"local\" or \"local_world_aligned\", got \"{other}\""
                )));
            }
        };
        let f = self
            .inner
            .frame_index(frame)
            .ok_or_else(|| PyValueError::new_err(format!("frame: no frame `{frame}` in the model")))?;
        let mut d = self.work();
        let j = alg::frame_jacobian(&self.inner, &mut d, &q, f, reference).map_err(value_error)?;
        dmatrix_out(py, j)
    }

    /// The names of the kinematic chains (paper 000's five for the human
    /// body: `trunk`, the legs and the arms).
    #[getter]
    fn chain_names(&self) -> Vec<String> {
        self.inner.chains().iter().map(|c| c.name.clone()).collect()
    }

    /// Paper 000's coupled model, eq 12: `τ = H(q) a + h(q, v) − Σ J_iᵀ φ_i`
    /// (nv), with `reactions` a dict from chain name to the external
    /// wrench on its end segment, `(force, moment)` (N, and N·m about the
    /// end segment's mass centre, world axes; each of shape (3,)).
    #[pyo3(signature = (q, v, a, reactions = None))]
    fn coupled_model<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        v: &Bound<'py, PyAny>,
        a: &Bound<'py, PyAny>,
        reactions: Option<&Bound<'py, pyo3::types::PyDict>>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let (q, v, a) = (self.vector("q", q, Size::Q)?, self.vector("v", v, Size::V)?, self.vector("a", a, Size::V)?);
        self.check_q(&q)?;
        let mut list = vec![];
        for (k, w) in reactions.map(|r| r.iter().collect::<Vec<_>>()).unwrap_or_default() {
            let name: String = k.extract().map_err(|_| PyValueError::new_err("reactions: keys are chain names"))?;
            let chain = self.inner.chains().iter().position(|c| c.name == name).ok_or_else(|| {
                PyValueError::new_err(format!(
                    "reactions: no chain `{name}` (chains: {})",
                    self.chain_names().join(", ")
                ))
            })?;
            let (f, m): (Bound<'py, PyAny>, Bound<'py, PyAny>) = w
                .extract()
                .map_err(|_| PyValueError::new_err(format!("reactions[{name:?}]: expected a pair (force, moment)")))?;
            let three = |what: &str, x: &Bound<'py, PyAny>| -> PyResult<nalgebra::Vector3<f64>> {
                let label = format!("reactions[{name:?}].{what}");
                let arr = float_array(&label, x)?;
                if arr.shape() != [3] {
                    return Err(PyValueError::new_err(format!(
                        "{label}: expected shape (3,), got {}",
                        shape_text(arr.shape())
                    )));
                }
                let r: PyReadonlyArray1<'_, f64> = arr.as_any().extract()?;
                let v = r.as_array().to_vec();
                finite(&label, &v)?;
                Ok(nalgebra::Vector3::new(v[0], v[1], v[2]))
            };
            list.push(alg::ChainReaction { chain, force: three("force", &f)?, moment: three("moment", &m)? });
        }
        let mut d = self.work();
        let tau = alg::coupled_model(&self.inner, &mut d, &q, &v, &a, &list).map_err(value_error)?;
        Ok(vector_out(py, tau.as_slice()))
    }

    /// Inverse dynamics of every sample of a trial: `q` (T × nq), `v` and
    /// `a` (T × nv) give `τ` (T × nv), computed in Rust without the GIL.
    fn rnea_batch<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        v: &Bound<'py, PyAny>,
        a: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        self.batch(py, (q, v, a), "a", alg::rnea::<f64>)
    }

    /// Bias forces and gravity of every sample: `q` (T × nq) and `v`
    /// (T × nv) give `h` (T × nv), without the GIL.
    fn nle_batch<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        v: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        self.batch(py, (q, v, v), "v", nle_of)
    }

    /// Forward dynamics of every sample: `q` (T × nq), `v`, `tau`
    /// (T × nv) give `a` (T × nv), without the GIL.
    fn aba_batch<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        v: &Bound<'py, PyAny>,
        tau: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        self.batch(py, (q, v, tau), "tau", alg::aba::<f64>)
    }

    /// Converts humdyn states to Pinocchio's layout: `(q, v, a, tau)` with
    /// `None` for what is not given (q is needed for the free joints'
    /// frames). Pinocchio stores quaternions `(x, y, z, w)` and a free
    /// joint's velocity as `(v, ω)` in its local frame.
    #[pyo3(signature = (q, v = None, a = None, tau = None))]
    fn to_pinocchio<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        v: Option<&Bound<'py, PyAny>>,
        a: Option<&Bound<'py, PyAny>>,
        tau: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Converted<'py>> {
        self.convert(py, humdyn::model::Layout::Pinocchio, true, q, v, a, tau)
    }

    /// Converts states in Pinocchio's layout to humdyn's (see
    /// `to_pinocchio`).
    #[pyo3(signature = (q, v = None, a = None, tau = None))]
    fn from_pinocchio<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        v: Option<&Bound<'py, PyAny>>,
        a: Option<&Bound<'py, PyAny>>,
        tau: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Converted<'py>> {
        self.convert(py, humdyn::model::Layout::Pinocchio, false, q, v, a, tau)
    }

    /// Converts humdyn states to MuJoCo's layout (`qpos`, `qvel`, `qacc`,
    /// `qfrc`): quaternions `(w, x, y, z)`, a free joint's linear velocity in
    /// the world frame and its angular velocity in the body frame.
    #[pyo3(signature = (q, v = None, a = None, tau = None))]
    fn to_mujoco<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        v: Option<&Bound<'py, PyAny>>,
        a: Option<&Bound<'py, PyAny>>,
        tau: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Converted<'py>> {
        self.convert(py, humdyn::model::Layout::Mujoco, true, q, v, a, tau)
    }

    /// Converts states in MuJoCo's layout to humdyn's (see `to_mujoco`).
    #[pyo3(signature = (q, v = None, a = None, tau = None))]
    fn from_mujoco<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        v: Option<&Bound<'py, PyAny>>,
        a: Option<&Bound<'py, PyAny>>,
        tau: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Converted<'py>> {
        self.convert(py, humdyn::model::Layout::Mujoco, false, q, v, a, tau)
    }

    /// The model description as humdyn's TOML model file (lossless).
    fn to_toml(&self) -> PyResult<String> {
        humdyn::io::model_file::spec_to_string(self.inner.spec()).map_err(value_error)
    }

    /// Pickling: the model crosses the wire as its TOML description.
    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<(Bound<'py, PyAny>, (Bound<'py, PyBytes>,))> {
        let py = slf.py();
        let text = slf.get().to_toml()?;
        let ctor = py.import("humdyn._humdyn")?.getattr("_model_from_toml")?;
        Ok((ctor, (PyBytes::new(py, text.as_bytes()),)))
    }

    fn __repr__(&self) -> String {
        format!(
            "Model('{}', nq={}, nv={}, bodies={}, mass={:.3} kg)",
            self.inner.name(),
            self.inner.nq(),
            self.inner.nv(),
            self.inner.nbodies() - 1,
            self.inner.total_mass()
        )
    }
}

fn load(path: &std::path::Path, floating: bool) -> PyResult<Model> {
    if !path.is_file() {
        return Err(PyOSError::new_err(format!("{}: no such file", path.display())));
    }
    humdyn::io::load::load_model(path, floating).map(|l| Model::new(l.model)).map_err(value_error)
}

/// The model of a TOML description (the unpickler).
#[pyfunction]
pub(crate) fn _model_from_toml(text: &[u8]) -> PyResult<Model> {
    let text = std::str::from_utf8(text).map_err(value_error)?;
    humdyn::io::model_file::model_from_str(text).map(Model::new).map_err(value_error)
}

/// The 17-segment human body from a stature (m), a mass (kg) and a sex
/// (`male` or `female`), with optional variants (`euler`, `rigid-spine`,
/// `revolute-elbows`, `ellipsoids`).
#[pyfunction]
#[pyo3(signature = (height, mass, sex = "male", variants = None))]
pub(crate) fn human(height: f64, mass: f64, sex: &str, variants: Option<Vec<String>>) -> PyResult<Model> {
    let mut o = humdyn::human::HumanOptions::new(height, mass, choice("sex", sex)?);
    for v in variants.unwrap_or_default() {
        o.apply(choice("variants", &v)?);
    }
    humdyn::human::human(&o).map(Model::new).map_err(value_error)
}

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

use humdyn::model::Model as Engine;
use humdyn::algorithms as alg;
use numpy::{PyArray1, PyArray2, PyArrayMethods, PyReadonlyArray1, PyReadonlyArray2, PyUntypedArrayMethods};
use pyo3::exceptions::{PyOSError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyBytes;
use std::path::PathBuf;

/// A closed choice (a sex, a formulation ...) by its name; a ValueError
/// naming the argument and the choices otherwise.
fn choice<T: std::str::FromStr<Err = humdyn::UnknownChoice>>(argument: &str, name: &str) -> PyResult<T> {
    name.parse().map_err(|e| PyValueError::new_err(format!("{argument}: {e}")))
}

/// An engine error as a Python exception.
fn value_error(e: impl std::fmt::Display) -> PyErr {
    PyValueError::new_err(e.to_string())
}

/// A rigid-body model (`humdyn::model::Model`): immutable, shareable, picklable.
#[pyclass(module = "humdyn", name = "Model", frozen)]
struct Model {
    inner: Engine,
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
enum Size {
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
    fn vector(&self, name: &str, x: &Bound<'_, PyAny>, size: Size) -> PyResult<Vec<f64>> {
        let (n, what) = self.expected(size);
        // the common case first: a float64 vector of the right length
        if let Ok(a) = x.extract::<PyReadonlyArray1<'_, f64>>()
            && a.len() == n
        {
            let v = match a.as_slice() {
                Ok(s) => s.to_vec(),
                Err(_) => a.as_array().to_vec(),
            };
            finite(name, &v)?;
            return Ok(v);
        }
        let array = float_array(name, x)?;
        let shape = array.shape().to_vec();
        if shape != [n] {
            return Err(PyValueError::new_err(format!(
                "{name}: expected shape ({n},) ({what} = {n}), got {}",
                shape_text(&shape)
            )));
        }
        let a: PyReadonlyArray1<'_, f64> = array.as_any().extract()?;
        let v = a.as_array().to_vec();
        finite(name, &v)?;
        Ok(v)
    }

    /// `x` as `T` rows of `size` float64 values: its row count and the
    /// array, borrowed read-only (see [`rows_of`]).
    fn matrix<'py>(
        &self,
        name: &str,
        x: &Bound<'py, PyAny>,
        size: Size,
        rows: Option<usize>,
    ) -> PyResult<(usize, PyReadonlyArray2<'py, f64>)> {
        let (n, what) = self.expected(size);
        let array = float_array(name, x)?;
        let shape = array.shape().to_vec();
        let ok = shape.len() == 2 && shape[1] == n && rows.is_none_or(|t| shape[0] == t);
        if !ok {
            let t = rows.map_or("T".to_string(), |t| t.to_string());
            return Err(PyValueError::new_err(format!(
                "{name}: expected shape ({t}, {n}) ({what} = {n}), got {}",
                shape_text(&shape)
            )));
        }
        Ok((shape[0], array.as_any().extract()?))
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
        let (t, q) = self.matrix("q", q, Size::Q, None)?;
        let (_, v) = self.matrix("v", v, Size::V, Some(t))?;
        let (_, x) = self.matrix(x_name, x, Size::V, Some(t))?;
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

    fn check_q(&self, q: &[f64]) -> PyResult<()> {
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

/// The values of a T × n array, row-major: borrowed when it is
/// C-contiguous, else copied into `keep`; all finite.
fn rows_of<'a>(name: &str, a: &'a PyReadonlyArray2<'_, f64>, keep: &'a mut Vec<f64>) -> PyResult<&'a [f64]> {
    let values = match a.as_slice() {
        Ok(s) => s,
        Err(_) => {
            *keep = a.as_array().iter().copied().collect();
            keep.as_slice()
        }
    };
    finite(name, values)?;
    Ok(values)
}

/// The float64 numpy array `x` is (or that a list or tuple of numbers
/// converts to); other arrays' dtypes are refused rather than cast.
fn float_array<'py>(name: &str, x: &Bound<'py, PyAny>) -> PyResult<Bound<'py, numpy::PyUntypedArray>> {
    let py = x.py();
    let numpy = py.import("numpy")?;
    let is_array = x.is_instance(&numpy.getattr("ndarray")?)?;
    let array = if is_array {
        x.clone()
    } else if x.is_instance_of::<pyo3::types::PyList>() || x.is_instance_of::<pyo3::types::PyTuple>() {
        numpy.call_method1("asarray", (x, "float64")).map_err(|_| {
            PyValueError::new_err(format!("{name}: expected numbers (a float64 array), got a sequence that is not"))
        })?
    } else {
        let kind = x.get_type().name().map(|n| n.to_string()).unwrap_or_default();
        return Err(PyValueError::new_err(format!("{name}: expected a float64 numpy array, got {kind}")));
    };
    let dtype = array.getattr("dtype")?.str()?.to_string();
    if dtype != "float64" {
        return Err(PyValueError::new_err(format!(
            "{name}: expected dtype float64, got {dtype} (convert with numpy.asarray(x, dtype=float))"
        )));
    }
    Ok(array.cast_into::<numpy::PyUntypedArray>()?)
}

fn shape_text(shape: &[usize]) -> String {
    match shape {
        [n] => format!("({n},)"),
        s => format!("({})", s.iter().map(|d| d.to_string()).collect::<Vec<_>>().join(", ")),
    }
}

fn finite(name: &str, x: &[f64]) -> PyResult<()> {
    match x.iter().position(|v| !v.is_finite()) {
        Some(k) => Err(PyValueError::new_err(format!("{name}: entry {k} is {}, expected a finite number", x[k]))),
        None => Ok(()),
    }
}

fn vector_out<'py>(py: Python<'py>, x: &[f64]) -> Bound<'py, PyArray1<f64>> {
    PyArray1::from_slice(py, x)
}

fn matrix_out<'py>(
    py: Python<'py>,
    rows: usize,
    cols: usize,
    row_major: Vec<f64>,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let flat = PyArray1::from_vec(py, row_major);
    flat.reshape([rows, cols])
}

/// An nalgebra matrix (any size and storage) as a 2-D numpy array
/// (row-major copy).
fn dmatrix_out<'py, R, C, St>(
    py: Python<'py>,
    m: &nalgebra::Matrix<f64, R, C, St>,
) -> PyResult<Bound<'py, PyArray2<f64>>>
where
    R: nalgebra::Dim,
    C: nalgebra::Dim,
    St: nalgebra::RawStorage<f64, R, C>,
{
    let (r, c) = m.shape();
    let mut v = Vec::with_capacity(r * c);
    for i in 0..r {
        for j in 0..c {
            v.push(m[(i, j)]);
        }
    }
    matrix_out(py, r, c, v)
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

/// Converted states: `(q, v, a, tau)`, `None` where not given.
type Converted<'py> = (
    Bound<'py, PyArray1<f64>>,
    Option<Bound<'py, PyArray1<f64>>>,
    Option<Bound<'py, PyArray1<f64>>>,
    Option<Bound<'py, PyArray1<f64>>>,
);

impl Model {
    /// The states in (`to`) or out of `layout`.
    #[allow(clippy::too_many_arguments)]
    fn convert<'py>(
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

fn load(path: &std::path::Path, floating: bool) -> PyResult<Model> {
    if !path.is_file() {
        return Err(PyOSError::new_err(format!("{}: no such file", path.display())));
    }
    humdyn::io::load::load_model(path, floating).map(|l| Model::new(l.model)).map_err(value_error)
}

/// The model of a TOML description (the unpickler).
#[pyfunction]
fn _model_from_toml(text: &[u8]) -> PyResult<Model> {
    let text = std::str::from_utf8(text).map_err(value_error)?;
    humdyn::io::model_file::model_from_str(text).map(Model::new).map_err(value_error)
}

/// The 17-segment human body from a stature (m), a mass (kg) and a sex
/// (`male` or `female`), with optional variants (`euler`, `rigid-spine`,
/// `revolute-elbows`, `ellipsoids`).
#[pyfunction]
#[pyo3(signature = (height, mass, sex = "male", variants = None))]
fn human(height: f64, mass: f64, sex: &str, variants: Option<Vec<String>>) -> PyResult<Model> {
    let mut o = humdyn::human::HumanOptions::new(height, mass, choice("sex", sex)?);
    for v in variants.unwrap_or_default() {
        o.apply(choice("variants", &v)?);
    }
    humdyn::human::human(&o).map(Model::new).map_err(value_error)
}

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
fn _run_scenario<'py>(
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

/// A run's samples as `(columns, samples)`.
fn recording_out<'py>(
    py: Python<'py>,
    r: &humdyn::sim::Recording,
) -> PyResult<(Vec<String>, Bound<'py, PyArray2<f64>>)> {
    let values: Vec<f64> = r.rows().flat_map(|row| row.iter().copied()).collect();
    Ok((r.columns().to_vec(), matrix_out(py, r.len(), r.columns().len(), values)?))
}

/// A table's labels and rows as `(columns, samples)`.
fn table_out<'py>(py: Python<'py>, t: &humdyn::Table) -> PyResult<(Vec<String>, Bound<'py, PyArray2<f64>>)> {
    let values: Vec<f64> = t.rows.iter().flat_map(|r| r.iter().copied()).collect();
    Ok((t.labels.clone(), matrix_out(py, t.rows.len(), t.labels.len(), values)?))
}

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
fn _inverse_dynamics<'py>(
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

/// Simulates `model` from `(q0, v0)` under its joint springs, `damping`
/// and `limits`, without contacts or actuation, for `duration` s sampled
/// at `rate` per s; `formulation` `reduced` or `body`, `integrator` `bdf`,
/// `rk45` or `semi-implicit`. Returns `(columns, samples)`.
#[pyfunction]
#[pyo3(signature = (model, q0, v0, duration = 1.0, rate = 100.0, formulation = "reduced", integrator = "bdf",
                    rtol = 1e-6, atol = 1e-8, damping = true, limits = true))]
#[allow(clippy::too_many_arguments)]
fn _simulate<'py>(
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

/// The native module.
#[pymodule]
fn _humdyn(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<Model>()?;
    m.add_function(wrap_pyfunction!(human, m)?)?;
    m.add_function(wrap_pyfunction!(_model_from_toml, m)?)?;
    m.add_function(wrap_pyfunction!(_run_scenario, m)?)?;
    m.add_function(wrap_pyfunction!(_inverse_dynamics, m)?)?;
    m.add_function(wrap_pyfunction!(_simulate, m)?)?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}

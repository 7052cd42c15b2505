//! The three kinds of system the integrators advance, and the adapters
//! between them: a mechanical system is an ODE ([`Mechanical`]), an ODE is
//! a DAE ([`Explicit`]).

use nalgebra::DMatrix;

/// What a system function reports instead of a value.
#[derive(Clone, Debug, PartialEq)]
pub enum SystemError {
    /// The trial state is outside the system's domain (a non-finite value,
    /// a singular parameterisation): the adaptive integrators reject the
    /// step and retry with a smaller one; the fixed-step one stops.
    Illegal(String),
    /// Stop the integration with this message.
    Stop(String),
}

impl SystemError {
    /// The message.
    pub fn message(&self) -> &str {
        match self {
            SystemError::Illegal(m) | SystemError::Stop(m) => m,
        }
    }
}

/// The structure of an iteration matrix, for finite-difference Jacobians
/// with several columns per function evaluation (Curtis, Powell & Reid).
#[derive(Clone, Debug, PartialEq)]
pub struct Sparsity {
    /// Groups of columns that share no row: perturbed together.
    pub groups: Vec<Vec<usize>>,
    /// For every column, the rows where it may be non-zero.
    pub rows: Vec<Vec<usize>>,
}

impl Sparsity {
    /// Groups the columns greedily so that no two columns of a group share
    /// a row, from each column's row pattern.
    pub fn from_rows(rows: Vec<Vec<usize>>, nrows: usize) -> Self {
        let mut groups: Vec<Vec<usize>> = vec![];
        let mut used: Vec<Vec<bool>> = vec![];
        for (j, r) in rows.iter().enumerate() {
            let g = (0..groups.len()).find(|&g| r.iter().all(|&i| !used[g][i]));
            let g = g.unwrap_or_else(|| {
                groups.push(vec![]);
                used.push(vec![false; nrows]);
                groups.len() - 1
            });
            groups[g].push(j);
            for &i in r {
                used[g][i] = true;
            }
        }
        Sparsity { groups, rows }
    }
}

/// An explicit ODE `ẏ = f(t, y)`.
pub trait OdeSystem {
    /// Dimension of `y`.
    fn dim(&self) -> usize;
    /// `dy = f(t, y)`.
    fn rhs(&mut self, t: f64, y: &[f64], dy: &mut [f64]) -> Result<(), SystemError>;
    /// Typical magnitudes of the components (0 where unknown), as
    /// [`DaeSystem::typical`]. Default: all 0.
    fn typical(&self, _out: &mut [f64]) {}
    /// The Jacobian `∂f/∂y` (dim × dim) if the system has it in closed
    /// form; `None` lets the integrator take finite differences.
    fn jacobian(&mut self, _t: f64, _y: &[f64], _jac: &mut DMatrix<f64>) -> Option<Result<(), SystemError>> {
        None
    }
    /// Maps an accepted solution back onto the system's manifold (unit
    /// quaternions, constraints); returns whether `y` changed.
    fn project(&mut self, _t: f64, _y: &mut [f64]) -> Result<bool, SystemError> {
        Ok(false)
    }
    /// Number of event functions.
    fn event_count(&self) -> usize {
        0
    }
    /// The event functions `g(t, y)` (event_count entries); their sign
    /// changes are located.
    fn events(&mut self, _t: f64, _y: &[f64], _g: &mut [f64]) {}
    /// What component `i` of `y` is, for error messages. Default:
    /// "state component i".
    fn component_name(&self, i: usize) -> String {
        format!("state component {i}")
    }
}

/// An implicit DAE `F(t, y, ẏ) = 0`.
pub trait DaeSystem {
    /// Dimension of `y` (and of `F`).
    fn dim(&self) -> usize;
    /// The residual `res = F(t, y, yp)`.
    fn residual(&mut self, t: f64, y: &[f64], yp: &[f64], res: &mut [f64]) -> Result<(), SystemError>;
    /// Makes `(y, yp)` consistent at `t`: fills `yp` and may correct the
    /// algebraic components of `y`.
    fn consistent_initial(&mut self, t: f64, y: &mut [f64], yp: &mut [f64]) -> Result<(), SystemError>;
    /// Marks the algebraic components (those whose derivative does not
    /// appear in `F`, such as Lagrange multipliers) in `mask`; they are
    /// left out of the local error test. Default: none.
    fn algebraic(&self, _mask: &mut [bool]) {}
    /// Typical magnitudes of the components (0 where unknown): the
    /// finite-difference Jacobian perturbs component `i` by at least
    /// `√ε · typical_i`, so that a component near zero with a tiny
    /// tolerance (a multiplier) is not perturbed below the round-off of
    /// the residual. Default: all 0.
    fn typical(&self, _out: &mut [f64]) {}
    /// The iteration matrix `∂F/∂y + cj ∂F/∂ẏ` if the system has it in
    /// closed form; `None` lets the integrator take finite differences.
    fn iteration_matrix(
        &mut self,
        _t: f64,
        _y: &[f64],
        _yp: &[f64],
        _cj: f64,
        _m: &mut DMatrix<f64>,
    ) -> Option<Result<(), SystemError>> {
        None
    }
    /// Whether `∂F/∂ẏ` is the identity (an explicit ODE `ẏ = f(t, y)`
    /// written as `F = ẏ − f`): the BDF then keeps `∂F/∂y` and forms the
    /// iteration matrix `∂F/∂y + c_j I` for every new `c_j` without
    /// evaluating it again. Asked once per initialisation. Default: false.
    fn identity_derivative(&self) -> bool {
        false
    }
    /// The structure of the iteration matrix, for grouped finite
    /// differences. Asked once per initialisation.
    fn sparsity(&self) -> Option<Sparsity> {
        None
    }
    /// As [`OdeSystem::project`], for `y` and `yp`.
    fn project(&mut self, _t: f64, _y: &mut [f64], _yp: &mut [f64]) -> Result<bool, SystemError> {
        Ok(false)
    }
    /// Number of event functions.
    fn event_count(&self) -> usize {
        0
    }
    /// The event functions `g(t, y)`.
    fn events(&mut self, _t: f64, _y: &[f64], _g: &mut [f64]) {}
    /// What component `i` of `y` is, for error messages (the body or joint
    /// it belongs to). Default: "state component i".
    fn component_name(&self, i: usize) -> String {
        format!("state component {i}")
    }
}

/// A mechanical system: positions `q` (nq) on a manifold, velocities `v`
/// (nv), `q̇ = G(q) v`, `v̇ = a(t, q, v)`.
pub trait MechanicalSystem {
    /// Number of position coordinates.
    fn nq(&self) -> usize;
    /// Number of velocity coordinates.
    fn nv(&self) -> usize;
    /// `qdot = G(q) v` (nq).
    fn position_rate(&self, q: &[f64], v: &[f64], qdot: &mut [f64]);
    /// `out = q ⊕ h v`: the position reached moving at constant velocity
    /// `v` for time `h` (on the manifold).
    fn integrate_position(&self, q: &[f64], v: &[f64], h: f64, out: &mut [f64]);
    /// The accelerations `a = v̇(t, q, v)` (nv).
    fn acceleration(&mut self, t: f64, q: &[f64], v: &[f64], a: &mut [f64]) -> Result<(), SystemError>;
    /// Maps an accepted `(q, v)` back onto the manifold; returns whether
    /// they changed.
    fn project(&mut self, _t: f64, _q: &mut [f64], _v: &mut [f64]) -> Result<bool, SystemError> {
        Ok(false)
    }
    /// Number of event functions.
    fn event_count(&self) -> usize {
        0
    }
    /// The event functions `g(t, q, v)`.
    fn events(&mut self, _t: f64, _q: &[f64], _v: &[f64], _g: &mut [f64]) {}
    /// What component `i` of `(q, v)` is (`i < nq`: a position), for error
    /// messages. Default: "position i" or "velocity i".
    fn component_name(&self, i: usize) -> String {
        if i < self.nq() { format!("position {i}") } else { format!("velocity {}", i - self.nq()) }
    }
}

/// The typical magnitude of a mechanical system's coordinates and rates
/// for finite differences (m, rad, m/s, rad/s): a millimetre or milliradian
/// — large enough that a coordinate at zero under a tight absolute
/// tolerance is not perturbed below the round-off of the accelerations,
/// small enough that a perturbation stays near the closed chains'
/// constraint manifold (1 fails the rigid contacts' Newton iterations).
const MECHANICAL_TYPICAL: f64 = 1e-3;

/// A mechanical system seen as the first-order ODE of `y = (q, v)`.
#[derive(Clone, Debug)]
pub struct Mechanical<M>(pub M);

impl<M: MechanicalSystem> OdeSystem for Mechanical<M> {
    fn dim(&self) -> usize {
        self.0.nq() + self.0.nv()
    }

    fn rhs(&mut self, t: f64, y: &[f64], dy: &mut [f64]) -> Result<(), SystemError> {
        let nq = self.0.nq();
        let (q, v) = y.split_at(nq);
        let (qd, vd) = dy.split_at_mut(nq);
        self.0.position_rate(q, v, qd);
        self.0.acceleration(t, q, v, vd)
    }

    fn project(&mut self, t: f64, y: &mut [f64]) -> Result<bool, SystemError> {
        let (q, v) = y.split_at_mut(self.0.nq());
        self.0.project(t, q, v)
    }

    /// 1e-3 (a millimetre or milliradian, per second for rates) for every
    /// coordinate and rate.
    fn typical(&self, out: &mut [f64]) {
        out.iter_mut().for_each(|x| *x = MECHANICAL_TYPICAL);
    }

    fn event_count(&self) -> usize {
        self.0.event_count()
    }

    fn events(&mut self, t: f64, y: &[f64], g: &mut [f64]) {
        let (q, v) = y.split_at(self.0.nq());
        self.0.events(t, q, v, g)
    }

    fn component_name(&self, i: usize) -> String {
        self.0.component_name(i)
    }
}

/// An explicit ODE seen as the DAE `ẏ − f(t, y) = 0`.
#[derive(Clone, Debug)]
pub struct Explicit<O> {
    /// The ODE.
    pub ode: O,
    f: Vec<f64>,
}

impl<O: OdeSystem> Explicit<O> {
    /// Wraps `ode`.
    pub fn new(ode: O) -> Self {
        let n = ode.dim();
        Explicit { ode, f: vec![0.0; n] }
    }
}

impl<O: OdeSystem> DaeSystem for Explicit<O> {
    fn dim(&self) -> usize {
        self.ode.dim()
    }

    fn residual(&mut self, t: f64, y: &[f64], yp: &[f64], res: &mut [f64]) -> Result<(), SystemError> {
        self.ode.rhs(t, y, &mut self.f)?;
        for i in 0..res.len() {
            res[i] = yp[i] - self.f[i];
        }
        Ok(())
    }

    fn consistent_initial(&mut self, t: f64, y: &mut [f64], yp: &mut [f64]) -> Result<(), SystemError> {
        self.ode.rhs(t, y, yp)
    }

    fn typical(&self, out: &mut [f64]) {
        self.ode.typical(out)
    }

    fn identity_derivative(&self) -> bool {
        true
    }

    fn iteration_matrix(
        &mut self,
        t: f64,
        y: &[f64],
        _yp: &[f64],
        cj: f64,
        m: &mut DMatrix<f64>,
    ) -> Option<Result<(), SystemError>> {
        let r = self.ode.jacobian(t, y, m)?;
        Some(r.map(|()| {
            m.neg_mut();
            for i in 0..m.nrows() {
                m[(i, i)] += cj;
            }
        }))
    }

    fn project(&mut self, t: f64, y: &mut [f64], _yp: &mut [f64]) -> Result<bool, SystemError> {
        self.ode.project(t, y)
    }

    fn event_count(&self) -> usize {
        self.ode.event_count()
    }

    fn events(&mut self, t: f64, y: &[f64], g: &mut [f64]) {
        self.ode.events(t, y, g)
    }

    fn component_name(&self, i: usize) -> String {
        self.ode.component_name(i)
    }
}

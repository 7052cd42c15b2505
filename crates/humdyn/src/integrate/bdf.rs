//! Gear's method: backward differentiation formulas of orders 1–5, with
//! variable step and variable order, for `F(t, y, ẏ) = 0`.
//!
//! The fixed-leading-coefficient BDF in modified-divided-difference form
//! of DASSL (Brenan, Campbell & Petzold 1996, §5.2–5.4; Petzold 1982):
//! `φ_j` are the modified divided differences of the solution history,
//! the predictor is `y⁽⁰⁾ = Σ_{j≤k} φ*_j`, `ẏ⁽⁰⁾ = Σ γ_j φ*_j`, and the
//! corrector solves `F(t, y⁽⁰⁾ + e, ẏ⁽⁰⁾ + c_j e) = 0` with
//! `c_j = −α_s / h`, `α_s = −Σ_{i≤k} 1/i`, by a modified Newton iteration
//! on the iteration matrix `G = ∂F/∂y + c_j ∂F/∂ẏ`. `G` is reused across
//! steps while `c_j` stays within a factor (1 ± 0.25)^±1 of the value it
//! was formed with and the iteration converges at rate below 0.9; it is
//! formed again otherwise, from the saved parts `∂F/∂y` and `∂F/∂ẏ` (the
//! identity for an explicit ODE) for every new `c_j`, the parts themselves
//! evaluated again after 50 accepted steps or when an iteration diverges
//! or fails on them (as CVODE keeps its Jacobian); they outlive a restart. The local error `c_k ‖e‖` and the estimates at
//! orders k−2…k+1 (`σ`-scaled differences) choose the next order and step.
//!
//! Algebraic components (the Lagrange multipliers of a DAE) enter the
//! error test and the order and step selection with their estimates
//! multiplied by `h`, as Brenan, Campbell & Petzold (§5.4.3) prescribe for
//! index-2 variables (an index-2 variable is determined to O(1/h) of the
//! others' accuracy), or not at all ([`AlgebraicErrors::Excluded`]). The
//! Newton convergence test weighs them plainly, but where it finds the
//! iteration diverging (or undecided at its last iteration), the same
//! test in the error test's weights decides: at small steps the iteration
//! matrix of an index-2 system has a condition number of order 1/h² and the
//! multipliers' corrections carry round-off of order ε/h²; judged on their
//! plain weights alone the iteration fails on that noise, each failure
//! quarters the step, and no step converges again (the 55-dof human in
//! body coordinates at rtol 1e-10 stopped at steps of 1e-15 s from 10 of 24
//! random states; now from none of 200: docs/integrators.md). The first
//! step is sized from an estimate of `ÿ` (see `start`), so that start-up
//! does not reach the tiny steps at which an index-2 iteration matrix is
//! too ill-conditioned to converge.
//!
//! Dense output: the interpolating polynomial of the last step (DASSL's
//! `DDATRP`), of the order used in that step.

use super::events::EventState;
use super::lu::DenseLu;
use super::{
    DaeSystem, EventHit, IntegrateError, Integrator, IntegratorState, Sparsity, Stats, StepReport, SystemError,
    Tolerances, check_positive, check_state, check_stop, wrms,
};
use nalgebra::DMatrix;

/// How the iteration matrix is formed.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum JacobianSource {
    /// The system's own [`DaeSystem::iteration_matrix`] where it has one,
    /// finite differences otherwise (grouped by [`DaeSystem::sparsity`]).
    Auto,
    /// Always finite differences.
    FiniteDifference,
}

/// How the local error test treats algebraic components (Lagrange
/// multipliers).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum AlgebraicErrors {
    /// Their error estimates count multiplied by the step `h`, as for
    /// index-2 variables in Brenan, Campbell & Petzold §5.4.3 (default).
    ScaledByStep,
    /// They are left out (IDA's `suppressalg`).
    Excluded,
}

/// Settings of [`Bdf`].
#[derive(Clone, Debug, PartialEq)]
pub struct BdfOptions {
    /// Local error tolerances.
    pub tolerances: Tolerances,
    /// Highest order, 1–5.
    pub max_order: usize,
    /// First step, s (default: from the stop time and `ẏ(t0)`).
    pub h_init: Option<f64>,
    /// Largest step, s.
    pub h_max: f64,
    /// Newton iterations per corrector solve.
    pub max_newton_iterations: usize,
    /// Where the iteration matrix comes from.
    pub jacobian: JacobianSource,
    /// How algebraic components enter the local error test.
    pub algebraic: AlgebraicErrors,
}

impl Default for BdfOptions {
    fn default() -> Self {
        BdfOptions {
            tolerances: Tolerances::new(1e-6, 1e-8),
            max_order: 5,
            h_init: None,
            h_max: f64::INFINITY,
            max_newton_iterations: 4,
            jacobian: JacobianSource::Auto,
            algebraic: AlgebraicErrors::ScaledByStep,
        }
    }
}

/// Whether the iteration matrix matches the current step.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Matrix {
    /// To be formed before the next corrector iteration.
    Stale,
    /// Formed during this step from a Jacobian evaluated for it.
    Fresh,
    /// Formed during this step from the saved Jacobian `∂F/∂y` of an
    /// earlier one (a system whose `∂F/∂ẏ` is the identity).
    Reformed,
    /// Formed in an earlier step.
    Old,
}

/// Which part of the iteration matrix a difference evaluates.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Part {
    /// `∂F/∂y`.
    Value,
    /// `∂F/∂ẏ`.
    Rate,
}

/// Most differences kept: order 5 needs φ_0 … φ_6.
const NPHI: usize = 7;
/// Convergence-rate bound for reusing the iteration matrix (DASSL's XRATE).
const XRATE: f64 = 0.25;
/// Most steps a saved Jacobian `∂F/∂y` serves before it is evaluated
/// again (CVODE's MSBJ).
const MAX_JACOBIAN_AGE: usize = 50;

/// The BDF integrator. Create with [`Bdf::new`], then [`Integrator::init`].
#[derive(Clone, Debug)]
pub struct Bdf {
    opts: BdfOptions,
    n: usize,
    initialised: bool,
    first_step: bool,
    t: f64,
    t_prev: f64,
    h: f64,
    h_old: f64,
    h_min: f64,
    k: usize,
    k_old: usize,
    ns: usize,
    /// Order and step still rising at start-up (DASSL's IPHASE = 0).
    start_up: bool,
    cj: f64,
    cj_old: f64,
    /// Convergence-rate factor `ρ/(1−ρ)` of the Newton iteration.
    s: f64,
    matrix: Matrix,
    phi: Vec<Vec<f64>>,
    psi: [f64; NPHI],
    alpha: [f64; NPHI],
    beta: [f64; NPHI],
    gamma: [f64; NPHI],
    sigma: [f64; NPHI],
    y: Vec<f64>,
    yp: Vec<f64>,
    delta: Vec<f64>,
    e: Vec<f64>,
    wt: Vec<f64>,
    /// Weights of the local error test.
    we: Vec<f64>,
    work: Vec<f64>,
    algebraic: Vec<bool>,
    /// Its complement: the components whose derivatives size the first step.
    differential: Vec<bool>,
    /// Typical magnitudes (finite-difference perturbations).
    typical: Vec<f64>,
    /// Components in the error test (empty: all).
    tested: Vec<bool>,
    sparsity: Option<Sparsity>,
    lu: DenseLu,
    /// Whether `∂F/∂ẏ = I` (an explicit ODE): the iteration matrix is then
    /// `∂F/∂y + c_j I`.
    identity: bool,
    /// `∂F/∂y`, saved (kept across restarts): with `saved_b` it serves
    /// every `c_j` for up to [`MAX_JACOBIAN_AGE`] steps.
    saved: Option<DMatrix<f64>>,
    /// `∂F/∂ẏ`, saved with `saved` (none where it is the identity).
    saved_b: Option<DMatrix<f64>>,
    saved_age: usize,
    /// The next matrix must come from a newly evaluated Jacobian (the
    /// iteration diverged with a reused one).
    want_fresh: bool,
    events: EventState,
    interp: Vec<f64>,
    /// The component of the last Newton correction largest against its
    /// weight, and that ratio (for the error when the iteration fails).
    worst: Option<(usize, f64)>,
    stats: Stats,
}

impl Bdf {
    /// A BDF integrator with these settings (checked at
    /// [`Integrator::init`]).
    pub fn new(opts: BdfOptions) -> Self {
        Bdf {
            opts,
            n: 0,
            initialised: false,
            first_step: true,
            t: 0.0,
            t_prev: 0.0,
            h: 0.0,
            h_old: 0.0,
            h_min: 0.0,
            k: 1,
            k_old: 0,
            ns: 0,
            start_up: true,
            cj: 0.0,
            cj_old: 0.0,
            s: 100.0,
            matrix: Matrix::Stale,
            phi: vec![],
            psi: [0.0; NPHI],
            alpha: [0.0; NPHI],
            beta: [0.0; NPHI],
            gamma: [0.0; NPHI],
            sigma: [0.0; NPHI],
            y: vec![],
            yp: vec![],
            delta: vec![],
            e: vec![],
            wt: vec![],
            we: vec![],
            work: vec![],
            algebraic: vec![],
            differential: vec![],
            typical: vec![],
            tested: vec![],
            sparsity: None,
            identity: false,
            saved: None,
            saved_b: None,
            saved_age: 0,
            want_fresh: false,
            lu: DenseLu::new(0),
            events: EventState::default(),
            interp: vec![],
            worst: None,
            stats: Stats::default(),
        }
    }

    /// The settings.
    pub fn options(&self) -> &BdfOptions {
        &self.opts
    }

    /// The derivative `ẏ` at the current time.
    pub fn yp(&self) -> &[f64] {
        &self.yp
    }

    /// The order the next step will try.
    pub fn order(&self) -> usize {
        self.k
    }

    /// The step size the next step will try, s.
    pub fn step_size(&self) -> f64 {
        self.h
    }

    fn check_options(&self) -> Result<(), IntegrateError> {
        let o = &self.opts;
        o.tolerances.check(self.n)?;
        if !(1..=5).contains(&o.max_order) {
            return Err(IntegrateError::Setting {
                name: "max_order",
                problem: format!("{}, expected 1 to 5", o.max_order),
            });
        }
        check_positive("h_max", o.h_max)?;
        if let Some(h) = o.h_init {
            check_positive("h_init", h)?;
        }
        if o.max_newton_iterations == 0 {
            return Err(IntegrateError::Setting { name: "max_newton_iterations", problem: "0, expected ≥ 1".into() });
        }
        Ok(())
    }

    /// Error weights from the current solution.
    fn update_weights(&mut self) -> Result<(), IntegrateError> {
        self.opts.tolerances.weights(&self.phi[0], &mut self.wt);
        if let Some(i) = self.wt.iter().position(|w| w.partial_cmp(&0.0) != Some(std::cmp::Ordering::Greater)) {
            return Err(IntegrateError::Setting {
                name: "atol",
                problem: format!("component {i} has a zero error weight (y = 0 and atol = 0): give it atol > 0"),
            });
        }
        Ok(())
    }

    /// Forms and factors the iteration matrix `G = ∂F/∂y + c_j ∂F/∂ẏ` at
    /// the predicted point from the saved parts (then [`Matrix::Reformed`]),
    /// or from parts evaluated and saved when `fresh` asks for new ones,
    /// when there are none of this size, or when they have served
    /// [`MAX_JACOBIAN_AGE`] steps (then [`Matrix::Fresh`]); `Ok(false)` when
    /// `G` is singular. `∂F/∂ẏ` is the identity where the system says so
    /// ([`DaeSystem::identity_derivative`]).
    fn form_matrix<S: DaeSystem + ?Sized>(&mut self, sys: &mut S, fresh: bool) -> Result<bool, SystemError> {
        let n = self.n;
        let sized = |m: &Option<DMatrix<f64>>| m.as_ref().is_some_and(|m| m.nrows() == n);
        let have = sized(&self.saved) && (self.identity || sized(&self.saved_b));
        if !fresh && have && self.saved_age < MAX_JACOBIAN_AGE {
            self.matrix = Matrix::Reformed;
        } else {
            self.matrix = Matrix::Fresh;
            self.stats.jacobian_evals += 1;
            let mut a = self.saved.take().filter(|m| m.nrows() == n).unwrap_or_else(|| DMatrix::zeros(n, n));
            let mut b = self.saved_b.take().filter(|m| m.nrows() == n).unwrap_or_else(|| DMatrix::zeros(n, n));
            let r = self.evaluate_parts(sys, &mut a, &mut b);
            self.saved = Some(a);
            self.saved_b = (!self.identity).then_some(b);
            if r.is_err() {
                self.saved = None;
            }
            r?;
            self.saved_age = 0;
        }
        let (Some(a), cj) = (&self.saved, self.cj) else { return Ok(false) };
        self.lu.a.copy_from(a);
        match &self.saved_b {
            Some(b) if !self.identity => self.lu.a.zip_apply(b, |g, b| *g += cj * b),
            _ => (0..n).for_each(|i| self.lu.a[(i, i)] += cj),
        }
        self.stats.factorizations += 1;
        Ok(self.lu.factor())
    }

    /// `∂F/∂y` into `a` and, unless the system's is the identity,
    /// `∂F/∂ẏ` into `b`: the system's own (its iteration matrix at `c_j = 0`
    /// and 1), or finite differences in `y` alone and in `ẏ` alone.
    fn evaluate_parts<S: DaeSystem + ?Sized>(
        &mut self,
        sys: &mut S,
        a: &mut DMatrix<f64>,
        b: &mut DMatrix<f64>,
    ) -> Result<(), SystemError> {
        if self.opts.jacobian == JacobianSource::Auto
            && let Some(r) = sys.iteration_matrix(self.t, &self.y, &self.yp, 0.0, a)
        {
            r?;
            if !self.identity {
                if let Some(r) = sys.iteration_matrix(self.t, &self.y, &self.yp, 1.0, b) {
                    r?;
                    *b -= &*a;
                    return Ok(());
                }
                return self.differences(sys, b, Part::Rate);
            }
            return Ok(());
        }
        self.differences(sys, a, Part::Value)?;
        if self.identity { Ok(()) } else { self.differences(sys, b, Part::Rate) }
    }

    /// One part of the iteration matrix by finite differences from the
    /// residual at the predicted point (in `delta`), perturbing `y` (ẏ
    /// held) or `ẏ` (y held): the columns of each group of the system's
    /// sparsity pattern together, or one column per evaluation when it has
    /// none. Column `j` of `y` is perturbed by
    /// [`perturbation`]; of `ẏ`, by that times `c_j`.
    fn differences<S: DaeSystem + ?Sized>(
        &mut self,
        sys: &mut S,
        out: &mut DMatrix<f64>,
        part: Part,
    ) -> Result<(), SystemError> {
        let (t, n, cj) = (self.t, self.n, self.cj);
        out.fill(0.0);
        let singles: Vec<Vec<usize>>;
        let groups = match &self.sparsity {
            Some(sp) => &sp.groups,
            None => {
                singles = (0..n).map(|j| vec![j]).collect();
                &singles
            }
        };
        for group in groups {
            for &j in group {
                let d = perturbation(self.y[j], self.yp[j], self.wt[j].max(self.typical[j]), self.h);
                let d = if part == Part::Rate { d * cj } else { d };
                self.work[j] = d;
                match part {
                    Part::Value => self.y[j] += d,
                    Part::Rate => self.yp[j] += d,
                }
            }
            self.stats.function_evals += 1;
            let r = sys.residual(t, &self.y, &self.yp, &mut self.e);
            for &j in group {
                let d = self.work[j];
                match part {
                    Part::Value => self.y[j] -= d,
                    Part::Rate => self.yp[j] -= d,
                }
                if r.is_ok() {
                    match &self.sparsity {
                        Some(sp) => {
                            for &i in &sp.rows[j] {
                                out[(i, j)] = (self.e[i] - self.delta[i]) / d;
                            }
                        }
                        None => {
                            for i in 0..n {
                                out[(i, j)] = (self.e[i] - self.delta[i]) / d;
                            }
                        }
                    }
                }
            }
            r?;
        }
        Ok(())
    }

    /// The first step's size and differences. The size: DASSL's
    /// `‖h ẏ‖ ≤ 1/2`, raised to the step whose first-order local error
    /// `h² ‖ÿ‖ / 2` is a quarter of the tolerance, with `ÿ` from the
    /// consistent derivative at `(t + δ, y + δ ẏ)`; at most 1 % of the
    /// way to the stop time.
    fn start<S: DaeSystem + ?Sized>(&mut self, sys: &mut S, t_stop: f64) {
        let tdist = (t_stop - self.t).abs();
        let mut h = match self.opts.h_init {
            Some(h) => h,
            None => {
                // sized on the differential components: an algebraic one's
                // derivative says nothing of the first step's error
                let mut h = 0.001 * tdist;
                let ypnorm = wrms(&self.yp, &self.wt, &self.differential);
                if ypnorm > 0.5 / h {
                    h = 0.5 / ypnorm;
                }
                let d = h;
                for i in 0..self.n {
                    self.e[i] = if self.algebraic[i] { self.y[i] } else { self.y[i] + d * self.yp[i] };
                }
                self.stats.function_evals += 1;
                if sys.consistent_initial(self.t + d, &mut self.e, &mut self.delta).is_ok() {
                    for i in 0..self.n {
                        self.delta[i] = (self.delta[i] - self.yp[i]) / d;
                    }
                    let ydd = wrms(&self.delta, &self.wt, &self.differential);
                    if ydd.is_finite() {
                        let h2 = if ydd > 0.0 { (0.5 / ydd).sqrt() } else { f64::INFINITY };
                        h = h.max(h2.min(0.01 * tdist));
                    }
                }
                h
            }
        };
        h = h.min(self.opts.h_max).min(tdist);
        self.h = h;
        for i in 0..self.n {
            self.phi[1][i] = h * self.yp[i];
        }
        self.psi[0] = h;
        self.cj_old = 1.0 / h;
        self.cj = self.cj_old;
        self.s = 100.0;
        self.matrix = Matrix::Stale;
        self.k = 1;
        self.k_old = 0;
        self.h_old = 0.0;
        self.ns = 0;
        self.start_up = true;
        self.first_step = false;
    }

    /// One step (DASSL's DDASTP) from `self.t` with `self.h` and `self.k`:
    /// attempts until one converges and passes the error test, each failed
    /// attempt undone and retried shorter; on success the order and step
    /// of the next step are chosen and the differences updated.
    fn advance<S: DaeSystem + ?Sized>(&mut self, sys: &mut S) -> Result<(), IntegrateError> {
        let t_old = self.t;
        let mut failures = Failures::default();
        loop {
            self.set_step_coefficients();
            let ck = self.set_leading_coefficient();
            self.scale_differences();
            self.t = t_old + self.h;
            self.set_test_weights();
            let failure = match self.correct(sys, &mut failures) {
                Correction::Converged => {
                    let estimates = self.estimate_errors(ck);
                    if estimates.passed {
                        self.accept(estimates);
                        return Ok(());
                    }
                    Failure::ErrorTest(estimates)
                }
                Correction::Singular => {
                    failures.singular_component = self.lu.degenerate.map(|i| sys.component_name(i));
                    Failure::Singular
                }
                Correction::Failed(Some(SystemError::Stop(message))) => {
                    self.t = t_old;
                    self.restore();
                    return Err(IntegrateError::System { t: t_old + self.h, message });
                }
                Correction::Failed(reason) => {
                    if let (None, Some((i, ratio))) = (&reason, self.worst) {
                        failures.last_reason = Some(format!(
                            "the largest correction was in {} ({ratio:.1e} times its error weight)",
                            sys.component_name(i)
                        ));
                    }
                    Failure::Convergence(reason)
                }
            };
            // a failed iteration tries again with a newly evaluated Jacobian
            if !matches!(failure, Failure::ErrorTest(_)) {
                self.want_fresh = true;
            }
            self.reject(t_old, failure, &mut failures)?;
        }
    }

    /// The coefficients ψ, α, β, γ and σ of this step from the history's
    /// step sizes (DASSL's block 2); kept as they are once the step and
    /// order have stayed constant for `k + 1` steps (`ns > k + 1`).
    fn set_step_coefficients(&mut self) {
        let k = self.k;
        let kp1 = k + 1;
        if self.h != self.h_old || k != self.k_old {
            self.ns = 0;
        }
        self.ns = (self.ns + 1).min(self.k_old + 2);
        let ns = self.ns;
        if kp1 >= ns {
            self.beta[0] = 1.0;
            self.alpha[0] = 1.0;
            self.gamma[0] = 0.0;
            self.sigma[0] = 1.0;
            let mut temp1 = self.h;
            for i in 1..kp1 {
                let temp2 = self.psi[i - 1];
                self.psi[i - 1] = temp1;
                self.beta[i] = self.beta[i - 1] * self.psi[i - 1] / temp2;
                temp1 = temp2 + self.h;
                self.alpha[i] = self.h / temp1;
                self.sigma[i] = i as f64 * self.sigma[i - 1] * self.alpha[i];
                self.gamma[i] = self.gamma[i - 1] + self.alpha[i - 1] / self.h;
            }
            self.psi[kp1 - 1] = temp1;
        }
    }

    /// The leading coefficient `c_j = −α_s / h` of this step; marks the
    /// iteration matrix stale when `c_j` has moved out of the range the
    /// matrix may be reused over (XRATE), and resets the convergence-rate
    /// factor when it changed. Returns the error constant `c_k`.
    fn set_leading_coefficient(&mut self) -> f64 {
        let k = self.k;
        let mut alphas = 0.0;
        let mut alpha0 = 0.0;
        for i in 0..k {
            alphas -= 1.0 / (i + 1) as f64;
            alpha0 -= self.alpha[i];
        }
        let cj_last = self.cj;
        self.cj = -alphas / self.h;
        let ck = (self.alpha[k] + alphas - alpha0).abs().max(self.alpha[k]);
        let ratio = self.cj / self.cj_old;
        let lo = (1.0 - XRATE) / (1.0 + XRATE);
        if ratio < lo || ratio > 1.0 / lo {
            self.matrix = Matrix::Stale;
        }
        if self.cj != cj_last {
            self.s = 100.0;
        }
        ck
    }

    /// φ → φ*: the differences that the new spacing changes, scaled by β.
    fn scale_differences(&mut self) {
        for j in self.ns..self.k + 1 {
            let b = self.beta[j];
            for v in self.phi[j].iter_mut() {
                *v *= b;
            }
        }
    }

    /// The weights of this step's error test: the error weights, divided
    /// by `h` for the algebraic components under
    /// [`AlgebraicErrors::ScaledByStep`] (their estimates count times `h`).
    fn set_test_weights(&mut self) {
        let scale = self.opts.algebraic == AlgebraicErrors::ScaledByStep;
        for i in 0..self.n {
            self.we[i] = if scale && self.algebraic[i] { self.wt[i] / self.h } else { self.wt[i] };
        }
    }

    /// The predictor: `y⁽⁰⁾ = Σ_{j≤k} φ*_j`, `ẏ⁽⁰⁾ = Σ γ_j φ*_j`.
    fn predict(&mut self) {
        let n = self.n;
        for i in 0..n {
            self.y[i] = self.phi[0][i];
            self.yp[i] = 0.0;
        }
        for j in 1..self.k + 1 {
            let g = self.gamma[j];
            for i in 0..n {
                let p = self.phi[j][i];
                self.y[i] += p;
                self.yp[i] += g * p;
            }
        }
    }

    /// The corrector (DASSL's block 3): predicts, forms the iteration
    /// matrix if it is stale, and iterates by modified Newton; when an
    /// iteration with a matrix of an earlier step fails, once more from the
    /// prediction with a fresh matrix. The correction is left in `e`.
    fn correct<S: DaeSystem + ?Sized>(&mut self, sys: &mut S, failures: &mut Failures) -> Correction {
        let outcome = loop {
            self.predict();
            let pnorm = wrms(&self.y, &self.wt, &[]);
            self.stats.function_evals += 1;
            if let Err(e) = sys.residual(self.t, &self.y, &self.yp, &mut self.delta) {
                break Correction::Failed(Some(e));
            }
            if self.matrix == Matrix::Stale {
                self.cj_old = self.cj;
                self.s = 100.0;
                let fresh = std::mem::take(&mut self.want_fresh);
                match self.form_matrix(sys, fresh) {
                    Err(e) => break Correction::Failed(Some(e)),
                    Ok(false) => break Correction::Singular,
                    Ok(true) => failures.singular = 0,
                }
            }
            match self.newton(sys, pnorm) {
                Newton::Converged => break Correction::Converged,
                Newton::Refused(e) => break Correction::Failed(Some(e)),
                Newton::Diverged if self.matrix == Matrix::Fresh => break Correction::Failed(None),
                // retry with a fresh matrix, from a newly evaluated Jacobian
                Newton::Diverged => {
                    self.matrix = Matrix::Stale;
                    self.want_fresh = true;
                }
            }
        };
        self.matrix = if self.matrix == Matrix::Stale { Matrix::Stale } else { Matrix::Old };
        outcome
    }

    /// The modified Newton iteration from the predicted point, whose
    /// residual is in `delta`: converged when the correction is negligible
    /// beside `pnorm = ‖y⁽⁰⁾‖` or the estimated remaining error
    /// `ρ/(1−ρ) ‖δ‖` is at most 0.33; diverged at a non-finite correction,
    /// a rate above 0.9, or the iteration limit — unless, where these
    /// norms (plain weights) say diverged, or undecided at the limit, the
    /// same test in the error test's weights says converged (the module
    /// notes).
    fn newton<S: DaeSystem + ?Sized>(&mut self, sys: &mut S, pnorm: f64) -> Newton {
        self.e.fill(0.0);
        self.worst = None;
        let mut m = 0usize;
        // the test in the plain weights, and the same in the error test's
        let mut plain = Convergence { first: 1.0, rate_factor: self.s };
        let mut scaled = plain;
        loop {
            self.stats.newton_iterations += 1;
            let (delnrm, delnrm_scaled) = self.newton_correction();
            if !delnrm.is_finite() {
                return self.diverged();
            }
            let verdict = plain.test(delnrm, pnorm, m);
            let fallback = scaled.test(delnrm_scaled, pnorm, m) == Some(true);
            self.s = plain.rate_factor;
            let last = m + 1 >= self.opts.max_newton_iterations;
            match verdict {
                Some(true) => return Newton::Converged,
                Some(false) | None if fallback && (verdict.is_some() || last) => return Newton::Converged,
                Some(false) => return self.diverged(),
                None => {}
            }
            m += 1;
            if last {
                return self.diverged();
            }
            self.stats.function_evals += 1;
            if let Err(e) = sys.residual(self.t, &self.y, &self.yp, &mut self.delta) {
                return Newton::Refused(e);
            }
        }
    }

    /// A diverged iteration: notes the component its last correction moved
    /// most against its weight (a non-finite one first), for the error.
    fn diverged(&mut self) -> Newton {
        self.worst = (0..self.n).map(|i| (i, (self.delta[i] / self.wt[i]).abs())).max_by(|a, b| {
            let nan_first = if a.1.is_nan() { std::cmp::Ordering::Greater } else { std::cmp::Ordering::Less };
            a.1.partial_cmp(&b.1).unwrap_or(nan_first)
        });
        Newton::Diverged
    }

    /// One Newton correction: `δ = G⁻¹ r` for the residual `r` in `delta`
    /// (scaled by `2/(1 + c_j/c_j,old)` for a matrix formed at another
    /// `c_j`), taken from `y` and `e`, and `c_j δ` from `ẏ`; returns the
    /// norm of `δ` in the plain weights and in the error test's (the
    /// algebraic components' divided by `h` under
    /// [`AlgebraicErrors::ScaledByStep`]).
    fn newton_correction(&mut self) -> (f64, f64) {
        let scale = 2.0 / (1.0 + self.cj / self.cj_old);
        for d in self.delta.iter_mut() {
            *d *= scale;
        }
        self.lu.solve(&mut self.delta);
        for i in 0..self.n {
            let d = self.delta[i];
            self.y[i] -= d;
            self.e[i] -= d;
            self.yp[i] -= self.cj * d;
        }
        (wrms(&self.delta, &self.wt, &[]), wrms(&self.delta, &self.we, &[]))
    }

    /// The error test of a converged attempt (DASSL's block 4): the local
    /// error `c_k ‖e‖`, and the estimates at orders k, k−1 and k−2 that
    /// say whether order k − 1 would do better.
    fn estimate_errors(&mut self, ck: f64) -> ErrorEstimates {
        let (n, k) = (self.n, self.k);
        let mut knew = k;
        let (mut terkm1, mut erkm1) = (0.0, 0.0);
        let tested = &self.tested;
        let enorm = wrms(&self.e, &self.we, tested);
        let erk = self.sigma[k] * enorm;
        let terk = (k + 1) as f64 * erk;
        let mut est = erk;
        if k != 1 {
            for i in 0..n {
                self.delta[i] = self.phi[k][i] + self.e[i];
            }
            erkm1 = self.sigma[k - 1] * wrms(&self.delta, &self.we, tested);
            terkm1 = k as f64 * erkm1;
            let lower = if k > 2 {
                for i in 0..n {
                    self.delta[i] += self.phi[k - 1][i];
                }
                let erkm2 = self.sigma[k - 2] * wrms(&self.delta, &self.we, tested);
                let terkm2 = (k - 1) as f64 * erkm2;
                terkm1.max(terkm2) <= terk
            } else {
                terkm1 <= 0.5 * terk
            };
            if lower {
                knew = k - 1;
                est = erkm1;
            }
        }
        ErrorEstimates { knew, est, terk, terkm1, erkm1, passed: ck * enorm <= 1.0 }
    }

    /// A step that passed the error test (DASSL's block 5): recorded, the
    /// next order and step chosen (at start-up, one order higher and twice
    /// the step), at most `h_max`, and the differences updated.
    fn accept(&mut self, estimates: ErrorEstimates) {
        let k = self.k;
        let kdiff = k as isize - self.k_old as isize;
        self.k_old = k;
        self.h_old = self.h;
        self.saved_age += 1;
        self.stats.accepted(self.t, self.h, k);
        if estimates.knew + 1 == k || k == self.opts.max_order {
            self.start_up = false;
        }
        if self.start_up {
            self.k = k + 1;
            self.h *= 2.0;
        } else {
            self.select_order_and_step(k, kdiff, estimates);
        }
        self.h = self.h.min(self.opts.h_max);
        self.update_differences(k);
    }

    /// The order and step after an accepted step at order `k` (`kdiff`:
    /// its change from the step before): one lower when the error terms
    /// say so; one higher when the estimate at k + 1 (formed only after
    /// k + 1 steps of constant step and order, and not right after a
    /// raise) is smaller; then the step from the estimate at the new order,
    /// doubled, kept, or shrunk by a factor in [0.5, 0.9].
    fn select_order_and_step(&mut self, k: usize, kdiff: isize, estimates: ErrorEstimates) {
        let (n, kp1, maxord) = (self.n, k + 1, self.opts.max_order);
        let ErrorEstimates { knew, mut est, terk, terkm1, erkm1, .. } = estimates;
        let mut lower = knew + 1 == k;
        if !lower && k != maxord && kp1 < self.ns && kdiff != 1 {
            for i in 0..n {
                self.delta[i] = self.e[i] - self.phi[kp1][i];
            }
            let erkp1 = wrms(&self.delta, &self.we, &self.tested) / (k + 2) as f64;
            let terkp1 = (k + 2) as f64 * erkp1;
            if k > 1 {
                if terkm1 <= terk.min(terkp1) {
                    lower = true;
                } else if !(terkp1 >= terk || k == maxord) {
                    self.k = kp1;
                    est = erkp1;
                }
            } else if terkp1 < 0.5 * terk {
                self.k = kp1;
                est = erkp1;
            }
        }
        if lower {
            self.k = k - 1;
            est = erkm1;
        }
        let r = (2.0 * est + 1e-4).powf(-1.0 / (self.k + 1) as f64);
        if r >= 2.0 {
            self.h *= 2.0;
        } else if r <= 1.0 {
            self.h *= r.clamp(0.5, 0.9);
        }
    }

    /// The differences after an accepted step at order `k`: `φ_{k+1} = e`
    /// (below the highest order), `φ_k += e`, then `φ_j += φ_{j+1}` for
    /// `j = k−1 … 0`.
    fn update_differences(&mut self, k: usize) {
        if k != self.opts.max_order {
            self.phi[k + 1].copy_from_slice(&self.e);
        }
        for i in 0..self.n {
            self.phi[k][i] += self.e[i];
        }
        for j in (0..k).rev() {
            let (lo, hi) = self.phi.split_at_mut(j + 1);
            for (a, b) in lo[j].iter_mut().zip(&hi[0]) {
                *a += b;
            }
        }
    }

    /// A failed attempt (DASSL's block 6): undone, then the step shrunk
    /// (and perhaps the order lowered) by the kind of failure; an error
    /// when failures repeat too often or the step falls below `h_min`.
    fn reject(&mut self, t_old: f64, failure: Failure, failures: &mut Failures) -> Result<(), IntegrateError> {
        self.start_up = false;
        self.t = t_old;
        self.restore();
        match failure {
            Failure::ErrorTest(estimates) => self.retry_after_error_test(t_old, estimates, failures)?,
            Failure::Singular => self.retry_after_singular_matrix(t_old, failures)?,
            Failure::Convergence(reason) => self.retry_after_convergence_failure(t_old, reason, failures)?,
        }
        if self.h.abs() < self.h_min {
            return Err(IntegrateError::StepTooSmall {
                t: t_old,
                h: self.h,
                h_min: self.h_min,
                reason: failures.last_reason.take(),
            });
        }
        Ok(())
    }

    /// After a failed error test: the first time, the order the estimates
    /// favour and the step from its estimate (a factor in [0.25, 0.9]); the
    /// second, that order and a quarter of the step; then order 1 and a
    /// quarter of the step. An error after 20 failures.
    fn retry_after_error_test(
        &mut self,
        t_old: f64,
        estimates: ErrorEstimates,
        failures: &mut Failures,
    ) -> Result<(), IntegrateError> {
        failures.error_test += 1;
        let nef = failures.error_test;
        self.stats.rejected_steps += 1;
        if nef == 1 {
            self.k = estimates.knew;
            let r = 0.9 * (2.0 * estimates.est + 1e-4).powf(-1.0 / (self.k + 1) as f64);
            self.h *= r.clamp(0.25, 0.9);
        } else if nef == 2 {
            self.k = estimates.knew;
            self.h *= 0.25;
        } else {
            self.k = 1;
            self.h *= 0.25;
        }
        if nef > 20 {
            return Err(IntegrateError::ErrorTest { t: t_old, h: self.h, failures: nef });
        }
        Ok(())
    }

    /// After a singular iteration matrix: a quarter of the step; an error
    /// at the third in a row.
    fn retry_after_singular_matrix(&mut self, t_old: f64, failures: &mut Failures) -> Result<(), IntegrateError> {
        self.stats.convergence_failures += 1;
        failures.singular += 1;
        self.h *= 0.25;
        if failures.singular >= 3 {
            return Err(IntegrateError::Singular {
                t: t_old,
                h: self.h,
                component: failures.singular_component.take(),
            });
        }
        Ok(())
    }

    /// After the corrector failed to converge (or the system refused a
    /// point, `reason`): a quarter of the step; an error after 10 failures,
    /// with the system's last reason.
    fn retry_after_convergence_failure(
        &mut self,
        t_old: f64,
        reason: Option<SystemError>,
        failures: &mut Failures,
    ) -> Result<(), IntegrateError> {
        self.stats.convergence_failures += 1;
        if failures.convergence == 0 {
            failures.first_h = self.h;
        }
        failures.convergence += 1;
        failures.last_reason = reason.map(|e| e.message().to_string()).or(failures.last_reason.take());
        self.h *= 0.25;
        if failures.convergence >= 10 {
            return Err(IntegrateError::Convergence {
                t: t_old,
                first_h: failures.first_h,
                h: self.h,
                failures: failures.convergence,
                last_reason: failures.last_reason.take(),
            });
        }
        Ok(())
    }

    /// Undoes φ → φ* and the ψ update of a failed attempt at order
    /// `self.k`.
    fn restore(&mut self) {
        let (kp1, ns) = (self.k + 1, self.ns);
        for j in ns..kp1 {
            let b = 1.0 / self.beta[j];
            for v in self.phi[j].iter_mut() {
                *v *= b;
            }
        }
        for i in 1..kp1 {
            self.psi[i - 1] = self.psi[i] - self.h;
        }
    }
}

/// The finite-difference perturbation of a component, as DASSL's DDAJAC:
/// `sqrt(u) · max(|y|, |h ẏ|, w)` with the sign of `h ẏ`, as the
/// difference it makes to `y` in floating point (`w` is at least the
/// typical magnitude).
fn perturbation(y: f64, yp: f64, w: f64, h: f64) -> f64 {
    let squr = f64::EPSILON.sqrt();
    let d = squr * y.abs().max((h * yp).abs()).max(w);
    let d = if h * yp < 0.0 { -d } else { d };
    (y + d) - y
}

/// One norm's view of a modified Newton iteration (DASSL's test): the
/// first correction's norm and the rate factor `ρ/(1−ρ)`.
#[derive(Clone, Copy)]
struct Convergence {
    first: f64,
    rate_factor: f64,
}

impl Convergence {
    /// The test after correction `m` (0-based) of norm `delnrm`:
    /// `Some(true)` converged (negligible beside `pnorm`, or the estimated
    /// remaining error `ρ/(1−ρ) ‖δ‖` at most 0.33), `Some(false)` diverging
    /// (a rate above 0.9), `None` undecided.
    fn test(&mut self, delnrm: f64, pnorm: f64, m: usize) -> Option<bool> {
        if delnrm <= 100.0 * f64::EPSILON * pnorm {
            return Some(true);
        }
        if m > 0 {
            let rate = (delnrm / self.first).powf(1.0 / m as f64);
            if rate > 0.9 {
                return Some(false);
            }
            self.rate_factor = rate / (1.0 - rate);
        } else {
            self.first = delnrm;
        }
        (self.rate_factor * delnrm <= 0.33).then_some(true)
    }
}

/// How the corrector ended.
enum Correction {
    Converged,
    /// The iteration matrix is singular.
    Singular,
    /// No convergence; the system's error when it refused a point.
    Failed(Option<SystemError>),
}

/// How a Newton iteration ended.
enum Newton {
    Converged,
    /// Diverging, too slow, or out of iterations.
    Diverged,
    /// The system refused an iterate.
    Refused(SystemError),
}

/// The error estimates of a converged attempt (DASSL's ERK, TERK, …).
#[derive(Clone, Copy)]
struct ErrorEstimates {
    /// The order the estimates favour: k, or k − 1.
    knew: usize,
    /// The error estimate at that order.
    est: f64,
    /// The error term `(k+1) σ_k ‖e‖` at order k.
    terk: f64,
    /// The error term at order k − 1 (0 at order 1).
    terkm1: f64,
    /// The error estimate at order k − 1 (0 at order 1).
    erkm1: f64,
    /// Whether the local error passes the test, `c_k ‖e‖ ≤ 1`.
    passed: bool,
}

/// Why an attempt failed.
enum Failure {
    /// The local error test, with the attempt's estimates.
    ErrorTest(ErrorEstimates),
    /// A singular iteration matrix.
    Singular,
    /// The corrector did not converge; the system's error when it refused
    /// a point.
    Convergence(Option<SystemError>),
}

/// The failed attempts of one step (DASSL's NEF, NCF and NSF), and why
/// the system last refused a point.
#[derive(Default)]
struct Failures {
    error_test: usize,
    convergence: usize,
    singular: usize,
    /// The component the last singular matrix had no entry for.
    singular_component: Option<String>,
    last_reason: Option<String>,
    /// The step of the first convergence failure in a row.
    first_h: f64,
}

/// The interpolating polynomial of the last step at `t_out` (DASSL's
/// DDATRP): `y(t_out)` into `y`.
fn interpolate_into(t_out: f64, t: f64, k_old: usize, phi: &[Vec<f64>], psi: &[f64], y: &mut [f64]) {
    let temp1 = t_out - t;
    y.copy_from_slice(&phi[0]);
    let mut c = 1.0;
    let mut gamma = temp1 / psi[0];
    for j in 1..=k_old {
        c *= gamma;
        gamma = (temp1 + psi[j - 1]) / psi[j];
        for (yi, p) in y.iter_mut().zip(&phi[j]) {
            *yi += c * p;
        }
    }
}

impl IntegratorState for Bdf {
    fn name(&self) -> &'static str {
        "bdf"
    }

    fn t(&self) -> f64 {
        self.t
    }

    fn y(&self) -> &[f64] {
        &self.y
    }

    fn interpolate(&self, t: f64, y: &mut [f64]) -> Result<(), IntegrateError> {
        let tol = 1e-9 * (self.t - self.t_prev).abs() + 4.0 * f64::EPSILON * self.t.abs();
        if t < self.t_prev - tol || t > self.t + tol {
            return Err(IntegrateError::OutsideStep { t, t0: self.t_prev, t1: self.t });
        }
        if self.k_old == 0 {
            y.copy_from_slice(&self.y);
        } else {
            interpolate_into(t, self.t, self.k_old, &self.phi, &self.psi, y);
        }
        Ok(())
    }

    fn stats(&self) -> &Stats {
        &self.stats
    }

    fn simultaneous_events(&self) -> &[EventHit] {
        self.events.simultaneous()
    }

    fn restarted(&mut self, hits: &[EventHit], keep_sides: bool, state_kept: bool) {
        self.events.restarted(hits, keep_sides, state_kept);
    }
}

impl<S: DaeSystem + ?Sized> Integrator<S> for Bdf {
    fn dim(&self, sys: &S) -> usize {
        sys.dim()
    }

    fn init(&mut self, sys: &mut S, t0: f64, y0: &[f64]) -> Result<(), IntegrateError> {
        let n = sys.dim();
        self.n = n;
        self.check_options()?;
        check_state(y0, n)?;
        if !t0.is_finite() {
            return Err(IntegrateError::Setting { name: "initial time", problem: format!("{t0}") });
        }
        if self.initialised {
            self.stats.restarts += 1;
        }
        self.phi = vec![vec![0.0; n]; NPHI];
        self.y = y0.to_vec();
        self.yp = vec![0.0; n];
        self.delta = vec![0.0; n];
        self.e = vec![0.0; n];
        self.wt = vec![0.0; n];
        self.we = vec![0.0; n];
        self.work = vec![0.0; n];
        self.interp = vec![0.0; n];
        if self.lu.a.nrows() != n {
            self.lu = DenseLu::new(n);
        }
        self.algebraic = vec![false; n];
        sys.algebraic(&mut self.algebraic);
        self.differential = self.algebraic.iter().map(|a| !a).collect();
        self.typical = vec![0.0; n];
        sys.typical(&mut self.typical);
        self.tested = if self.opts.algebraic == AlgebraicErrors::Excluded && self.algebraic.iter().any(|&a| a) {
            self.algebraic.iter().map(|&a| !a).collect()
        } else {
            vec![]
        };
        self.sparsity = sys.sparsity();
        // a saved Jacobian outlives a restart (an event changes the forces
        // a little; the first iteration that diverges on it replaces it)
        self.identity = sys.identity_derivative();
        self.want_fresh = false;
        if let Some(sp) = &self.sparsity
            && (sp.rows.len() != n || sp.rows.iter().flatten().any(|&i| i >= n))
        {
            return Err(IntegrateError::Setting {
                name: "sparsity",
                problem: format!("the pattern has {} columns or a row ≥ {n}, expected {n} columns", sp.rows.len()),
            });
        }
        sys.consistent_initial(t0, &mut self.y, &mut self.yp)
            .map_err(|e| IntegrateError::System { t: t0, message: e.message().to_string() })?;
        self.phi[0].copy_from_slice(&self.y);
        self.t = t0;
        self.t_prev = t0;
        self.update_weights()?;
        self.events = EventState::new(sys.event_count());
        let y = &self.y;
        self.events.start(t0, |g| sys.events(t0, y, g));
        self.first_step = true;
        self.initialised = true;
        Ok(())
    }

    fn step(&mut self, sys: &mut S, t_stop: f64) -> Result<StepReport, IntegrateError> {
        if !self.initialised {
            return Err(IntegrateError::NotInitialised);
        }
        check_stop(self.t, t_stop)?;
        self.update_weights()?;
        if self.first_step {
            self.start(sys, t_stop);
        }
        self.h_min = (4.0 * f64::EPSILON * self.t.abs()).max(f64::MIN_POSITIVE);
        if self.t + self.h > t_stop {
            self.h = t_stop - self.t;
        }
        let t_old = self.t;
        self.advance(sys)?;
        self.t_prev = t_old;
        // land exactly on the stop time
        if (self.t - t_stop).abs() <= 4.0 * f64::EPSILON * t_stop.abs().max(1.0) {
            self.t = t_stop;
        }
        if sys
            .project(self.t, &mut self.y, &mut self.yp)
            .map_err(|e| IntegrateError::System { t: self.t, message: e.message().to_string() })?
        {
            self.stats.projections += 1;
            self.phi[0].copy_from_slice(&self.y);
        }
        let mut event = None;
        if !self.events.is_empty() {
            let (t, k_old) = (self.t, self.k_old);
            let (phi, psi, interp) = (&self.phi, &self.psi, &mut self.interp);
            event = self.events.locate(t, |te, g| {
                interpolate_into(te, t, k_old, phi, psi, interp);
                sys.events(te, interp, g);
            });
            if event.is_some() {
                self.stats.events += 1;
            }
        }
        Ok(StepReport { t: self.t, event })
    }
}

//! The Dormand–Prince 5(4) explicit Runge–Kutta pair (Dormand & Prince
//! 1980) with its fourth-order continuous extension and the PI step-size
//! controller of Hairer, Nørsett & Wanner (*Solving ODEs I*, §II.4–II.6,
//! the DOPRI5 code).
//!
//! For ODEs `ẏ = f(t, y)`: each step evaluates the seven stages (the last
//! is the next step's first), advances with the fifth-order solution, and
//! takes its difference to the embedded fourth-order one as the local error
//! estimate. Dense output: Hairer's fourth-order continuous extension
//! (CONTD5) of the last step, made to end on the projected state when the
//! system projects.

use super::events::EventState;
use super::{
    EventHit, IntegrateError, Integrator, IntegratorState, OdeSystem, Stats, StepReport, SystemError, Tolerances,
    check_positive, check_state, check_stop,
};

/// Settings of [`Dopri5`].
#[derive(Clone, Debug, PartialEq)]
pub struct Dopri5Options {
    /// Local error tolerances.
    pub tolerances: Tolerances,
    /// First step, s (default: Hairer's estimate from `f(t0, y0)`).
    pub h_init: Option<f64>,
    /// Largest step, s.
    pub h_max: f64,
}

impl Default for Dopri5Options {
    fn default() -> Self {
        Dopri5Options { tolerances: Tolerances::new(1e-6, 1e-8), h_init: None, h_max: f64::INFINITY }
    }
}

// Butcher tableau (Hairer, Nørsett & Wanner, Table II.5.2)
const C2: f64 = 1.0 / 5.0;
const C3: f64 = 3.0 / 10.0;
const C4: f64 = 4.0 / 5.0;
const C5: f64 = 8.0 / 9.0;
const A21: f64 = 1.0 / 5.0;
const A31: f64 = 3.0 / 40.0;
const A32: f64 = 9.0 / 40.0;
const A41: f64 = 44.0 / 45.0;
const A42: f64 = -56.0 / 15.0;
const A43: f64 = 32.0 / 9.0;
const A51: f64 = 19372.0 / 6561.0;
const A52: f64 = -25360.0 / 2187.0;
const A53: f64 = 64448.0 / 6561.0;
const A54: f64 = -212.0 / 729.0;
const A61: f64 = 9017.0 / 3168.0;
const A62: f64 = -355.0 / 33.0;
const A63: f64 = 46732.0 / 5247.0;
const A64: f64 = 49.0 / 176.0;
const A65: f64 = -5103.0 / 18656.0;
const A71: f64 = 35.0 / 384.0;
const A73: f64 = 500.0 / 1113.0;
const A74: f64 = 125.0 / 192.0;
const A75: f64 = -2187.0 / 6784.0;
const A76: f64 = 11.0 / 84.0;
// error coefficients: fifth minus fourth order weights
const E1: f64 = 71.0 / 57600.0;
const E3: f64 = -71.0 / 16695.0;
const E4: f64 = 71.0 / 1920.0;
const E5: f64 = -17253.0 / 339200.0;
const E6: f64 = 22.0 / 525.0;
const E7: f64 = -1.0 / 40.0;
// dense output (Hairer's CONTD5 coefficients)
const D1: f64 = -12715105075.0 / 11282082432.0;
const D3: f64 = 87487479700.0 / 32700410799.0;
const D4: f64 = -10690763975.0 / 1880347072.0;
const D5: f64 = 701980252875.0 / 199316789632.0;
const D6: f64 = -1453857185.0 / 822651844.0;
const D7: f64 = 69997945.0 / 29380423.0;

// PI step-size control (Hairer's DOPRI5): β, the exponent 1/5 − 0.75 β,
// the safety factor, and the bounds 1/FAC1, 1/FAC2 on the step ratio's
// inverse
const BETA: f64 = 0.04;
const EXPO1: f64 = 0.2 - BETA * 0.75;
const SAFE: f64 = 0.9;
const FACC1: f64 = 1.0 / 0.2;
const FACC2: f64 = 1.0 / 10.0;

/// The Dormand–Prince integrator. Create with [`Dopri5::new`], then
/// [`Integrator::init`].
#[derive(Clone, Debug)]
pub struct Dopri5 {
    opts: Dopri5Options,
    initialised: bool,
    t: f64,
    t_prev: f64,
    h: f64,
    h_first: bool,
    fac_old: f64,
    rejected_last: bool,
    y: Vec<f64>,
    k: [Vec<f64>; 7],
    y_new: Vec<f64>,
    stage: Vec<f64>,
    /// Dense-output coefficients of the last step.
    rcont: [Vec<f64>; 5],
    events: EventState,
    interp: Vec<f64>,
    stats: Stats,
    /// Why the last rejected stage was outside the system's domain.
    illegal: Option<String>,
}

impl Dopri5 {
    /// An integrator with these settings (checked at [`Integrator::init`]).
    pub fn new(opts: Dopri5Options) -> Self {
        Dopri5 {
            opts,
            initialised: false,
            t: 0.0,
            t_prev: 0.0,
            h: 0.0,
            h_first: true,
            fac_old: 1e-4,
            rejected_last: false,
            y: vec![],
            k: Default::default(),
            y_new: vec![],
            stage: vec![],
            rcont: Default::default(),
            events: EventState::default(),
            interp: vec![],
            stats: Stats::default(),
            illegal: None,
        }
    }

    fn rhs<S: OdeSystem + ?Sized>(
        stats: &mut Stats,
        sys: &mut S,
        t: f64,
        y: &[f64],
        dy: &mut [f64],
    ) -> Result<(), IntegrateError> {
        let mut illegal = None;
        Self::stage(stats, &mut illegal, sys, t, y, dy)?;
        match illegal {
            Some(message) => Err(IntegrateError::System { t, message }),
            None => Ok(()),
        }
    }

    /// A stage of a step: a state outside the system's domain makes the
    /// stage non-finite, so the step is rejected and retried shorter (the
    /// reason is kept for the error, should the step become too small).
    fn stage<S: OdeSystem + ?Sized>(
        stats: &mut Stats,
        illegal: &mut Option<String>,
        sys: &mut S,
        t: f64,
        y: &[f64],
        dy: &mut [f64],
    ) -> Result<(), IntegrateError> {
        stats.function_evals += 1;
        match sys.rhs(t, y, dy) {
            Ok(()) => Ok(()),
            Err(SystemError::Illegal(message)) => {
                *illegal = Some(message);
                dy.fill(f64::NAN);
                Ok(())
            }
            Err(e) => Err(IntegrateError::System { t, message: e.message().to_string() }),
        }
    }

    /// Hairer's starting step (HINIT) for order 5.
    fn initial_step<S: OdeSystem + ?Sized>(&mut self, sys: &mut S, t_stop: f64) -> Result<f64, IntegrateError> {
        let n = self.y.len();
        let tol = &self.opts.tolerances;
        let (mut dnf, mut dny) = (0.0, 0.0);
        for i in 0..n {
            let sk = tol.atol(i) + tol.rtol * self.y[i].abs();
            dnf += (self.k[0][i] / sk).powi(2);
            dny += (self.y[i] / sk).powi(2);
        }
        let mut h = if dnf <= 1e-10 || dny <= 1e-10 { 1e-6 } else { 0.01 * (dny / dnf).sqrt() };
        h = h.min(self.opts.h_max).min(t_stop - self.t);
        for i in 0..n {
            self.stage[i] = self.y[i] + h * self.k[0][i];
        }
        let (t, stage) = (self.t, &self.stage);
        let k1 = &mut self.k[1];
        Self::rhs(&mut self.stats, sys, t + h, stage, k1)?;
        let mut der2 = 0.0;
        for i in 0..n {
            let sk = tol.atol(i) + tol.rtol * self.y[i].abs();
            der2 += ((self.k[1][i] - self.k[0][i]) / sk).powi(2);
        }
        let der2 = (der2 / n.max(1) as f64).sqrt() / h;
        let der12 = der2.abs().max((dnf / n.max(1) as f64).sqrt());
        let h1 = if der12 <= 1e-15 { (h * 1e-3).max(1e-6) } else { (0.01 / der12).powf(1.0 / 5.0) };
        Ok((100.0 * h).min(h1).min(self.opts.h_max).min(t_stop - self.t))
    }

    /// The size of the next attempt: the step, cut to end at the stop time
    /// (and stretched onto it rather than leaving a sliver); an error when
    /// it is below `h_min`.
    fn attempt_size(&mut self, t_stop: f64) -> Result<f64, IntegrateError> {
        let h_min = (4.0 * f64::EPSILON * self.t.abs()).max(f64::MIN_POSITIVE);
        let mut h = self.h.min(t_stop - self.t);
        // stretch onto the stop time instead of leaving a sliver
        if t_stop - (self.t + h) < 1e-10 * h {
            h = t_stop - self.t;
        }
        if h < h_min {
            return Err(IntegrateError::StepTooSmall { t: self.t, h, h_min, reason: self.illegal.take() });
        }
        Ok(h)
    }

    /// The stages `k2 … k7` of a step of size `h` from `(t, y)` (`k1 =
    /// f(t, y)` is there already) and the fifth-order solution `y_new`, at
    /// which `k7` is evaluated (first same as last).
    fn evaluate_stages<S: OdeSystem + ?Sized>(&mut self, sys: &mut S, h: f64) -> Result<(), IntegrateError> {
        let n = self.y.len();
        let t = self.t;
        let y = &self.y;
        let [k1, k2, k3, k4, k5, k6, k7] = &mut self.k;
        let st = &mut self.stage;
        let stats = &mut self.stats;
        let illegal = &mut self.illegal;
        for i in 0..n {
            st[i] = y[i] + h * A21 * k1[i];
        }
        Self::stage(stats, illegal, sys, t + C2 * h, st, k2)?;
        for i in 0..n {
            st[i] = y[i] + h * (A31 * k1[i] + A32 * k2[i]);
        }
        Self::stage(stats, illegal, sys, t + C3 * h, st, k3)?;
        for i in 0..n {
            st[i] = y[i] + h * (A41 * k1[i] + A42 * k2[i] + A43 * k3[i]);
        }
        Self::stage(stats, illegal, sys, t + C4 * h, st, k4)?;
        for i in 0..n {
            st[i] = y[i] + h * (A51 * k1[i] + A52 * k2[i] + A53 * k3[i] + A54 * k4[i]);
        }
        Self::stage(stats, illegal, sys, t + C5 * h, st, k5)?;
        for i in 0..n {
            st[i] = y[i] + h * (A61 * k1[i] + A62 * k2[i] + A63 * k3[i] + A64 * k4[i] + A65 * k5[i]);
        }
        Self::stage(stats, illegal, sys, t + h, st, k6)?;
        let yn = &mut self.y_new;
        for i in 0..n {
            yn[i] = y[i] + h * (A71 * k1[i] + A73 * k3[i] + A74 * k4[i] + A75 * k5[i] + A76 * k6[i]);
        }
        Self::stage(stats, illegal, sys, t + h, yn, k7)?;
        Ok(())
    }

    /// The local error of the step of size `h`: the RMS norm of the
    /// difference of the fifth- and fourth-order solutions, scaled by
    /// `atol + rtol · max(|y|, |y_new|)` (non-finite when a stage was).
    fn error_norm(&self, h: f64) -> f64 {
        let n = self.y.len();
        let tol = &self.opts.tolerances;
        let (y, yn) = (&self.y, &self.y_new);
        let [k1, _, k3, k4, k5, k6, k7] = &self.k;
        let mut err = 0.0;
        for i in 0..n {
            let e = h * (E1 * k1[i] + E3 * k3[i] + E4 * k4[i] + E5 * k5[i] + E6 * k6[i] + E7 * k7[i]);
            let sk = tol.atol(i) + tol.rtol * y[i].abs().max(yn[i].abs());
            err += (e / sk).powi(2);
        }
        (err / n.max(1) as f64).sqrt()
    }

    /// An accepted step of size `h` with error `err` (`fac11 = err^EXPO1`):
    /// the next step chosen, the dense output of this one formed, and
    /// `(t, y)` moved to its end (onto the stop time when within rounding),
    /// `k7` becoming the next step's `k1`.
    fn accept(&mut self, h: f64, err: f64, fac11: f64, t_stop: f64) {
        let h_new = self.next_step_size(h, err, fac11);
        self.illegal = None;
        self.set_dense_output(h);
        let t = self.t;
        self.stats.accepted(t + h, h, 5);
        self.t_prev = t;
        self.t = if (t + h - t_stop).abs() <= 4.0 * f64::EPSILON * t_stop.abs().max(1.0) { t_stop } else { t + h };
        std::mem::swap(&mut self.y, &mut self.y_new);
        let (kf, kl) = self.k.split_at_mut(6);
        std::mem::swap(&mut kf[0], &mut kl[0]); // FSAL: k1 of the next step
        self.h = h_new.min(self.opts.h_max);
    }

    /// PI control of the step after an accepted one of size `h` (as
    /// Hairer's DOPRI5): `h / fac` with `fac` from this error and the last
    /// accepted one, no larger than `h` right after a rejection.
    fn next_step_size(&mut self, h: f64, err: f64, fac11: f64) -> f64 {
        let fac = (fac11 / self.fac_old.powf(BETA) / SAFE).clamp(FACC2, FACC1);
        let mut h_new = h / fac;
        self.fac_old = err.max(1e-4);
        if self.rejected_last {
            h_new = h_new.min(h);
        }
        self.rejected_last = false;
        h_new
    }

    /// The continuous extension's coefficients of the step of size `h`
    /// from `y` to `y_new` (Hairer's CONTD5 form).
    fn set_dense_output(&mut self, h: f64) {
        let n = self.y.len();
        let (y, yn) = (&self.y, &self.y_new);
        let [k1, _, k3, k4, k5, k6, k7] = &self.k;
        for i in 0..n {
            let ydiff = yn[i] - y[i];
            let bspl = h * k1[i] - ydiff;
            self.rcont[0][i] = y[i];
            self.rcont[1][i] = ydiff;
            self.rcont[2][i] = bspl;
            self.rcont[3][i] = ydiff - h * k7[i] - bspl;
            self.rcont[4][i] = h * (D1 * k1[i] + D3 * k3[i] + D4 * k4[i] + D5 * k5[i] + D6 * k6[i] + D7 * k7[i]);
        }
    }

    /// A rejected attempt: the step to retry with.
    fn reject(&mut self, h_next: f64) {
        self.stats.rejected_steps += 1;
        self.h = h_next;
        self.rejected_last = true;
    }

    /// The system's projection of the new state; when it moves the state,
    /// the dense output is made to end on it and `k1` is re-evaluated.
    fn project_state<S: OdeSystem + ?Sized>(&mut self, sys: &mut S) -> Result<(), IntegrateError> {
        let n = self.y.len();
        let projected = sys
            .project(self.t, &mut self.y)
            .map_err(|e| IntegrateError::System { t: self.t, message: e.message().to_string() })?;
        if projected {
            self.stats.projections += 1;
            // the dense output ends on the projected state: the
            // correction blends in linearly over the step
            for i in 0..n {
                self.rcont[1][i] = self.y[i] - self.rcont[0][i];
            }
            let (t, y, k0) = (self.t, &self.y, &mut self.k[0]);
            Self::rhs(&mut self.stats, sys, t, y, k0)?;
        }
        Ok(())
    }

    /// The first event in the last step, located on its dense output.
    fn locate_event<S: OdeSystem + ?Sized>(&mut self, sys: &mut S) -> Option<EventHit> {
        if self.events.is_empty() {
            return None;
        }
        let (t0, t1, rcont, interp) = (self.t_prev, self.t, &self.rcont, &mut self.interp);
        let event = self.events.locate(t1, |te, g| {
            dense(rcont, (te - t0) / (t1 - t0), interp);
            sys.events(te, interp, g);
        });
        if event.is_some() {
            self.stats.events += 1;
        }
        event
    }
}

impl IntegratorState for Dopri5 {
    fn name(&self) -> &'static str {
        "rk45"
    }

    fn t(&self) -> f64 {
        self.t
    }

    fn y(&self) -> &[f64] {
        &self.y
    }

    fn interpolate(&self, t: f64, y: &mut [f64]) -> Result<(), IntegrateError> {
        let (t0, t1) = (self.t_prev, self.t);
        let tol = 1e-9 * (t1 - t0).abs() + 4.0 * f64::EPSILON * t1.abs();
        if t < t0 - tol || t > t1 + tol {
            return Err(IntegrateError::OutsideStep { t, t0, t1 });
        }
        if t1 == t0 {
            y.copy_from_slice(&self.y);
        } else {
            dense(&self.rcont, (t - t0) / (t1 - t0), y);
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

impl<S: OdeSystem + ?Sized> Integrator<S> for Dopri5 {
    fn dim(&self, sys: &S) -> usize {
        sys.dim()
    }

    fn init(&mut self, sys: &mut S, t0: f64, y0: &[f64]) -> Result<(), IntegrateError> {
        let n = sys.dim();
        self.opts.tolerances.check(n)?;
        check_positive("h_max", self.opts.h_max)?;
        if let Some(h) = self.opts.h_init {
            check_positive("h_init", h)?;
        }
        check_state(y0, n)?;
        if self.initialised {
            self.stats.restarts += 1;
        }
        self.y = y0.to_vec();
        self.k = std::array::from_fn(|_| vec![0.0; n]);
        self.rcont = std::array::from_fn(|_| vec![0.0; n]);
        self.y_new = vec![0.0; n];
        self.stage = vec![0.0; n];
        self.interp = vec![0.0; n];
        self.t = t0;
        self.t_prev = t0;
        self.h_first = true;
        self.fac_old = 1e-4;
        self.rejected_last = false;
        self.rcont[0].copy_from_slice(y0);
        let k0 = &mut self.k[0];
        Self::rhs(&mut self.stats, sys, t0, y0, k0)?;
        self.events = EventState::new(sys.event_count());
        self.events.start(t0, |g| sys.events(t0, y0, g));
        self.initialised = true;
        Ok(())
    }

    fn step(&mut self, sys: &mut S, t_stop: f64) -> Result<StepReport, IntegrateError> {
        if !self.initialised {
            return Err(IntegrateError::NotInitialised);
        }
        check_stop(self.t, t_stop)?;
        if self.h_first {
            self.h = match self.opts.h_init {
                Some(h) => h.min(t_stop - self.t),
                None => self.initial_step(sys, t_stop)?,
            };
            self.h_first = false;
        }
        let mut failures = 0usize;
        loop {
            if failures > 100 {
                return Err(IntegrateError::ErrorTest { t: self.t, h: self.h, failures });
            }
            let h = self.attempt_size(t_stop)?;
            self.evaluate_stages(sys, h)?;
            let err = self.error_norm(h);
            if !err.is_finite() {
                self.reject(0.25 * h);
                failures += 1;
                continue;
            }
            let fac11 = err.powf(EXPO1);
            if err <= 1.0 {
                self.accept(h, err, fac11, t_stop);
                self.project_state(sys)?;
                let event = self.locate_event(sys);
                return Ok(StepReport { t: self.t, event });
            }
            self.reject(h / FACC1.min(fac11 / SAFE));
            failures += 1;
        }
    }
}

/// The continuous extension at `θ = (t − t_n)/h ∈ [0, 1]`.
fn dense(rcont: &[Vec<f64>; 5], theta: f64, y: &mut [f64]) {
    let theta1 = 1.0 - theta;
    for i in 0..y.len() {
        y[i] =
            rcont[0][i] + theta * (rcont[1][i] + theta1 * (rcont[2][i] + theta * (rcont[3][i] + theta1 * rcont[4][i])));
    }
}

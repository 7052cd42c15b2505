//! Fixed-step semi-implicit (symplectic) Euler for mechanical systems:
//! `v_{n+1} = v_n + h a(t_n, q_n, v_n)`, then `q_{n+1} = q_n ⊕ h v_{n+1}`
//! on the configuration manifold (Hairer, Lubich & Wanner, *Geometric
//! Numerical Integration*, §VI.3). First order, explicit, one
//! acceleration per step: the real-time integrator.
//!
//! Dense output: linear in time between the step's end points, first
//! order as the scheme (quaternion components are interpolated as numbers:
//! normalise them before use).

use super::events::EventState;
use super::{
    EventHit, IntegrateError, Integrator, IntegratorState, MechanicalSystem, Stats, StepReport, check_positive,
    check_state, check_stop,
};

/// The semi-implicit Euler integrator with a fixed step.
#[derive(Clone, Debug)]
pub struct SemiImplicitEuler {
    h: f64,
    initialised: bool,
    nq: usize,
    t: f64,
    t_prev: f64,
    y: Vec<f64>,
    y_prev: Vec<f64>,
    a: Vec<f64>,
    events: EventState,
    interp: Vec<f64>,
    stats: Stats,
}

impl SemiImplicitEuler {
    /// An integrator with step `h` (s, > 0; checked at [`Integrator::init`]).
    pub fn new(h: f64) -> Self {
        SemiImplicitEuler {
            h,
            initialised: false,
            nq: 0,
            t: 0.0,
            t_prev: 0.0,
            y: vec![],
            y_prev: vec![],
            a: vec![],
            events: EventState::default(),
            interp: vec![],
            stats: Stats::default(),
        }
    }

    /// The step, s.
    pub fn step_size(&self) -> f64 {
        self.h
    }
}

/// Linear interpolation between `(t0, y0)` and `(t1, y1)` at `t`.
fn lerp(t0: f64, t1: f64, y0: &[f64], y1: &[f64], t: f64, out: &mut [f64]) {
    let theta = if t1 > t0 { (t - t0) / (t1 - t0) } else { 1.0 };
    for i in 0..out.len() {
        out[i] = y0[i] + theta * (y1[i] - y0[i]);
    }
}

impl IntegratorState for SemiImplicitEuler {
    fn name(&self) -> &'static str {
        "semi-implicit"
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
        lerp(t0, t1, &self.y_prev, &self.y, t, y);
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

impl<S: MechanicalSystem + ?Sized> Integrator<S> for SemiImplicitEuler {
    fn dim(&self, sys: &S) -> usize {
        sys.nq() + sys.nv()
    }

    fn init(&mut self, sys: &mut S, t0: f64, y0: &[f64]) -> Result<(), IntegrateError> {
        check_positive("step", self.h)?;
        if !self.h.is_finite() {
            return Err(IntegrateError::Setting { name: "step", problem: "infinite".into() });
        }
        let n = sys.nq() + sys.nv();
        check_state(y0, n)?;
        if self.initialised {
            self.stats.restarts += 1;
        }
        self.nq = sys.nq();
        self.y = y0.to_vec();
        self.y_prev = y0.to_vec();
        self.a = vec![0.0; sys.nv()];
        self.interp = vec![0.0; n];
        self.t = t0;
        self.t_prev = t0;
        self.events = EventState::new(sys.event_count());
        let (q, v) = y0.split_at(self.nq);
        self.events.start(t0, |g| sys.events(t0, q, v, g));
        self.initialised = true;
        Ok(())
    }

    fn step(&mut self, sys: &mut S, t_stop: f64) -> Result<StepReport, IntegrateError> {
        if !self.initialised {
            return Err(IntegrateError::NotInitialised);
        }
        check_stop(self.t, t_stop)?;
        let mut h = self.h.min(t_stop - self.t);
        if t_stop - (self.t + h) < 1e-9 * self.h {
            h = t_stop - self.t;
        }
        let nq = self.nq;
        self.y_prev.copy_from_slice(&self.y);
        {
            let (q, v) = self.y_prev.split_at(nq);
            self.stats.function_evals += 1;
            sys.acceleration(self.t, q, v, &mut self.a)
                .map_err(|e| IntegrateError::System { t: self.t, message: e.message().to_string() })?;
            let (qn, vn) = self.y.split_at_mut(nq);
            for i in 0..vn.len() {
                vn[i] = v[i] + h * self.a[i];
            }
            sys.integrate_position(q, vn, h, qn);
        }
        self.t_prev = self.t;
        self.t =
            if (self.t + h - t_stop).abs() <= 4.0 * f64::EPSILON * t_stop.abs().max(1.0) { t_stop } else { self.t + h };
        self.stats.accepted(self.t, h, 1);
        let (q, v) = self.y.split_at_mut(nq);
        if sys
            .project(self.t, q, v)
            .map_err(|e| IntegrateError::System { t: self.t, message: e.message().to_string() })?
        {
            self.stats.projections += 1;
        }
        let mut event = None;
        if !self.events.is_empty() {
            let (t0, t1, y0, y1, interp) = (self.t_prev, self.t, &self.y_prev, &self.y, &mut self.interp);
            event = self.events.locate(t1, |te, g| {
                lerp(t0, t1, y0, y1, te, interp);
                let (q, v) = interp.split_at(nq);
                sys.events(te, q, v, g);
            });
            if event.is_some() {
                self.stats.events += 1;
            }
        }
        Ok(StepReport { t: self.t, event })
    }
}

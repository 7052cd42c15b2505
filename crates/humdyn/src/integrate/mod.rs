//! Time integration: ODEs `ẏ = f(t, y)`, DAEs `F(t, y, ẏ) = 0`, and
//! mechanical systems `q̇ = G(q) v, v̇ = a(t, q, v)`, behind one
//! [`Integrator`] interface.
//!
//! - [`Bdf`]: Gear's backward differentiation formulas of orders 1–5 with
//!   variable order and step, in the fixed-leading-coefficient,
//!   modified-divided-difference form of DASSL (Brenan, Campbell & Petzold,
//!   *Numerical Solution of Initial-Value Problems in DAEs*, SIAM 1996,
//!   ch. 5), for stiff ODEs and DAEs of index up to 2 (the stabilised
//!   multibody equations);
//! - [`Dopri5`]: the explicit Dormand–Prince 5(4) Runge–Kutta pair with its
//!   fourth-order dense output (Hairer, Nørsett & Wanner, *Solving ODEs I*,
//!   II.5);
//! - [`SemiImplicitEuler`]: fixed-step symplectic Euler for mechanical
//!   systems (velocity first, then position with the new velocity).
//!
//! Every integrator steps one internal step at a time, never past a given
//! stop time, gives its solution anywhere in the last step from its dense
//! output ([`IntegratorState::interpolate`]), locates sign changes of the
//! system's event functions within a step (the step then reports the
//! earliest root, and the caller restarts there, see [`Integrator::init`]),
//! and counts its work in [`Stats`].

mod bdf;
mod dopri5;
mod euler;
mod events;
pub(crate) mod lu;
pub mod problems;
mod systems;

pub use bdf::{AlgebraicErrors, Bdf, BdfOptions, JacobianSource};
pub use dopri5::{Dopri5, Dopri5Options};
pub use euler::SemiImplicitEuler;
pub use systems::{DaeSystem, Explicit, Mechanical, MechanicalSystem, OdeSystem, Sparsity, SystemError};

/// Why an integration stopped.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum IntegrateError {
    /// The system function failed for good (or asked to stop).
    #[error("the system stopped the integration at t = {t} s: {message}")]
    System {
        /// Time of the failing evaluation.
        t: f64,
        /// The system's message.
        message: String,
    },
    /// The local error test failed too many times in a row.
    #[error("the error test failed {failures} times in a row at t = {t} s (last step {h:e} s)")]
    ErrorTest {
        /// Time of the last accepted solution.
        t: f64,
        /// The last step tried.
        h: f64,
        /// Failures in a row.
        failures: usize,
    },
    /// The Newton iteration failed to converge too many times in a row.
    #[error("the corrector (Newton iteration) failed to converge {failures} times in a row at t = {t} s (steps tried from {first_h:e} s down to {h:e} s, each a quarter of the one before, every one with a freshly formed iteration matrix){}", last_reason.as_ref().map(|r| format!(": {r}")).unwrap_or_default())]
    Convergence {
        /// Time of the last accepted solution.
        t: f64,
        /// The first step of the failures in a row.
        first_h: f64,
        /// The last step tried.
        h: f64,
        /// Failures in a row.
        failures: usize,
        /// What the system reported on the last try, if anything.
        last_reason: Option<String>,
    },
    /// The iteration matrix stayed singular.
    #[error("the iteration matrix is singular at t = {t} s (step {h:e} s){}", component.as_ref().map_or(String::new(), |c| format!(": nothing in it determines {c} (its row or column is empty)")))]
    Singular {
        /// Time of the last accepted solution.
        t: f64,
        /// The last step tried.
        h: f64,
        /// The component whose row or column of the matrix was empty, by
        /// the system's name for it ([`DaeSystem::component_name`]).
        component: Option<String>,
    },
    /// The step size fell below the smallest one allowed.
    #[error("the step size {h:e} s fell below the minimum {h_min:e} s at t = {t} s{}", reason.as_ref().map(|r| format!(" (the system reported: {r})")).unwrap_or_default())]
    StepTooSmall {
        /// Time of the last accepted solution.
        t: f64,
        /// The step size.
        h: f64,
        /// The minimum.
        h_min: f64,
        /// What the system reported on the last try, if anything.
        reason: Option<String>,
    },
    /// An option or argument is invalid.
    #[error("invalid {name}: {problem}")]
    Setting {
        /// The option's name.
        name: &'static str,
        /// What is wrong.
        problem: String,
    },
    /// A time outside the last step was asked of the dense output.
    #[error("t = {t} s is outside the last step [{t0}, {t1}] s")]
    OutsideStep {
        /// The time asked.
        t: f64,
        /// The step's start.
        t0: f64,
        /// The step's end.
        t1: f64,
    },
    /// The integrator was used before [`Integrator::init`].
    #[error("the integrator was stepped before it was initialised")]
    NotInitialised,
}

/// Tolerances of the local error test: component `i` is accepted when its
/// error estimate is below `rtol · |y_i| + atol_i` (in the weighted RMS
/// norm over all tested components).
#[derive(Clone, Debug, PartialEq)]
pub struct Tolerances {
    /// Relative tolerance (> 0).
    pub rtol: f64,
    /// Absolute tolerances: one value for every component, or one per
    /// component (≥ 0, and > 0 where `rtol · |y|` may vanish).
    pub atol: Vec<f64>,
}

impl Tolerances {
    /// The same absolute tolerance for every component.
    pub fn new(rtol: f64, atol: f64) -> Self {
        Tolerances { rtol, atol: vec![atol] }
    }

    /// Checks the values against a system of dimension `n`.
    pub(crate) fn check(&self, n: usize) -> Result<(), IntegrateError> {
        if !(self.rtol.is_finite() && self.rtol > 0.0) {
            return Err(IntegrateError::Setting {
                name: "rtol",
                problem: format!("{} is not a positive number", self.rtol),
            });
        }
        if self.rtol < 1e-14 {
            return Err(IntegrateError::Setting {
                name: "rtol",
                problem: format!("{:e} is below what double precision can deliver (1e-14)", self.rtol),
            });
        }
        if self.atol.len() != 1 && self.atol.len() != n {
            return Err(IntegrateError::Setting {
                name: "atol",
                problem: format!("{} values given, expected 1 or {n}", self.atol.len()),
            });
        }
        if let Some(a) = self.atol.iter().find(|a| !(a.is_finite() && **a >= 0.0)) {
            return Err(IntegrateError::Setting { name: "atol", problem: format!("{a} is not a non-negative number") });
        }
        Ok(())
    }

    /// The absolute tolerance of component `i`.
    #[inline]
    pub(crate) fn atol(&self, i: usize) -> f64 {
        if self.atol.len() == 1 { self.atol[0] } else { self.atol[i] }
    }

    /// Error weights `rtol · |y_i| + atol_i`.
    pub(crate) fn weights(&self, y: &[f64], w: &mut [f64]) {
        for (i, (wi, yi)) in w.iter_mut().zip(y).enumerate() {
            *wi = self.rtol * yi.abs() + self.atol(i);
        }
    }
}

/// What an integrator has done so far.
#[derive(Clone, Debug, Default, PartialEq, serde::Serialize)]
pub struct Stats {
    /// Accepted steps.
    pub steps: u64,
    /// Steps rejected by the local error test.
    pub rejected_steps: u64,
    /// Steps abandoned because the Newton iteration did not converge (or
    /// the system rejected a trial state).
    pub convergence_failures: u64,
    /// Evaluations of the system function (right-hand side or residual),
    /// those for finite-difference Jacobians included.
    pub function_evals: u64,
    /// Evaluations of the Jacobian (iteration matrix).
    pub jacobian_evals: u64,
    /// LU factorisations of the iteration matrix.
    pub factorizations: u64,
    /// Newton iterations.
    pub newton_iterations: u64,
    /// Accepted steps at each order (index = order; BDF 1–5, 5 for
    /// Dormand–Prince, 1 for Euler).
    pub order_steps: [u64; 6],
    /// Times the order changed between accepted steps.
    pub order_changes: u64,
    /// `(t, order)` at the start and at every order change (the first
    /// [`Stats::ORDER_HISTORY_CAPACITY`] of them).
    pub order_history: Vec<(f64, u8)>,
    /// Roots of event functions located.
    pub events: u64,
    /// Accepted steps after which the system projected the solution.
    pub projections: u64,
    /// Restarts (initialisations after the first).
    pub restarts: u64,
    /// Smallest and largest accepted step, s.
    pub h_min_used: f64,
    /// Largest accepted step, s.
    pub h_max_used: f64,
}

impl Stats {
    /// How many order changes `order_history` keeps.
    pub const ORDER_HISTORY_CAPACITY: usize = 4096;

    /// Records an accepted step of order `order` and size `h` ending at `t`.
    pub(crate) fn accepted(&mut self, t: f64, h: f64, order: usize) {
        self.steps += 1;
        self.order_steps[order.min(5)] += 1;
        let h = h.abs();
        if self.steps == 1 {
            self.h_min_used = h;
            self.h_max_used = h;
        } else {
            self.h_min_used = self.h_min_used.min(h);
            self.h_max_used = self.h_max_used.max(h);
        }
        let last = self.order_history.last().map(|&(_, o)| o as usize);
        if last != Some(order) {
            if last.is_some() {
                self.order_changes += 1;
            }
            if self.order_history.len() < Self::ORDER_HISTORY_CAPACITY {
                self.order_history.push((t, order as u8));
            }
        }
    }
}

/// An event function's sign change located within a step.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EventHit {
    /// Index of the event function.
    pub index: usize,
    /// Time of the root (the first time at which the new sign holds,
    /// within the root-finding tolerance).
    pub t: f64,
    /// +1 when the function went from negative to positive, −1 otherwise.
    pub direction: i8,
}

/// The result of one step.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StepReport {
    /// Time reached by the step.
    pub t: f64,
    /// The earliest event root within the step, if any. The integrator's
    /// own state stays at `t`; interpolate to `hit.t` and re-initialise
    /// there to continue from the event.
    pub event: Option<EventHit>,
}

/// What every integrator tells of its current solution, whatever the
/// system type.
pub trait IntegratorState {
    /// A short name (`"bdf"`, `"rk45"`, `"semi-implicit"`).
    fn name(&self) -> &'static str;
    /// Time of the current solution.
    fn t(&self) -> f64;
    /// The current solution.
    fn y(&self) -> &[f64];
    /// The solution at time `t` within the last step (from its dense
    /// output), written into `y`.
    fn interpolate(&self, t: f64, y: &mut [f64]) -> Result<(), IntegrateError>;
    /// The work done so far.
    fn stats(&self) -> &Stats;
    /// The other event roots at the same instant as the last step's
    /// [`StepReport::event`] (their functions crossed within the
    /// root-finding tolerance of it); handle them before the restart.
    fn simultaneous_events(&self) -> &[EventHit];
    /// After a restart at the roots `hits` (handled there): their event
    /// functions count as crossed, and with `keep_sides` (the handling
    /// changed no other function's meaning) no other function is carried
    /// across zero by the restart's round-off (see the events module).
    /// With `state_kept` (the handling moved no state and changed no
    /// status: joint limits engaged or released) a handled function found
    /// back on the side it came from counts as at its root, however far.
    fn restarted(&mut self, hits: &[EventHit], keep_sides: bool, state_kept: bool);
}

/// A time integrator for systems of type `S`.
pub trait Integrator<S: ?Sized>: IntegratorState {
    /// Dimension of the state vector `y` the integrator advances for `sys`.
    fn dim(&self, sys: &S) -> usize;
    /// Starts (or restarts, with fresh history) at time `t0` from state
    /// `y0`. Statistics accumulate across restarts.
    fn init(&mut self, sys: &mut S, t0: f64, y0: &[f64]) -> Result<(), IntegrateError>;
    /// Takes one step, never beyond `t_stop` (> current time).
    fn step(&mut self, sys: &mut S, t_stop: f64) -> Result<StepReport, IntegrateError>;
}

/// Weighted root-mean-square norm `sqrt(mean((v_i / w_i)²))` over the
/// components where `mask` is true (all when `mask` is empty).
pub(crate) fn wrms(v: &[f64], w: &[f64], mask: &[bool]) -> f64 {
    let mut sum = 0.0;
    let mut n = 0usize;
    for i in 0..v.len() {
        if mask.is_empty() || mask[i] {
            let r = v[i] / w[i];
            sum += r * r;
            n += 1;
        }
    }
    if n == 0 { 0.0 } else { (sum / n as f64).sqrt() }
}

/// Checks a state vector's length and finiteness.
pub(crate) fn check_state(y: &[f64], n: usize) -> Result<(), IntegrateError> {
    if y.len() != n {
        return Err(IntegrateError::Setting {
            name: "initial state",
            problem: format!("{} entries, expected {n}", y.len()),
        });
    }
    if let Some(i) = y.iter().position(|v| !v.is_finite()) {
        return Err(IntegrateError::Setting {
            name: "initial state",
            problem: format!("entry {i} is {}, expected a finite number", y[i]),
        });
    }
    Ok(())
}

/// Checks that the stop time lies after the current time.
pub(crate) fn check_stop(t: f64, t_stop: f64) -> Result<(), IntegrateError> {
    if t_stop.partial_cmp(&t) == Some(std::cmp::Ordering::Greater) {
        Ok(())
    } else {
        Err(IntegrateError::Setting {
            name: "stop time",
            problem: format!("{t_stop} s is not after the current time {t} s"),
        })
    }
}

/// Checks that a setting is a positive number (infinity allowed).
pub(crate) fn check_positive(name: &'static str, value: f64) -> Result<(), IntegrateError> {
    if value > 0.0 {
        Ok(())
    } else {
        Err(IntegrateError::Setting { name, problem: format!("{value}, expected a positive number") })
    }
}

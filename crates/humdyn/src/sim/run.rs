//! The simulation loop: one driver for every formulation and integrator.
//! It steps the integrator onto the stop time and the actuation's
//! breakpoints, records samples at the output rate from the dense output,
//! and restarts the integrator at every event (a joint reaching or leaving
//! a limit, a body coordinate re-parameterised) and every breakpoint.

use super::body::{BodyCoordinates, BodyDae, BodyOde};
use super::error::SimError;
use super::events::{ContactEvent, Impact};
use super::forces::JointForces;
use super::recorder::{Recorder, Recording};
use super::reduced::ReducedSystem;
use super::settings::{Formulation, IntegratorKind, Settings};
use super::system::Simulated;
use crate::integrate::{
    Bdf, BdfOptions, Dopri5, Dopri5Options, EventHit, Explicit, IntegrateError, Integrator, Mechanical,
    SemiImplicitEuler, Stats, Tolerances,
};
use crate::model::Model;
use std::sync::atomic::{AtomicBool, Ordering};

/// What a simulation produced.
#[derive(Clone, Debug)]
pub struct Outcome {
    /// The samples.
    pub recording: Recording,
    /// The integrator's work.
    pub stats: Stats,
    /// Largest constraint residual seen in the samples (the body
    /// formulation's joints; in reduced coordinates the closed chains'
    /// rigid contacts and handholds), m or rad.
    pub max_constraint_drift: f64,
    /// Events handled: joint-limit crossings.
    pub limit_events: u64,
    /// Re-parameterisations of body orientations (at their events, and of
    /// every body found past the threshold at a restart).
    pub reparameterizations: u64,
    /// Every contact status change, in time order.
    pub contact_events: Vec<ContactEvent>,
    /// Every impact of rigid contacts, in time order.
    pub impacts: Vec<Impact>,
    /// The time the run was stopped at before its end (by
    /// [`simulate_with_stop`]'s flag), `None` when it ran to the end.
    pub stopped_at: Option<f64>,
}

/// How far a run has come, reported after every step.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Progress {
    /// Simulated time reached, s.
    pub t: f64,
    /// The run's duration, s.
    pub duration: f64,
    /// Accepted steps so far.
    pub steps: u64,
    /// Rejected steps so far (error test and convergence failures).
    pub rejected_steps: u64,
}

/// Simulates `model` under `forces` from `(q0, v0)` (reduced coordinates)
/// for `settings.duration`; `progress` is called after every step.
pub fn simulate(
    model: &Model,
    forces: JointForces,
    settings: &Settings,
    q0: &[f64],
    v0: &[f64],
    progress: &mut dyn FnMut(&Progress),
) -> Result<Outcome, SimError> {
    simulate_with_stop(model, forces, settings, q0, v0, progress, &AtomicBool::new(false))
}

/// [`simulate`], stopping after the step during which `stop` becomes true
/// (set from a signal handler, another thread, or `progress`): the outcome
/// then holds the samples so far and [`Outcome::stopped_at`].
pub fn simulate_with_stop(
    model: &Model,
    forces: JointForces,
    settings: &Settings,
    q0: &[f64],
    v0: &[f64],
    progress: &mut dyn FnMut(&Progress),
    stop: &AtomicBool,
) -> Result<Outcome, SimError> {
    settings.check()?;
    model.check_configuration("q", q0, crate::model::QUATERNION_TOLERANCE)?;
    model.check_len("v", v0.len(), true)?;
    crate::model::check_finite("v", v0)?;
    let mut q = q0.to_vec();
    model.normalize(&mut q)?;
    let tol = Tolerances::new(settings.rtol, settings.atol);
    match (settings.formulation, settings.integrator) {
        (Formulation::Reduced, IntegratorKind::Bdf) => {
            let mut sys = Explicit::new(Mechanical(reduced(model, forces, settings)));
            let mut int = Bdf::new(BdfOptions { tolerances: tol, ..Default::default() });
            drive(&mut sys, &mut int, settings, &q, v0, progress, stop)
        }
        (Formulation::Reduced, IntegratorKind::Rk45) => {
            let mut sys = Mechanical(reduced(model, forces, settings));
            let mut int = Dopri5::new(Dopri5Options { tolerances: tol, ..Default::default() });
            drive(&mut sys, &mut int, settings, &q, v0, progress, stop)
        }
        (Formulation::Reduced, IntegratorKind::SemiImplicit) => {
            let mut sys = reduced(model, forces, settings);
            let mut int = SemiImplicitEuler::new(settings.step);
            drive(&mut sys, &mut int, settings, &q, v0, progress, stop)
        }
        (Formulation::Body, kind) => {
            let body = BodyCoordinates::new(model, forces)?;
            match kind {
                IntegratorKind::Bdf => {
                    let mut sys = BodyDae::new(body);
                    let tolerances = Tolerances { rtol: settings.rtol, atol: sys.absolute_tolerances(settings.atol) };
                    let mut int = Bdf::new(BdfOptions { tolerances, ..Default::default() });
                    drive(&mut sys, &mut int, settings, &q, v0, progress, stop)
                }
                IntegratorKind::Rk45 => {
                    let mut sys = Mechanical(BodyOde::new(body));
                    let mut int = Dopri5::new(Dopri5Options { tolerances: tol, ..Default::default() });
                    drive(&mut sys, &mut int, settings, &q, v0, progress, stop)
                }
                IntegratorKind::SemiImplicit => {
                    let mut sys = BodyOde::new(body);
                    let mut int = SemiImplicitEuler::new(settings.step);
                    drive(&mut sys, &mut int, settings, &q, v0, progress, stop)
                }
            }
        }
    }
}

/// The reduced system of a run: its constraints projected past the run's
/// absolute tolerance (the semi-implicit Euler step's: 1e-10).
fn reduced<'m>(model: &'m Model, forces: JointForces, settings: &Settings) -> ReducedSystem<'m> {
    let mut sys = ReducedSystem::new(model, forces);
    if settings.integrator != IntegratorKind::SemiImplicit {
        sys.projection_tolerance = settings.atol;
    }
    sys
}

/// The output samples: the times `t0 + k / rate` up to the end, taken
/// from the integrator's dense output as the run passes them.
struct Sampler {
    recorder: Recorder,
    q: Vec<f64>,
    v: Vec<f64>,
    y: Vec<f64>,
    max_drift: f64,
    t0: f64,
    rate: f64,
    next: u64,
    last: u64,
}

impl Sampler {
    fn time(&self, k: u64) -> f64 {
        self.t0 + k as f64 / self.rate
    }

    /// Records the sample of state `y` at time `t`.
    fn record<S: Simulated>(&mut self, sys: &mut S, model: &Model, t: f64) {
        let drift = sys.reduced(&self.y, &mut self.q, &mut self.v);
        self.max_drift = self.max_drift.max(drift);
        // (the constraint reactions of the contacts are solved on the way)
        let reactions = &mut self.recorder.reactions;
        if sys.joint_reactions(t, &self.y, &self.q, &self.v, reactions).is_err() {
            reactions.fill(f64::NAN);
        }
        self.recorder.record(model, sys.forces_mut(), t, &self.q, &self.v, drift);
    }

    /// Records every sample due up to `t` (before `t` only, when the
    /// integrator restarts there) from the dense output.
    fn take_until<S: Simulated, I: Integrator<S>>(
        &mut self,
        sys: &mut S,
        int: &I,
        model: &Model,
        t: f64,
        inclusive: bool,
    ) -> Result<(), IntegrateError> {
        while self.next <= self.last {
            let ts = self.time(self.next);
            let due = if inclusive { ts <= t * (1.0 + 1e-14) + 1e-300 } else { ts < t };
            if !due {
                break;
            }
            let ts = ts.min(t);
            int.interpolate(ts, &mut self.y)?;
            self.record(sys, model, ts);
            self.next += 1;
        }
        Ok(())
    }
}

/// The loop, for any system and integrator.
fn drive<S: Simulated, I: Integrator<S>>(
    sys: &mut S,
    int: &mut I,
    settings: &Settings,
    q0: &[f64],
    v0: &[f64],
    progress: &mut dyn FnMut(&Progress),
    halt: &AtomicBool,
) -> Result<Outcome, SimError> {
    let model = sys.model().clone();
    let (t0, t_end) = (0.0, settings.duration);
    let (mut out, n) = start(sys, int, &model, settings, q0, v0)?;
    let mut tally = Tally::default();
    let mut breaks = Breakpoints::new(sys.forces(), t0, t_end);
    let mut t = t0;
    let mut y = vec![0.0; n];
    let mut stopped_at = None;
    let mut hits: Vec<EventHit> = vec![];
    while t < t_end {
        let stop = breaks.next_stop(t, t_end);
        let report = int.step(sys, stop).map_err(fail(t))?;
        let event = report.event;
        let t_new = event.map(|hit| hit.t).unwrap_or(report.t);
        let at_break = event.is_none() && breaks.reached(t_new);
        // an event or a breakpoint restarts the integrator at t_new: the
        // samples there come from the fresh start
        out.take_until(sys, int, &model, t_new, event.is_none() && !at_break).map_err(fail(t))?;
        t = t_new;
        if event.is_some() || at_break {
            int.interpolate(t, &mut y).map_err(fail(t))?;
            // the event and any others at the same instant (a symmetric
            // body's left and right limits): after the restart their roots
            // would lie behind it
            hits.clear();
            hits.extend(event.into_iter().chain(int.simultaneous_events().iter().copied()));
            let (mut keep_sides, mut state_kept) = (true, true);
            for (k, hit) in hits.iter().enumerate() {
                let (unchanged, settled, kept) = handle_event(sys, &model, hit, t, &mut y, &mut out, &mut tally)?;
                keep_sides &= unchanged;
                state_kept &= kept;
                if settled {
                    hits.truncate(k + 1);
                    break;
                }
            }
            // at a breakpoint the forces' slope jumps: no history across it
            int.init(sys, t, &y).map_err(fail(t))?;
            int.restarted(&hits, keep_sides, state_kept && !at_break);
            out.take_until(sys, int, &model, t, true).map_err(fail(t))?;
        }
        if sys.forces().contacts.is_some() {
            int.interpolate(t, &mut y).map_err(fail(t))?;
            check_penetration(sys, &model, t, &y, &mut out.q, &mut out.v)?;
        }
        report_progress(int.stats(), progress, t, t_end - t0);
        if t < t_end && halt.load(Ordering::Relaxed) {
            stopped_at = Some(t);
            break;
        }
    }
    Ok(Outcome {
        recording: out.recorder.recording,
        stats: int.stats().clone(),
        max_constraint_drift: out.max_drift,
        limit_events: tally.limit_events,
        reparameterizations: tally.reparameterizations,
        contact_events: tally.contact_events,
        impacts: tally.impacts,
        stopped_at,
    })
}

/// The integration failure at time `t`, as the run's error.
fn fail(t: f64) -> impl Fn(IntegrateError) -> SimError {
    move |error: IntegrateError| SimError::Integration { t, error }
}

/// Starts the run at `t = 0`: the forces engaged, the integrator
/// initialised from `(q0, v0)`, the first sample recorded. Returns the
/// sampler and the state's dimension.
fn start<S: Simulated, I: Integrator<S>>(
    sys: &mut S,
    int: &mut I,
    model: &Model,
    settings: &Settings,
    q0: &[f64],
    v0: &[f64],
) -> Result<(Sampler, usize), SimError> {
    let (t0, t_end) = (0.0, settings.duration);
    sys.forces_mut().engage(model, q0, v0);
    let y0 = sys.initial(q0, v0)?;
    int.init(sys, t0, &y0).map_err(fail(t0))?;
    let n = y0.len();
    let mut out = Sampler {
        recorder: Recorder::new(model, sys.forces()),
        q: vec![0.0; model.nq()],
        v: vec![0.0; model.nv()],
        y: y0,
        max_drift: 0.0,
        t0,
        rate: settings.rate,
        next: 1,
        last: ((t_end - t0) * settings.rate * (1.0 + 1e-12)).floor() as u64,
    };
    out.record(sys, model, t0);
    Ok((out, n))
}

/// What the run's events came to.
#[derive(Default)]
struct Tally {
    limit_events: u64,
    reparameterizations: u64,
    contact_events: Vec<ContactEvent>,
    impacts: Vec<Impact>,
}

/// The actuation's breakpoints strictly inside the run, in order, and the
/// next one not yet passed.
struct Breakpoints {
    times: Vec<f64>,
    next: usize,
}

impl Breakpoints {
    /// The breakpoints of `forces`' actuation strictly between `t0` and
    /// `t_end`.
    fn new(forces: &JointForces, t0: f64, t_end: f64) -> Self {
        let mut times: Vec<f64> =
            forces.actuation.breakpoints().iter().copied().filter(|&b| b > t0 && b < t_end).collect();
        times.dedup();
        Breakpoints { times, next: 0 }
    }

    /// Where a step from `t` stops: the first breakpoint after `t`, or the
    /// end.
    fn next_stop(&mut self, t: f64, t_end: f64) -> f64 {
        while self.next < self.times.len() && self.times[self.next] <= t {
            self.next += 1;
        }
        if self.next < self.times.len() { self.times[self.next] } else { t_end }
    }

    /// Whether a step that ended at `t` reached the next breakpoint.
    fn reached(&self, t: f64) -> bool {
        self.next < self.times.len() && t >= self.times[self.next]
    }
}

/// Handles the event `hit` at time `t` (state `y`, changed as the event
/// requires): counts the limit events, impacts and re-parameterisations,
/// and records the contacts' status changes with the velocities they
/// happened at. Returns [`super::Handled::others_unchanged`],
/// [`super::Handled::settled`], and whether the event only engaged or
/// released joint limits (no state moved, no status changed: the
/// integrator's `state_kept`).
fn handle_event<S: Simulated>(
    sys: &mut S,
    model: &Model,
    hit: &EventHit,
    t: f64,
    y: &mut [f64],
    out: &mut Sampler,
    tally: &mut Tally,
) -> Result<(bool, bool, bool), SimError> {
    let handled = sys.event(hit, y)?;
    // a joint limit engaged or released, nothing else: no state moved
    let kept =
        handled.limit && handled.contacts.is_empty() && handled.impacts.is_empty() && handled.reparameterizations == 0;
    let flags = (handled.others_unchanged, handled.settled, kept);
    tally.limit_events += handled.limit as u64;
    tally.impacts.extend(handled.impacts);
    tally.reparameterizations += handled.reparameterizations as u64;
    if !handled.contacts.is_empty() {
        sys.reduced(y, &mut out.q, &mut out.v);
    }
    if let Some(contacts) = sys.forces_mut().contacts.as_mut() {
        for c in handled.contacts {
            let (touch, velocity) = contacts.touch_at(model, c.contact, &out.q, &out.v);
            tally.contact_events.push(ContactEvent {
                t,
                contact: contacts.environment().contacts[c.contact].name.clone(),
                from: c.from,
                to: c.to,
                velocity,
                normal_velocity: velocity.dot(&touch.normal),
            });
        }
    }
    Ok(flags)
}

/// Reports the run's progress at time `t` of `duration`, with the
/// integrator's work `stats`.
fn report_progress(stats: &Stats, progress: &mut dyn FnMut(&Progress), t: f64, duration: f64) {
    progress(&Progress {
        t,
        duration,
        steps: stats.steps,
        rejected_steps: stats.rejected_steps + stats.convergence_failures,
    });
}

/// Stops the run when a contact is deeper than the environment's bound.
/// `q`, `v`: work space (nq, nv).
fn check_penetration<S: Simulated>(
    sys: &mut S,
    model: &Model,
    t: f64,
    y: &[f64],
    q: &mut [f64],
    v: &mut [f64],
) -> Result<(), SimError> {
    sys.reduced(y, q, v);
    let Some(contacts) = sys.forces_mut().contacts.as_mut() else { return Ok(()) };
    let bound = contacts.environment().penetration_bound;
    match contacts.max_penetration(model, q, v) {
        (depth, Some(k)) if depth > bound => {
            let (touch, vel) = contacts.touch(k);
            Err(SimError::Penetration {
                contact: contacts.environment().contacts[k].name.clone(),
                t,
                depth,
                bound,
                point: touch.point.into(),
                velocity: vel.into(),
            })
        }
        _ => Ok(()),
    }
}

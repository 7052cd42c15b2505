//! From sampled coordinates to `q`, `q̇`, `q̈` at the output frames: the
//! signal paths of inverse dynamics.
//!
//! - [`Filter::OpenSim`] reproduces OpenSim's inverse-dynamics tool: each
//!   coordinate padded with `N/2` samples at each end (reflected and
//!   negated, [`pad_odd`]), resampled at the smallest time step by the
//!   natural quintic spline when the steps are not uniform, low-pass
//!   filtered by the 3rd-order Butterworth run forward then backward
//!   ([`lowpass_iir_opensim`]), and differentiated by the interpolating
//!   natural quintic spline through the filtered samples; the output frames
//!   are the (resampled) grid's samples from the last at or before the
//!   first time to the last at or before the end time.
//! - [`Filter::Butterworth`]: a zero-lag Butterworth of the chosen order
//!   and cutoff ([`butterworth_zero_phase`], odd padding and steady-state
//!   start) on the uniformly resampled samples, then the quintic spline.
//! - [`Filter::None`]: the quintic spline through the samples as they are.

use crate::motion::{
    MotionError, QuinticSpline, butterworth_zero_phase, lowpass_iir_opensim, min_step, pad_odd, resample,
};

/// How coordinates are smoothed before differentiation.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Filter {
    /// No filtering: the interpolating quintic spline differentiates the
    /// samples.
    None,
    /// Zero-lag Butterworth low-pass: cutoff (Hz) and order (each pass).
    Butterworth {
        /// Cutoff frequency, Hz.
        cutoff: f64,
        /// Filter order.
        order: usize,
    },
    /// OpenSim's inverse-dynamics signal path at the cutoff (Hz).
    OpenSim {
        /// Cutoff frequency, Hz.
        cutoff: f64,
    },
}

impl Filter {
    /// Its cutoff, Hz (`None` without filtering).
    pub fn cutoff(&self) -> Option<f64> {
        match self {
            Filter::None => None,
            Filter::Butterworth { cutoff, .. } | Filter::OpenSim { cutoff } => Some(*cutoff),
        }
    }

    /// A one-line description for output headers.
    pub fn describe(&self) -> String {
        match self {
            Filter::None => "none (interpolating natural quintic spline)".into(),
            Filter::Butterworth { cutoff, order } => format!(
                "butterworth: zero-lag order-{order} low-pass at {cutoff} Hz (forward-backward, odd padding), natural quintic spline derivatives"
            ),
            Filter::OpenSim { cutoff } => format!(
                "opensim: N/2 odd padding, resampling at the smallest step, 3rd-order Butterworth forward and backward at {cutoff} Hz, interpolating natural quintic spline derivatives"
            ),
        }
    }
}

/// A signal path by name, as files, flags and function arguments give it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FilterKind {
    /// [`Filter::Butterworth`].
    Butterworth,
    /// [`Filter::OpenSim`].
    OpenSim,
    /// [`Filter::None`].
    None,
}

crate::error::named_choices!(FilterKind, "butterworth, opensim or none", {
    Butterworth => "butterworth",
    OpenSim => "opensim",
    None => "none",
});

/// A cutoff that is not a positive frequency.
#[derive(Clone, Copy, Debug, PartialEq, thiserror::Error)]
#[error("expected a positive frequency in Hz, got {0}")]
pub struct BadCutoff(pub f64);

impl Filter {
    /// The filter of `kind` at `cutoff` (Hz) and, for the Butterworth,
    /// `order` (each pass); the cutoff is checked even where it is unused.
    pub fn new(kind: FilterKind, cutoff: f64, order: usize) -> Result<Filter, BadCutoff> {
        if !(cutoff.is_finite() && cutoff > 0.0) {
            return Err(BadCutoff(cutoff));
        }
        Ok(match kind {
            FilterKind::Butterworth => Filter::Butterworth { cutoff, order },
            FilterKind::OpenSim => Filter::OpenSim { cutoff },
            FilterKind::None => Filter::None,
        })
    }
}

/// Coordinates, rates and accelerations at the output frames.
#[derive(Clone, Debug, PartialEq)]
pub struct Differentiated {
    /// Output times, s.
    pub times: Vec<f64>,
    /// Per coordinate (the input columns' order), values at `times`.
    pub q: Vec<Vec<f64>>,
    /// Per coordinate, first derivatives.
    pub qd: Vec<Vec<f64>>,
    /// Per coordinate, second derivatives.
    pub qdd: Vec<Vec<f64>>,
}

impl Differentiated {
    /// Frame `fr`'s coordinates, rates and accelerations, one per column,
    /// into `q`, `qd`, `qdd`.
    pub fn frame(&self, fr: usize, q: &mut [f64], qd: &mut [f64], qdd: &mut [f64]) {
        for k in 0..self.q.len() {
            q[k] = self.q[k][fr];
            qd[k] = self.qd[k][fr];
            qdd[k] = self.qdd[k][fr];
        }
    }
}

/// Smooths and differentiates `columns` (each sampled at `times`) over
/// `[start, end]`.
pub fn differentiate(
    times: &[f64],
    columns: &[Vec<f64>],
    filter: Filter,
    start: f64,
    end: f64,
) -> Result<Differentiated, MotionError> {
    let n = times.len();
    let (grid, series): (Vec<f64>, Vec<Vec<f64>>) = match filter {
        Filter::OpenSim { cutoff } => {
            let pad = n / 2;
            let (pt, _) = pad_odd(times, &columns.first().cloned().unwrap_or_else(|| vec![0.0; n]), pad)?;
            let dt = min_step(&pt)?;
            let uniform = (pt[pt.len() - 1] - pt[0]) / (pt.len() - 1) as f64 - dt <= f64::EPSILON;
            let mut grid = pt.clone();
            let mut out = vec![];
            for c in columns {
                let (pt, py) = pad_odd(times, c, pad)?;
                let (g, y) = if uniform { (pt, py) } else { resample(&pt, &py, dt)? };
                grid = g;
                out.push(lowpass_iir_opensim(dt, cutoff, &y)?);
            }
            (grid, out)
        }
        Filter::Butterworth { cutoff, order } => {
            let dt = min_step(times)?;
            let uniform = (times[n - 1] - times[0]) / (n - 1) as f64 - dt <= 1e-9 * dt;
            let mut grid = times.to_vec();
            let mut out = vec![];
            for c in columns {
                let (g, y) = if uniform { (times.to_vec(), c.clone()) } else { resample(times, c, dt)? };
                let f = butterworth_zero_phase(order, cutoff, 1.0 / dt, false)?;
                out.push(crate::motion::filtfilt(&f, &y)?);
                grid = g;
            }
            (grid, out)
        }
        Filter::None => (times.to_vec(), columns.to_vec()),
    };
    // output frames: from the last sample at or before `start` to the last
    // at or before `end`
    let tol = 1e-9 * (grid[grid.len() - 1] - grid[0]).abs().max(1.0);
    let first = grid.iter().rposition(|&t| t <= start + tol).unwrap_or(0);
    let last = grid.iter().rposition(|&t| t <= end + tol).unwrap_or(grid.len() - 1).max(first);
    let out_times: Vec<f64> = grid[first..=last].to_vec();
    let mut d = Differentiated { times: out_times.clone(), q: vec![], qd: vec![], qdd: vec![] };
    for s in &series {
        let spline = QuinticSpline::new(&grid, s)?;
        let (mut q, mut qd, mut qdd) = (vec![], vec![], vec![]);
        for &t in &out_times {
            let [a, b, c] = spline.eval(t);
            q.push(a);
            qd.push(b);
            qdd.push(c);
        }
        d.q.push(q);
        d.qd.push(qd);
        d.qdd.push(qdd);
    }
    Ok(d)
}

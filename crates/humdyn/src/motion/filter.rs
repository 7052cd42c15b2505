//! Low-pass filtering of sampled signals: the digital Butterworth filter as
//! second-order sections, zero-lag forward-backward filtering, and the
//! pieces of OpenSim's coordinate filtering.
//!
//! **Butterworth.** The analog prototype of order N has the poles
//! e^{iπ(2k+N+1)/(2N)}, k = 0..N−1; paired, they give the sections
//! 1/(s² + 2ζ_k s + 1) with ζ_k = sin((2k+1)π/(2N)), k = 0..⌊N/2⌋−1, and
//! 1/(s + 1) when N is odd. The bilinear transform s = (1 − z⁻¹)/(1 + z⁻¹)
//! with the pre-warped cutoff W = tan(π f_c / f_s) maps each section to
//!
//! ```text
//! (W² (1 + 2 z⁻¹ + z⁻²)) / ((1 + 2ζW + W²) + (2W² − 2) z⁻¹ + (1 − 2ζW + W²) z⁻²)
//! (W (1 + z⁻¹)) / ((1 + W) + (W − 1) z⁻¹)
//! ```
//!
//! so that |H(e^{iω})|² = 1 / (1 + (tan(ω/2)/W)^{2N}): gain 1 at DC and
//! exactly 1/√2 at f_c. Sections run in transposed direct form II.
//!
//! **Forward-backward.** [`filtfilt`] runs the filter forward, then
//! backward over the reversed output: zero phase lag, gain |H|² (the
//! effective order doubles and the −3 dB point falls below the design
//! cutoff, at |H|² = 1/√2 ⇔ tan(πf/f_s) = W (√2 − 1)^{1/(2N)}). The signal
//! is first extended at each end by odd padding ([`pad_odd`], reflected and
//! negated) long enough for the filter's slowest transient to decay to
//! 1e-6 (⌈ln 10⁻⁶ / ln r⌉ samples for the largest pole radius r, at least
//! 3 (N + 1), at most one less than the signal's length: 61 samples for a
//! 4th-order 6 Hz filter at 60 Hz, 958 at 1000 Hz); each pass starts every
//! section in the steady state of its first (padded) sample, so that a
//! constant comes out constant and a ramp very nearly a ramp (the start
//! error of a ramp, its slope times the group delay, has decayed by 10⁶
//! when the padding ends). [`filtfilt_padded`] takes another length (3 (N + 1)
//! is SciPy's default). [`butterworth_zero_phase`] with `correct_cutoff` applies
//! Winter's correction C = (2^{1/n_passes} − 1)^{1/(2N)}, n_passes = 2,
//! to the pre-warped cutoff (W/C), which puts the two-pass −3 dB point
//! exactly at the requested cutoff (dividing the cutoff in hertz by C, as
//! Winter's book does, is the same to first order in f_c/f_s).
//!
//! **OpenSim's path.** OpenSim filters coordinates by padding the signal
//! ([`pad_odd`]), resampling it on a uniform grid of its smallest step when
//! the sampling is uneven ([`min_step`], [`resample`], which uses the
//! natural quintic spline), then running a 3rd-order Butterworth forward
//! and backward with zero initial history ([`lowpass_iir_opensim`], whose
//! arithmetic, operation by operation, is that of the published reference
//! implementation), and differentiates with the same quintic spline.

use super::spline::QuinticSpline;
use super::{MotionError, check_finite, check_len, check_times};
use std::f64::consts::PI;

/// One section of a cascade: y_k = b0 x_k + b1 x_{k−1} + b2 x_{k−2}
/// − a1 y_{k−1} − a2 y_{k−2} (a0 = 1). A first-order section has
/// b2 = a2 = 0.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Section {
    /// Numerator (b0, b1, b2).
    pub b: [f64; 3],
    /// Denominator (a1, a2), a0 being 1.
    pub a: [f64; 2],
}

impl Section {
    /// The gain at zero frequency, (b0 + b1 + b2)/(1 + a1 + a2).
    pub fn dc_gain(&self) -> f64 {
        (self.b[0] + self.b[1] + self.b[2]) / (1.0 + self.a[0] + self.a[1])
    }

    /// The largest modulus of the section's poles (roots of z² + a1 z + a2).
    pub fn pole_radius(&self) -> f64 {
        let [a1, a2] = self.a;
        let disc = a1 * a1 - 4.0 * a2;
        if disc < 0.0 {
            a2.sqrt()
        } else {
            let r = disc.sqrt();
            (0.5 * (-a1 + r)).abs().max((0.5 * (-a1 - r)).abs())
        }
    }

    /// |H(e^{iω})| at the normalised angular frequency ω (rad/sample).
    fn gain(&self, w: f64) -> f64 {
        let (c1, s1, c2, s2) = (w.cos(), w.sin(), (2.0 * w).cos(), (2.0 * w).sin());
        let (nr, ni) = (self.b[0] + self.b[1] * c1 + self.b[2] * c2, -self.b[1] * s1 - self.b[2] * s2);
        let (dr, di) = (1.0 + self.a[0] * c1 + self.a[1] * c2, -self.a[0] * s1 - self.a[1] * s2);
        (nr.hypot(ni)) / (dr.hypot(di))
    }
}

/// The most sections a filter has (order 8).
const MAX_SECTIONS: usize = 4;

/// A digital low-pass filter as a cascade of second-order sections (and one
/// first-order section for odd orders), from [`butterworth`] or
/// [`butterworth_zero_phase`].
#[derive(Clone, Debug, PartialEq)]
pub struct SosFilter {
    sections: Vec<Section>,
    order: usize,
    cutoff_hz: f64,
    design_cutoff_hz: f64,
    sample_rate_hz: f64,
}

impl SosFilter {
    /// The sections, in the order they run (⌈order/2⌉ of them).
    pub fn sections(&self) -> &[Section] {
        &self.sections
    }

    /// The filter order N.
    pub fn order(&self) -> usize {
        self.order
    }

    /// The cutoff asked for, Hz.
    pub fn cutoff_hz(&self) -> f64 {
        self.cutoff_hz
    }

    /// The single-pass −3 dB frequency the filter was designed with, Hz:
    /// the requested cutoff, or above it after Winter's correction.
    pub fn design_cutoff_hz(&self) -> f64 {
        self.design_cutoff_hz
    }

    /// The sample rate, Hz.
    pub fn sample_rate_hz(&self) -> f64 {
        self.sample_rate_hz
    }

    /// The single-pass gain |H| at `freq_hz` (a forward-backward pass has
    /// its square).
    pub fn gain(&self, freq_hz: f64) -> f64 {
        let w = 2.0 * PI * freq_hz / self.sample_rate_hz;
        self.sections.iter().map(|s| s.gain(w)).product()
    }

    /// The gain at zero frequency (1 up to rounding).
    pub fn dc_gain(&self) -> f64 {
        self.sections.iter().map(|s| s.dc_gain()).product()
    }

    /// The number of samples over which the filter's slowest transient
    /// decays to 1e-6 of its start: ⌈ln 10⁻⁶ / ln r⌉ for the largest pole
    /// radius r, and at least 3 (N + 1).
    pub fn transient_len(&self) -> usize {
        let r = self.sections.iter().map(Section::pole_radius).fold(0.0, f64::max);
        let n = if r > 0.0 && r < 1.0 { (1e-6f64.ln() / r.ln()).ceil() } else { 0.0 };
        // a pole radius within 1e-9 of 1 would ask for ~1e10 samples; the signal's length caps it anyway
        (n.min(1e9) as usize).max(3 * (self.order + 1))
    }

    /// The padding [`filtfilt`] uses for a signal of `len` samples:
    /// [`transient_len`](Self::transient_len), at most `len − 1`.
    pub fn default_pad_len(&self, len: usize) -> usize {
        self.transient_len().min(len.saturating_sub(1))
    }

    /// One causal pass with zero initial state (x and y zero before the
    /// first sample). Errors if `signal` has a non-finite entry.
    pub fn apply(&self, signal: &[f64]) -> Result<Vec<f64>, MotionError> {
        check_finite("signal", signal)?;
        let mut y = signal.to_vec();
        self.run(&mut y, false);
        Ok(y)
    }

    /// One causal pass in place, with zero initial state or, if
    /// `steady_start`, every section starting in the steady state of a
    /// constant input equal to `x[0]`. Allocates nothing.
    pub fn apply_in_place(&self, x: &mut [f64], steady_start: bool) {
        self.run(x, steady_start);
    }

    fn run(&self, x: &mut [f64], steady_start: bool) {
        let mut z = [[0.0f64; 2]; MAX_SECTIONS];
        if steady_start && !x.is_empty() {
            let mut u = x[0];
            for (s, zs) in self.sections.iter().zip(z.iter_mut()) {
                let g = s.dc_gain();
                *zs = [(g - s.b[0]) * u, (s.b[2] - s.a[1] * g) * u];
                u *= g;
            }
        }
        for v in x.iter_mut() {
            let mut u = *v;
            for (s, zs) in self.sections.iter().zip(z.iter_mut()) {
                let y = s.b[0] * u + zs[0];
                zs[0] = s.b[1] * u - s.a[0] * y + zs[1];
                zs[1] = s.b[2] * u - s.a[1] * y;
                u = y;
            }
            *v = u;
        }
    }
}

/// The digital low-pass Butterworth filter of `order` 1..=8 with its −3 dB
/// point at `cutoff_hz` for samples at `sample_rate_hz` (bilinear transform
/// with pre-warping, W = tan(π f_c/f_s)). Errors unless
/// 0 < cutoff_hz < sample_rate_hz / 2.
///
/// ```
/// let f = humdyn::motion::butterworth(4, 6.0, 60.0).unwrap();
/// assert!((f.gain(6.0) - 0.5f64.sqrt()).abs() < 1e-12);
/// ```
pub fn butterworth(order: usize, cutoff_hz: f64, sample_rate_hz: f64) -> Result<SosFilter, MotionError> {
    design(order, cutoff_hz, sample_rate_hz, false)
}

/// The Butterworth filter meant for [`filtfilt`]: with `correct_cutoff`, its
/// pre-warped cutoff is divided by Winter's C = (√2 − 1)^{1/(2·order)}, so
/// that the forward-backward −3 dB point (|H|² = 1/2) lands exactly at
/// `cutoff_hz`; without, it is [`butterworth`] (the two passes then have
/// their −3 dB point below `cutoff_hz`). The same errors as [`butterworth`].
pub fn butterworth_zero_phase(
    order: usize,
    cutoff_hz: f64,
    sample_rate_hz: f64,
    correct_cutoff: bool,
) -> Result<SosFilter, MotionError> {
    design(order, cutoff_hz, sample_rate_hz, correct_cutoff)
}

fn design(order: usize, cutoff_hz: f64, sample_rate_hz: f64, correct: bool) -> Result<SosFilter, MotionError> {
    if !(1..=8).contains(&order) {
        return Err(MotionError::OutOfRange {
            argument: "order",
            value: order as f64,
            expected: "an integer from 1 to 8".into(),
        });
    }
    if !(sample_rate_hz.is_finite() && sample_rate_hz > 0.0) {
        return Err(MotionError::OutOfRange {
            argument: "sample_rate_hz",
            value: sample_rate_hz,
            expected: "a finite positive number".into(),
        });
    }
    let nyquist = 0.5 * sample_rate_hz;
    if !(cutoff_hz > 0.0 && cutoff_hz < nyquist) {
        return Err(MotionError::OutOfRange {
            argument: "cutoff_hz",
            value: cutoff_hz,
            expected: format!("0 < cutoff_hz < {nyquist} Hz (half of sample_rate_hz)"),
        });
    }
    let n = order as f64;
    let mut w = (PI * cutoff_hz / sample_rate_hz).tan();
    if correct {
        w /= (2f64.sqrt() - 1.0).powf(1.0 / (2.0 * n));
    }
    let w2 = w * w;
    let mut sections = Vec::with_capacity(order.div_ceil(2));
    if order % 2 == 1 {
        let a0 = 1.0 + w;
        sections.push(Section { b: [w / a0, w / a0, 0.0], a: [(w - 1.0) / a0, 0.0] });
    }
    for k in 0..order / 2 {
        let zeta = ((2 * k + 1) as f64 * PI / (2.0 * n)).sin();
        let a0 = 1.0 + 2.0 * zeta * w + w2;
        let b0 = w2 / a0;
        sections.push(Section { b: [b0, 2.0 * b0, b0], a: [(2.0 * w2 - 2.0) / a0, (1.0 - 2.0 * zeta * w + w2) / a0] });
    }
    Ok(SosFilter { sections, order, cutoff_hz, design_cutoff_hz: sample_rate_hz / PI * w.atan(), sample_rate_hz })
}

/// Zero-lag forward-backward filtering with the default padding
/// ([`SosFilter::default_pad_len`]): odd padding at both ends, each pass
/// starting in the steady state of its first sample, padding removed.
/// Returns one value per sample. Errors if `signal` is empty or has a
/// non-finite entry.
pub fn filtfilt(filter: &SosFilter, signal: &[f64]) -> Result<Vec<f64>, MotionError> {
    filtfilt_padded(filter, signal, filter.default_pad_len(signal.len()))
}

/// [`filtfilt`] with `pad_len` samples of odd padding at each end
/// (`pad_len` < the signal's length).
pub fn filtfilt_padded(filter: &SosFilter, signal: &[f64], pad_len: usize) -> Result<Vec<f64>, MotionError> {
    if signal.is_empty() {
        return Err(MotionError::TooShort { argument: "signal", min: 1, found: 0 });
    }
    check_finite("signal", signal)?;
    let n = signal.len();
    if pad_len >= n {
        return Err(MotionError::OutOfRange {
            argument: "pad_len",
            value: pad_len as f64,
            expected: format!("fewer than the signal's {n} samples"),
        });
    }
    let mut x = Vec::with_capacity(n + 2 * pad_len);
    odd_extend(signal, pad_len, &mut x);
    filter.run(&mut x, true);
    x.reverse();
    filter.run(&mut x, true);
    x.reverse();
    x.drain(..pad_len);
    x.truncate(n);
    Ok(x)
}

/// Appends `y` extended by `n` reflected-and-negated samples at each end.
fn odd_extend(y: &[f64], n: usize, out: &mut Vec<f64>) {
    let last = y.len() - 1;
    out.extend((1..=n).rev().map(|k| 2.0 * y[0] - y[k]));
    out.extend_from_slice(y);
    out.extend((1..=n).map(|k| 2.0 * y[last] - y[last - k]));
}

/// Checks OpenSim's filter arguments; returns its coefficients
/// (b0, b1, b2, b3) and (a1, a2, a3).
fn opensim_coefficients(dt: f64, cutoff_hz: f64, signal: &[f64]) -> Result<([f64; 4], [f64; 3]), MotionError> {
    if !(dt.is_finite() && dt > 0.0) {
        return Err(MotionError::OutOfRange {
            argument: "dt",
            value: dt,
            expected: "a finite positive step, s".into(),
        });
    }
    if !(cutoff_hz > 0.0 && cutoff_hz < 0.5 / dt) {
        return Err(MotionError::OutOfRange {
            argument: "cutoff_hz",
            value: cutoff_hz,
            expected: format!("0 < cutoff_hz < {} Hz (0.5/dt)", 0.5 / dt),
        });
    }
    if signal.len() < 4 {
        return Err(MotionError::TooShort { argument: "signal", min: 4, found: signal.len() });
    }
    check_finite("signal", signal)?;
    let fc = cutoff_hz;
    let wc = 2.0 * PI * fc;
    let wa = (wc * dt / 2.0).tan();
    let wa2 = wa * wa;
    let wa3 = wa2 * wa;
    let denom = 1.0 + 2.0 * wa + 2.0 * wa2 + wa3;
    let a1 = (-3.0 - 2.0 * wa + 2.0 * wa2 + 3.0 * wa3) / denom;
    let a2 = (3.0 - 2.0 * wa - 2.0 * wa2 + 3.0 * wa3) / denom;
    let a3 = (-1.0 + 2.0 * wa - 2.0 * wa2 + wa3) / denom;
    let b0 = wa3 / denom;
    let b1 = 3.0 * wa3 / denom;
    let b2 = b1;
    let b3 = b0;
    Ok(([b0, b1, b2, b3], [a1, a2, a3]))
}

/// One causal pass of OpenSim's 3rd-order filter, zero history.
fn opensim_pass(b: &[f64; 4], a: &[f64; 3], x: &[f64]) -> Vec<f64> {
    let [b0, b1, b2, b3] = *b;
    let [a1, a2, a3] = *a;
    let mut y = vec![0.0; x.len()];
    y[0] = b0 * x[0];
    y[1] = b0 * x[1] + b1 * x[0] - a1 * y[0];
    y[2] = b0 * x[2] + b1 * x[1] + b2 * x[0] - a1 * y[1] - a2 * y[0];
    for i in 3..x.len() {
        y[i] =
            b0 * x[i] + b1 * x[i - 1] + b2 * x[i - 2] + b3 * x[i - 3] - a1 * y[i - 1] - a2 * y[i - 2] - a3 * y[i - 3];
    }
    y
}

/// OpenSim's low-pass filter of coordinates: the 3rd-order Butterworth
/// (pre-warped bilinear transform, W = tan(2π f_c dt / 2)) run forward,
/// then backward over the reversed result, each pass with zero initial
/// history, in the reference implementation's exact order of operations.
/// `dt` is the (uniform) sample step, s. Errors unless dt > 0,
/// 0 < cutoff_hz < 0.5/dt, `signal` has at least 4 samples and all are
/// finite. Pad the signal first ([`pad_odd`]) to keep the zero history
/// from pulling the ends towards zero.
pub fn lowpass_iir_opensim(dt: f64, cutoff_hz: f64, signal: &[f64]) -> Result<Vec<f64>, MotionError> {
    let (b, a) = opensim_coefficients(dt, cutoff_hz, signal)?;
    let mut y = opensim_pass(&b, &a, signal);
    y.reverse();
    let mut y = opensim_pass(&b, &a, &y);
    y.reverse();
    Ok(y)
}

/// One causal (forward) pass of [`lowpass_iir_opensim`]'s filter, with the
/// same checks: equal, up to rounding, to [`butterworth`]`(3, cutoff_hz,
/// 1/dt)` applied with zero initial state.
pub fn lowpass_iir_opensim_pass(dt: f64, cutoff_hz: f64, signal: &[f64]) -> Result<Vec<f64>, MotionError> {
    let (b, a) = opensim_coefficients(dt, cutoff_hz, signal)?;
    Ok(opensim_pass(&b, &a, signal))
}

/// Pads a sampled signal with `n` samples at each end, reflected and
/// negated about the end samples: t_{−k} = 2 t_0 − t_k, y_{−k} = 2 y_0 − y_k
/// for k = n..1 before the start, and likewise about the last sample after
/// the end. Returns (times, values), each of length len + 2n. `times` must
/// be finite and strictly increasing, `values` finite with one per time,
/// and n < len.
pub fn pad_odd(times: &[f64], values: &[f64], n: usize) -> Result<(Vec<f64>, Vec<f64>), MotionError> {
    check_times("times", times, 1)?;
    check_len("values", values.len(), times.len(), "one per time")?;
    check_finite("values", values)?;
    if n >= times.len() {
        return Err(MotionError::OutOfRange {
            argument: "n",
            value: n as f64,
            expected: format!("fewer than the {} samples", times.len()),
        });
    }
    let (mut t, mut y) = (Vec::with_capacity(times.len() + 2 * n), Vec::with_capacity(times.len() + 2 * n));
    odd_extend(times, n, &mut t);
    odd_extend(values, n, &mut y);
    Ok((t, y))
}

/// The smallest step t_{i+1} − t_i, s. Errors if `times` has fewer than two
/// entries or is not finite and strictly increasing.
pub fn min_step(times: &[f64]) -> Result<f64, MotionError> {
    check_times("times", times, 2)?;
    Ok(times.windows(2).map(|w| w[1] - w[0]).fold(f64::INFINITY, f64::min))
}

/// The most samples [`resample`] produces.
const MAX_RESAMPLED: f64 = 1e8;

/// Resamples on the uniform grid t_0 + k·dt, k = 0, 1, ... while
/// t ≤ t_last + 1e-9·dt, by the natural quintic spline through the samples
/// ([`QuinticSpline`]). Returns (grid times, values). `times` finite and
/// strictly increasing with at least 3 entries, `values` finite with one
/// per time, `dt` finite and positive, and at most 10⁸ grid points.
pub fn resample(times: &[f64], values: &[f64], dt: f64) -> Result<(Vec<f64>, Vec<f64>), MotionError> {
    check_times("times", times, 3)?;
    check_len("values", values.len(), times.len(), "one per time")?;
    check_finite("values", values)?;
    let (t0, tn) = (times[0], times[times.len() - 1]);
    let count = (tn - t0) / dt + 1.0;
    if !(dt.is_finite() && dt > 0.0 && count <= MAX_RESAMPLED) {
        return Err(MotionError::OutOfRange {
            argument: "dt",
            value: dt,
            expected: format!("a finite positive step giving at most 1e8 samples over {} s", tn - t0),
        });
    }
    let spline = QuinticSpline::new(times, values)?;
    let limit = tn + 1e-9 * dt;
    let mut k = count.floor() as usize + 1;
    while k > 1 && t0 + (k - 1) as f64 * dt > limit {
        k -= 1;
    }
    while t0 + k as f64 * dt <= limit {
        k += 1;
    }
    let grid: Vec<f64> = (0..k).map(|i| t0 + i as f64 * dt).collect();
    let y = grid.iter().map(|&t| spline.value(t)).collect();
    Ok((grid, y))
}

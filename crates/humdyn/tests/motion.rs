//! Prescribed motion: splines (interpolation, continuity, end conditions,
//! accuracy, exactness on low-degree polynomials, 100 000 points), filters
//! (Butterworth responses, zero-lag filtering, OpenSim's filter and padding,
//! resampling), key frames and the gait pattern, errors on bad input, and
//! allocation-free evaluation.

// Index loops over knots and coordinates read like the formulas they check.
#![allow(clippy::needless_range_loop)]

use humdyn::motion::{ANKLE_DORSIFLEXION_LANDMARKS, GAIT_COORDINATES, HIP_FLEXION_LANDMARKS, KNEE_FLEXION_LANDMARKS};
use humdyn::motion::{
    CubicEnd, CubicSpline, GaitParameters, GaitPattern, KeyFrameMotion, KeyFrames, MotionError, QuinticSpline,
    butterworth, butterworth_zero_phase, filtfilt, filtfilt_padded, lowpass_iir_opensim, lowpass_iir_opensim_pass,
    min_step, pad_odd, resample,
};
use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;
use std::f64::consts::PI;
use std::time::Instant;

// ---------------------------------------------------------------- helpers

struct CountingAllocator;

thread_local! {
    /// Allocations made by this thread (tests run on parallel threads).
    static ALLOCATED: Cell<usize> = const { Cell::new(0) };
}

unsafe impl GlobalAlloc for CountingAllocator {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCATED.with(|c| c.set(c.get() + 1));
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        ALLOCATED.with(|c| c.set(c.get() + 1));
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static ALLOCATOR: CountingAllocator = CountingAllocator;

fn allocations(f: impl FnOnce()) -> usize {
    let before = ALLOCATED.with(Cell::get);
    f();
    ALLOCATED.with(Cell::get) - before
}

/// A small deterministic generator of uniform numbers in [0, 1).
struct Lcg(u64);

impl Lcg {
    fn next(&mut self) -> f64 {
        self.0 = self.0.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// Strictly increasing, unevenly spaced times: steps between 0.5 h and 1.5 h.
fn uneven_times(n: usize, h: f64, seed: u64) -> Vec<f64> {
    let mut r = Lcg(seed);
    let mut t = vec![0.3];
    for _ in 1..n {
        let last = *t.last().unwrap();
        t.push(last + h * (0.5 + r.next()));
    }
    t
}

/// Least-squares fit of `y[i] ≈ α sin(ω t_i + φ) + β cos(ω t_i + φ)` over
/// `range`; returns (gain, phase lead) = (hypot(α, β), atan2(β, α)).
fn sine_fit(t: &[f64], y: &[f64], w: f64, phi: f64, range: std::ops::Range<usize>) -> (f64, f64) {
    let (mut ss, mut sc, mut cc, mut ys, mut yc) = (0.0, 0.0, 0.0, 0.0, 0.0);
    for i in range {
        let (s, c) = (w * t[i] + phi).sin_cos();
        ss += s * s;
        sc += s * c;
        cc += c * c;
        ys += y[i] * s;
        yc += y[i] * c;
    }
    let det = ss * cc - sc * sc;
    let alpha = (ys * cc - yc * sc) / det;
    let beta = (yc * ss - ys * sc) / det;
    (alpha.hypot(beta), beta.atan2(alpha))
}

fn max_abs_diff(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| (x - y).abs()).fold(0.0, f64::max)
}

/// The Butterworth's analytic single-pass power gain |H|² at f.
fn butterworth_power(order: usize, fc: f64, fs: f64, f: f64) -> f64 {
    let r = (PI * f / fs).tan() / (PI * fc / fs).tan();
    1.0 / (1.0 + r.powi(2 * order as i32))
}

// ---------------------------------------------------------------- cubic spline

#[test]
fn natural_cubic_interpolates_is_c2_and_extends_linearly() {
    let t = uneven_times(40, 0.1, 1);
    let y: Vec<f64> = t.iter().map(|&t| (2.0 * t).sin() + 0.3 * t * t).collect();
    let s = CubicSpline::new(&t, &y, CubicEnd::Natural).unwrap();
    let n = t.len();
    for i in 0..n {
        assert!((s.value(t[i]) - y[i]).abs() < 1e-14 * (1.0 + y[i].abs()), "knot {i}");
    }
    // natural ends
    assert_eq!(s.second_derivatives()[0], 0.0);
    assert_eq!(s.second_derivatives()[n - 1], 0.0);
    // C² at the interior knots: one-sided limits agree
    let eps = 1e-9;
    for i in 1..n - 1 {
        let (l, r) = (s.eval(t[i] - eps), s.eval(t[i] + eps));
        assert!((l[0] - r[0]).abs() < 1e-8 && (l[1] - r[1]).abs() < 1e-7 && (l[2] - r[2]).abs() < 1e-6, "knot {i}");
    }
    // linear continuation: value and slope continuous, no curvature
    let (t0, tn) = (t[0], t[n - 1]);
    let [y0, d0, _] = s.eval(t0);
    let [yn, dn, _] = s.eval(tn);
    for dt in [0.01, 0.5, 3.0] {
        assert!((s.value(t0 - dt) - (y0 - d0 * dt)).abs() < 1e-13);
        assert!((s.value(tn + dt) - (yn + dn * dt)).abs() < 1e-12);
        assert_eq!(s.derivative(t0 - dt), d0);
        assert_eq!(s.derivative(tn + dt), dn);
        assert_eq!(s.second_derivative(t0 - dt), 0.0);
        assert_eq!(s.second_derivative(tn + dt), 0.0);
    }
    // the third derivative is the jump of the piecewise-linear y″
    let i = 7;
    let expect = (s.second_derivatives()[i + 1] - s.second_derivatives()[i]) / (t[i + 1] - t[i]);
    assert!((s.third_derivative(0.5 * (t[i] + t[i + 1])) - expect).abs() < 1e-12);
}

#[test]
fn natural_cubic_reproduces_straight_lines_and_two_points() {
    let t = uneven_times(25, 0.2, 2);
    let y: Vec<f64> = t.iter().map(|&t| 1.5 - 0.7 * t).collect();
    let s = CubicSpline::new(&t, &y, CubicEnd::Natural).unwrap();
    for k in 0..200 {
        let x = -1.0 + 0.04 * k as f64;
        let [v, d, a] = s.eval(x);
        assert!((v - (1.5 - 0.7 * x)).abs() < 1e-13 && (d + 0.7).abs() < 1e-12 && a.abs() < 1e-11, "t = {x}");
    }
    let two = CubicSpline::new(&[1.0, 3.0], &[2.0, 6.0], CubicEnd::Natural).unwrap();
    assert_eq!(two.eval(2.0), [4.0, 2.0, 0.0]);
    assert_eq!(two.value(4.0), 8.0);
}

#[test]
fn natural_cubic_converges_on_a_smooth_function() {
    // 1 Hz sine at 60 Hz: interior errors O(h⁴), O(h³), O(h²)
    let t: Vec<f64> = (0..121).map(|i| i as f64 / 60.0).collect();
    let w = 2.0 * PI;
    let y: Vec<f64> = t.iter().map(|&t| (w * t).sin()).collect();
    let s = CubicSpline::new(&t, &y, CubicEnd::Natural).unwrap();
    let (mut e0, mut e1, mut e2) = (0.0f64, 0.0f64, 0.0f64);
    for k in 0..=600 {
        let x = 0.5 + k as f64 / 600.0;
        let [v, d, a] = s.eval(x);
        e0 = e0.max((v - (w * x).sin()).abs());
        e1 = e1.max((d - w * (w * x).cos()).abs() / w);
        e2 = e2.max((a + w * w * (w * x).sin()).abs() / (w * w));
    }
    println!("natural cubic, 1 Hz sine at 60 Hz: errors {e0:.1e}, {e1:.1e}, {e2:.1e} (value, d/ω, d²/ω²)");
    assert!(e0 < 2e-6 && e1 < 1e-4 && e2 < 2e-3, "{e0:e} {e1:e} {e2:e}");
}

#[test]
fn periodic_cubic_is_c2_across_the_wrap_and_wraps_time() {
    let t = uneven_times(30, 0.05, 3);
    let t0 = t[0];
    let period = *t.last().unwrap() - t0;
    let w = 2.0 * PI / period;
    let mut y: Vec<f64> = t.iter().map(|&t| (w * (t - t0)).sin() + 0.5 * (2.0 * w * (t - t0)).cos()).collect();
    let n = t.len();
    y[n - 1] = y[0] * (1.0 + 1e-14); // within tolerance
    let s = CubicSpline::new(&t, &y, CubicEnd::Periodic).unwrap();
    assert_eq!(s.period(), Some(period));
    let (a, b) = (s.eval(t[0]), s.eval(t[n - 1]));
    for k in 0..3 {
        assert!((a[k] - b[k]).abs() < 1e-12 * (1.0 + a[k].abs()), "derivative {k}: {} vs {}", a[k], b[k]);
    }
    // one-sided limits across the wrap
    let eps = 1e-9;
    let (l, r) = (s.eval(t[n - 1] - eps), s.eval(t[0] + eps));
    assert!((l[1] - r[1]).abs() < 1e-6 && (l[2] - r[2]).abs() < 1e-5);
    for x in [-2.3, -0.01, 0.37, 1.9, 5.55] {
        let e = s.eval(x);
        for m in [-3.0, -1.0, 1.0, 2.0, 7.0] {
            let f = s.eval(x + m * period);
            for k in 0..3 {
                assert!((e[k] - f[k]).abs() < 1e-9 * (1.0 + e[k].abs()), "t = {x} + {m} periods, derivative {k}");
            }
        }
    }
    // accuracy against the function
    let (mut e0, mut e1) = (0.0f64, 0.0f64);
    for k in 0..500 {
        let x = t0 + period * k as f64 / 500.0;
        let ph = w * (x - t0);
        e0 = e0.max((s.value(x) - (ph.sin() + 0.5 * (2.0 * ph).cos())).abs());
        e1 = e1.max((s.derivative(x) - w * (ph.cos() - (2.0 * ph).sin())).abs() / w);
    }
    println!("periodic cubic, 30 uneven points per period: errors {e0:.1e}, {e1:.1e}");
    assert!(e0 < 1e-3 && e1 < 2e-2, "{e0:e} {e1:e}");
    // small cases: 2 points give a constant, 3 points a smooth closed curve
    let c = CubicSpline::new(&[0.0, 1.0], &[4.0, 4.0], CubicEnd::Periodic).unwrap();
    assert_eq!(c.eval(0.3), [4.0, 0.0, 0.0]);
    let c3 = CubicSpline::new(&[0.0, 1.0, 3.0], &[0.0, 1.0, 0.0], CubicEnd::Periodic).unwrap();
    let (a, b) = (c3.eval(0.0), c3.eval(3.0));
    assert!((a[1] - b[1]).abs() < 1e-12 && (a[2] - b[2]).abs() < 1e-12);
    assert!((c3.value(1.0) - 1.0).abs() < 1e-15);
}

#[test]
fn cubic_spline_rejects_bad_input() {
    let e = CubicSpline::new(&[0.0], &[1.0], CubicEnd::Natural).unwrap_err();
    assert_eq!(e, MotionError::TooShort { argument: "t", min: 2, found: 1 });
    let e = CubicSpline::new(&[0.0, 1.0, 1.0], &[1.0, 2.0, 3.0], CubicEnd::Natural).unwrap_err();
    assert_eq!(e, MotionError::NotIncreasing { argument: "t", index: 2, previous: 1.0, value: 1.0 });
    assert!(e.to_string().contains("strictly increasing"), "{e}");
    let e = CubicSpline::new(&[0.0, 1.0], &[1.0, f64::NAN], CubicEnd::Natural).unwrap_err();
    assert!(matches!(e, MotionError::NotFinite { argument: "y", index: 1, .. }));
    let e = CubicSpline::new(&[0.0, f64::INFINITY], &[1.0, 2.0], CubicEnd::Natural).unwrap_err();
    assert!(matches!(e, MotionError::NotFinite { argument: "t", index: 1, .. }));
    let e = CubicSpline::new(&[0.0, 1.0], &[1.0], CubicEnd::Natural).unwrap_err();
    assert_eq!(e, MotionError::Length { argument: "y", expected: 2, what: "one per time", found: 1 });
    let e = CubicSpline::new(&[0.0, 1.0, 2.0], &[1.0, 0.0, 1.001], CubicEnd::Periodic).unwrap_err();
    assert_eq!(e, MotionError::NotPeriodic { argument: "y", first: 1.0, last: 1.001 });
    // NaN time in evaluation: NaN out, no panic
    let s = CubicSpline::new(&[0.0, 1.0, 2.0], &[1.0, 0.0, 1.0], CubicEnd::Periodic).unwrap();
    assert!(s.value(f64::NAN).is_nan());
}

// ---------------------------------------------------------------- quintic spline

#[test]
fn quintic_reproduces_quadratics_everywhere() {
    let t = uneven_times(57, 1.0 / 60.0, 4);
    let f = |x: f64| [2.0 - 1.3 * x + 4.1 * x * x, -1.3 + 8.2 * x, 8.2];
    let y: Vec<f64> = t.iter().map(|&x| f(x)[0]).collect();
    let s = QuinticSpline::new(&t, &y).unwrap();
    let (a, b) = (t[0] - 0.5, t[t.len() - 1] + 0.5);
    let mut worst = [0.0f64; 3];
    for k in 0..=1000 {
        let x = a + (b - a) * k as f64 / 1000.0;
        let (e, g) = (s.eval(x), f(x));
        for j in 0..3 {
            worst[j] = worst[j].max((e[j] - g[j]).abs() / (1.0 + g[j].abs()));
        }
        assert!(s.third_derivative(x).abs() < 1e-4, "t = {x}: y‴ = {}", s.third_derivative(x));
    }
    println!("quintic on a quadratic: relative errors {worst:?}");
    assert!(worst[0] < 2e-12 && worst[1] < 1e-11 && worst[2] < 1e-9, "{worst:?}");
    // three points: the interpolating parabola
    let p = QuinticSpline::new(&[0.0, 1.0, 3.0], &[1.0, 0.0, 4.0]).unwrap();
    // the parabola through (0,1), (1,0), (3,4): (x − 1)²
    for x in [-1.0, 0.5, 2.0, 4.0] {
        let g = (x - 1.0) * (x - 1.0);
        assert!(
            (p.value(x) - g).abs() < 1e-13 && (p.second_derivative(x) - 2.0).abs() < 1e-12,
            "t = {x}: {:?} vs {g}",
            p.eval(x)
        );
    }
}

#[test]
fn quintic_interpolates_is_c4_and_natural() {
    let t = uneven_times(80, 0.01, 5);
    let mut r = Lcg(9);
    let y: Vec<f64> = (0..t.len()).map(|_| r.next() * 2.0 - 1.0).collect();
    let s = QuinticSpline::new(&t, &y).unwrap();
    let n = t.len();
    for i in 0..n {
        assert!((s.value(t[i]) - y[i]).abs() < 1e-12, "knot {i}");
    }
    // one-sided derivatives 0..4 at the interior knots, scaled by h^k
    let mut worst = [0.0f64; 5];
    for i in 1..n - 1 {
        let l = s.piece_derivatives(i - 1, t[i]).unwrap();
        let rr = s.piece_derivatives(i, t[i]).unwrap();
        let h = t[i + 1] - t[i];
        for k in 0..5 {
            let scale = h.powi(k as i32);
            worst[k] = worst[k].max((l[k] - rr[k]).abs() * scale);
        }
    }
    println!("quintic jumps at the knots × h^k, k = 0..4: {worst:?}");
    assert!(worst.iter().all(|&e| e < 1e-9), "jumps × h^k: {worst:?}");
    assert!(s.piece_derivatives(n - 1, 0.0).is_none());
    // natural ends: y‴ = y⁗ = 0
    let a = s.piece_derivatives(0, t[0]).unwrap();
    let b = s.piece_derivatives(n - 2, t[n - 1]).unwrap();
    let h0 = t[1] - t[0];
    let hn = t[n - 1] - t[n - 2];
    assert!(a[3].abs() * h0.powi(3) < 1e-10 && a[4].abs() * h0.powi(4) < 1e-10, "{a:?}");
    assert!(b[3].abs() * hn.powi(3) < 1e-10 && b[4].abs() * hn.powi(4) < 1e-10, "{b:?}");
    // outside: the quadratic with the end value, slope and curvature
    for dt in [0.001, 0.1, 1.0] {
        let g = a[0] - a[1] * dt + 0.5 * a[2] * dt * dt;
        assert!((s.value(t[0] - dt) - g).abs() < 1e-9 * (1.0 + g.abs()));
        assert_eq!(s.second_derivative(t[0] - dt), a[2]);
        let g = b[0] + b[1] * dt + 0.5 * b[2] * dt * dt;
        assert!((s.value(t[n - 1] + dt) - g).abs() < 1e-9 * (1.0 + g.abs()));
        assert_eq!(s.derivatives(t[n - 1] + dt)[3], 0.0);
    }
}

#[test]
fn quintic_differentiates_a_sine_sampled_at_60_hz() {
    let t: Vec<f64> = (0..=180).map(|i| i as f64 / 60.0).collect();
    let w = 2.0 * PI * 1.5;
    let y: Vec<f64> = t.iter().map(|&t| (w * t).sin()).collect();
    let s = QuinticSpline::new(&t, &y).unwrap();
    let (mut e0, mut e1, mut e2) = (0.0f64, 0.0f64, 0.0f64);
    for k in 0..=1000 {
        let x = 0.5 + 2.0 * k as f64 / 1000.0; // interior: away from the natural ends
        let [v, d, a] = s.eval(x);
        e0 = e0.max((v - (w * x).sin()).abs());
        e1 = e1.max((d - w * (w * x).cos()).abs() / w);
        e2 = e2.max((a + w * w * (w * x).sin()).abs() / (w * w));
    }
    println!("quintic, 1.5 Hz sine at 60 Hz: errors {e0:.1e}, {e1:.1e}, {e2:.1e} (value, d/ω, d²/ω²)");
    assert!(e0 < 1e-8 && e1 < 1e-7 && e2 < 2e-6, "relative errors {e0:e} {e1:e} {e2:e}");
}

#[test]
fn quintic_rejects_bad_input() {
    let e = QuinticSpline::new(&[0.0, 1.0], &[0.0, 1.0]).unwrap_err();
    assert_eq!(e, MotionError::TooShort { argument: "t", min: 3, found: 2 });
    let e = QuinticSpline::new(&[0.0, 2.0, 1.0], &[0.0, 1.0, 2.0]).unwrap_err();
    assert!(matches!(e, MotionError::NotIncreasing { argument: "t", index: 2, .. }));
    let e = QuinticSpline::new(&[0.0, 1.0, 2.0], &[0.0, f64::NAN, 2.0]).unwrap_err();
    assert!(matches!(e, MotionError::NotFinite { argument: "y", index: 1, .. }));
    let e = QuinticSpline::new(&[0.0, 1.0, 2.0], &[0.0, 1.0]).unwrap_err();
    assert!(matches!(e, MotionError::Length { argument: "y", expected: 3, found: 2, .. }));
}

#[test]
fn splines_handle_100_000_points_quickly() {
    let n = 100_000;
    let t = uneven_times(n, 1.0 / 100.0, 6);
    let w = 2.0 * PI * 0.7;
    let y: Vec<f64> = t.iter().map(|&t| (w * t).sin()).collect();
    let start = Instant::now();
    let q = QuinticSpline::new(&t, &y).unwrap();
    let c = CubicSpline::new(&t, &y, CubicEnd::Natural).unwrap();
    let p = CubicSpline::new(&t, &y.iter().map(|v| v - y[0]).collect::<Vec<_>>()[..n - 1], CubicEnd::Natural);
    assert!(p.is_err()); // lengths differ
    let mut yp = y.clone();
    yp[n - 1] = yp[0];
    let cp = CubicSpline::new(&t, &yp, CubicEnd::Periodic).unwrap();
    let built = start.elapsed().as_secs_f64();
    let start = Instant::now();
    let mut err = 0.0f64;
    let mut r = Lcg(11);
    for _ in 0..n {
        // the interior: within a second of the ends, the natural end conditions (y‴ = 0) cost accuracy
        let x = t[0] + 1.0 + r.next() * (t[n - 1] - t[0] - 2.0);
        let [v, d, _] = q.eval(x);
        err = err.max((v - (w * x).sin()).abs()).max((d / w - (w * x).cos()).abs());
        std::hint::black_box(c.eval(x));
        std::hint::black_box(cp.eval(x));
    }
    let evaluated = start.elapsed().as_secs_f64();
    println!(
        "100 000 points: build (quintic + 2 cubics) {built:.3} s, 3 × 100 000 evaluations {evaluated:.3} s, quintic error {err:.1e}"
    );
    assert!(err < 1e-9, "quintic error at 100 000 points: {err:e}");
    assert!(built < 2.0 && evaluated < 2.0, "build {built} s, 3 × 100 000 evaluations {evaluated} s");
}

// ---------------------------------------------------------------- Butterworth

#[test]
fn butterworth_gain_is_one_at_dc_and_one_over_sqrt2_at_cutoff() {
    for order in 1..=8 {
        for (fc, fs) in [(6.0, 60.0), (10.0, 1000.0), (40.0, 100.0)] {
            let f = butterworth(order, fc, fs).unwrap();
            assert_eq!(f.sections().len(), order.div_ceil(2));
            assert!((f.dc_gain() - 1.0).abs() < 1e-12, "order {order}: DC gain {}", f.dc_gain());
            assert!((f.gain(fc) - 0.5f64.sqrt()).abs() < 1e-12, "order {order}: gain at fc {}", f.gain(fc));
            for x in [0.3, 0.8, 1.7, 3.0] {
                let fx = (x * fc).min(0.49 * fs);
                let g2 = f.gain(fx).powi(2);
                let expect = butterworth_power(order, fc, fs, fx);
                assert!((g2 - expect).abs() < 1e-10 * (1.0 + expect), "order {order} f {fx}: {g2} vs {expect}");
            }
        }
    }
}

#[test]
fn butterworth_measured_response_at_cutoff() {
    // a sine at the cutoff, filtered once: steady-state amplitude 1/√2
    let (fc, fs) = (6.0, 60.0);
    let t: Vec<f64> = (0..3000).map(|i| i as f64 / fs).collect();
    let x: Vec<f64> = t.iter().map(|&t| (2.0 * PI * fc * t + 0.3).sin()).collect();
    for order in [2, 3, 4] {
        let y = butterworth(order, fc, fs).unwrap().apply(&x).unwrap();
        let (g, _) = sine_fit(&t, &y, 2.0 * PI * fc, 0.3, 500..3000);
        println!("order {order}: measured single-pass gain at the cutoff {g:.12} (1/√2 = {:.12})", 0.5f64.sqrt());
        assert!((g - 0.5f64.sqrt()).abs() < 1e-9, "order {order}: measured gain {g}");
    }
}

#[test]
fn butterworth_rejects_bad_design() {
    for (order, fc, fs) in [(4, 0.0, 60.0), (4, 30.0, 60.0), (4, -1.0, 60.0), (4, f64::NAN, 60.0), (0, 6.0, 60.0)] {
        let e = butterworth(order, fc, fs).unwrap_err();
        let arg = if order == 0 { "order" } else { "cutoff_hz" };
        assert!(matches!(e, MotionError::OutOfRange { argument, .. } if argument == arg), "{e}");
    }
    assert!(butterworth(9, 6.0, 60.0).is_err());
    assert!(butterworth(2, 6.0, 0.0).is_err());
    let e = butterworth(4, 31.0, 60.0).unwrap_err().to_string();
    assert!(e.contains("cutoff_hz") && e.contains("31") && e.contains("30"), "{e}");
}

// ---------------------------------------------------------------- forward-backward filtering

#[test]
fn filtfilt_keeps_constants_and_ramps() {
    let f = butterworth(4, 6.0, 60.0).unwrap();
    let c = vec![3.7; 200];
    let y = filtfilt(&f, &c).unwrap();
    assert_eq!(y.len(), c.len());
    assert!(max_abs_diff(&y, &c) < 1e-12, "constant: {:e}", max_abs_diff(&y, &c));
    let ramp: Vec<f64> = (0..200).map(|i| -1.0 + 0.05 * i as f64).collect();
    let y = filtfilt(&f, &ramp).unwrap();
    let e = max_abs_diff(&y, &ramp);
    println!("filtfilt ramp error {e:e}");
    // the ramp rises 10 over the signal; its filtered version stays within 1e-6 of it
    assert!(e < 1e-6, "ramp error {e:e}");
    // a short signal: padding limited by its length
    let y = filtfilt(&f, &[1.0, 2.0, 3.0]).unwrap();
    assert!(y.len() == 3 && y.iter().all(|v| v.is_finite()), "{y:?}");
    assert!((filtfilt(&f, &[5.0]).unwrap()[0] - 5.0).abs() < 1e-12);
}

#[test]
fn filtfilt_passes_1_hz_without_lag_and_attenuates_20_hz_as_h_squared() {
    let (fc, fs) = (6.0, 60.0);
    let t: Vec<f64> = (0..600).map(|i| i as f64 / fs).collect();
    for order in [2, 4] {
        let f = butterworth(order, fc, fs).unwrap();
        // 1 Hz
        let w = 2.0 * PI;
        let x: Vec<f64> = t.iter().map(|&t| (w * t + 0.4).sin()).collect();
        let y = filtfilt(&f, &x).unwrap();
        let (g, lag) = sine_fit(&t, &y, w, 0.4, 60..540);
        let expect = butterworth_power(order, fc, fs, 1.0);
        assert!((g - expect).abs() < 1e-5, "order {order} 1 Hz: gain {g}, |H|² {expect}");
        assert!(lag.abs() < 1e-5, "order {order} 1 Hz: phase {lag} rad");
        println!("order {order} filtfilt 1 Hz: gain {g:.8} (|H|² {expect:.8}), phase {lag:.1e} rad");
        assert!(max_abs_diff(&y[60..540], &x[60..540]) < 2e-3);
        // 20 Hz
        let w = 2.0 * PI * 20.0;
        let x: Vec<f64> = t.iter().map(|&t| (w * t + 0.4).sin()).collect();
        let y = filtfilt(&f, &x).unwrap();
        let (g, _) = sine_fit(&t, &y, w, 0.4, 60..540);
        let expect = butterworth_power(order, fc, fs, 20.0);
        println!("order {order} filtfilt 20 Hz: gain {g:.6e} (|H|² {expect:.6e})");
        assert!((g - expect).abs() < 1e-3 * expect + 1e-9, "order {order} 20 Hz: gain {g:e}, |H|² {expect:e}");
    }
}

#[test]
fn winter_correction_puts_the_two_pass_cutoff_where_asked() {
    let (fc, fs) = (6.0, 60.0);
    for order in [2, 3, 4] {
        let plain = butterworth_zero_phase(order, fc, fs, false).unwrap();
        // uncorrected, the two passes are −6 dB at the design cutoff
        assert!((plain.gain(fc).powi(2) - 0.5).abs() < 1e-12);
        let f = butterworth_zero_phase(order, fc, fs, true).unwrap();
        assert!((f.gain(fc).powi(2) - 0.5f64.sqrt()).abs() < 1e-12, "order {order}: {}", f.gain(fc).powi(2));
        // the design cutoff moved up by about 1/C
        let c = (2f64.sqrt() - 1.0).powf(1.0 / (2.0 * order as f64));
        assert!(f.design_cutoff_hz() > fc && (f.design_cutoff_hz() - fc / c).abs() < 0.05 * fc);
        // measured on a sine at fc through filtfilt
        let t: Vec<f64> = (0..1200).map(|i| i as f64 / fs).collect();
        let x: Vec<f64> = t.iter().map(|&t| (2.0 * PI * fc * t).sin()).collect();
        let y = filtfilt(&f, &x).unwrap();
        let (g, lag) = sine_fit(&t, &y, 2.0 * PI * fc, 0.0, 100..1100);
        println!(
            "order {order} corrected: design cutoff {:.4} Hz, measured two-pass gain at 6 Hz {g:.9}, phase {lag:.1e}",
            f.design_cutoff_hz()
        );
        assert!((g - 0.5f64.sqrt()).abs() < 1e-6 && lag.abs() < 1e-6, "order {order}: {g} {lag}");
    }
}

#[test]
fn filtfilt_rejects_bad_signals() {
    let f = butterworth(2, 6.0, 60.0).unwrap();
    assert_eq!(filtfilt(&f, &[]).unwrap_err(), MotionError::TooShort { argument: "signal", min: 1, found: 0 });
    assert!(matches!(filtfilt(&f, &[0.0, f64::NAN]).unwrap_err(), MotionError::NotFinite { index: 1, .. }));
    assert!(matches!(
        filtfilt_padded(&f, &[0.0, 1.0, 2.0], 3).unwrap_err(),
        MotionError::OutOfRange { argument: "pad_len", .. }
    ));
    // the padding lets the slowest transient decay to 1e-6, capped by the signal's length
    for (order, fs) in [(2, 60.0), (4, 60.0), (4, 1000.0), (3, 100.0)] {
        let f = butterworth(order, 6.0, fs).unwrap();
        let r = f.sections().iter().map(|s| s.pole_radius()).fold(0.0, f64::max);
        let len = f.transient_len();
        assert!(r < 1.0 && r.powi(len as i32) <= 1e-6 && r.powi(len as i32 - 1) > 1e-6, "order {order} at {fs} Hz");
        assert_eq!(f.default_pad_len(100_000), len);
        assert_eq!(f.default_pad_len(5), 4);
    }
    assert_eq!(butterworth(4, 6.0, 60.0).unwrap().transient_len(), 61);
    println!("transient_len 4th order 6 Hz at 1000 Hz: {}", butterworth(4, 6.0, 1000.0).unwrap().transient_len());
}

// ---------------------------------------------------------------- OpenSim's path

#[test]
fn opensim_filter_matches_the_third_order_butterworth() {
    let dt = 1.0 / 60.0;
    let mut r = Lcg(12);
    let x: Vec<f64> = (0..400).map(|i| (0.05 * i as f64).sin() + 0.2 * (r.next() - 0.5)).collect();
    for fc in [1.0, 6.0, 15.0, 25.0] {
        let a = lowpass_iir_opensim_pass(dt, fc, &x).unwrap();
        let b = butterworth(3, fc, 1.0 / dt).unwrap().apply(&x).unwrap();
        let e = max_abs_diff(&a, &b);
        println!("OpenSim pass vs SOS at {fc} Hz: {e:.1e}");
        assert!(e < 1e-12, "fc {fc}: single pass differs by {e:e}");
        // forward then backward over the reversed output
        let full = lowpass_iir_opensim(dt, fc, &x).unwrap();
        let mut back = b.clone();
        back.reverse();
        let mut back = butterworth(3, fc, 1.0 / dt).unwrap().apply(&back).unwrap();
        back.reverse();
        assert!(max_abs_diff(&full, &back) < 1e-11, "fc {fc}");
    }
    // the arithmetic of the reference: first three outputs written out
    let wa = (2.0 * PI * 6.0 * dt / 2.0).tan();
    let denom = 1.0 + 2.0 * wa + 2.0 * wa * wa + wa * wa * wa;
    let (b0, b1) = (wa * wa * wa / denom, 3.0 * wa * wa * wa / denom);
    let a1 = (-3.0 - 2.0 * wa + 2.0 * wa * wa + 3.0 * wa * wa * wa) / denom;
    let y = lowpass_iir_opensim_pass(dt, 6.0, &[1.0, 2.0, 0.0, 0.0]).unwrap();
    assert_eq!(y[0], b0);
    assert_eq!(y[1], b0 * 2.0 + b1 * 1.0 - a1 * y[0]);
    // errors
    assert!(matches!(
        lowpass_iir_opensim(dt, 30.0, &x).unwrap_err(),
        MotionError::OutOfRange { argument: "cutoff_hz", .. }
    ));
    assert!(matches!(
        lowpass_iir_opensim(dt, 6.0, &x[..3]).unwrap_err(),
        MotionError::TooShort { argument: "signal", min: 4, found: 3 }
    ));
    assert!(matches!(lowpass_iir_opensim(0.0, 6.0, &x).unwrap_err(), MotionError::OutOfRange { argument: "dt", .. }));
}

#[test]
fn pad_odd_reflects_and_negates() {
    let t = [0.0, 0.1, 0.3, 0.6];
    let y = [1.0, 2.0, 4.0, 3.0];
    let (pt, py) = pad_odd(&t, &y, 2).unwrap();
    let expect_t = [-0.3, -0.1, 0.0, 0.1, 0.3, 0.6, 0.9, 1.1];
    let expect_y = [-2.0, 0.0, 1.0, 2.0, 4.0, 3.0, 2.0, 4.0];
    assert!(max_abs_diff(&pt, &expect_t) < 1e-15, "{pt:?}");
    assert_eq!(py, expect_y);
    assert_eq!(pad_odd(&t, &y, 0).unwrap(), (t.to_vec(), y.to_vec()));
    assert!(matches!(pad_odd(&t, &y, 4).unwrap_err(), MotionError::OutOfRange { argument: "n", .. }));
    assert!(matches!(pad_odd(&t, &y[..3], 1).unwrap_err(), MotionError::Length { argument: "values", .. }));
    // padded, filtered and cut, a ramp keeps its ends (the zero history would otherwise pull them to 0)
    let t: Vec<f64> = (0..120).map(|i| i as f64 / 60.0).collect();
    let ramp: Vec<f64> = t.iter().map(|&t| 5.0 + t).collect();
    let (_, p) = pad_odd(&t, &ramp, 60).unwrap();
    let f = lowpass_iir_opensim(1.0 / 60.0, 6.0, &p).unwrap();
    let e = max_abs_diff(&f[60..180], &ramp);
    println!("OpenSim filter, ramp padded by 60: error {e:.1e}");
    assert!(e < 1e-3, "padded ramp error {e:e}");
    let unpadded = lowpass_iir_opensim(1.0 / 60.0, 6.0, &ramp).unwrap();
    assert!((unpadded[0] - ramp[0]).abs() > 0.5);
}

#[test]
fn min_step_and_resample_on_uneven_times() {
    let t = [0.0, 0.01, 0.025, 0.03, 0.05, 0.1];
    assert!((min_step(&t).unwrap() - 0.005).abs() < 1e-15);
    assert!(matches!(min_step(&[1.0]).unwrap_err(), MotionError::TooShort { argument: "times", .. }));
    assert!(matches!(min_step(&[1.0, 0.5]).unwrap_err(), MotionError::NotIncreasing { argument: "times", .. }));
    // a quadratic is resampled exactly; the grid reaches the last time within 1e-9 dt
    let y: Vec<f64> = t.iter().map(|&t| 1.0 + 3.0 * t - 20.0 * t * t).collect();
    let (grid, values) = resample(&t, &y, 0.005).unwrap();
    assert_eq!(grid.len(), 21);
    assert!((grid[20] - 0.1).abs() < 1e-15 && grid[0] == 0.0);
    for (g, v) in grid.iter().zip(&values) {
        assert!((v - (1.0 + 3.0 * g - 20.0 * g * g)).abs() < 1e-13, "t = {g}");
    }
    let (grid, _) = resample(&t, &y, 0.03).unwrap();
    assert_eq!(grid.len(), 4); // 0, 0.03, 0.06, 0.09
    let (grid, _) = resample(&t, &y, 0.1 / 3.0).unwrap();
    assert_eq!(grid.len(), 4); // 0.1 reached within the tolerance
    assert!(matches!(resample(&t, &y, 0.0).unwrap_err(), MotionError::OutOfRange { argument: "dt", .. }));
    assert!(matches!(resample(&t, &y, 1e-12).unwrap_err(), MotionError::OutOfRange { argument: "dt", .. }));
    assert!(matches!(resample(&t[..2], &y[..2], 0.01).unwrap_err(), MotionError::TooShort { argument: "times", .. }));
}

// ---------------------------------------------------------------- key frames

fn walking_frames(periodic: bool) -> KeyFrames {
    KeyFrames {
        names: vec!["hip_r".into(), "knee_r".into(), "pelvis_tz".into()],
        times: vec![0.0, 0.25, 0.5, 0.8, 1.2],
        values: vec![
            vec![0.5, 0.1, 1.0],
            vec![0.2, 0.3, 1.02],
            vec![-0.2, 0.1, 0.98],
            vec![0.0, 1.0, 1.0],
            vec![0.5, 0.1, 1.0],
        ],
        periodic,
    }
}

#[test]
fn key_frames_interpolate_with_analytic_derivatives() {
    for periodic in [false, true] {
        let frames = walking_frames(periodic);
        let m = KeyFrameMotion::new(&frames).unwrap();
        assert_eq!(m.names(), &frames.names[..]);
        assert_eq!(m.index("knee_r"), Some(1));
        assert_eq!(m.duration(), 1.2);
        assert_eq!(m.start_time(), 0.0);
        assert_eq!(m.is_periodic(), periodic);
        let (mut q, mut v, mut a) = ([0.0; 3], [0.0; 3], [0.0; 3]);
        for (f, &t) in frames.times.iter().enumerate() {
            m.eval(t, &mut q, &mut v, &mut a).unwrap();
            assert!(max_abs_diff(&q, &frames.values[f]) < 1e-14, "frame {f}");
        }
        // velocities and accelerations against central differences
        let h = 1e-5;
        let (mut qp, mut qm, mut vp, mut vm, mut s) = ([0.0; 3], [0.0; 3], [0.0; 3], [0.0; 3], [0.0; 3]);
        for t in [0.1, 0.37, 0.66, 1.0] {
            m.eval(t, &mut q, &mut v, &mut a).unwrap();
            m.eval(t + h, &mut qp, &mut vp, &mut s).unwrap();
            m.eval(t - h, &mut qm, &mut vm, &mut s).unwrap();
            for i in 0..3 {
                assert!((v[i] - (qp[i] - qm[i]) / (2.0 * h)).abs() < 1e-6, "t {t} coordinate {i}");
                assert!((a[i] - (vp[i] - vm[i]) / (2.0 * h)).abs() < 1e-5, "t {t} coordinate {i}");
            }
        }
        // outside: wraps, or continues linearly
        let (mut q2, mut v2, mut a2) = ([0.0; 3], [0.0; 3], [0.0; 3]);
        m.eval(0.3, &mut q, &mut v, &mut a).unwrap();
        m.eval(0.3 + 2.0 * 1.2, &mut q2, &mut v2, &mut a2).unwrap();
        if periodic {
            assert!(max_abs_diff(&q, &q2) < 1e-12 && max_abs_diff(&a, &a2) < 1e-9);
        } else {
            m.eval(1.2, &mut q, &mut v, &mut a).unwrap();
            m.eval(1.7, &mut q2, &mut v2, &mut a2).unwrap();
            for i in 0..3 {
                assert!((q2[i] - (q[i] + 0.5 * v[i])).abs() < 1e-12 && v2[i] == v[i] && a2[i] == 0.0);
            }
        }
    }
}

#[test]
fn key_frames_errors_name_frame_and_column() {
    let mut f = walking_frames(false);
    f.values[2].pop();
    let e = KeyFrameMotion::new(&f).unwrap_err();
    assert_eq!(e, MotionError::FrameLength { frame: 2, time: 0.5, expected: 3, found: 2 });
    assert!(e.to_string().contains("key frame 2"), "{e}");

    let mut f = walking_frames(false);
    f.times[3] = 0.5;
    let e = KeyFrameMotion::new(&f).unwrap_err();
    assert_eq!(e, MotionError::FrameTime { frame: 3, time: 0.5, previous: 0.5 });

    let mut f = walking_frames(false);
    f.values[1][1] = f64::NAN;
    let e = KeyFrameMotion::new(&f).unwrap_err();
    assert!(matches!(&e, MotionError::FrameNotFinite { frame: 1, column, .. } if column == "knee_r"), "{e}");
    assert!(e.to_string().contains("`knee_r`"));

    let mut f = walking_frames(true);
    f.values[4][2] = 1.01;
    let e = KeyFrameMotion::new(&f).unwrap_err();
    assert_eq!(e, MotionError::FrameNotPeriodic { column: "pelvis_tz".into(), first: 1.0, last: 1.01 });

    let mut f = walking_frames(false);
    f.times.truncate(1);
    f.values.truncate(1);
    assert_eq!(KeyFrameMotion::new(&f).unwrap_err(), MotionError::TooShort { argument: "times", min: 2, found: 1 });

    let mut f = walking_frames(false);
    f.values.pop();
    assert!(matches!(KeyFrameMotion::new(&f).unwrap_err(), MotionError::Length { argument: "values", .. }));

    let mut f = walking_frames(false);
    f.names[2] = "hip_r".into();
    assert_eq!(KeyFrameMotion::new(&f).unwrap_err(), MotionError::DuplicateName("hip_r".into()));

    let m = walking_frames(false).motion().unwrap();
    let (mut q, mut v, mut a) = ([0.0; 2], [0.0; 3], [0.0; 3]);
    assert!(matches!(m.eval(0.1, &mut q, &mut v, &mut a).unwrap_err(), MotionError::Length { argument: "q", .. }));
}

// ---------------------------------------------------------------- gait

#[test]
fn gait_parameters_resolve_and_check() {
    let t = GaitParameters::from_speed_cadence(1.3, 110.0).resolve().unwrap();
    assert!((t.step_length - 1.3 * 60.0 / 110.0).abs() < 1e-15);
    assert!((t.stride_time() - 120.0 / 110.0).abs() < 1e-15);
    let t = GaitParameters::from_cadence_step_length(120.0, 0.7).resolve().unwrap();
    assert!((t.speed - 1.4).abs() < 1e-15 && (t.stride_length() - 1.4).abs() < 1e-15);
    let t = GaitParameters::from_speed_step_length(1.2, 0.6).resolve().unwrap();
    assert!((t.cadence - 120.0).abs() < 1e-12);
    let ok = GaitParameters { speed: Some(1.3), cadence: Some(111.0), step_length: Some(0.7) };
    assert!(ok.resolve().is_ok()); // 0.7 × 111 / 60 = 1.295: within 1 %
    let bad = GaitParameters { speed: Some(1.3), cadence: Some(100.0), step_length: Some(0.7) };
    let e = bad.resolve().unwrap_err();
    assert!(matches!(e, MotionError::InconsistentGait { .. }));
    let s = e.to_string();
    assert!(s.contains("speed") && s.contains("step_length") && s.contains("cadence"), "{s}");
    let e = GaitParameters { speed: Some(1.3), ..Default::default() }.resolve().unwrap_err();
    assert_eq!(e, MotionError::UnderdeterminedGait { given: 1 });
    for (p, arg) in [
        (GaitParameters::from_speed_cadence(5.0, 110.0), "speed"),
        (GaitParameters::from_speed_cadence(1.0, 20.0), "cadence"),
        (GaitParameters::from_speed_cadence(f64::NAN, 110.0), "speed"),
        (GaitParameters::from_speed_step_length(1.0, 2.0), "step_length"),
        (GaitParameters::from_cadence_step_length(190.0, 1.4), "speed (step_length × cadence / 60)"),
    ] {
        let e = p.resolve().unwrap_err();
        assert!(matches!(e, MotionError::OutOfRange { argument, .. } if argument == arg), "{e}");
    }
}

/// (max, phase of max, min, phase of min) of a joint over phases in [a, b], degrees.
fn extremes(g: &GaitPattern, joint: usize, a: f64, b: f64) -> (f64, f64, f64, f64) {
    let (mut mx, mut pmx, mut mn, mut pmn) = (f64::MIN, 0.0, f64::MAX, 0.0);
    for k in 0..=1000 {
        let p = a + (b - a) * k as f64 / 1000.0;
        let q = g.angles_at_phase(p)[joint].to_degrees();
        if q > mx {
            (mx, pmx) = (q, p);
        }
        if q < mn {
            (mn, pmn) = (q, p);
        }
    }
    (mx, pmx, mn, pmn)
}

#[test]
fn gait_curves_have_the_normative_shapes() {
    let g = GaitPattern::new(&GaitParameters::from_speed_cadence(1.3, 110.0)).unwrap();
    assert_eq!(g.amplitude_scale(), 1.0);
    assert_eq!(g.names(), &GAIT_COORDINATES);
    // near every landmark
    let mut worst = [0.0f64; 3];
    for (j, table) in [HIP_FLEXION_LANDMARKS, KNEE_FLEXION_LANDMARKS, ANKLE_DORSIFLEXION_LANDMARKS].iter().enumerate() {
        for &(pct, deg) in table.iter() {
            let q = g.angles_at_phase(pct / 100.0)[j].to_degrees();
            assert!((q - deg).abs() < 2.0, "joint {j} at {pct} %: {q:.2}° vs {deg}°");
            worst[j] = worst[j].max((q - deg).abs());
        }
    }
    println!("gait curves vs landmarks (hip, knee, ankle): {worst:.2?} degrees");
    let at = |j: usize, p: f64| g.angles_at_phase(p)[j].to_degrees();
    for (j, a, b) in
        [(0, 0.0, 1.0), (1, 0.0, 0.3), (1, 0.3, 0.5), (1, 0.5, 1.0), (2, 0.0, 0.2), (2, 0.2, 0.55), (2, 0.5, 0.8)]
    {
        let (mx, pmx, mn, pmn) = extremes(&g, j, a, b);
        println!(
            "joint {j} over {a}..{b}: max {mx:.1}° at {:.1} %, min {mn:.1}° at {:.1} %; at 0: {:.1}°",
            100.0 * pmx,
            100.0 * pmn,
            at(j, 0.0)
        );
    }
    // hip: ~+30° at heel strike, ~−10° extension near 50 %
    assert!((at(0, 0.0) - 30.0).abs() < 2.0);
    let (_, _, mn, pmn) = extremes(&g, 0, 0.0, 1.0);
    assert!((-13.0..=-8.0).contains(&mn) && (0.45..=0.56).contains(&pmn), "hip min {mn} at {pmn}");
    // knee: ~5° at heel strike, 15–20° loading peak ~15 %, ~60° swing peak ~70 %
    assert!((at(1, 0.0) - 5.0).abs() < 2.0);
    let (mx, pmx, _, _) = extremes(&g, 1, 0.0, 0.3);
    assert!((15.0..=20.0).contains(&mx) && (0.1..=0.2).contains(&pmx), "knee loading {mx} at {pmx}");
    let (mx, pmx, _, _) = extremes(&g, 1, 0.5, 1.0);
    assert!((57.0..=63.0).contains(&mx) && (0.66..=0.76).contains(&pmx), "knee swing {mx} at {pmx}");
    // ankle: ~0° at heel strike, ~−5° at ~8 %, ~+10° at ~45 %, −15…−20° at toe-off ~62 %
    assert!(at(2, 0.0).abs() < 2.0);
    let (_, _, mn, pmn) = extremes(&g, 2, 0.0, 0.2);
    assert!((-7.0..=-3.0).contains(&mn) && (0.04..=0.12).contains(&pmn), "ankle loading {mn} at {pmn}");
    let (mx, pmx, _, _) = extremes(&g, 2, 0.2, 0.55);
    assert!((8.0..=12.0).contains(&mx) && (0.4..=0.5).contains(&pmx), "ankle dorsiflexion {mx} at {pmx}");
    let (_, _, mn, pmn) = extremes(&g, 2, 0.5, 0.8);
    assert!((-20.0..=-15.0).contains(&mn) && (0.58..=0.66).contains(&pmn), "ankle toe-off {mn} at {pmn}");
}

#[test]
fn gait_eval_is_periodic_antiphase_and_differentiates() {
    let g = GaitPattern::new(&GaitParameters::from_speed_cadence(1.3, 110.0)).unwrap();
    let period = g.stride_time();
    let (mut q, mut v, mut a) = ([0.0; 6], [0.0; 6], [0.0; 6]);
    let (mut q2, mut v2, mut a2) = ([0.0; 6], [0.0; 6], [0.0; 6]);
    for t in [0.0, 0.13, 0.5, 0.9] {
        g.eval(t, &mut q, &mut v, &mut a).unwrap();
        g.eval(t + 3.0 * period, &mut q2, &mut v2, &mut a2).unwrap();
        assert!(max_abs_diff(&q, &q2) < 1e-12 && max_abs_diff(&v, &v2) < 1e-10);
        // the left leg is the right leg half a cycle later
        g.eval(t + 0.5 * period, &mut q2, &mut v2, &mut a2).unwrap();
        assert!(max_abs_diff(&q[..3], &q2[3..]) < 1e-12 && max_abs_diff(&a[..3], &a2[3..]) < 1e-9);
        // analytic derivatives against central differences
        let h = 1e-5;
        let (mut qp, mut qm, mut vp, mut vm, mut s) = ([0.0; 6], [0.0; 6], [0.0; 6], [0.0; 6], [0.0; 6]);
        g.eval(t + h, &mut qp, &mut vp, &mut s).unwrap();
        g.eval(t - h, &mut qm, &mut vm, &mut s).unwrap();
        for i in 0..6 {
            assert!((v[i] - (qp[i] - qm[i]) / (2.0 * h)).abs() < 1e-6 * (1.0 + v[i].abs()), "t {t} coordinate {i}");
            assert!((a[i] - (vp[i] - vm[i]) / (2.0 * h)).abs() < 1e-4 * (1.0 + a[i].abs()), "t {t} coordinate {i}");
        }
    }
    assert_eq!(g.speed(), 1.3);
    assert!((g.pelvis_tx(2.0) - 2.6).abs() < 1e-15);
    let e = g.eval(0.0, &mut [0.0; 5], &mut v, &mut a).unwrap_err();
    assert!(matches!(e, MotionError::Length { argument: "q", expected: 6, found: 5, .. }));
}

#[test]
fn gait_amplitude_scales_with_speed() {
    let range = |g: &GaitPattern, j: usize| {
        let (mx, _, mn, _) = extremes(g, j, 0.0, 1.0);
        mx - mn
    };
    let normal = GaitPattern::new(&GaitParameters::from_speed_cadence(1.3, 110.0)).unwrap();
    let slow = GaitPattern::new(&GaitParameters::from_speed_cadence(0.9, 95.0)).unwrap();
    let fast = GaitPattern::new(&GaitParameters::from_speed_cadence(2.5, 130.0)).unwrap();
    let s = (0.9f64 / 1.3).sqrt();
    assert!((slow.amplitude_scale() - s).abs() < 1e-15);
    assert_eq!(fast.amplitude_scale(), 1.2); // clamped
    for j in [0, 1] {
        assert!((range(&slow, j) / range(&normal, j) - s).abs() < 1e-3, "joint {j}");
    }
    assert!((range(&slow, 2) - range(&normal, 2)).abs() < 1e-9);
    assert!((slow.stride_time() - 120.0 / 95.0).abs() < 1e-15);
}

#[test]
fn gait_key_frames_follow_the_curves() {
    let g = GaitPattern::new(&GaitParameters::from_speed_cadence(1.3, 110.0)).unwrap();
    let frames = g.key_frames(40).unwrap();
    assert_eq!(frames.times.len(), 41);
    assert!(frames.periodic && frames.values[0] == frames.values[40]);
    assert_eq!(frames.names, GAIT_COORDINATES.map(String::from).to_vec());
    let m = g.to_motion(40).unwrap();
    assert!((m.duration() - g.stride_time()).abs() < 1e-15);
    let (mut q, mut v, mut a) = ([0.0; 6], [0.0; 6], [0.0; 6]);
    let (mut qm, mut vm, mut am) = ([0.0; 6], [0.0; 6], [0.0; 6]);
    let (mut eq, mut ev) = (0.0f64, 0.0f64);
    for k in 0..500 {
        let t = 5.0 * k as f64 / 500.0;
        g.eval(t, &mut q, &mut v, &mut a).unwrap();
        m.eval(t, &mut qm, &mut vm, &mut am).unwrap();
        eq = eq.max(max_abs_diff(&q, &qm));
        ev = ev.max(max_abs_diff(&v, &vm));
    }
    // 40 frames per cycle: within 0.3° and 3 % of the peak speed (about 7 rad/s)
    println!("40 key frames vs the gait curves: {:.3}°, {ev:.3} rad/s", eq.to_degrees());
    assert!(eq.to_degrees() < 0.3 && ev < 0.2, "angle error {:.3}°, velocity error {ev:.3} rad/s", eq.to_degrees());
    assert!(matches!(g.key_frames(2).unwrap_err(), MotionError::OutOfRange { argument: "frames_per_cycle", .. }));
}

// ---------------------------------------------------------------- no allocation

#[test]
fn evaluations_allocate_nothing() {
    let t = uneven_times(100, 0.02, 7);
    let y: Vec<f64> = t.iter().map(|&t| t.sin()).collect();
    let mut yp = y.clone();
    yp[99] = yp[0];
    let c = CubicSpline::new(&t, &y, CubicEnd::Natural).unwrap();
    let cp = CubicSpline::new(&t, &yp, CubicEnd::Periodic).unwrap();
    let qs = QuinticSpline::new(&t, &y).unwrap();
    let m = walking_frames(true).motion().unwrap();
    let g = GaitPattern::new(&GaitParameters::from_speed_cadence(1.3, 110.0)).unwrap();
    let f = butterworth(4, 6.0, 60.0).unwrap();
    let mut signal = y.clone();
    let (mut q, mut v, mut a) = ([0.0; 6], [0.0; 6], [0.0; 6]);
    let mut sum = 0.0;
    let n = allocations(|| {
        for k in 0..1000 {
            let x = -1.0 + 0.005 * k as f64;
            sum += c.eval(x)[1] + cp.eval(x)[2] + qs.eval(x)[0] + c.third_derivative(x) + qs.derivatives(x)[4];
            m.eval(x, &mut q[..3], &mut v[..3], &mut a[..3]).unwrap();
            g.eval(x, &mut q, &mut v, &mut a).unwrap();
            sum += q[0] + v[1] + a[2];
        }
        f.apply_in_place(&mut signal, true);
    });
    assert!(sum.is_finite());
    assert_eq!(n, 0, "{n} allocations");
}

/// The sign conventions of docs/motion.md's table: on humdyn's human model
/// (facing world +x), hip flexion is −hip_*_1x (Euler variant), knee flexion
/// +knee_*, ankle dorsiflexion −ankle_*.
#[test]
fn gait_signs_on_the_human_model() {
    use humdyn::algorithms::forward_kinematics;
    use humdyn::human::{HumanOptions, Sex, ThreeDof, human};
    let mut o = HumanOptions::new(1.75, 70.0, Sex::Male);
    o.three_dof = ThreeDof::Euler;
    let model = human(&o).unwrap();
    let names = model.q_names();
    let idx = |n: &str| names.iter().position(|x| x == n).unwrap();
    let standing = model.pose("standing").unwrap().to_vec();
    let mut data = model.data();
    for side in ["r", "l"] {
        let calf = model.body_index(&format!("calf_{side}")).unwrap();
        let foot = model.body_index(&format!("foot_{side}")).unwrap();
        let flex = |coord: String, value: f64, data: &mut humdyn::Data| {
            let mut q = standing.clone();
            forward_kinematics(&model, data, &q).unwrap();
            let before = (data.placement(calf).trans, data.placement(foot).trans, data.placement(foot).rot.column(2).z);
            q[idx(&coord)] = value;
            forward_kinematics(&model, data, &q).unwrap();
            let after = (data.placement(calf).trans, data.placement(foot).trans, data.placement(foot).rot.column(2).z);
            (after.0 - before.0, after.1 - before.1, after.2 - before.2)
        };
        // hip flexion 0.3 rad = hip_1x −0.3: the knee moves forward
        let (knee, _, _) = flex(format!("hip_{side}_1x"), -0.3, &mut data);
        assert!(knee.x > 0.1, "{side}: {knee:?}");
        // knee flexion 0.5 rad = knee +0.5: the ankle moves backward
        let (_, ankle, _) = flex(format!("knee_{side}"), 0.5, &mut data);
        assert!(ankle.x < -0.1, "{side}: {ankle:?}");
        // dorsiflexion 0.3 rad = ankle −0.3: the heel-to-toe axis tilts up by sin 0.3
        let (_, _, toe_up) = flex(format!("ankle_{side}"), -0.3, &mut data);
        assert!((toe_up - 0.3f64.sin()).abs() < 1e-12, "{side}: {toe_up}");
    }
}

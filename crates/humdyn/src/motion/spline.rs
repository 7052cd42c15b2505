//! Interpolating splines through samples (t_i, y_i), i = 0..n−1, with
//! strictly increasing times: the cubic spline (natural or periodic) and
//! the natural quintic spline. Both give the value and its first and second
//! derivatives analytically; evaluation finds the interval by binary search
//! and allocates nothing.
//!
//! **Cubic.** On [t_i, t_{i+1}], h_i = t_{i+1} − t_i, A = (t_{i+1} − t)/h_i,
//! B = 1 − A, with the knot second derivatives M_i:
//!
//! ```text
//! y(t) = A y_i + B y_{i+1} + ((A³ − A) M_i + (B³ − B) M_{i+1}) h_i² / 6
//! h_{i−1} M_{i−1} + 2 (h_{i−1} + h_i) M_i + h_i M_{i+1}
//!     = 6 ((y_{i+1} − y_i) / h_i − (y_i − y_{i−1}) / h_{i−1})
//! ```
//!
//! (continuity of y′ at the interior knots). Natural: M_0 = M_{n−1} = 0, a
//! tridiagonal system solved by elimination without pivoting (it is
//! diagonally dominant); outside [t_0, t_{n−1}] the spline continues as the
//! straight line with the end value and slope. Periodic: y_{n−1} = y_0, the
//! equation also holds at the wrap (indices modulo n − 1), a cyclic
//! tridiagonal system solved by the Sherman–Morrison correction of one
//! tridiagonal solve; times outside the range wrap by the period
//! t_{n−1} − t_0. n = 2 gives the straight line (natural) or the constant
//! (periodic). O(n) time and memory.
//!
//! **Quintic.** The natural spline of degree 5 that interpolates every
//! sample: the minimiser of ∫ y‴² dt among interpolants, which is Woltring's
//! GCVSPL (1986) of half-order m = 3 with zero error variance, and the
//! spline that OpenSim's `GCVSpline` of degree 5 reduces to when it does not
//! smooth. On each interval it is the quintic Hermite polynomial of the
//! knot values y_i, slopes d_i and second derivatives s_i; in the local
//! variable u = (t − t_i)/h_i, with D_k = h d, S_k = h² s, Δ = y_{i+1} − y_i,
//!
//! ```text
//! p(u) = y_i + D_0 u + S_0 u²/2 + c3 u³ + c4 u⁴ + c5 u⁵
//! c3 =  10 Δ − 6 D_0 − 4 D_1 − 3/2 S_0 + 1/2 S_1
//! c4 = −15 Δ + 8 D_0 + 7 D_1 + 3/2 S_0 −     S_1
//! c5 =   6 Δ − 3 D_0 − 3 D_1 − 1/2 S_0 + 1/2 S_1
//! ```
//!
//! The 2n unknowns (d_i, s_i) follow from continuity of y‴ and y⁗ at the
//! n − 2 interior knots and the natural end conditions y‴ = y⁗ = 0 at t_0
//! and at t_{n−1}: a banded system (three sub- and three super-diagonals
//! when the unknowns are ordered d_0, s_0, d_1, s_1, ...) solved by banded
//! Gaussian elimination with partial pivoting. The unknowns are scaled by
//! the local step σ_i = (h_{i−1} + h_i)/2 (σ_i d_i, σ_i² s_i) and each
//! equation at knot i by σ_i³ or σ_i⁴, so that the coefficients are O(1)
//! whatever the sample rate. The spline is C⁴ and reproduces every
//! polynomial of degree ≤ 2 exactly; outside [t_0, t_{n−1}] it continues as
//! the quadratic with the end value, slope and second derivative (as a
//! natural spline of order 6 does). It needs n ≥ 3 (with two points the
//! quadratic is not determined); fewer is an error. O(n) time and memory.

use super::{MotionError, check_finite, check_len, check_times};

/// The end conditions of a [`CubicSpline`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum CubicEnd {
    /// y″ = 0 at both ends; linear continuation outside the data.
    Natural,
    /// y_{n−1} = y_0 and C² across the wrap; time wraps by the period
    /// t_{n−1} − t_0.
    Periodic,
}

/// Where a time falls relative to the knots.
#[derive(Clone, Copy, Debug)]
pub(crate) enum Located {
    /// Before t_0, by this much (negative), natural ends only.
    Before(f64),
    /// In interval `i` (between knots i and i+1) at this (wrapped) time.
    Inside(usize, f64),
    /// After t_{n−1}, by this much (positive), natural ends only.
    After(f64),
}

/// Index of the interval [t_i, t_{i+1}] holding `tau` (clamped to 0..n−2).
fn interval(t: &[f64], tau: f64) -> usize {
    t.partition_point(|&x| x <= tau).saturating_sub(1).min(t.len() - 2)
}

/// An interpolating cubic spline: C², through every sample, natural or
/// periodic.
///
/// ```
/// use humdyn::motion::{CubicEnd, CubicSpline};
/// let s = CubicSpline::new(&[0.0, 1.0, 2.0], &[0.0, 1.0, 0.0], CubicEnd::Natural).unwrap();
/// assert_eq!(s.value(1.0), 1.0);
/// assert!(s.derivative(1.0).abs() < 1e-15);
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct CubicSpline {
    /// Knot times, s (n).
    t: Vec<f64>,
    /// Knot values (n; for periodic ends the last equals the first exactly).
    y: Vec<f64>,
    /// Second derivatives at the knots (n).
    m: Vec<f64>,
    end: CubicEnd,
}

impl CubicSpline {
    /// The spline through `(t[i], y[i])`: `t` strictly increasing and
    /// finite, n ≥ 2 samples, `y` finite with one value per time. Periodic
    /// ends need `|y[0] − y[n−1]| ≤ 1e-12 · max|y|` (the last value is then
    /// taken equal to the first).
    pub fn new(t: &[f64], y: &[f64], end: CubicEnd) -> Result<Self, MotionError> {
        check_times("t", t, 2)?;
        check_len("y", y.len(), t.len(), "one per time")?;
        check_finite("y", y)?;
        let n = t.len();
        let mut y = y.to_vec();
        let m = match end {
            CubicEnd::Natural => natural_moments(t, &y),
            CubicEnd::Periodic => {
                let scale = y.iter().fold(0.0f64, |a, v| a.max(v.abs()));
                if (y[0] - y[n - 1]).abs() > 1e-12 * scale {
                    return Err(MotionError::NotPeriodic { argument: "y", first: y[0], last: y[n - 1] });
                }
                y[n - 1] = y[0];
                periodic_moments(t, &y)
            }
        };
        Ok(CubicSpline { t: t.to_vec(), y, m, end })
    }

    /// The knot times, s (n).
    pub fn times(&self) -> &[f64] {
        &self.t
    }

    /// The knot values (n).
    pub fn values(&self) -> &[f64] {
        &self.y
    }

    /// The second derivatives at the knots (n), per s².
    pub fn second_derivatives(&self) -> &[f64] {
        &self.m
    }

    /// The end conditions.
    pub fn end(&self) -> CubicEnd {
        self.end
    }

    /// The period t_{n−1} − t_0 of a periodic spline, s.
    pub fn period(&self) -> Option<f64> {
        match self.end {
            CubicEnd::Periodic => Some(self.t[self.t.len() - 1] - self.t[0]),
            CubicEnd::Natural => None,
        }
    }

    /// The value at `t`.
    pub fn value(&self, t: f64) -> f64 {
        self.eval(t)[0]
    }

    /// The first derivative at `t`, per s.
    pub fn derivative(&self, t: f64) -> f64 {
        self.eval(t)[1]
    }

    /// The second derivative at `t`, per s².
    pub fn second_derivative(&self, t: f64) -> f64 {
        self.eval(t)[2]
    }

    /// The third derivative at `t`, per s³: constant on each interval (at a
    /// knot, the interval to its right), zero outside a natural spline's
    /// range.
    pub fn third_derivative(&self, t: f64) -> f64 {
        match self.locate(t) {
            Located::Inside(i, _) => (self.m[i + 1] - self.m[i]) / (self.t[i + 1] - self.t[i]),
            _ => 0.0,
        }
    }

    /// Value, first and second derivative at `t`.
    pub fn eval(&self, t: f64) -> [f64; 3] {
        self.eval_located(self.locate(t))
    }

    /// Where `t` falls: the interval and the (wrapped) time.
    pub(crate) fn locate(&self, t: f64) -> Located {
        let n = self.t.len();
        let (t0, tn) = (self.t[0], self.t[n - 1]);
        match self.end {
            CubicEnd::Natural if t < t0 => Located::Before(t - t0),
            CubicEnd::Natural if t > tn => Located::After(t - tn),
            CubicEnd::Natural => Located::Inside(interval(&self.t, t), t),
            CubicEnd::Periodic => {
                let tau = if (t0..=tn).contains(&t) { t } else { t0 + (t - t0).rem_euclid(tn - t0) };
                Located::Inside(interval(&self.t, tau), tau)
            }
        }
    }

    /// Value, first and second derivative at a located time.
    pub(crate) fn eval_located(&self, at: Located) -> [f64; 3] {
        match at {
            Located::Inside(i, tau) => self.piece(i, tau),
            Located::Before(dt) => {
                let [y, d, _] = self.piece(0, self.t[0]);
                [y + d * dt, d, 0.0]
            }
            Located::After(dt) => {
                let n = self.t.len();
                let [y, d, _] = self.piece(n - 2, self.t[n - 1]);
                [y + d * dt, d, 0.0]
            }
        }
    }

    /// The cubic of interval `i` at time `tau`.
    fn piece(&self, i: usize, tau: f64) -> [f64; 3] {
        let h = self.t[i + 1] - self.t[i];
        let a = (self.t[i + 1] - tau) / h;
        let b = (tau - self.t[i]) / h;
        let (m0, m1) = (self.m[i], self.m[i + 1]);
        let (y0, y1) = (self.y[i], self.y[i + 1]);
        let value = a * y0 + b * y1 + ((a * a * a - a) * m0 + (b * b * b - b) * m1) * (h * h / 6.0);
        let slope = (y1 - y0) / h + ((1.0 - 3.0 * a * a) * m0 + (3.0 * b * b - 1.0) * m1) * (h / 6.0);
        [value, slope, a * m0 + b * m1]
    }
}

/// Tridiagonal solve (Thomas): `sub[i]` multiplies x_{i−1}, `diag[i]` x_i,
/// `sup[i]` x_{i+1}; `rhs` becomes the solution. No pivoting: the callers'
/// systems are strictly diagonally dominant.
fn solve_tridiagonal(sub: &[f64], diag: &[f64], sup: &[f64], rhs: &mut [f64]) {
    let n = diag.len();
    let mut c = vec![0.0; n];
    c[0] = sup[0] / diag[0];
    rhs[0] /= diag[0];
    for i in 1..n {
        let w = diag[i] - sub[i] * c[i - 1];
        c[i] = sup[i] / w;
        rhs[i] = (rhs[i] - sub[i] * rhs[i - 1]) / w;
    }
    for i in (0..n - 1).rev() {
        rhs[i] -= c[i] * rhs[i + 1];
    }
}

/// Knot second derivatives of the natural cubic spline.
fn natural_moments(t: &[f64], y: &[f64]) -> Vec<f64> {
    let n = t.len();
    let mut m = vec![0.0; n];
    if n < 3 {
        return m;
    }
    let k = n - 2;
    let (mut sub, mut diag, mut sup, mut rhs) = (vec![0.0; k], vec![0.0; k], vec![0.0; k], vec![0.0; k]);
    for j in 0..k {
        let i = j + 1;
        let (ha, hb) = (t[i] - t[i - 1], t[i + 1] - t[i]);
        sub[j] = ha;
        diag[j] = 2.0 * (ha + hb);
        sup[j] = hb;
        rhs[j] = 6.0 * ((y[i + 1] - y[i]) / hb - (y[i] - y[i - 1]) / ha);
    }
    solve_tridiagonal(&sub, &diag, &sup, &mut rhs);
    m[1..n - 1].copy_from_slice(&rhs);
    m
}

/// Knot second derivatives of the periodic cubic spline (y\[n−1\] == y\[0\]).
fn periodic_moments(t: &[f64], y: &[f64]) -> Vec<f64> {
    let n = t.len();
    let k = n - 1; // unknowns M_0..M_{k−1}, M_k = M_0
    let h = |i: usize| t[i + 1] - t[i];
    let slope = |i: usize| (y[i + 1] - y[i]) / h(i);
    let mut m = vec![0.0; n];
    // equation at knot i: h_{i−1} M_{i−1} + 2 (h_{i−1} + h_i) M_i + h_i M_{i+1} = r_i (indices mod k)
    let prev = |i: usize| (i + k - 1) % k;
    let r = |i: usize| 6.0 * (slope(i) - slope(prev(i)));
    match k {
        1 => {} // a constant
        2 => {
            // both neighbours of each knot are the other knot
            let s = h(0) + h(1);
            let (r0, r1) = (r(0), r(1));
            m[0] = (2.0 * r0 - r1) / (3.0 * s);
            m[1] = (2.0 * r1 - r0) / (3.0 * s);
        }
        _ => {
            let (mut sub, mut diag, mut sup, mut rhs) = (vec![0.0; k], vec![0.0; k], vec![0.0; k], vec![0.0; k]);
            for i in 0..k {
                sub[i] = h(prev(i));
                diag[i] = 2.0 * (h(prev(i)) + h(i));
                sup[i] = h(i);
                rhs[i] = r(i);
            }
            // Sherman–Morrison: A = T + u vᵀ with the corners a = sub[0] (row 0, column k−1) and
            // c = sup[k−1] (row k−1, column 0); u = (γ, 0.., c), v = (1, 0.., a/γ).
            let (a, c) = (sub[0], sup[k - 1]);
            let gamma = -diag[0];
            diag[0] -= gamma;
            diag[k - 1] -= a * c / gamma;
            let mut z = vec![0.0; k];
            z[0] = gamma;
            z[k - 1] = c;
            solve_tridiagonal(&sub, &diag, &sup, &mut rhs);
            solve_tridiagonal(&sub, &diag, &sup, &mut z);
            let vx = rhs[0] + a / gamma * rhs[k - 1];
            let vz = z[0] + a / gamma * z[k - 1];
            let f = vx / (1.0 + vz);
            for i in 0..k {
                m[i] = rhs[i] - f * z[i];
            }
        }
    }
    m[k] = m[0];
    m
}

/// The interpolating natural quintic spline: C⁴, through every sample,
/// y‴ = y⁗ = 0 at both ends, quadratic continuation outside the data.
///
/// ```
/// use humdyn::motion::QuinticSpline;
/// let t: Vec<f64> = (0..50).map(|i| i as f64 / 60.0).collect();
/// let y: Vec<f64> = t.iter().map(|&t| 1.0 + 2.0 * t - 3.0 * t * t).collect();
/// let s = QuinticSpline::new(&t, &y).unwrap();
/// let [v, d, a] = s.eval(0.3);
/// assert!((v - 1.33).abs() < 1e-12 && (d - 0.2).abs() < 1e-10 && (a + 6.0).abs() < 1e-8);
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct QuinticSpline {
    /// Knot times, s (n).
    t: Vec<f64>,
    /// Knot values (n).
    y: Vec<f64>,
    /// First derivatives at the knots (n), per s.
    d: Vec<f64>,
    /// Second derivatives at the knots (n), per s².
    s: Vec<f64>,
    /// Per interval (n − 1), the coefficients k1..k5 of
    /// p(u) = y_i + k1 u + k2 u² + k3 u³ + k4 u⁴ + k5 u⁵, u = (t − t_i)/h_i.
    k: Vec<[f64; 5]>,
}

/// Coefficients (Δ, D_0, S_0, D_1, S_1) of p‴ and p⁗ at u = 0 and u = 1.
const P3_AT_0: [f64; 5] = [60.0, -36.0, -9.0, -24.0, 3.0];
const P3_AT_1: [f64; 5] = [60.0, -24.0, -3.0, -36.0, 9.0];
const P4_AT_0: [f64; 5] = [-360.0, 192.0, 36.0, 168.0, -24.0];
const P4_AT_1: [f64; 5] = [360.0, -168.0, -24.0, -192.0, 36.0];

/// A square band matrix (kl sub-, ku super-diagonals) with room for the
/// fill-in of partial pivoting, row-major: row r holds columns
/// r − kl ..= r + kl + ku.
struct Band {
    n: usize,
    kl: usize,
    ku: usize,
    a: Vec<f64>,
}

impl Band {
    fn new(n: usize, kl: usize, ku: usize) -> Band {
        Band { n, kl, ku, a: vec![0.0; n * (2 * kl + ku + 1)] }
    }

    fn idx(&self, r: usize, c: usize) -> usize {
        r * (2 * self.kl + self.ku + 1) + (c + self.kl - r)
    }

    fn add(&mut self, r: usize, c: usize, v: f64) {
        let i = self.idx(r, c);
        self.a[i] += v;
    }

    /// Solves A x = b in place by Gaussian elimination with partial
    /// pivoting (rows exchanged within the band); `b` becomes x.
    fn solve(mut self, b: &mut [f64], what: &'static str) -> Result<(), MotionError> {
        let (n, kl, ku) = (self.n, self.kl, self.ku);
        for k in 0..n {
            let last_row = (k + kl).min(n - 1);
            let last_col = (k + kl + ku).min(n - 1);
            let mut p = k;
            let mut best = self.a[self.idx(k, k)].abs();
            for r in k + 1..=last_row {
                let v = self.a[self.idx(r, k)].abs();
                if v > best {
                    best = v;
                    p = r;
                }
            }
            if best == 0.0 || !best.is_finite() {
                return Err(MotionError::Singular { what, row: k });
            }
            if p != k {
                for c in k..=last_col {
                    let (i, j) = (self.idx(k, c), self.idx(p, c));
                    self.a.swap(i, j);
                }
                b.swap(k, p);
            }
            let pivot = self.a[self.idx(k, k)];
            for r in k + 1..=last_row {
                let l = self.a[self.idx(r, k)] / pivot;
                if l == 0.0 {
                    continue;
                }
                for c in k..=last_col {
                    let v = self.a[self.idx(k, c)];
                    let i = self.idx(r, c);
                    self.a[i] -= l * v;
                }
                b[r] -= l * b[k];
            }
        }
        for k in (0..n).rev() {
            let last_col = (k + kl + ku).min(n - 1);
            let mut s = b[k];
            for c in k + 1..=last_col {
                s -= self.a[self.idx(k, c)] * b[c];
            }
            b[k] = s / self.a[self.idx(k, k)];
        }
        Ok(())
    }
}

impl QuinticSpline {
    /// The natural quintic spline through `(t[i], y[i])`: `t` strictly
    /// increasing and finite, n ≥ 3 samples, `y` finite with one value per
    /// time. Fewer than 3 samples is [`MotionError::TooShort`].
    pub fn new(t: &[f64], y: &[f64]) -> Result<Self, MotionError> {
        check_times("t", t, 3)?;
        check_len("y", y.len(), t.len(), "one per time")?;
        check_finite("y", y)?;
        let n = t.len();
        let h: Vec<f64> = t.windows(2).map(|w| w[1] - w[0]).collect();
        let sigma: Vec<f64> = (0..n)
            .map(|i| match i {
                0 => h[0],
                i if i == n - 1 => h[n - 2],
                i => 0.5 * (h[i - 1] + h[i]),
            })
            .collect();
        let mut band = Band::new(2 * n, 3, 3);
        let mut rhs = vec![0.0; 2 * n];
        // adds w·σ_knot^k·y^(k) of piece j (at its left end if `coef` is *_AT_0) to `row`
        let add_piece =
            |band: &mut Band, rhs: &mut [f64], row: usize, j: usize, knot: usize, coef: &[f64; 5], k: i32, w: f64| {
                let hj = h[j];
                let f = w * (sigma[knot] / hj).powi(k);
                let (rl, rr) = (hj / sigma[j], hj / sigma[j + 1]);
                band.add(row, 2 * j, coef[1] * f * rl);
                band.add(row, 2 * j + 1, coef[2] * f * rl * rl);
                band.add(row, 2 * j + 2, coef[3] * f * rr);
                band.add(row, 2 * j + 3, coef[4] * f * rr * rr);
                rhs[row] -= coef[0] * f * (y[j + 1] - y[j]);
            };
        // natural ends: y‴ = y⁗ = 0 at t_0 (piece 0, u = 0) and at t_{n−1} (piece n−2, u = 1)
        add_piece(&mut band, &mut rhs, 0, 0, 0, &P3_AT_0, 3, 1.0);
        add_piece(&mut band, &mut rhs, 1, 0, 0, &P4_AT_0, 4, 1.0);
        add_piece(&mut band, &mut rhs, 2 * n - 2, n - 2, n - 1, &P3_AT_1, 3, 1.0);
        add_piece(&mut band, &mut rhs, 2 * n - 1, n - 2, n - 1, &P4_AT_1, 4, 1.0);
        // interior knots: y‴ and y⁗ continuous
        for i in 1..n - 1 {
            add_piece(&mut band, &mut rhs, 2 * i, i - 1, i, &P3_AT_1, 3, 1.0);
            add_piece(&mut band, &mut rhs, 2 * i, i, i, &P3_AT_0, 3, -1.0);
            add_piece(&mut band, &mut rhs, 2 * i + 1, i - 1, i, &P4_AT_1, 4, 1.0);
            add_piece(&mut band, &mut rhs, 2 * i + 1, i, i, &P4_AT_0, 4, -1.0);
        }
        band.solve(&mut rhs, "quintic spline")?;
        let d: Vec<f64> = (0..n).map(|i| rhs[2 * i] / sigma[i]).collect();
        let s: Vec<f64> = (0..n).map(|i| rhs[2 * i + 1] / (sigma[i] * sigma[i])).collect();
        if let Some(row) = rhs.iter().position(|v| !v.is_finite()) {
            return Err(MotionError::Singular { what: "quintic spline", row });
        }
        let k = (0..n - 1)
            .map(|i| {
                let hi = h[i];
                let dy = y[i + 1] - y[i];
                let (d0, d1) = (hi * d[i], hi * d[i + 1]);
                let (s0, s1) = (hi * hi * s[i], hi * hi * s[i + 1]);
                let c3 = 10.0 * dy - 6.0 * d0 - 4.0 * d1 - 1.5 * s0 + 0.5 * s1;
                let c4 = -15.0 * dy + 8.0 * d0 + 7.0 * d1 + 1.5 * s0 - s1;
                let c5 = 6.0 * dy - 3.0 * d0 - 3.0 * d1 - 0.5 * s0 + 0.5 * s1;
                [d0, 0.5 * s0, c3, c4, c5]
            })
            .collect();
        Ok(QuinticSpline { t: t.to_vec(), y: y.to_vec(), d, s, k })
    }

    /// The knot times, s (n).
    pub fn times(&self) -> &[f64] {
        &self.t
    }

    /// The knot values (n).
    pub fn values(&self) -> &[f64] {
        &self.y
    }

    /// The first derivatives at the knots (n), per s.
    pub fn knot_derivatives(&self) -> &[f64] {
        &self.d
    }

    /// The second derivatives at the knots (n), per s².
    pub fn knot_second_derivatives(&self) -> &[f64] {
        &self.s
    }

    /// The value at `t`.
    pub fn value(&self, t: f64) -> f64 {
        self.derivatives(t)[0]
    }

    /// The first derivative at `t`, per s.
    pub fn derivative(&self, t: f64) -> f64 {
        self.eval(t)[1]
    }

    /// The second derivative at `t`, per s².
    pub fn second_derivative(&self, t: f64) -> f64 {
        self.eval(t)[2]
    }

    /// The third derivative at `t`, per s³ (zero outside the data range).
    pub fn third_derivative(&self, t: f64) -> f64 {
        self.derivatives(t)[3]
    }

    /// Value, first and second derivative at `t`.
    pub fn eval(&self, t: f64) -> [f64; 3] {
        let [v, d1, d2, _, _] = self.derivatives(t);
        [v, d1, d2]
    }

    /// Value and derivatives of orders 1 to 4 at `t` (per s^k). Outside the
    /// data range the third and fourth are zero.
    pub fn derivatives(&self, t: f64) -> [f64; 5] {
        let n = self.t.len();
        let (t0, tn) = (self.t[0], self.t[n - 1]);
        if t < t0 {
            let dt = t - t0;
            let (y, d, s) = (self.y[0], self.d[0], self.s[0]);
            [y + dt * (d + 0.5 * s * dt), d + s * dt, s, 0.0, 0.0]
        } else if t > tn {
            let dt = t - tn;
            let (y, d, s) = (self.y[n - 1], self.d[n - 1], self.s[n - 1]);
            [y + dt * (d + 0.5 * s * dt), d + s * dt, s, 0.0, 0.0]
        } else {
            self.piece(interval(&self.t, t), t)
        }
    }

    /// Value and derivatives of orders 1 to 4 of the polynomial of interval
    /// `i` (between knots i and i + 1, i < n − 1) at any time `t`, for
    /// one-sided limits at the knots. `None` if there is no interval `i`.
    pub fn piece_derivatives(&self, i: usize, t: f64) -> Option<[f64; 5]> {
        (i + 1 < self.t.len()).then(|| self.piece(i, t))
    }

    fn piece(&self, i: usize, t: f64) -> [f64; 5] {
        let h = self.t[i + 1] - self.t[i];
        let u = (t - self.t[i]) / h;
        let [k1, k2, k3, k4, k5] = self.k[i];
        let p = self.y[i] + u * (k1 + u * (k2 + u * (k3 + u * (k4 + u * k5))));
        let p1 = k1 + u * (2.0 * k2 + u * (3.0 * k3 + u * (4.0 * k4 + u * 5.0 * k5)));
        let p2 = 2.0 * k2 + u * (6.0 * k3 + u * (12.0 * k4 + u * 20.0 * k5));
        let p3 = 6.0 * k3 + u * (24.0 * k4 + u * 60.0 * k5);
        let p4 = 24.0 * k4 + u * 120.0 * k5;
        let g = 1.0 / h;
        let g2 = g * g;
        [p, p1 * g, p2 * g2, p3 * g2 * g, p4 * g2 * g2]
    }
}

//! The function-based joint: a joint whose rotations and translations are
//! functions of its coordinates (OpenSim's `CustomJoint` and its
//! `SpatialTransform`; the knee of the common gait models translates along
//! splines of the knee angle).
//!
//! A [`CustomJoint`] with `n` coordinates has three rotation axes and three
//! translation axes, each with a function of at most one coordinate. With
//! `θ_i = f_i(q)` and `d_k = g_k(q)`, the child frame M sits in the joint
//! frame F at
//!
//! - `R_FM = R(a_1, θ_1) R(a_2, θ_2) R(a_3, θ_3)` (a body-fixed sequence:
//!   axis `a_i` is carried by the rotations before it),
//! - `p_FM = Σ_k d_k t_k` (the translation axes `t_k` are fixed in F).
//!
//! Its velocities are the coordinates' rates (`nv = nq = n`). Writing
//! `a_i^F = R_1⋯R_{i−1} a_i`, `θ̇_i = f_i′ q̇`, the motion-subspace column
//! of coordinate `j`, in F at F's origin, is
//! `s_j = (w_j, l_j − w_j × p_FM)` with `w_j = Σ_{i: c(i)=j} f_i′ a_i^F`
//! and `l_j = Σ_{k: c(k)=j} g_k′ t_k`, and the velocity-product term is
//! `Σ_j ṡ_j q̇_j = (α, β − α × p_FM − ω × ṗ_FM)` with
//! `α = Σ_i (f_i″ q̇_c(i)² a_i^F + ω_{<i} × θ̇_i a_i^F)`,
//! `ω_{<i} = Σ_{m<i} θ̇_m a_m^F`, `β = Σ_k g_k″ q̇_c(k)² t_k` — exact in
//! the functions' first and second derivatives.
//!
//! The coordinate functions ([`AxisFunction`]) are those of OpenSim:
//! constant, linear, polynomial, the cubic spline of SimmSpline and
//! NaturalCubicSpline (Forsythe, Malcolm & Moler's `SPLINE`: end third
//! derivatives from divided differences; linear beyond the end knots) and a
//! multiple of another function.

use crate::scalar::{Real, real};
use crate::spatial::rotation::rot_unit_axis;
use crate::spatial::{Motion, Transform};
use nalgebra::{Matrix3, Vector3};

/// A function of one coordinate, with exact first and second derivatives.
#[derive(Clone, Debug, PartialEq)]
pub enum AxisFunction {
    /// `f(x) = c`.
    Constant(f64),
    /// `f(x) = slope x + intercept`.
    Linear {
        /// Slope.
        slope: f64,
        /// Value at zero.
        intercept: f64,
    },
    /// `f(x) = Σ c_k x^(n−k)`: coefficients from the highest power down
    /// (OpenSim's order).
    Polynomial(Vec<f64>),
    /// A cubic spline through knots.
    Spline(CubicPieces),
    /// `f(x) = scale · g(x)`.
    Multiplier {
        /// The factor.
        scale: f64,
        /// The function scaled.
        function: Box<AxisFunction>,
    },
}

/// A piecewise cubic `y_i + b_i h + c_i h² + d_i h³`, `h = x − x_i`, on
/// `[x_i, x_{i+1}]`, continued linearly with the end slopes outside
/// `[x_0, x_{n−1}]`.
#[derive(Clone, Debug, PartialEq)]
pub struct CubicPieces {
    x: Vec<f64>,
    y: Vec<f64>,
    b: Vec<f64>,
    c: Vec<f64>,
    d: Vec<f64>,
}

/// Why a coordinate function cannot be built.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum FunctionError {
    /// Knot abscissae and ordinates differ in count, or there are fewer
    /// than two knots.
    #[error("a spline needs as many x as y values and at least 2 knots (got {x} x and {y} y values)")]
    Knots {
        /// Abscissae given.
        x: usize,
        /// Ordinates given.
        y: usize,
    },
    /// The abscissae do not increase.
    #[error("spline knots must increase strictly (x[{index}] = {value} does not exceed the knot before it)")]
    NotIncreasing {
        /// Index of the offending knot.
        index: usize,
        /// Its abscissa.
        value: f64,
    },
    /// A value is not finite.
    #[error("a function coefficient or knot is not finite")]
    NotFinite,
    /// A polynomial without coefficients.
    #[error("a polynomial needs at least one coefficient")]
    EmptyPolynomial,
}

/// Why a function-based joint is invalid; `kind` and `index` name the
/// transform axis (`rotation1` … `translation3`).
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum CustomJointError {
    /// The coordinate names do not match the coordinate count.
    #[error("{names} coordinate names for {coordinates} coordinates")]
    Names {
        /// Names given.
        names: usize,
        /// Coordinates.
        coordinates: usize,
    },
    /// An axis that is not a unit vector.
    #[error("{kind}{index}: axis {axis:?} is not a unit vector")]
    Axis {
        /// `rotation` or `translation`.
        kind: &'static str,
        /// 1-based.
        index: usize,
        /// The axis given.
        axis: [f64; 3],
    },
    /// A coordinate index beyond the joint's coordinates.
    #[error("{kind}{index}: coordinate index {coordinate} is out of range (the joint has {coordinates} coordinates)")]
    Coordinate {
        /// `rotation` or `translation`.
        kind: &'static str,
        /// 1-based.
        index: usize,
        /// The index given.
        coordinate: usize,
        /// The joint's coordinates.
        coordinates: usize,
    },
    /// An axis whose function is invalid.
    #[error("{kind}{index}: {problem}")]
    Function {
        /// `rotation` or `translation`.
        kind: &'static str,
        /// 1-based.
        index: usize,
        /// What is wrong with the function.
        problem: FunctionError,
    },
}

impl CubicPieces {
    /// The spline of Forsythe, Malcolm & Moler (Computer Methods for
    /// Mathematical Computations, 1977, `SPLINE`) through `(x_i, y_i)`: C²,
    /// with the third derivative at each end matched to the cubic through
    /// the four end knots (n ≥ 4), the parabola-free end conditions for
    /// n = 3, and the straight line for n = 2. OpenSim's SimmSpline and
    /// NaturalCubicSpline compute these coefficients.
    pub fn fmm(x: &[f64], y: &[f64]) -> Result<Self, FunctionError> {
        let n = x.len();
        if n != y.len() || n < 2 {
            return Err(FunctionError::Knots { x: x.len(), y: y.len() });
        }
        if x.iter().chain(y).any(|v| !v.is_finite()) {
            return Err(FunctionError::NotFinite);
        }
        if let Some(k) = (1..n).find(|&k| x[k] <= x[k - 1]) {
            return Err(FunctionError::NotIncreasing { index: k, value: x[k] });
        }
        let (mut b, mut c, mut d) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
        if n == 2 {
            b[0] = (y[1] - y[0]) / (x[1] - x[0]);
            b[1] = b[0];
            return Ok(Self { x: x.to_vec(), y: y.to_vec(), b, c, d });
        }
        let nm1 = n - 1;
        // tridiagonal system: b diagonal, d off-diagonal, c right-hand side
        d[0] = x[1] - x[0];
        c[1] = (y[1] - y[0]) / d[0];
        for i in 1..nm1 {
            d[i] = x[i + 1] - x[i];
            b[i] = 2.0 * (d[i - 1] + d[i]);
            c[i + 1] = (y[i + 1] - y[i]) / d[i];
            c[i] = c[i + 1] - c[i];
        }
        // end conditions: third derivatives from divided differences
        b[0] = -d[0];
        b[nm1] = -d[n - 2];
        c[0] = 0.0;
        c[nm1] = 0.0;
        if n > 3 {
            c[0] = c[2] / (x[3] - x[1]) - c[1] / (x[2] - x[0]);
            c[nm1] = c[n - 2] / (x[nm1] - x[n - 3]) - c[n - 3] / (x[n - 2] - x[n - 4]);
            c[0] = c[0] * d[0] * d[0] / (x[3] - x[0]);
            c[nm1] = -c[nm1] * d[n - 2] * d[n - 2] / (x[nm1] - x[n - 4]);
        }
        for i in 1..n {
            let t = d[i - 1] / b[i - 1];
            b[i] -= t * d[i - 1];
            c[i] -= t * c[i - 1];
        }
        c[nm1] /= b[nm1];
        for i in (0..nm1).rev() {
            c[i] = (c[i] - d[i] * c[i + 1]) / b[i];
        }
        b[nm1] = (y[nm1] - y[n - 2]) / d[n - 2] + d[n - 2] * (c[n - 2] + 2.0 * c[nm1]);
        for i in 0..nm1 {
            b[i] = (y[i + 1] - y[i]) / d[i] - d[i] * (c[i + 1] + 2.0 * c[i]);
            d[i] = (c[i + 1] - c[i]) / d[i];
            c[i] *= 3.0;
        }
        c[nm1] *= 3.0;
        d[nm1] = d[n - 2];
        Ok(Self { x: x.to_vec(), y: y.to_vec(), b, c, d })
    }

    /// The knots' abscissae.
    pub fn x(&self) -> &[f64] {
        &self.x
    }

    /// The knots' ordinates.
    pub fn y(&self) -> &[f64] {
        &self.y
    }

    /// Value, first and second derivative at `t`.
    pub fn eval<S: Real>(&self, t: S) -> [S; 3] {
        let n = self.x.len();
        let (x0, xn) = (real::<S>(self.x[0]), real::<S>(self.x[n - 1]));
        if t < x0 {
            let b = real::<S>(self.b[0]);
            return [real::<S>(self.y[0]) + (t - x0) * b, b, S::zero()];
        }
        if t > xn {
            let b = real::<S>(self.b[n - 1]);
            return [real::<S>(self.y[n - 1]) + (t - xn) * b, b, S::zero()];
        }
        // the last knot not beyond t, within 0..n−2
        let (mut lo, mut hi) = (0usize, n - 1);
        while hi - lo > 1 {
            let mid = (lo + hi) / 2;
            if real::<S>(self.x[mid]) <= t {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        let h = t - real::<S>(self.x[lo]);
        let (b, c, d) = (real::<S>(self.b[lo]), real::<S>(self.c[lo]), real::<S>(self.d[lo]));
        let two = real::<S>(2.0);
        let three = real::<S>(3.0);
        [
            real::<S>(self.y[lo]) + h * (b + h * (c + h * d)),
            b + h * (two * c + three * h * d),
            two * c + real::<S>(6.0) * h * d,
        ]
    }
}

impl AxisFunction {
    /// Value, first and second derivative at `x`.
    pub fn eval<S: Real>(&self, x: S) -> [S; 3] {
        match self {
            AxisFunction::Constant(c) => [real(*c), S::zero(), S::zero()],
            AxisFunction::Linear { slope, intercept } => {
                [real::<S>(*slope) * x + real(*intercept), real(*slope), S::zero()]
            }
            AxisFunction::Polynomial(c) => {
                // Horner for p, p′, p″ together
                let (mut p, mut d1, mut d2) = (S::zero(), S::zero(), S::zero());
                for &ck in c {
                    d2 = d2 * x + real::<S>(2.0) * d1;
                    d1 = d1 * x + p;
                    p = p * x + real(ck);
                }
                [p, d1, d2]
            }
            AxisFunction::Spline(s) => s.eval(x),
            AxisFunction::Multiplier { scale, function } => {
                let k = real::<S>(*scale);
                let [f, d1, d2] = function.eval(x);
                [k * f, k * d1, k * d2]
            }
        }
    }

    /// Whether the function is the identity `f(x) = x`.
    pub fn is_identity(&self) -> bool {
        match self {
            AxisFunction::Linear { slope, intercept } => *slope == 1.0 && *intercept == 0.0,
            AxisFunction::Multiplier { scale, function } => *scale == 1.0 && function.is_identity(),
            AxisFunction::Polynomial(c) => {
                c.len() >= 2 && c.iter().enumerate().all(|(k, &v)| v == if k + 2 == c.len() { 1.0 } else { 0.0 })
            }
            _ => false,
        }
    }

    /// The function's value when it is constant (no coordinate can move it).
    pub fn constant_value(&self) -> Option<f64> {
        match self {
            AxisFunction::Constant(c) => Some(*c),
            AxisFunction::Multiplier { scale, function } => function.constant_value().map(|v| scale * v),
            AxisFunction::Polynomial(c) if c.len() == 1 => Some(c[0]),
            AxisFunction::Linear { slope, intercept } if *slope == 0.0 => Some(*intercept),
            _ => None,
        }
    }

    /// Checks that every coefficient is finite.
    pub fn check(&self) -> Result<(), FunctionError> {
        let finite = |v: &[f64]| v.iter().all(|x| x.is_finite());
        let ok = match self {
            AxisFunction::Constant(c) => c.is_finite(),
            AxisFunction::Linear { slope, intercept } => slope.is_finite() && intercept.is_finite(),
            AxisFunction::Polynomial(c) => {
                if c.is_empty() {
                    return Err(FunctionError::EmptyPolynomial);
                }
                finite(c)
            }
            AxisFunction::Spline(s) => finite(&s.x) && finite(&s.y),
            AxisFunction::Multiplier { scale, function } => {
                function.check()?;
                scale.is_finite()
            }
        };
        if ok { Ok(()) } else { Err(FunctionError::NotFinite) }
    }
}

/// One axis of a [`CustomJoint`]: a unit direction and the function of one
/// coordinate (or of none: a constant) that gives the angle (rad) or the
/// displacement (m) along it.
#[derive(Clone, Debug, PartialEq)]
pub struct TransformAxis {
    /// Unit axis, in the joint frame for translations and for the first
    /// rotation, carried by the rotations before it for the others.
    pub axis: Vector3<f64>,
    /// Index of the joint's coordinate the function takes, if any.
    pub coordinate: Option<usize>,
    /// The function.
    pub function: AxisFunction,
}

impl TransformAxis {
    /// An axis held at a constant value.
    pub fn constant(axis: Vector3<f64>, value: f64) -> Self {
        Self { axis, coordinate: None, function: AxisFunction::Constant(value) }
    }

    /// Value and derivatives of the axis's function at the joint's `q`
    /// (derivatives with respect to its coordinate).
    #[inline(always)]
    fn eval<S: Real>(&self, q: &[S]) -> [S; 3] {
        match self.coordinate {
            Some(c) => self.function.eval(q[c]),
            None => [self.function.eval(S::zero())[0], S::zero(), S::zero()],
        }
    }
}

/// A joint whose placement is a function of its coordinates (see the
/// module header). `nq = nv = coordinates`.
#[derive(Clone, Debug, PartialEq)]
pub struct CustomJoint {
    /// Number of coordinates.
    pub coordinates: usize,
    /// The coordinates' names (`coordinates` entries), e.g. OpenSim's
    /// `knee_angle_r`.
    pub names: Vec<String>,
    /// The three rotations, applied in order (body-fixed sequence).
    pub rotations: [TransformAxis; 3],
    /// The three translations, along axes of the joint frame.
    pub translations: [TransformAxis; 3],
}

/// What the joint's functions give at one configuration, in the joint frame
/// F: the child placement, the axes `a_i^F` carried by the rotations, the
/// rotation and translation functions' values and derivatives.
struct Evaluated<S: Real> {
    rot: Matrix3<S>,
    trans: Vector3<S>,
    axes: [Vector3<S>; 3],
    angles: [[S; 3]; 3],
    displacements: [[S; 3]; 3],
}

impl CustomJoint {
    /// Checks the joint: unit-length axes, coordinate indices below the
    /// coordinate count, finite functions.
    pub fn check(&self) -> Result<(), CustomJointError> {
        if self.names.len() != self.coordinates {
            return Err(CustomJointError::Names { names: self.names.len(), coordinates: self.coordinates });
        }
        for (kind, axes) in [("rotation", &self.rotations), ("translation", &self.translations)] {
            for (k, ax) in axes.iter().enumerate() {
                let n = ax.axis.norm();
                if !n.is_finite() || (n - 1.0).abs() > 1e-6 {
                    return Err(CustomJointError::Axis { kind, index: k + 1, axis: ax.axis.into() });
                }
                if let Some(c) = ax.coordinate
                    && c >= self.coordinates
                {
                    return Err(CustomJointError::Coordinate {
                        kind,
                        index: k + 1,
                        coordinate: c,
                        coordinates: self.coordinates,
                    });
                }
                ax.function.check().map_err(|problem| CustomJointError::Function { kind, index: k + 1, problem })?;
            }
        }
        Ok(())
    }

    /// Whether coordinate `k` drives a rotation (its unit is the radian);
    /// otherwise it drives translations only (metres) or nothing.
    pub fn rotational(&self, k: usize) -> bool {
        self.rotations.iter().any(|ax| ax.coordinate == Some(k))
    }

    fn evaluate<S: Real>(&self, q: &[S]) -> Evaluated<S> {
        let c = |v: &Vector3<f64>| v.map(real::<S>);
        let mut rot = Matrix3::identity();
        let mut axes = [Vector3::zeros(); 3];
        let mut angles = [[S::zero(); 3]; 3];
        for (k, ax) in self.rotations.iter().enumerate() {
            let f = ax.eval(q);
            let a = c(&ax.axis);
            axes[k] = rot * a;
            rot *= rot_unit_axis(&a, f[0]);
            angles[k] = f;
        }
        let mut trans = Vector3::zeros();
        let mut displacements = [[S::zero(); 3]; 3];
        for (k, ax) in self.translations.iter().enumerate() {
            let f = ax.eval(q);
            trans += c(&ax.axis) * f[0];
            displacements[k] = f;
        }
        Evaluated { rot, trans, axes, angles, displacements }
    }

    /// The joint motion `X_J(q)`: the child frame in the joint frame.
    pub fn transform<S: Real>(&self, q: &[S]) -> Transform<S> {
        let e = self.evaluate(q);
        Transform::new(e.rot, e.trans)
    }

    /// The motion-subspace columns in the joint frame F, at F's origin, and
    /// the child placement in F.
    fn columns<S: Real>(&self, e: &Evaluated<S>, out: &mut [Motion<S>]) {
        out.iter_mut().for_each(|o| *o = Motion::zero());
        for (k, ax) in self.rotations.iter().enumerate() {
            if let Some(j) = ax.coordinate {
                out[j].ang += e.axes[k] * e.angles[k][1];
            }
        }
        for (k, ax) in self.translations.iter().enumerate() {
            if let Some(j) = ax.coordinate {
                out[j].lin += ax.axis.map(real::<S>) * e.displacements[k][1];
            }
        }
        for o in out.iter_mut() {
            o.lin -= o.ang.cross(&e.trans);
        }
    }

    /// World kinematics: given `pre`, the world placement of the joint
    /// frame, returns the child's world placement and writes the world
    /// motion-subspace columns (at the world origin) when `SUBSPACE`.
    pub(crate) fn world_kinematics<S: Real, const SUBSPACE: bool>(
        &self,
        pre: &Transform<S>,
        q: &[S],
        cdof: &mut [Motion<S>],
    ) -> Transform<S> {
        let e = self.evaluate(q);
        if SUBSPACE {
            self.columns(&e, cdof);
            for s in cdof.iter_mut() {
                *s = pre.act_motion(s);
            }
        }
        Transform::new(pre.rot * e.rot, pre.trans + pre.rot * e.trans)
    }

    /// The motion subspace in the child body frame.
    pub(crate) fn local_subspace<S: Real>(&self, q: &[S], out: &mut [Motion<S>]) {
        let e = self.evaluate(q);
        self.columns(&e, out);
        let x = Transform::new(e.rot, e.trans);
        for s in out.iter_mut() {
            *s = x.inv_act_motion(s);
        }
    }

    /// The velocity-product term of the joint's own motion, `Σ_j ṡ_j q̇_j`
    /// (module header), mapped to the world by `pre`, the joint frame's
    /// world placement. The parent's share `v_λ × v_J` is not included.
    pub(crate) fn own_bias<S: Real>(&self, pre: &Transform<S>, q: &[S], qd: &[S]) -> Motion<S> {
        let e = self.evaluate(q);
        let c = |v: &Vector3<f64>| v.map(real::<S>);
        let rate = |ax: &TransformAxis| ax.coordinate.map_or(S::zero(), |j| qd[j]);
        let mut alpha = Vector3::zeros();
        let mut omega = Vector3::zeros();
        for (k, ax) in self.rotations.iter().enumerate() {
            let r = rate(ax);
            let [_, d1, d2] = e.angles[k];
            let theta_dot = d1 * r;
            alpha += e.axes[k] * (d2 * r * r) + omega.cross(&(e.axes[k] * theta_dot));
            omega += e.axes[k] * theta_dot;
        }
        let mut beta = Vector3::zeros();
        let mut pdot = Vector3::zeros();
        for (k, ax) in self.translations.iter().enumerate() {
            let r = rate(ax);
            let [_, d1, d2] = e.displacements[k];
            beta += c(&ax.axis) * (d2 * r * r);
            pdot += c(&ax.axis) * (d1 * r);
        }
        let local = Motion::new(alpha, beta - alpha.cross(&e.trans) - omega.cross(&pdot));
        pre.act_motion(&local)
    }

    /// The coordinates whose placement is nearest `x` (the child frame in
    /// the joint frame), by Gauss–Newton from `near` on the rotation vector
    /// and translation errors (least squares where the joint cannot reach
    /// `x`).
    pub(crate) fn coordinates_of(&self, x: &Transform<f64>, near: &[f64], out: &mut [f64]) {
        out.copy_from_slice(near);
        let n = self.coordinates;
        let mut cols = vec![Motion::zero(); n];
        for _ in 0..50 {
            let e = self.evaluate(out);
            let rel = nalgebra::UnitQuaternion::from_matrix(&e.rot.tr_mul(&x.rot));
            let err_rot = e.rot * crate::spatial::rotation::log_so3(&rel);
            let err = nalgebra::Vector6::new(
                err_rot.x,
                err_rot.y,
                err_rot.z,
                x.trans.x - e.trans.x,
                x.trans.y - e.trans.y,
                x.trans.z - e.trans.z,
            );
            if err.norm() < 1e-13 {
                return;
            }
            self.columns(&e, &mut cols);
            let jac = nalgebra::DMatrix::from_fn(6, n, |r, j| {
                let point = cols[j].lin + cols[j].ang.cross(&e.trans);
                if r < 3 { cols[j].ang[r] } else { point[r - 3] }
            });
            let Ok(step) = jac.svd(true, true).solve(&nalgebra::DVector::from_column_slice(err.as_slice()), 1e-12)
            else {
                return;
            };
            if step.norm() < 1e-15 {
                return;
            }
            for (o, d) in out.iter_mut().zip(step.iter()) {
                *o += d;
            }
        }
    }
}

//! Joint-space key frames (as paper 001's Fig. 2 gives its walking step: a
//! list of times and, per frame, the values of named coordinates), made a
//! smooth motion by one interpolating cubic spline per coordinate
//! ([`CubicSpline`], natural or periodic), with analytic velocities and
//! accelerations.
//!
//! A periodic motion's last frame closes the cycle: it must repeat the first
//! frame's values (to 1e-12 of each column's largest magnitude) and its time
//! is t_0 + period. Times then wrap; a non-periodic motion continues
//! linearly (constant velocity, zero acceleration) outside its frames.
//! Evaluation finds the interval once for all coordinates and allocates
//! nothing.

use super::spline::{CubicEnd, CubicSpline};
use super::{MotionError, check_len};

/// Key frames of named coordinates: `values[f][c]` is coordinate
/// `names[c]` at `times[f]` (units of the coordinate: rad or m; times in
/// s, strictly increasing, at least 2 frames).
#[derive(Clone, Debug, PartialEq, Default)]
pub struct KeyFrames {
    /// Coordinate names (columns), unique.
    pub names: Vec<String>,
    /// Frame times, s (one per frame).
    pub times: Vec<f64>,
    /// Per frame, one value per name.
    pub values: Vec<Vec<f64>>,
    /// Whether the motion repeats; the last frame must then equal the first
    /// and the period is `times[last] − times[0]`.
    pub periodic: bool,
}

/// A motion interpolated through [`KeyFrames`]: one cubic spline per
/// coordinate, all on the same knot times.
#[derive(Clone, Debug, PartialEq)]
pub struct KeyFrameMotion {
    names: Vec<String>,
    splines: Vec<CubicSpline>,
    periodic: bool,
}

impl KeyFrameMotion {
    /// Checks the frames and builds the splines. Errors name the frame and
    /// column: fewer than 2 frames, no or duplicate names, a frame with the
    /// wrong number of values, a time that is not finite or not after the
    /// previous one, a value that is not finite, a periodic last frame that
    /// does not repeat the first.
    pub fn new(frames: &KeyFrames) -> Result<KeyFrameMotion, MotionError> {
        let KeyFrames { names, times, values, periodic } = frames;
        if names.is_empty() {
            return Err(MotionError::TooShort { argument: "names", min: 1, found: 0 });
        }
        for (i, n) in names.iter().enumerate() {
            if names[..i].contains(n) {
                return Err(MotionError::DuplicateName(n.clone()));
            }
        }
        if times.len() < 2 {
            return Err(MotionError::TooShort { argument: "times", min: 2, found: times.len() });
        }
        check_len("values", values.len(), times.len(), "one frame per time")?;
        for (f, &t) in times.iter().enumerate() {
            let previous = if f == 0 { f64::NAN } else { times[f - 1] };
            if !t.is_finite() || (f > 0 && t <= previous) {
                return Err(MotionError::FrameTime { frame: f, time: t, previous });
            }
            let row = &values[f];
            if row.len() != names.len() {
                return Err(MotionError::FrameLength { frame: f, time: t, expected: names.len(), found: row.len() });
            }
            if let Some(c) = row.iter().position(|v| !v.is_finite()) {
                return Err(MotionError::FrameNotFinite { frame: f, time: t, column: names[c].clone(), value: row[c] });
            }
        }
        let end = if *periodic { CubicEnd::Periodic } else { CubicEnd::Natural };
        let last = values.len() - 1;
        let mut column = vec![0.0; times.len()];
        let mut splines = Vec::with_capacity(names.len());
        for (c, name) in names.iter().enumerate() {
            for (f, row) in values.iter().enumerate() {
                column[f] = row[c];
            }
            let spline = CubicSpline::new(times, &column, end).map_err(|e| match e {
                MotionError::NotPeriodic { .. } => {
                    MotionError::FrameNotPeriodic { column: name.clone(), first: values[0][c], last: values[last][c] }
                }
                e => e,
            })?;
            splines.push(spline);
        }
        Ok(KeyFrameMotion { names: names.clone(), splines, periodic: *periodic })
    }

    /// The coordinate names, in the order of `eval`'s outputs.
    pub fn names(&self) -> &[String] {
        &self.names
    }

    /// The index of a coordinate.
    pub fn index(&self, name: &str) -> Option<usize> {
        self.names.iter().position(|n| n == name)
    }

    /// The spline of coordinate `i`.
    pub fn spline(&self, i: usize) -> Option<&CubicSpline> {
        self.splines.get(i)
    }

    /// Whether the motion repeats.
    pub fn is_periodic(&self) -> bool {
        self.periodic
    }

    /// The time of the first frame, s.
    pub fn start_time(&self) -> f64 {
        self.splines[0].times()[0]
    }

    /// From the first frame to the last (the period if periodic), s.
    pub fn duration(&self) -> f64 {
        let t = self.splines[0].times();
        t[t.len() - 1] - t[0]
    }

    /// Positions, velocities (per s) and accelerations (per s²) of every
    /// coordinate at time `t`, s, into `q`, `v`, `a` (one entry per name).
    /// Allocates nothing; errors only if a slice has the wrong length.
    pub fn eval(&self, t: f64, q: &mut [f64], v: &mut [f64], a: &mut [f64]) -> Result<(), MotionError> {
        let n = self.names.len();
        check_len("q", q.len(), n, "one per coordinate")?;
        check_len("v", v.len(), n, "one per coordinate")?;
        check_len("a", a.len(), n, "one per coordinate")?;
        let at = self.splines[0].locate(t);
        for (i, s) in self.splines.iter().enumerate() {
            [q[i], v[i], a[i]] = s.eval_located(at);
        }
        Ok(())
    }
}

impl KeyFrames {
    /// The interpolated motion ([`KeyFrameMotion::new`]).
    pub fn motion(&self) -> Result<KeyFrameMotion, MotionError> {
        KeyFrameMotion::new(self)
    }
}

//! A parametric walking cycle: sagittal hip flexion, knee flexion and ankle
//! dorsiflexion of both legs as periodic functions of the gait-cycle phase,
//! from speed, cadence and step length.
//!
//! **Timing.** Any two of speed v (m/s), cadence c (steps/min) and step
//! length L (m) give the third, v = L c / 60; given all three, they must
//! agree within 1 %. Accepted ranges: v 0.2–3 m/s, c 40–200 steps/min,
//! L 0.1–1.5 m (a derived value must fall in its range too). A stride (gait
//! cycle) is two steps: T = 120 / c s, stride length 2 L. The phase
//! φ = t / T (mod 1) starts at the right heel strike; the left leg runs half
//! a cycle behind, q_l(φ) = q_r(φ − ½). The pelvis moves forward at v
//! (prescribe pelvis_tx = v t).
//!
//! **Shapes.** Each joint's curve at about 1.3 m/s is defined by landmarks
//! (percent of cycle, degrees; the `*_LANDMARKS` tables) placed within the
//! normative sagittal ranges (Winter, *The Biomechanics and Motor Control
//! of Human Gait*, 1991; Perry, *Gait Analysis*, 1992) — hip about +30° at
//! heel strike, about −10° at 52 %, about +32° in late swing; knee about 5°
//! at heel strike, a loading peak near 18° at 15 %, about 5° at 40 %, a
//! swing peak near 60° at 72 %; ankle 0° at heel strike, about −5° at 8 %,
//! about +10° at 45 %, about −17.5° at toe-off (63 %). They are ranges, not a
//! reproduction of any published table. A periodic cubic spline through
//! the landmarks, sampled at 720 phases, is projected on its first
//! [`HARMONICS`] Fourier harmonics (the discrete least-squares fit), so
//! that the curves are smooth (C^∞) with analytic velocities and
//! accelerations; they stay within 1.1° of the landmarks.
//!
//! **Speed.** The hip's excursion about its cycle mean and the knee's
//! angle are scaled by s = (v / 1.3)^{1/2}, clamped to 0.7–1.2; the ankle
//! is left as it is. A simple rule (slower walking has smaller hip and knee
//! excursions), not a regression.
//!
//! **Conventions.** Angles in radians in the API (degrees only in the
//! landmark tables): hip flexion positive (thigh forward), knee flexion
//! positive (shank behind the thigh's line), ankle dorsiflexion positive
//! (toes up); zero is the standing posture.

use super::keyframes::{KeyFrameMotion, KeyFrames};
use super::spline::{CubicEnd, CubicSpline};
use super::{MotionError, check_len};
use std::f64::consts::PI;
use std::sync::OnceLock;

/// Hip flexion landmarks at about 1.3 m/s: (percent of cycle from heel
/// strike, degrees).
pub const HIP_FLEXION_LANDMARKS: &[(f64, f64)] = &[
    (0.0, 30.0),
    (8.0, 29.0),
    (15.0, 24.0),
    (25.0, 14.0),
    (35.0, 4.0),
    (45.0, -6.0),
    (52.0, -10.0),
    (58.0, -7.0),
    (62.0, -3.0),
    (70.0, 10.0),
    (78.0, 22.0),
    (85.0, 30.0),
    (90.0, 32.0),
    (95.0, 31.0),
];

/// Knee flexion landmarks at about 1.3 m/s: (percent of cycle, degrees).
pub const KNEE_FLEXION_LANDMARKS: &[(f64, f64)] = &[
    (0.0, 5.0),
    (5.0, 10.0),
    (10.0, 16.0),
    (15.0, 18.0),
    (20.0, 16.0),
    (30.0, 9.0),
    (40.0, 5.0),
    (45.0, 6.0),
    (50.0, 10.0),
    (55.0, 20.0),
    (62.0, 38.0),
    (66.0, 50.0),
    (70.0, 59.0),
    (74.0, 59.0),
    (80.0, 50.0),
    (86.0, 32.0),
    (92.0, 13.0),
    (97.0, 4.0),
];

/// Ankle dorsiflexion landmarks at about 1.3 m/s: (percent of cycle,
/// degrees).
pub const ANKLE_DORSIFLEXION_LANDMARKS: &[(f64, f64)] = &[
    (0.0, 0.0),
    (4.0, -3.0),
    (8.0, -5.0),
    (12.0, -3.0),
    (20.0, 2.0),
    (30.0, 6.0),
    (40.0, 9.0),
    (46.0, 10.0),
    (51.0, 8.0),
    (55.0, 1.0),
    (58.0, -7.0),
    (62.0, -18.0),
    (66.0, -14.0),
    (70.0, -7.0),
    (76.0, -2.0),
    (82.0, 0.0),
    (90.0, 1.0),
    (96.0, 0.5),
];

/// The number of Fourier harmonics of each curve.
pub const HARMONICS: usize = 8;

/// The coordinates a [`GaitPattern`] produces, in order.
pub const GAIT_COORDINATES: [&str; 6] = [
    "hip_flexion_r",
    "knee_flexion_r",
    "ankle_dorsiflexion_r",
    "hip_flexion_l",
    "knee_flexion_l",
    "ankle_dorsiflexion_l",
];

/// The speed the landmarks describe, m/s.
pub const REFERENCE_SPEED: f64 = 1.3;

/// Speed (m/s), cadence (steps/min) and step length (m): give any two, or
/// all three consistently.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct GaitParameters {
    /// Walking speed, m/s.
    pub speed: Option<f64>,
    /// Steps per minute (two steps per stride).
    pub cadence: Option<f64>,
    /// Step length (heel strike to the other foot's heel strike), m.
    pub step_length: Option<f64>,
}

/// Resolved gait timing: all three parameters.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GaitTiming {
    /// Walking speed, m/s.
    pub speed: f64,
    /// Steps per minute.
    pub cadence: f64,
    /// Step length, m.
    pub step_length: f64,
}

impl GaitTiming {
    /// The gait cycle (stride, two steps), s: 120 / cadence.
    pub fn stride_time(&self) -> f64 {
        120.0 / self.cadence
    }

    /// The stride length (two steps), m.
    pub fn stride_length(&self) -> f64 {
        2.0 * self.step_length
    }
}

fn check_range(argument: &'static str, value: f64, lo: f64, hi: f64, unit: &str) -> Result<(), MotionError> {
    if !(lo..=hi).contains(&value) {
        return Err(MotionError::OutOfRange { argument, value, expected: format!("{lo} to {hi} {unit}") });
    }
    Ok(())
}

impl GaitParameters {
    /// From speed (m/s) and cadence (steps/min).
    pub fn from_speed_cadence(speed: f64, cadence: f64) -> GaitParameters {
        GaitParameters { speed: Some(speed), cadence: Some(cadence), step_length: None }
    }

    /// From speed (m/s) and step length (m).
    pub fn from_speed_step_length(speed: f64, step_length: f64) -> GaitParameters {
        GaitParameters { speed: Some(speed), cadence: None, step_length: Some(step_length) }
    }

    /// From cadence (steps/min) and step length (m).
    pub fn from_cadence_step_length(cadence: f64, step_length: f64) -> GaitParameters {
        GaitParameters { speed: None, cadence: Some(cadence), step_length: Some(step_length) }
    }

    /// Completes the parameters (v = L c / 60) and checks their ranges
    /// (speed 0.2–3 m/s, cadence 40–200 steps/min, step length 0.1–1.5 m)
    /// and, if all three are given, their agreement within 1 %.
    pub fn resolve(&self) -> Result<GaitTiming, MotionError> {
        let given = [self.speed, self.cadence, self.step_length].iter().filter(|p| p.is_some()).count();
        if let Some(v) = self.speed {
            check_range("speed", v, 0.2, 3.0, "m/s")?;
        }
        if let Some(c) = self.cadence {
            check_range("cadence", c, 40.0, 200.0, "steps/min")?;
        }
        if let Some(l) = self.step_length {
            check_range("step_length", l, 0.1, 1.5, "m")?;
        }
        let timing = match (self.speed, self.cadence, self.step_length) {
            (Some(speed), Some(cadence), Some(step_length)) => {
                let implied = step_length * cadence / 60.0;
                if (speed - implied).abs() > 0.01 * implied {
                    return Err(MotionError::InconsistentGait { speed, cadence, step_length, implied });
                }
                GaitTiming { speed, cadence, step_length }
            }
            (Some(speed), Some(cadence), None) => {
                let step_length = 60.0 * speed / cadence;
                check_range("step_length (speed × 60 / cadence)", step_length, 0.1, 1.5, "m")?;
                GaitTiming { speed, cadence, step_length }
            }
            (Some(speed), None, Some(step_length)) => {
                let cadence = 60.0 * speed / step_length;
                check_range("cadence (speed × 60 / step_length)", cadence, 40.0, 200.0, "steps/min")?;
                GaitTiming { speed, cadence, step_length }
            }
            (None, Some(cadence), Some(step_length)) => {
                let speed = step_length * cadence / 60.0;
                check_range("speed (step_length × cadence / 60)", speed, 0.2, 3.0, "m/s")?;
                GaitTiming { speed, cadence, step_length }
            }
            _ => return Err(MotionError::UnderdeterminedGait { given }),
        };
        Ok(timing)
    }
}

/// Fourier coefficients of a curve: [a_0, a_1, b_1, ..., a_K, b_K] of
/// q(φ) = a_0 + Σ a_k cos 2πkφ + b_k sin 2πkφ.
type Series = [f64; 2 * HARMONICS + 1];

/// Phases sampled for the projection on the harmonics.
const SAMPLES: usize = 720;

/// The Fourier series of the periodic cubic spline through `landmarks`
/// (percent, degrees), in radians.
fn fit(landmarks: &[(f64, f64)]) -> Series {
    let mut phase: Vec<f64> = landmarks.iter().map(|p| p.0 / 100.0).collect();
    let mut value: Vec<f64> = landmarks.iter().map(|p| p.1.to_radians()).collect();
    phase.push(1.0);
    value.push(value[0]);
    // the tables are constants: strictly increasing phases and a closed cycle by construction
    let spline = CubicSpline::new(&phase, &value, CubicEnd::Periodic).expect("landmark tables are well formed");
    let mut c = [0.0; 2 * HARMONICS + 1];
    for j in 0..SAMPLES {
        let phi = j as f64 / SAMPLES as f64;
        let y = spline.value(phi);
        c[0] += y / SAMPLES as f64;
        for k in 1..=HARMONICS {
            let th = 2.0 * PI * k as f64 * phi;
            c[2 * k - 1] += 2.0 * y * th.cos() / SAMPLES as f64;
            c[2 * k] += 2.0 * y * th.sin() / SAMPLES as f64;
        }
    }
    c
}

/// Value and first two phase derivatives (per cycle, per cycle²) of a series.
fn series_eval(c: &Series, phi: f64) -> [f64; 3] {
    let th = 2.0 * PI * phi;
    let (s1, c1) = th.sin_cos();
    let (mut sk, mut ck) = (s1, c1);
    let mut out = [c[0], 0.0, 0.0];
    for k in 1..=HARMONICS {
        let w = 2.0 * PI * k as f64;
        let (a, b) = (c[2 * k - 1], c[2 * k]);
        let f = a * ck + b * sk;
        out[0] += f;
        out[1] += w * (b * ck - a * sk);
        out[2] -= w * w * f;
        (sk, ck) = (sk * c1 + ck * s1, ck * c1 - sk * s1);
    }
    out
}

/// A walking cycle of the six sagittal leg angles ([`GAIT_COORDINATES`]).
///
/// ```
/// use humdyn::motion::{GaitParameters, GaitPattern};
/// let gait = GaitPattern::new(&GaitParameters::from_speed_cadence(1.3, 110.0)).unwrap();
/// assert!((gait.stride_time() - 120.0 / 110.0).abs() < 1e-12);
/// let (mut q, mut v, mut a) = ([0.0; 6], [0.0; 6], [0.0; 6]);
/// gait.eval(0.0, &mut q, &mut v, &mut a).unwrap();
/// assert!((q[0].to_degrees() - 30.0).abs() < 3.0); // right hip at heel strike
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct GaitPattern {
    timing: GaitTiming,
    scale: f64,
    /// Hip, knee and ankle series (rad), speed scaling applied.
    series: [Series; 3],
}

impl GaitPattern {
    /// The pattern for these parameters ([`GaitParameters::resolve`]'s
    /// errors).
    pub fn new(parameters: &GaitParameters) -> Result<GaitPattern, MotionError> {
        let timing = parameters.resolve()?;
        let scale = (timing.speed / REFERENCE_SPEED).sqrt().clamp(0.7, 1.2);
        static NORMATIVE: OnceLock<[Series; 3]> = OnceLock::new();
        let [mut hip, mut knee, ankle] = *NORMATIVE.get_or_init(|| {
            [fit(HIP_FLEXION_LANDMARKS), fit(KNEE_FLEXION_LANDMARKS), fit(ANKLE_DORSIFLEXION_LANDMARKS)]
        });
        for c in &mut hip[1..] {
            *c *= scale; // excursion about the mean
        }
        for c in &mut knee {
            *c *= scale; // the whole angle
        }
        Ok(GaitPattern { timing, scale, series: [hip, knee, ankle] })
    }

    /// The coordinate names, in the order of `eval`'s outputs.
    pub fn names(&self) -> &'static [&'static str; 6] {
        &GAIT_COORDINATES
    }

    /// Speed, cadence and step length.
    pub fn timing(&self) -> &GaitTiming {
        &self.timing
    }

    /// The forward speed of the pelvis, m/s.
    pub fn speed(&self) -> f64 {
        self.timing.speed
    }

    /// The gait cycle's duration, s (120 / cadence).
    pub fn stride_time(&self) -> f64 {
        self.timing.stride_time()
    }

    /// The amplitude scale s of the hip and knee curves.
    pub fn amplitude_scale(&self) -> f64 {
        self.scale
    }

    /// The pelvis' forward position at `t`, m (speed × t).
    pub fn pelvis_tx(&self, t: f64) -> f64 {
        self.timing.speed * t
    }

    /// The six angles (rad) at the right leg's phase `phase` (cycles from
    /// its heel strike).
    pub fn angles_at_phase(&self, phase: f64) -> [f64; 6] {
        let mut q = [0.0; 6];
        for (leg, shift) in [(0, 0.0), (1, 0.5)] {
            for j in 0..3 {
                q[3 * leg + j] = series_eval(&self.series[j], phase - shift)[0];
            }
        }
        q
    }

    /// Angles (rad), angular velocities (rad/s) and accelerations (rad/s²)
    /// of the six coordinates at time `t`, s (t = 0 at a right heel
    /// strike), into slices of 6. Allocates nothing; errors only if a slice
    /// has the wrong length.
    pub fn eval(&self, t: f64, q: &mut [f64], v: &mut [f64], a: &mut [f64]) -> Result<(), MotionError> {
        check_len("q", q.len(), 6, "one per gait coordinate")?;
        check_len("v", v.len(), 6, "one per gait coordinate")?;
        check_len("a", a.len(), 6, "one per gait coordinate")?;
        let period = self.stride_time();
        let phase = (t / period).rem_euclid(1.0);
        for (leg, shift) in [(0, 0.0), (1, 0.5)] {
            for j in 0..3 {
                let [x, dx, ddx] = series_eval(&self.series[j], phase - shift);
                let i = 3 * leg + j;
                q[i] = x;
                v[i] = dx / period;
                a[i] = ddx / (period * period);
            }
        }
        Ok(())
    }

    /// One cycle as periodic key frames: `frames_per_cycle` equally spaced
    /// frames from t = 0 plus the closing frame at t = T (equal to the
    /// first). `frames_per_cycle` from 4 to 10 000.
    pub fn key_frames(&self, frames_per_cycle: usize) -> Result<KeyFrames, MotionError> {
        if !(4..=10_000).contains(&frames_per_cycle) {
            return Err(MotionError::OutOfRange {
                argument: "frames_per_cycle",
                value: frames_per_cycle as f64,
                expected: "4 to 10000".into(),
            });
        }
        let period = self.stride_time();
        let n = frames_per_cycle;
        let times: Vec<f64> = (0..=n).map(|k| if k == n { period } else { period * k as f64 / n as f64 }).collect();
        let mut values: Vec<Vec<f64>> = (0..n).map(|k| self.angles_at_phase(k as f64 / n as f64).to_vec()).collect();
        values.push(values[0].clone());
        Ok(KeyFrames { names: GAIT_COORDINATES.iter().map(|s| s.to_string()).collect(), times, values, periodic: true })
    }

    /// [`key_frames`](Self::key_frames) interpolated by periodic cubic
    /// splines.
    pub fn to_motion(&self, frames_per_cycle: usize) -> Result<KeyFrameMotion, MotionError> {
        KeyFrameMotion::new(&self.key_frames(frames_per_cycle)?)
    }
}

//! A prescribed motion of the human body for a scenario: joint angles from
//! the gait pattern or from key frames of the model's own coordinates and
//! of the pelvis's angles ([`PELVIS_ANGLES`]), a constant pelvis tilt,
//! which leg supports when, and how many cycles — turned into planted
//! frames ([`super::planted`]).
//!
//! **The pelvis's angles** turn the root from its standing orientation
//! about the world's axes (x forward, y left, z up), as a gait lab reports
//! them for the right side: `R = R_z(rotation) R_x(−obliquity)
//! R_y(tilt) R_standing`, tilt anterior positive (the top forward),
//! obliquity with the right side up positive, rotation with the right side
//! forward positive. On the rigid-spine body the trunk turns with the
//! pelvis.

use super::{GaitPattern, KeyFrameMotion, MotionError, Planted, plant};
use crate::model::Model;
use nalgebra::{UnitQuaternion, Vector3};

/// The pelvis's angles key frames may give besides the model's
/// coordinates (the module notes).
pub const PELVIS_ANGLES: [&str; 3] = ["pelvis_tilt", "pelvis_obliquity", "pelvis_rotation"];

/// The root's orientation that the pelvis's angles `[tilt, obliquity,
/// rotation]` (rad) give, turned from `base` (the module notes):
/// `R_z(rotation) R_x(−obliquity) R_y(tilt) base`.
pub fn pelvis_orientation(angles: [f64; 3], base: &UnitQuaternion<f64>) -> UnitQuaternion<f64> {
    let [tilt, obliquity, rotation] = angles;
    UnitQuaternion::from_axis_angle(&Vector3::z_axis(), rotation)
        * UnitQuaternion::from_axis_angle(&Vector3::x_axis(), -obliquity)
        * UnitQuaternion::from_axis_angle(&Vector3::y_axis(), tilt)
        * base
}

/// The angular velocity (world axes, rad/s) of [`pelvis_orientation`] at
/// `angles` (rad) turning at `rates` (rad/s):
/// `ω = ṙ e_z − R_z ȯ e_x + R_z R_x(−o) ṫ e_y`.
pub fn pelvis_angular_velocity(angles: [f64; 3], rates: [f64; 3]) -> Vector3<f64> {
    let [_, obliquity, rotation] = angles;
    let [dt, dob, drot] = rates;
    let rz = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), rotation);
    let rx = UnitQuaternion::from_axis_angle(&Vector3::x_axis(), -obliquity);
    Vector3::z() * drot - rz * Vector3::x() * dob + rz * rx * Vector3::y() * dt
}

/// Where the joint angles come from.
#[derive(Clone, Debug)]
pub enum Source {
    /// The parametric gait pattern (hips, knees, ankles).
    Gait(Box<GaitPattern>),
    /// Key frames of model coordinates: the motion and the q index of each
    /// of its columns, or `nq + k` for the pelvis angle
    /// [`PELVIS_ANGLES`]`[k]` (rad).
    KeyFrames(KeyFrameMotion, Vec<usize>),
}

/// A prescribed motion, ready to place on the ground.
#[derive(Clone, Debug)]
pub struct PrescribedMotion {
    /// The joint angles.
    pub source: Source,
    /// Anterior tilt of the pelvis from the standing pose, rad.
    pub pelvis_tilt: f64,
    /// Number of cycles.
    pub cycles: f64,
    /// The part of each cycle the right leg supports, as fractions
    /// `[start, end)` of the cycle; the left supports the rest.
    pub right_support: [f64; 2],
    /// The double support after each change of supporting foot, as a
    /// fraction of the cycle.
    pub double_support: f64,
    /// Whether the root's path is balanced over the feet
    /// ([`plant`]'s residual reduction).
    pub balance: bool,
}

impl PrescribedMotion {
    /// The cycle's duration, s.
    pub fn period(&self) -> f64 {
        match &self.source {
            Source::Gait(g) => g.stride_time(),
            Source::KeyFrames(k, _) => k.duration(),
        }
    }

    /// The whole motion's duration, s.
    pub fn duration(&self) -> f64 {
        self.period() * self.cycles
    }

    /// The supporting foot at `t` (0 right, 1 left).
    pub fn support(&self, t: f64) -> usize {
        let phase = (t / self.period()).rem_euclid(1.0);
        let [a, b] = self.right_support;
        let right = if a <= b { phase >= a && phase < b } else { phase >= a || phase < b };
        usize::from(!right)
    }

    /// The frames at `rate` (Hz) over the whole motion and `pad` cycles
    /// before and after it (the motion is periodic: a lead-in and a
    /// lead-out keep a filter's ends off the motion), placed on the ground
    /// at height 0 with the supporting foot rolling. The motion's own
    /// frames are those at 0 ≤ t ≤ [`Self::duration`].
    pub fn frames(&self, model: &Model, rate: f64, pad: usize) -> Result<Planted, MotionError> {
        let n = (self.duration() * rate).round().max(2.0) as usize;
        let dt = self.duration() / n as f64;
        let lead = (pad as f64 * self.period() / dt).round() as i64;
        let times: Vec<f64> = (-lead..=n as i64 + lead).map(|k| k as f64 * dt).collect();
        let idx = |j: &str| model.joint_index(j).map(|b| model.idx_q(b));
        let legs: Option<Vec<[usize; 3]>> = ["r", "l"]
            .iter()
            .map(|s| Some([idx(&format!("hip_{s}"))?, idx(&format!("knee_{s}"))?, idx(&format!("ankle_{s}"))?]))
            .collect();
        let root = idx("root");
        let tilt = UnitQuaternion::from_axis_angle(&Vector3::y_axis(), self.pelvis_tilt);
        let mut buf = vec![0.0; 6];
        let (mut vd, mut ad) = (vec![0.0; 6], vec![0.0; 6]);
        let mut kq = vec![];
        let nq = model.nq();
        plant(
            model,
            &times,
            0.0,
            |t, q| {
                let mut pelvis = [0.0; 3];
                match &self.source {
                    Source::Gait(g) => {
                        let legs = legs.as_ref().ok_or(MotionError::OutOfRange {
                            argument: "model",
                            value: f64::NAN,
                            expected: "the human body's hip, knee and ankle joints".into(),
                        })?;
                        g.eval(t, &mut buf, &mut vd, &mut ad)?;
                        // flexion, knee flexion, dorsiflexion → the human's signs
                        for (k, [hip, knee, ankle]) in legs.iter().enumerate() {
                            q[*hip] = -buf[3 * k];
                            q[*knee] = buf[3 * k + 1];
                            q[*ankle] = -buf[3 * k + 2];
                        }
                    }
                    Source::KeyFrames(m, index) => {
                        kq.resize(index.len(), 0.0);
                        let (mut v, mut a) = (vec![0.0; index.len()], vec![0.0; index.len()]);
                        let period = m.duration();
                        m.eval(m.start_time() + t.rem_euclid(period), &mut kq, &mut v, &mut a)?;
                        for (&i, &x) in index.iter().zip(&kq) {
                            match pelvis.get_mut(i.wrapping_sub(nq)) {
                                Some(angle) => *angle = x,
                                None => q[i] = x,
                            }
                        }
                    }
                }
                if let Some(r) = root {
                    let base = UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(
                        q[r + 3],
                        q[r + 4],
                        q[r + 5],
                        q[r + 6],
                    ));
                    let turned = pelvis_orientation(pelvis, &(tilt * base));
                    q[r + 3..r + 7].copy_from_slice(&[turned.w, turned.i, turned.j, turned.k]);
                }
                Ok(())
            },
            |t| Some(self.support(t)),
            self.double_support * self.period(),
            self.balance,
        )
    }
}

//! A foot's rocker: the smooth convex sole a supporting foot rolls on
//! ([`super::planted`]), from the heel site to a front point (the
//! metatarsal heads, where a walking foot pivots after heel rise while its
//! toes stay flat; the foot is one rigid segment, as in the OpenSim gait
//! models whose inverse kinematics give measured angles), given by its
//! radius of curvature as a function of the foot's pitch θ (toes down
//! positive),
//!
//! ```text
//! ρ(θ) = r + A exp(−(θ/w)²),   A = L / (w √π)
//! ```
//!
//! with L the heel–front length, r = [`END_RADIUS`] the rounding of the
//! heel and of the front, w = [`FLAT_WIDTH`]. Its contact point for pitch θ is
//! p(θ) = p(0) + ∫₀^θ ρ(φ) (cos φ, sin φ) dφ (forward, up): the heel for a
//! foot whose toes point up, the sole's middle when the foot is flat (the
//! curve sags 2–3 mm there), the front from heel rise. The
//! contact point moves continuously along the sole and the curve has a
//! continuous curvature, so a motion rolled on it has continuous velocities
//! and accelerations.

use nalgebra::{Matrix3, Vector3};

/// The rounding radius of the rocker's heel and toe, m.
pub const END_RADIUS: f64 = 0.025;

/// The pitch over which the rocker's contact passes from the heel to the
/// toe (its flat part), rad: 2°.
pub const FLAT_WIDTH: f64 = 0.035;

/// A foot's rocker (the module's equations), in the foot's frame.
#[derive(Clone, Debug)]
pub(crate) struct Rocker {
    /// The foot's forward axis (heel to toe, level in the standing pose).
    forward: Vector3<f64>,
    /// The foot's up axis (world up in the standing pose).
    up: Vector3<f64>,
    /// The heel's point at the sole's level on the foot's midline, m.
    heel: Vector3<f64>,
    /// Heel–toe length L, m.
    length: f64,
    /// How far the rocker's middle lies below the sole's level, m (its ends
    /// are at the level).
    sag: f64,
}

impl Rocker {
    /// The rocker of a foot whose standing orientation is `rot` (world from
    /// foot), from its heel site to `front` (its toe), its sole
    /// sites `sole` setting the midline; positions in the foot's frame, m.
    pub(crate) fn new(rot: &Matrix3<f64>, heel: Vector3<f64>, front: Vector3<f64>, sole: &[Vector3<f64>]) -> Self {
        let up = rot.transpose() * Vector3::z();
        let d = front - heel;
        let along = d - up * d.dot(&up);
        let length = along.norm().max(1e-6);
        let forward = along / length;
        let lateral = forward.cross(&up);
        let mid = sole.iter().fold(Vector3::zeros(), |a, p| a + p) / sole.len().max(1) as f64;
        let heel = heel + lateral * (mid - heel).dot(&lateral);
        let mut r = Rocker { forward, up, heel, length, sag: 0.0 };
        let end = 4.0 * FLAT_WIDTH;
        r.sag = 0.5 * (r.profile(end)[1] + r.profile(-end)[1]);
        r
    }

    /// The radius of curvature ρ(θ), m.
    fn radius(&self, theta: f64) -> f64 {
        let a = self.length / (FLAT_WIDTH * std::f64::consts::PI.sqrt());
        END_RADIUS + a * (-(theta / FLAT_WIDTH).powi(2)).exp()
    }

    /// ∫₀^θ ρ(φ) (cos φ, sin φ, 1) dφ: the contact point's travel forward
    /// and up in the foot's frame, and the arc length rolled (composite
    /// Simpson over the flat part, closed form for the ends' constant r).
    fn profile(&self, theta: f64) -> [f64; 3] {
        let r = END_RADIUS;
        let mut out = [r * theta.sin(), r * (1.0 - theta.cos()), r * theta];
        let b = theta.clamp(-6.0 * FLAT_WIDTH, 6.0 * FLAT_WIDTH);
        let n = 48;
        let h = b / n as f64;
        for k in 0..=n {
            let phi = k as f64 * h;
            let w = if k == 0 || k == n {
                1.0
            } else if k % 2 == 1 {
                4.0
            } else {
                2.0
            };
            let g = (self.radius(phi) - r) * w * h / 3.0;
            out[0] += g * phi.cos();
            out[1] += g * phi.sin();
            out[2] += g;
        }
        out
    }

    /// The contact point for pitch `theta` (rad, toes down positive), in
    /// the foot's frame, and the arc length s(θ) from the flat pose, m.
    pub(crate) fn contact(&self, theta: f64) -> (Vector3<f64>, f64) {
        let [u, h, s] = self.profile(theta);
        (self.heel + self.forward * (0.5 * self.length + u) + self.up * (h - self.sag), s)
    }

    /// The pitch of a foot of orientation `rot` (world from foot), rad, and
    /// its heading (the forward axis on the ground, unit).
    pub(crate) fn pitch(&self, rot: &Matrix3<f64>) -> (f64, Vector3<f64>) {
        let f = rot * self.forward;
        let level = (f.x * f.x + f.y * f.y).sqrt();
        let heading = if level > 1e-9 { Vector3::new(f.x / level, f.y / level, 0.0) } else { Vector3::x() };
        ((-f.z).atan2(level), heading)
    }
}

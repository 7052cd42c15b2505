//! The contact laws: what a touching contact transmits.
//!
//! [`CompliantLaw`] gives a force that depends on the state:
//!
//! - normal: Hunt & Crossley (1975), `f_n = k δⁿ max(0, 1 + c δ̇)` with
//!   depth `δ ≥ 0` (m), stiffness `k` (N/mⁿ), exponent `n` (3/2 for
//!   Hertzian contact of spheres) and dissipation `c` (s/m). It is
//!   continuous at touchdown (`f_n = 0` at `δ = 0`) and a contact entering
//!   at speed `v⁻` leaves at the speed `v⁺` of the first integral
//!   `v⁺/c + ln(1 − c v⁺)/c² = v⁻/c − ln(1 + c v⁻)/c²` (without gravity;
//!   independent of `k` and `n`), see [`CompliantLaw::rebound_speed`].
//! - tangential: Coulomb friction `|f_t| ≤ μ f_n` with two
//!   regularisations. A *sticking* contact holds to an anchor by a
//!   tangential spring–damper proportional to the normal force,
//!   `f_t = −(f_n/ℓ)(d_t + T v_t)` (`d_t` the tangential displacement from
//!   the anchor, `ℓ` the stiction distance, `T` its damping time), so it
//!   never creeps and its force vanishes at lift-off; it slips when that
//!   force reaches `μ f_n`. A *slipping* contact feels
//!   `f_t = −μ f_n (v_t + v_s u₀)/‖v_t + v_s u₀‖`, `u₀` the direction it
//!   began to slip in and `v_s` the stiction velocity: exactly Coulomb's
//!   force when sliding fast, smooth through the stop; it sticks again when
//!   its velocity along `u₀` vanishes (anchored so that the friction force
//!   goes on unchanged: the spring then relaxes to what the load needs,
//!   moving the contact by less than `μℓ`), or when a re-evaluation finds
//!   it slower than `v_s`.
//!
//! Defaults for foot–ground contact: the contact spheres of Falisse et al.
//! (2019, *J. R. Soc. Interface* 16: 20190402), stiffness 1e6 N/m and
//! dissipation 2 s/m in OpenSim's smooth sphere–half-space law
//! `f = (4/3) k √R δ^{3/2} (1 + (3/2) c δ̇)` with heel-sphere radius
//! R = 0.032 m, written in the plain Hunt–Crossley form as
//! `k = (4/3)·1e6·√0.032 ≈ 2.4e5 N/m^{3/2}` and `c = 3 s/m`; friction
//! `μ = 0.8` (their static and dynamic coefficients). The stiction
//! distance (1 mm), damping time (20 ms) and velocity (0.01 m/s) are
//! numerical choices: a body resting on its contacts under its weight
//! has a tangential natural frequency `√(g/ℓ)/2π` ≈ 16 Hz and damping
//! ratio `T √(g/ℓ)/2` ≈ 1 (critical: a load applied at once does not
//! overshoot into slipping).

/// The law of one contact: compliant (a force of the state) or rigid (a
/// unilateral constraint with impacts).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ContactLaw {
    /// Hunt–Crossley and regularised Coulomb friction.
    Compliant(CompliantLaw),
    /// A unilateral constraint, Coulomb friction and Newton restitution.
    Rigid(RigidLaw),
}

impl ContactLaw {
    /// The compliant law, if the contact is compliant.
    pub fn compliant(&self) -> Option<&CompliantLaw> {
        match self {
            ContactLaw::Compliant(l) => Some(l),
            ContactLaw::Rigid(_) => None,
        }
    }

    /// The rigid law, if the contact is rigid.
    pub fn rigid(&self) -> Option<&RigidLaw> {
        match self {
            ContactLaw::Rigid(l) => Some(l),
            ContactLaw::Compliant(_) => None,
        }
    }

    /// The friction coefficient `μ`.
    pub fn friction(&self) -> f64 {
        match self {
            ContactLaw::Compliant(l) => l.friction,
            ContactLaw::Rigid(l) => l.friction,
        }
    }

    /// Checks every parameter; the error names it.
    pub fn check(&self) -> Result<(), (&'static str, f64)> {
        match self {
            ContactLaw::Compliant(l) => l.check(),
            ContactLaw::Rigid(l) => l.check(),
        }
    }
}

impl From<CompliantLaw> for ContactLaw {
    fn from(l: CompliantLaw) -> Self {
        ContactLaw::Compliant(l)
    }
}

impl From<RigidLaw> for ContactLaw {
    fn from(l: RigidLaw) -> Self {
        ContactLaw::Rigid(l)
    }
}

/// The rigid law: the contact is a unilateral constraint (gap `≥ 0`,
/// normal force `λ_n ≥ 0`, one of them zero) with Coulomb friction
/// (`‖λ_t‖ ≤ μ λ_n`: sticking contacts hold, slipping ones feel
/// `−μ λ_n u` along their sliding direction `u`). At touchdown the
/// velocities jump by the impact map `H (v⁺ − v⁻) = Jᵀ Λ` with Newton's
/// restitution `v_n⁺ ≥ −e v_n⁻` and the impulse in the friction cone (see
/// `contact::impact`); a contact that leaves slower than the
/// capture velocity stays closed (it ends the infinite sequence of ever
/// smaller bounces of `0 < e < 1` after finitely many). Scenario files give
/// it by these field names, each defaulting as here.
#[derive(Clone, Copy, Debug, PartialEq, serde::Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct RigidLaw {
    /// Coefficient of restitution `e` (0: plastic, 1: elastic).
    pub restitution: f64,
    /// Friction coefficient `μ`.
    pub friction: f64,
    /// A contact whose normal velocity after an impact is below this stays
    /// closed, m/s.
    pub capture_velocity: f64,
}

impl Default for RigidLaw {
    fn default() -> Self {
        RigidLaw { restitution: 0.0, friction: 0.8, capture_velocity: 0.01 }
    }
}

impl RigidLaw {
    /// Checks every parameter; the error names it.
    pub fn check(&self) -> Result<(), (&'static str, f64)> {
        let r = self.restitution;
        if !(0.0..=1.0).contains(&r) {
            return Err(("restitution", r));
        }
        for (name, x) in [("friction", self.friction), ("capture_velocity", self.capture_velocity)] {
            if !x.is_finite() || x < 0.0 {
                return Err((name, x));
            }
        }
        Ok(())
    }
}

/// The compliant law (see the module docs for the equations). Scenario
/// files give it by these field names, each defaulting as here.
#[derive(Clone, Copy, Debug, PartialEq, serde::Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct CompliantLaw {
    /// Stiffness `k`, N/mⁿ.
    pub stiffness: f64,
    /// Exponent `n` (≥ 1).
    pub exponent: f64,
    /// Hunt–Crossley dissipation `c`, s/m.
    pub dissipation: f64,
    /// Friction coefficient `μ`.
    pub friction: f64,
    /// Stiction velocity `v_s`, m/s.
    pub stiction_velocity: f64,
    /// Stiction distance `ℓ`: tangential displacement at which a sticking
    /// contact's spring force equals the normal force, m.
    pub stiction_distance: f64,
    /// Damping time `T` of the sticking spring, s.
    pub stiction_damping: f64,
}

impl Default for CompliantLaw {
    fn default() -> Self {
        CompliantLaw {
            stiffness: 2.4e5,
            exponent: 1.5,
            dissipation: 3.0,
            friction: 0.8,
            stiction_velocity: 0.01,
            stiction_distance: 1e-3,
            stiction_damping: 0.02,
        }
    }
}

impl CompliantLaw {
    /// The normal force at depth `depth` (m) growing at `rate` (m/s), N.
    pub fn normal_force(&self, depth: f64, rate: f64) -> f64 {
        if depth <= 0.0 {
            return 0.0;
        }
        self.stiffness * depth.powf(self.exponent) * (1.0 + self.dissipation * rate).max(0.0)
    }

    /// The elastic energy stored at depth `depth`, J:
    /// `k δⁿ⁺¹/(n + 1)`.
    pub fn elastic_energy(&self, depth: f64) -> f64 {
        if depth <= 0.0 { 0.0 } else { self.stiffness * depth.powf(self.exponent + 1.0) / (self.exponent + 1.0) }
    }

    /// The speed at which a rigid mass that enters the contact at
    /// `entry` (m/s, > 0) leaves it, without other forces: the root of the
    /// Hunt–Crossley first integral in the module docs (bisection to
    /// round-off). Independent of the mass, `k` and `n`.
    pub fn rebound_speed(&self, entry: f64) -> f64 {
        let c = self.dissipation;
        if c == 0.0 {
            return entry;
        }
        // F(u) = u/c − ln(1 + c u)/c² is the same at u = v⁻ and u = −v⁺
        let f = |u: f64| u / c - (1.0 + c * u).ln() / (c * c);
        let target = f(entry);
        let (mut lo, mut hi) = (0.0, (1.0 / c).min(entry));
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if f(-mid) < target { lo = mid } else { hi = mid }
        }
        0.5 * (lo + hi)
    }

    /// The law with its dissipation set so that a collision entering at
    /// `speed` (m/s) leaves at `restitution × speed` ([`Self::rebound_speed`]
    /// depends on `c v` alone: bisection on `c` to round-off); `None` unless
    /// `0 < restitution ≤ 1` and the speed is positive.
    pub fn with_restitution(self, restitution: f64, speed: f64) -> Option<Self> {
        if !(restitution > 0.0 && restitution <= 1.0 && speed.is_finite() && speed > 0.0) {
            return None;
        }
        let e = |c: f64| CompliantLaw { dissipation: c, ..self }.rebound_speed(speed) / speed;
        let (mut lo, mut hi) = (0.0, 1.0 / speed);
        while e(hi) > restitution {
            hi *= 2.0;
            if hi > 1e12 / speed {
                return None;
            }
        }
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if e(mid) > restitution { lo = mid } else { hi = mid }
        }
        Some(CompliantLaw { dissipation: 0.5 * (lo + hi), ..self })
    }

    /// Checks every parameter; the error names it.
    pub fn check(&self) -> Result<(), (&'static str, f64)> {
        let fields = [
            ("stiffness", self.stiffness, true),
            ("exponent", self.exponent, true),
            ("dissipation", self.dissipation, false),
            ("friction", self.friction, false),
            ("stiction_velocity", self.stiction_velocity, true),
            ("stiction_distance", self.stiction_distance, true),
            ("stiction_damping", self.stiction_damping, false),
        ];
        for (name, x, positive) in fields {
            if !x.is_finite() || x < 0.0 || (positive && x == 0.0) {
                return Err((name, x));
            }
        }
        if self.exponent < 1.0 {
            return Err(("exponent", self.exponent));
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rebound_speed_solves_the_first_integral() {
        let law = CompliantLaw { dissipation: 0.5, ..Default::default() };
        let c = law.dissipation;
        let f = |u: f64| u / c - (1.0 + c * u).ln() / (c * c);
        for v in [0.01, 0.3, 1.0, 4.4] {
            let out = law.rebound_speed(v);
            assert!(out < v && out < 1.0 / c);
            assert!((f(-out) - f(v)).abs() < 1e-12 * f(v).abs().max(1.0), "{v}");
        }
        // a law made for a restitution gives it at its speed
        for (e, v) in [(0.6, 20.0), (0.9, 1.0), (0.2, 3.0)] {
            let l = law.with_restitution(e, v).unwrap();
            assert!((l.rebound_speed(v) / v - e).abs() < 1e-9, "{e} at {v}: {l:?}");
        }
        assert!(law.with_restitution(1.2, 1.0).is_none() && law.with_restitution(0.5, -1.0).is_none());
        // small c v: e ≈ 1 − (2/3) c v (Marhefka & Orin 1999)
        let v = 1e-3;
        let e = law.rebound_speed(v) / v;
        assert!((e - (1.0 - 2.0 / 3.0 * c * v)).abs() < 1e-6, "{e}");
    }
}

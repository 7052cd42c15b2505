//! How to simulate: the formulation, the integrator, its tolerances or
//! step, the duration and the output rate.

use super::error::SimError;
use crate::integrate::Tolerances;

/// The most output samples a run records (each row holds every coordinate,
/// velocity and mass centre).
pub const MAX_SAMPLES: f64 = 1e7;

/// The equations of motion simulated.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Deserialize)]
#[serde(try_from = "String")]
pub enum Formulation {
    /// Joint coordinates, paper 000.
    Reduced,
    /// Body coordinates with Lagrange multipliers, paper 001.
    Body,
}

/// The time integrator.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Deserialize)]
#[serde(try_from = "String")]
pub enum IntegratorKind {
    /// Gear's variable-order variable-step BDF.
    Bdf,
    /// Dormand–Prince 5(4).
    Rk45,
    /// Fixed-step semi-implicit Euler.
    SemiImplicit,
}

crate::error::named_choices!(Formulation, "reduced or body", {
    Reduced => "reduced",
    Body => "body",
});

crate::error::named_choices!(IntegratorKind, "bdf, rk45 or semi-implicit", {
    Bdf => "bdf",
    Rk45 => "rk45",
    SemiImplicit => "semi-implicit",
});

/// How to simulate (a scenario file's `[simulation]`: every key may be
/// left out for its default).
#[derive(Clone, Debug, PartialEq, serde::Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Settings {
    /// Simulated time, s.
    pub duration: f64,
    /// Output samples per second, Hz.
    pub rate: f64,
    /// The equations.
    pub formulation: Formulation,
    /// The integrator.
    pub integrator: IntegratorKind,
    /// Relative tolerance (BDF, RK45).
    pub rtol: f64,
    /// Absolute tolerance (BDF, RK45).
    pub atol: f64,
    /// Step of the semi-implicit Euler integrator, s.
    pub step: f64,
}

impl Settings {
    /// Checks the settings: a positive duration, rate and (semi-implicit
    /// Euler) step, valid tolerances; the error names the setting.
    pub fn check(&self) -> Result<(), SimError> {
        let settings = self;
        let positive = |name: &'static str, x: f64| {
            if x.is_finite() && x > 0.0 {
                Ok(())
            } else {
                Err(SimError::Setting { name, problem: format!("{x}, expected a positive number") })
            }
        };
        positive("duration", settings.duration)?;
        positive("rate", settings.rate)?;
        let samples = settings.duration * settings.rate;
        if samples > MAX_SAMPLES {
            return Err(SimError::Setting {
                name: "rate",
                problem: format!(
                    "{} Hz over {} s gives {samples:.3e} samples, more than the {MAX_SAMPLES:.0e} a recording holds",
                    settings.rate, settings.duration
                ),
            });
        }
        if settings.integrator == IntegratorKind::SemiImplicit {
            positive("step", settings.step)?;
        } else {
            Tolerances::new(settings.rtol, settings.atol).check(1).map_err(|e| SimError::Setting {
                name: if settings.rtol.is_finite() && settings.rtol >= 1e-14 { "atol" } else { "rtol" },
                problem: e.to_string(),
            })?;
        }
        Ok(())
    }
}

impl Default for Settings {
    fn default() -> Self {
        Settings {
            duration: 1.0,
            rate: 100.0,
            formulation: Formulation::Reduced,
            integrator: IntegratorKind::Bdf,
            rtol: 1e-6,
            atol: 1e-8,
            step: 1e-4,
        }
    }
}

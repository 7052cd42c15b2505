//! Applied joint forces: none, a time table (linear between its rows, held
//! beyond its ends), a tracking controller ([`super::tracking`]), or a
//! user function of `(t, q, v)`.

use super::tracking::Tracking;
use crate::model::Model;
use crate::motion::TorqueTable;

/// A user function `f(t, q, v, tau)` adding generalized forces into `tau`
/// (nv, native layout).
pub type ActuationFn = Box<dyn FnMut(f64, &[f64], &[f64], &mut [f64]) + Send>;

/// Where the applied joint forces come from.
#[derive(Default)]
pub enum Actuation {
    /// No applied forces.
    #[default]
    None,
    /// A table of forces over time.
    Table(TorqueTable),
    /// A tracking controller (PD or computed torque about a reference).
    Tracking(Box<Tracking>),
    /// A function of time and state (a controller).
    Function(ActuationFn),
}

impl From<Tracking> for Actuation {
    fn from(t: Tracking) -> Self {
        Actuation::Tracking(Box::new(t))
    }
}

impl std::fmt::Debug for Actuation {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Actuation::None => write!(f, "None"),
            Actuation::Table(t) => f.debug_tuple("Table").field(t).finish(),
            Actuation::Tracking(_) => write!(f, "Tracking(..)"),
            Actuation::Function(_) => write!(f, "Function(..)"),
        }
    }
}

impl Actuation {
    /// Adds the applied forces at `(t, q, v)` into `tau` (nv), which holds
    /// every other generalized force at the state on entry (a
    /// computed-torque controller cancels them).
    pub fn apply(&mut self, model: &Model, t: f64, q: &[f64], v: &[f64], tau: &mut [f64]) {
        match self {
            Actuation::None => {}
            Actuation::Table(table) => table.add_into(t, tau),
            Actuation::Tracking(c) => c.apply(model, t, q, v, tau),
            Actuation::Function(f) => f(t, q, v, tau),
        }
    }

    /// A posture controller: joint-space PD holding the configuration
    /// `q_ref` (nq), `τ = −K (q ⊖ q_ref) − D v` with stiffness `K`
    /// (N·m/rad) and damping `D` (N·m·s/rad) on every rotational dof of
    /// every joint but free joints (the floating root); the translations
    /// of spring joints keep their own springs. `q ⊖ q_ref` is each
    /// joint's `difference` (the rotation vector for quaternions). A
    /// [`Tracking`] controller with a constant reference and no limits.
    pub fn hold_pose(model: &Model, q_ref: Vec<f64>, stiffness: f64, damping: f64) -> Self {
        Tracking::hold(model, q_ref, stiffness, damping).into()
    }

    /// The velocity coordinates the forces drive (a table's columns, a
    /// controller's actuated coordinates; none for a user function, whose
    /// reach is unknown).
    pub fn dofs(&self) -> &[usize] {
        match self {
            Actuation::Table(t) => t.dofs(),
            Actuation::Tracking(c) => c.actuated(),
            Actuation::None | Actuation::Function(_) => &[],
        }
    }

    /// The tracking controller, if the forces are one.
    pub fn tracking(&self) -> Option<&Tracking> {
        match self {
            Actuation::Tracking(c) => Some(c),
            _ => None,
        }
    }

    /// The tracking controller, if the forces are one, mutably.
    pub fn tracking_mut(&mut self) -> Option<&mut Tracking> {
        match self {
            Actuation::Tracking(c) => Some(c),
            _ => None,
        }
    }

    /// Times at which the forces' derivative jumps (a table's rows, a held
    /// reference's ends): the integrators step onto them rather than across.
    pub fn breakpoints(&self) -> &[f64] {
        match self {
            Actuation::Table(t) => t.times(),
            Actuation::Tracking(c) => c.reference_ends(),
            _ => &[],
        }
    }
}

//! Applied joint forces: none, a time table (linear between its rows, held
//! beyond its ends), a tracking controller ([`super::tracking`]), or a
//! user function of `(t, q, v)`.

use super::tracking::Tracking;
use crate::model::Model;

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
            Actuation::Table(t) => &t.dofs,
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
            Actuation::Table(t) => &t.times,
            Actuation::Tracking(c) => c.reference_ends(),
            _ => &[],
        }
    }
}

/// Generalized forces tabulated over time for some of the model's velocity
/// coordinates; linear interpolation between rows, constant beyond the
/// first and last.
#[derive(Clone, Debug, PartialEq)]
pub struct TorqueTable {
    /// Row times, strictly increasing, s.
    times: Vec<f64>,
    /// The velocity coordinate of each column.
    dofs: Vec<usize>,
    /// Row-major values: `values[row * dofs.len() + column]` (N·m or N).
    values: Vec<f64>,
}

/// Why a table cannot be built.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum TableError {
    /// A column names no velocity coordinate of the model.
    #[error("column `{name}` is not a velocity coordinate of the model (expected one of: {known})")]
    UnknownColumn {
        /// The column's name.
        name: String,
        /// Some of the model's names.
        known: String,
    },
    /// The same coordinate twice.
    #[error("column `{0}` appears twice")]
    Duplicate(String),
    /// Times not strictly increasing, or not finite.
    #[error("row {row}: time {time} s does not come after the previous row's")]
    Times {
        /// The row (0-based, data rows).
        row: usize,
        /// Its time.
        time: f64,
    },
    /// A row of the wrong length or a non-finite value.
    #[error("row {row}: {problem}")]
    Row {
        /// The row (0-based, data rows).
        row: usize,
        /// What is wrong.
        problem: String,
    },
    /// No rows.
    #[error("the table has no rows")]
    Empty,
}

impl TorqueTable {
    /// A table over `times` with one column per name in `columns` (the
    /// model's velocity-coordinate names, [`Model::v_names`]) and one row
    /// of values per time.
    pub fn new(model: &Model, times: Vec<f64>, columns: &[String], rows: Vec<Vec<f64>>) -> Result<Self, TableError> {
        let names = model.v_names();
        let mut dofs = Vec::with_capacity(columns.len());
        for c in columns {
            let Some(d) = names.iter().position(|n| n == c) else {
                let shown: Vec<&str> = names.iter().take(12).map(|s| s.as_str()).collect();
                let more = if names.len() > 12 { ", ..." } else { "" };
                return Err(TableError::UnknownColumn { name: c.clone(), known: shown.join(", ") + more });
            };
            if dofs.contains(&d) {
                return Err(TableError::Duplicate(c.clone()));
            }
            dofs.push(d);
        }
        if times.is_empty() {
            return Err(TableError::Empty);
        }
        for (row, w) in times.iter().enumerate() {
            if !w.is_finite() || (row > 0 && *w <= times[row - 1]) {
                return Err(TableError::Times { row, time: *w });
            }
        }
        let mut values = Vec::with_capacity(times.len() * dofs.len());
        for (row, r) in rows.iter().enumerate() {
            if r.len() != dofs.len() {
                return Err(TableError::Row {
                    row,
                    problem: format!("{} values, expected {} (one per column)", r.len(), dofs.len()),
                });
            }
            if let Some(k) = r.iter().position(|x| !x.is_finite()) {
                return Err(TableError::Row { row, problem: format!("column `{}` is {}", columns[k], r[k]) });
            }
            values.extend_from_slice(r);
        }
        if rows.len() != times.len() {
            return Err(TableError::Row {
                row: rows.len(),
                problem: format!("{} rows for {} times", rows.len(), times.len()),
            });
        }
        Ok(TorqueTable { times, dofs, values })
    }

    /// The row times, s.
    pub fn times(&self) -> &[f64] {
        &self.times
    }

    /// Adds the table's forces at time `t` into `tau` (nv).
    pub fn add_into(&self, t: f64, tau: &mut [f64]) {
        let n = self.dofs.len();
        let last = self.times.len() - 1;
        let (row, w) = if t <= self.times[0] {
            (0, 0.0)
        } else if t >= self.times[last] {
            (last, 0.0)
        } else {
            let r = self.times.partition_point(|&x| x <= t) - 1;
            (r, (t - self.times[r]) / (self.times[r + 1] - self.times[r]))
        };
        for (c, &d) in self.dofs.iter().enumerate() {
            let a = self.values[row * n + c];
            let b = if w > 0.0 { self.values[(row + 1) * n + c] } else { a };
            tau[d] += a + w * (b - a);
        }
    }
}

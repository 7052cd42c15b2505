//! From a motion's columns to the model's state, and the model's
//! generalized forces back to the columns reported: the trait, and the
//! direct map for motions whose columns are model coordinates.

/// Maps the differentiated motion coordinates of one frame (`q_m`, `q̇_m`,
/// `q̈_m`, one per motion column) to the model's `q` (nq), `v` and `a`
/// (nv), and the model's generalized forces back to the reported ones.
pub trait CoordinateMap {
    /// Fills `q`, `v`, `a`.
    fn map(&self, qm: &[f64], qdm: &[f64], qddm: &[f64], q: &mut [f64], v: &mut [f64], a: &mut [f64]);
    /// The reported generalized forces.
    fn reported(&self) -> &[Reported];
    /// The reported generalized forces (one per [`Self::reported`]) from
    /// the model's `tau` (nv) at the motion coordinates `qm`.
    fn forces(&self, qm: &[f64], tau: &[f64], out: &mut [f64]);
}

/// The motion's columns are model coordinates: column `k` is q index
/// `index[k]` (a joint with `nq = nv`, which holds for revolute, prismatic
/// and custom joints); the others keep `rest` (and zero rates). The
/// reported forces are `sign · τ[dof]`.
#[derive(Clone, Debug)]
pub struct DirectMap {
    /// q (= v) index of each motion column.
    pub index: Vec<usize>,
    /// The configuration of the coordinates the motion does not give (nq).
    pub rest: Vec<f64>,
    /// The generalized forces reported.
    pub reported: Vec<Reported>,
}

impl CoordinateMap for DirectMap {
    fn map(&self, qm: &[f64], qdm: &[f64], qddm: &[f64], q: &mut [f64], v: &mut [f64], a: &mut [f64]) {
        q.copy_from_slice(&self.rest);
        v.iter_mut().for_each(|x| *x = 0.0);
        a.iter_mut().for_each(|x| *x = 0.0);
        for (k, &i) in self.index.iter().enumerate() {
            q[i] = qm[k];
            v[i] = qdm[k];
            a[i] = qddm[k];
        }
    }

    fn reported(&self) -> &[Reported] {
        &self.reported
    }

    fn forces(&self, _qm: &[f64], tau: &[f64], out: &mut [f64]) {
        for (o, r) in out.iter_mut().zip(&self.reported) {
            *o = r.sign * tau[r.dof];
        }
    }
}

/// One reported generalized-force column: `sign · τ[dof]`, labelled
/// `{name}_moment` (rotational) or `{name}_force`.
#[derive(Clone, Debug, PartialEq)]
pub struct Reported {
    /// Coordinate name (OpenSim's where the motion came from OpenSim).
    pub name: String,
    /// Index in v (and τ).
    pub dof: usize,
    /// Sign (or scale) applied to τ.
    pub sign: f64,
    /// A rotation (N·m) rather than a translation (N).
    pub rotational: bool,
}

impl Reported {
    /// The column label: `{name}_moment` or `{name}_force`.
    pub fn label(&self) -> String {
        format!("{}_{}", self.name, if self.rotational { "moment" } else { "force" })
    }
}

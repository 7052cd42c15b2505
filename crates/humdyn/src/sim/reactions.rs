//! The joints' reactions of a forward run in reduced coordinates: the
//! Newton–Euler joint wrenches (paper 000 eq 8, [`rnea_with_external`])
//! at the state's accelerations, with the contacts' and handholds'
//! reactions as the external loads (paper 000's `F_R`, `M_R`). Each joint's
//! is everything its parent exerts on its child: constraint reaction and
//! the joint's own forces together. The body coordinates read the same
//! quantity from their multipliers ([`super::body`]).

use crate::Data;
use crate::algorithms::{ExternalWrench, rnea_with_external};
use crate::contact::Contacts;
use crate::model::Model;
use crate::spatial::Force;
use nalgebra::Vector3;

/// The Newton–Euler reactions' work space: the kinematics, the bodies'
/// external spatial forces and the wrenches handed to the pass.
#[derive(Debug)]
pub(crate) struct NewtonEulerReactions {
    data: Data,
    forces: Vec<Force<f64>>,
    wrenches: Vec<ExternalWrench<f64>>,
}

impl NewtonEulerReactions {
    /// The work space for `model`.
    pub(crate) fn new(model: &Model) -> Self {
        NewtonEulerReactions { data: model.data(), forces: vec![Force::zero(); model.nbodies()], wrenches: vec![] }
    }

    /// The wrench each joint's parent exerts on its child at `(q, v, a)`
    /// with the loads `contacts` transmitted at their last evaluation,
    /// into `out` (6 per model body after the world, in body order: force
    /// (N) and moment (N·m) about the joint centre, the child frame's
    /// origin, world axes).
    pub(crate) fn solve(
        &mut self,
        model: &Model,
        q: &[f64],
        v: &[f64],
        a: &[f64],
        contacts: Option<&Contacts>,
        out: &mut [f64],
    ) -> Result<(), crate::Error> {
        self.wrenches.clear();
        if let Some(c) = contacts {
            c.wrenches_on_bodies(&mut self.forces, true);
            for (b, f) in self.forces.iter().enumerate().skip(1) {
                if f.lin != Vector3::zeros() || f.ang != Vector3::zeros() {
                    // a world spatial force: its force through the origin
                    // plus its moment there
                    self.wrenches.push(ExternalWrench::world(b, Vector3::zeros(), f.lin, f.ang));
                }
            }
        }
        rnea_with_external(model, &mut self.data, q, v, a, &self.wrenches)?;
        for i in 1..model.nbodies() {
            let w = self.data.joint_wrench_at_joint(i);
            out[6 * (i - 1)..6 * (i - 1) + 3].copy_from_slice(w.lin.as_slice());
            out[6 * (i - 1) + 3..6 * i].copy_from_slice(w.ang.as_slice());
        }
        Ok(())
    }
}

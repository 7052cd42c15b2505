//! Collisions through compliant contacts, read from a run's contact
//! events: each time a contact closes and opens again, the speed its
//! point approached its surface at and the speed it left at (both located
//! exactly by the event functions), their ratio — the coefficient of
//! restitution the run produced — and the one the contact law predicts for
//! that approach speed (Hunt–Crossley's first integral,
//! [`CompliantLaw::rebound_speed`]: `e = v⁺/v⁻` for a collision of two
//! bodies under the contact force alone, whatever their masses).

use super::events::ContactEvent;
use crate::contact::{CompliantLaw, Environment};
use nalgebra::Vector3;

/// One collision: a contact from its closing to its opening.
#[derive(Clone, Debug, PartialEq)]
pub struct Collision {
    /// The contact's name.
    pub contact: String,
    /// When it closed and opened, s.
    pub t_in: f64,
    /// When it opened again, s.
    pub t_out: f64,
    /// Speed of approach along the normal at closing, m/s (> 0).
    pub approach: f64,
    /// Speed of separation along the normal at opening, m/s.
    pub separation: f64,
    /// The point's velocity relative to the surface at closing, world, m/s.
    pub velocity_in: Vector3<f64>,
    /// ... and at opening.
    pub velocity_out: Vector3<f64>,
    /// `separation / approach` (NaN for a contact that closed without
    /// approaching).
    pub restitution: f64,
    /// The contact law's restitution at this approach speed (compliant
    /// contacts; NaN for rigid ones, whose impacts are recorded apart).
    pub law_restitution: f64,
}

/// The collisions of `events` (a run's contact events, in time order) on
/// the contacts of `env`: every closing paired with the next opening of the
/// same contact (slip and stick changes between them belong to the same
/// collision). A contact still closed at the end gives none.
pub fn collisions(events: &[ContactEvent], env: &Environment) -> Vec<Collision> {
    let mut open: Vec<Option<&ContactEvent>> = vec![None; env.contacts.len()];
    let mut out = vec![];
    for e in events {
        let Some(k) = env.contacts.iter().position(|c| c.name == e.contact) else { continue };
        match (e.from.is_closed(), e.to.is_closed()) {
            (false, true) => open[k] = Some(e),
            (true, false) => {
                if let Some(start) = open[k].take() {
                    let approach = -start.normal_velocity;
                    let law: Option<&CompliantLaw> = env.contacts[k].law.compliant();
                    out.push(Collision {
                        contact: e.contact.clone(),
                        t_in: start.t,
                        t_out: e.t,
                        approach,
                        separation: e.normal_velocity,
                        velocity_in: start.velocity,
                        velocity_out: e.velocity,
                        // a graze that never approached has no ratio
                        restitution: if approach > 0.0 { e.normal_velocity / approach } else { f64::NAN },
                        law_restitution: law
                            .filter(|_| approach > 0.0)
                            .map_or(f64::NAN, |l| l.rebound_speed(approach) / approach),
                    });
                }
            }
            _ => {}
        }
    }
    out
}

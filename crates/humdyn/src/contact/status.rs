//! A contact's status (open, sticking, slipping), part of the simulated
//! state, and a change of it at an event.

use nalgebra::Vector3;

/// A contact's status: part of the simulated state.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ContactStatus {
    /// Not touching: the chain is open.
    Open,
    /// Touching and sticking to `anchor` (surface frame, m).
    Stick {
        /// The anchor, in the surface's frame, m.
        anchor: Vector3<f64>,
    },
    /// Touching and slipping, having started in direction `direction`
    /// (world, unit).
    Slip {
        /// The slip direction at its start, world.
        direction: Vector3<f64>,
    },
}

impl ContactStatus {
    /// 0 open, 1 sticking, 2 slipping (the recorded code).
    pub fn code(&self) -> u8 {
        match self {
            ContactStatus::Open => 0,
            ContactStatus::Stick { .. } => 1,
            ContactStatus::Slip { .. } => 2,
        }
    }

    /// `open`, `stick` or `slip` (as output files name it).
    pub fn name(&self) -> &'static str {
        match self {
            ContactStatus::Open => "open",
            ContactStatus::Stick { .. } => "stick",
            ContactStatus::Slip { .. } => "slip",
        }
    }

    /// Whether the contact is closed.
    pub fn is_closed(&self) -> bool {
        !matches!(self, ContactStatus::Open)
    }
}

/// A status change at an event.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StatusChange {
    /// The contact.
    pub contact: usize,
    /// Its status before.
    pub from: ContactStatus,
    /// Its status after.
    pub to: ContactStatus,
}

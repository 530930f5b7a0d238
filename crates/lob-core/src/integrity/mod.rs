//! Integrity: inconsistent LOBs, their detection and recovery (SPEC §6).
//!
//! F empty means the LOBs are inconsistent: some bearing error exceeded its ε. The
//! [`ConsistentRegion`] detects this at the LOB that empties F, names the constraints it
//! conflicts with ([`find_conflict`]: a Helly pair or triple with a Farkas certificate),
//! and recovers by a [`Policy`]: report and stop, drop the offending LOB(s) (a bounded
//! search in the core; a minimal-violation LP with clarabel under `std`), or inflate ε.
//! The state before the bad LOB is never lost.

mod conflict;
mod consistent;
#[cfg(feature = "lp")]
mod lp;

pub use conflict::{find_conflict, Conflict, LobSet, LOB_SET_CAPACITY};
pub use consistent::{
    angular_excess, AddReport, ConsistentRegion, LobRecord, LobStatus, Policy, Recovery,
    DEFAULT_INFLATE_FACTOR, DEFAULT_INFLATE_MAX_DEG, DEFAULT_MAX_DROPS,
};
#[cfg(feature = "lp")]
pub use lp::{min_violation, ViolationLp, SLACK_THRESHOLD_RAD};

use crate::geometry::GeometryError;

/// Errors of the integrity area.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum IntegrityError {
    /// The LOB history is full (its const-generic capacity); the LOB was not added.
    #[error("LOB history is full ({capacity} LOBs)")]
    HistoryFull {
        /// The capacity L.
        capacity: usize,
    },
    /// A [`Policy::Stop`] refusal stopped the region; call `resume` to go on.
    #[error("stopped at inconsistent LOB #{at_lob}")]
    Stopped {
        /// The refused LOB.
        at_lob: u32,
    },
    /// The recovery policy's parameters are out of range.
    #[error("invalid recovery policy: {reason}")]
    InvalidPolicy {
        /// What is wrong.
        reason: &'static str,
    },
    /// The minimal-violation LP failed.
    #[error("minimal-violation LP failed: {reason}")]
    Lp {
        /// What failed.
        reason: &'static str,
    },
    /// A geometry error other than an empty region (e.g. capacity).
    #[error(transparent)]
    Geometry(#[from] GeometryError),
}

#[cfg(test)]
mod tests;

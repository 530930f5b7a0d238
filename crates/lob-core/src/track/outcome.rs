//! What a [`super::Track`] did with one LOB (SPEC §10).

use crate::integrity::{IntegrityError, LobSet};
use crate::lob::InputError;

/// What happened to one LOB added to a track.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
#[must_use]
pub struct LobOutcome {
    /// The caller's id of the LOB ([`super::Observation::id`]).
    pub id: u32,
    /// Its sequence number in the track (0-based, every LOB submitted counts).
    pub index: u32,
    /// What it did.
    pub fate: LobFate,
    /// The region overflowed its vertex capacity and was simplified conservatively (it
    /// still contains the exact region, SPEC §3).
    pub region_simplified: bool,
    /// This LOB brought the selected ellipse's semi-major to the goal
    /// ([`super::TrackConfig::goal_semi_major_m`]).
    pub reached_goal: bool,
}

impl LobOutcome {
    /// Was the LOB used in the region (consistent, or made consistent by a recovery that
    /// kept it)?
    #[must_use]
    pub fn is_used(&self) -> bool {
        match self.fate {
            LobFate::Used | LobFate::Unbounded => true,
            LobFate::Inconsistent { action, .. } => action.keeps_this_lob(),
            LobFate::Rejected { .. } => false,
        }
    }

    /// Was the LOB inconsistent with the region (SPEC §6)?
    #[must_use]
    pub fn is_inconsistent(&self) -> bool {
        matches!(self.fate, LobFate::Inconsistent { .. })
    }
}

/// The four fates of a LOB (SPEC §10).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "snake_case", tag = "fate"))]
pub enum LobFate {
    /// Consistent; the region is bounded after it.
    Used,
    /// Consistent; the region still touches the search area (not bounded yet).
    Unbounded,
    /// The LOB would have emptied the region (SPEC §6): it conflicts with `conflicts_with`
    /// (ids of earlier LOBs; empty when the conflict is with the search area alone) and the
    /// policy did `action`.
    Inconsistent {
        /// Ids of the earlier LOBs named in the conflict.
        conflicts_with: LobSet,
        /// What the integrity policy did.
        action: IntegrityAction,
    },
    /// The LOB was not added (the state is as before it).
    Rejected {
        /// Why.
        reason: RejectReason,
    },
}

/// What the integrity policy did with an inconsistent LOB.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "snake_case"))]
pub enum IntegrityAction {
    /// Refused: the region is as before the LOB (`skip_lob`, `stop`, or no recovery found).
    Refused,
    /// These LOBs (ids; the new one may be among them) were dropped; the rest is consistent.
    Dropped {
        /// Ids of the dropped LOBs.
        lobs: LobSet,
        /// Whether this LOB itself is among them.
        this_lob: bool,
    },
    /// ε of these LOBs (ids, this one among them) was inflated to at most `max_epsilon_deg`.
    Inflated {
        /// Ids of the widened LOBs.
        lobs: LobSet,
        /// The largest ε now in use among them, degrees.
        max_epsilon_deg: f64,
    },
}

impl IntegrityAction {
    /// Does the region still use the LOB that triggered this action?
    #[must_use]
    pub fn keeps_this_lob(&self) -> bool {
        match self {
            IntegrityAction::Refused => false,
            IntegrityAction::Dropped { this_lob, .. } => !this_lob,
            IntegrityAction::Inflated { .. } => true,
        }
    }

    /// The snake_case name (`refused`, `dropped`, `inflated`).
    #[must_use]
    pub const fn name(&self) -> &'static str {
        match self {
            IntegrityAction::Refused => "refused",
            IntegrityAction::Dropped { .. } => "dropped",
            IntegrityAction::Inflated { .. } => "inflated",
        }
    }
}

/// Why a LOB was not added.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "snake_case"))]
pub enum RejectReason {
    /// A value of the observation is invalid (non-finite, σ ≤ 0, weight outside (0, 1]).
    Input(InputError),
    /// The track's history is full (its capacity `L`).
    HistoryFull {
        /// The capacity.
        capacity: usize,
    },
    /// The track stopped at an inconsistent LOB under [`crate::integrity::Policy::Stop`].
    Stopped {
        /// Id of the LOB it stopped at.
        at_id: u32,
    },
}

impl RejectReason {
    /// The snake_case name (`input`, `history_full`, `stopped`).
    #[must_use]
    pub const fn name(&self) -> &'static str {
        match self {
            RejectReason::Input(_) => "input",
            RejectReason::HistoryFull { .. } => "history_full",
            RejectReason::Stopped { .. } => "stopped",
        }
    }
}

/// Errors of a track that are not about one LOB: a configuration out of range, or a
/// failure inside the geometry or integrity code.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum TrackError {
    /// A configuration value is out of range; `what` names the field.
    #[error("invalid track configuration: {what}")]
    InvalidConfig {
        /// The field and what is wrong with it.
        what: &'static str,
    },
    /// The integrity or geometry code failed (e.g. the search area is invalid).
    #[error(transparent)]
    Integrity(#[from] IntegrityError),
}

//! How a [`super::Track`] localizes: integrity policy, estimator, ellipse, acquire and goal.

use super::TrackError;
use crate::ellipse::EllipseMethod;
use crate::estimate::Estimator;
use crate::integrity::Policy;

/// k of the wedge widening k·σ_pos for an uncertain sensor position (SPEC §6): with k = 3
/// the region stays a superset of the exact one whenever every position error is within
/// 3σ_pos.
pub const DEFAULT_POSITION_SIGMA_K: f64 = 3.0;

/// The settings of a track (SPEC §10). Every front end fills this one struct: the scenario
/// format and the simulator, the replay options, Python's `lobcore.Track`, the firmware.
///
/// ```
/// use lob_core::track::TrackConfig;
/// use lob_core::integrity::Policy;
/// let c = TrackConfig { policy: Policy::DropOffending { max_drops: 1 }, ..TrackConfig::default() };
/// assert!(c.validate().is_ok());
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(default, deny_unknown_fields))]
pub struct TrackConfig {
    /// What to do with a LOB that would empty the region (SPEC §6). Default `drop` (one drop).
    pub policy: Policy,
    /// The point estimator over the active LOBs (SPEC §4.4). Default `ple` (incremental).
    pub estimator: Estimator,
    /// The ellipse of the region that is reported and compared with the goal (SPEC §4).
    /// Default `vertex` (the thesis).
    pub ellipse: EllipseMethod,
    /// LOBs needed (at least) before the track counts as acquired (SPEC §5.1). Default 3.
    pub acquire_min_lobs: u16,
    /// The goal semi-major ρ_d of the selected ellipse, metres (SPEC §5.7); `None`: no goal.
    pub goal_semi_major_m: Option<f64>,
    /// k of the k·σ_pos wedge widening for sensor-position error (SPEC §6). Default 3.
    pub position_sigma_k: f64,
}

impl Default for TrackConfig {
    fn default() -> Self {
        TrackConfig {
            policy: Policy::default(),
            estimator: Estimator::Ple,
            ellipse: EllipseMethod::Vertex,
            acquire_min_lobs: 3,
            goal_semi_major_m: None,
            position_sigma_k: DEFAULT_POSITION_SIGMA_K,
        }
    }
}

impl TrackConfig {
    /// Check every field: the policy's parameters, a positive finite goal, k ≥ 0 finite.
    pub fn validate(&self) -> Result<(), TrackError> {
        self.policy.validate()?;
        if let Some(g) = self.goal_semi_major_m {
            if !(g.is_finite() && g > 0.0) {
                return Err(TrackError::InvalidConfig {
                    what: "goal_semi_major_m must be positive and finite",
                });
            }
        }
        if !(self.position_sigma_k.is_finite() && self.position_sigma_k >= 0.0) {
            return Err(TrackError::InvalidConfig {
                what: "position_sigma_k must be finite and >= 0",
            });
        }
        Ok(())
    }
}

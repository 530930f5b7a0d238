//! The non-fatal remarks on a resolved scenario: each a [`ScenarioWarning`] of a
//! [`WarningKind`], so a front end that has a remark of its own on the same matter (the
//! mission's loop-limit remark) matches it by kind, not by its text.

use crate::model::*;
use serde::{Deserialize, Serialize};

/// What a [`ScenarioWarning`] is about.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum WarningKind {
    /// The goal semi-major ρ_d is below the loop limit (V/ω_max)·ε (SPEC §5.7).
    BelowLoopLimit,
    /// The wedge half-width ε is below 3σ of the Gaussian bearing noise.
    EpsilonBelowThreeSigma,
    /// A key (or a value naming one) written in its old spelling `old`: it is read as `new`.
    /// The remark names the file:line:column.
    DeprecatedKey {
        /// The old spelling, as written.
        old: &'static str,
        /// The spelling to write instead.
        new: &'static str,
    },
    /// A remark read back from its text (a saved or edited scenario's `warnings`): the
    /// text form does not carry the kind.
    Recorded,
}

/// One non-fatal remark: its kind and its text. Serialized as the text (the scenario's
/// `warnings` are a list of strings in JSON and in Python).
///
/// ```
/// use lob_scenario::{ScenarioWarning, WarningKind};
/// let w: ScenarioWarning = serde_json::from_str("\"a remark\"").unwrap();
/// assert_eq!(w.kind, WarningKind::Recorded);
/// assert_eq!(w.to_string(), "a remark");
/// assert_eq!(serde_json::to_string(&w).unwrap(), "\"a remark\"");
/// ```
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
#[serde(into = "String", from = "String")]
pub struct ScenarioWarning {
    /// What it is about.
    pub kind: WarningKind,
    /// The remark.
    pub message: String,
}

impl std::fmt::Display for ScenarioWarning {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.message)
    }
}

impl From<ScenarioWarning> for String {
    fn from(w: ScenarioWarning) -> String {
        w.message
    }
}

impl From<String> for ScenarioWarning {
    fn from(message: String) -> ScenarioWarning {
        ScenarioWarning {
            kind: WarningKind::Recorded,
            message,
        }
    }
}

/// `s` with its [`warnings`], after the deprecation warnings of its file (which no edit of
/// the values changes).
pub(super) fn with_warnings(mut s: Scenario) -> Scenario {
    s.warnings
        .retain(|w| matches!(w.kind, WarningKind::DeprecatedKey { .. }));
    let computed = warnings(&s);
    s.warnings.extend(computed);
    s
}

/// The non-fatal remarks on a resolved scenario.
pub fn warnings(s: &Scenario) -> Vec<ScenarioWarning> {
    let mut w = Vec::new();
    let limit = s.loop_limit_m();
    if matches!(s.planner.path, PathKind::Optimized) && s.goal.semi_major_m < limit {
        w.push(ScenarioWarning {
            kind: WarningKind::BelowLoopLimit,
            message: format!(
                "goal semi-major {} m is below the loop limit (V/ω_max)·ε ≈ {:.1} m (SPEC §5.7): the agent may circle without reaching it",
                s.goal.semi_major_m, limit
            ),
        });
    }
    if let (Some(sig), NoiseModel::Gaussian { .. }) = (s.sensor.noise.sigma_deg(), s.sensor.noise) {
        if s.sensor.epsilon_deg < 3.0 * sig {
            w.push(ScenarioWarning {
                kind: WarningKind::EpsilonBelowThreeSigma,
                message: format!(
                    "ε = {}° is below 3σ = {:.2}°: wedges will often miss the target",
                    s.sensor.epsilon_deg,
                    3.0 * sig
                ),
            });
        }
    }
    w
}

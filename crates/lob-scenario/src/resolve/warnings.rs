//! The non-fatal remarks on a resolved scenario.

use crate::model::*;

/// `s` with its [`warnings`].
pub(super) fn with_warnings(mut s: Scenario) -> Scenario {
    s.warnings = warnings(&s);
    s
}

/// The non-fatal remarks on a resolved scenario.
pub fn warnings(s: &Scenario) -> Vec<String> {
    let mut w = Vec::new();
    let limit = s.loop_limit_m();
    if matches!(s.planner.path, PathKind::Optimized) && s.goal.semi_major_m < limit {
        w.push(format!(
            "goal semi-major {} m is below the loop limit (V/ω_max)·ε ≈ {:.1} m (SPEC §5.7): the agent may circle without reaching it",
            s.goal.semi_major_m, limit
        ));
    }
    if let (Some(sig), NoiseModel::Gaussian { .. }) = (s.sensor.noise.sigma_deg(), s.sensor.noise) {
        if s.sensor.epsilon_deg < 3.0 * sig {
            w.push(format!(
                "ε = {}° is below 3σ = {:.2}°: wedges will often miss the target",
                s.sensor.epsilon_deg,
                3.0 * sig
            ));
        }
    }
    w
}

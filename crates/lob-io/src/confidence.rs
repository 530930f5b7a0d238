//! The confidence ellipse of a target's point estimate (SPEC §6, §9
//! `targets[].confidence_ellipse`): the one place replay turns a [`Track`]'s estimate into
//! a probabilistic ellipse.
//!
//! Today: the inverse Fisher information (CRLB) of the active LOBs at the estimate, with
//! their weights and σ_eff² = σ² + (σ_pos/r)² (SPEC §4.5, §6) — the same for every
//! estimator, and honest about the GPS error, which the estimators' own covariances are
//! not — scaled to the level by the χ² quantile with 2 degrees of freedom (SPEC §4.6). σ is the rows' `sigma_deg` (or
//! ε/3). The calibrated ellipse of issue 9 (σ from the residuals — Lenth 1981 — and
//! F-distribution small-sample scaling) replaces the body of [`confidence_ellipse`] when it
//! lands in the core; nothing else changes.

use crate::report::ConfidenceEllipse;
use lob_core::ellipse::{confidence::confidence_scale, Ellipse};
use lob_core::track::Track;

/// The `level` confidence ellipse of the track's point estimate, or `None` when the
/// estimator has no estimate or the information is singular (e.g. parallel bearings).
#[must_use]
pub fn confidence_ellipse<const N: usize, const L: usize>(
    track: &Track<N, L>,
    level: f64,
) -> Option<ConfidenceEllipse> {
    let est = track.point_estimate()?;
    let cov = track.crlb()?.covariance()?;
    let basis = "CRLB at the estimate (sigma_eff), chi2(2) scale";
    let k = confidence_scale(level).ok()?;
    let e = Ellipse::from_covariance(est.position, &cov, k).ok()?;
    if !(e.semi_major_m.is_finite() && e.semi_minor_m.is_finite()) {
        return None;
    }
    Some(ConfidenceEllipse {
        level,
        center: [e.center.x, e.center.y],
        semi_major: e.semi_major_m,
        semi_minor: e.semi_minor_m,
        orientation_deg: e.orientation.deg(),
        basis: basis.to_string(),
    })
}

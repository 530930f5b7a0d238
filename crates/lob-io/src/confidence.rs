//! The confidence ellipse of a target's point estimate (SPEC §6, §9
//! `targets[].confidence_ellipse`): the one place replay turns a [`Track`]'s fix into a
//! probabilistic ellipse and a reliability verdict, through the core's
//! [`Track::confidence_ellipse`] (docs/confidence.md): σ as stated (χ²₂ scaling) or
//! estimated from the residuals (Lenth 1981, F scaling with n − 2 degrees of freedom), the
//! rows' weights and σ_eff² = σ² + (σ_pos/r)².

use crate::report::ConfidenceEllipse;
use lob_core::estimate::confidence::{SigmaSource, SigmaUsed};
use lob_core::track::Track;

/// The `level` confidence ellipse of the track's fix, or why the fix is unreliable (the
/// core's verdict: too few bearings, parallel bearings, no convergence, the fix behind the
/// sensors, …).
pub fn confidence_ellipse<const N: usize, const L: usize>(
    track: &Track<N, L>,
    level: f64,
    sigma: SigmaSource,
) -> Result<ConfidenceEllipse, String> {
    let c = track
        .confidence_ellipse(level, sigma)
        .map_err(|e| e.to_string())?;
    let e = c.ellipse;
    let (basis, sigma_deg) = match c.sigma {
        SigmaUsed::Given => ("sigma given, chi2(2) scale".to_string(), None),
        SigmaUsed::Estimated { sigma_rad, .. } => (
            format!(
                "sigma estimated from the residuals (Lenth 1981), F(2, {}) scale",
                c.dof.unwrap_or(0)
            ),
            Some(sigma_rad.to_degrees()),
        ),
    };
    Ok(ConfidenceEllipse {
        level: c.level,
        center: [e.center.x, e.center.y],
        semi_major: e.semi_major_m,
        semi_minor: e.semi_minor_m,
        orientation_deg: e.orientation.deg(),
        basis,
        dof: c.dof,
        sigma_deg,
    })
}

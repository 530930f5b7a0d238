//! The confidence ellipse of a target's point estimate (SPEC §6, §9
//! `targets[].confidence_ellipse`): the one place replay turns a [`Track`]'s fix into a
//! probabilistic ellipse and a reliability verdict, through the core's
//! [`Track::confidence_ellipse`] (docs/confidence.md): σ as stated (χ²₂ scaling) or
//! estimated from the residuals (Lenth 1981, F scaling with n − 2 degrees of freedom), the
//! rows' weights and σ_eff² = σ² + (σ_pos/r)².
//!
//! No confident nonsense (docs/confidence.md, "When there is no ellipse"):
//!
//! * the σ of the ellipse is never below the device's σ floor (`device_sigma_deg`, default
//!   [`DEFAULT_DEVICE_SIGMA_DEG`]): integer-rounded or identical bearings have zero
//!   residuals, not a zero error;
//! * a fix whose bearings are mostly exact repeats (the same sensor position and the same
//!   bearing; fewer distinct ones than half) gets the verdict `repeated_bearings`: repeated
//!   readings of one station share its error and are not independent bearings;
//! * a fix farther than [`MAX_ORIGIN_DISTANCE_M`] from the local frame's origin gets
//!   `outside_frame`: the tangent-plane frame does not hold there (near-parallel bearings
//!   "meet" thousands of kilometres away);
//! * and the core's verdicts: too few bearings, ill-conditioned (parallel) bearings, no
//!   convergence, the fix behind the sensors, on a sensor.

use crate::report::ConfidenceEllipse;
pub use lob_core::estimate::confidence::{EstimatorStatus, DEFAULT_DEVICE_SIGMA_DEG};
use lob_core::estimate::confidence::{SigmaSource, SigmaUsed};
pub use lob_core::geodesy::MAX_ORIGIN_DISTANCE_M;
use lob_core::integrity::LobStatus;
use lob_core::track::Track;

/// Why a fix gets no confidence ellipse: the verdict and its explanation, written
/// `"{status}: {reason}"`.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Unreliable {
    /// The verdict.
    pub status: EstimatorStatus,
    /// What was found.
    pub reason: String,
}

impl std::fmt::Display for Unreliable {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}: {}", self.status, self.reason)
    }
}

/// The `level` confidence ellipse of the track's fix with the default device σ floor, or why
/// the fix is unreliable (see the [module docs](self)).
pub fn confidence_ellipse<const N: usize, const L: usize>(
    track: &Track<N, L>,
    level: f64,
    sigma: SigmaSource,
) -> Result<ConfidenceEllipse, Unreliable> {
    confidence_ellipse_with_floor(track, level, sigma, DEFAULT_DEVICE_SIGMA_DEG)
}

/// The `level` confidence ellipse of the track's fix, its σ at least `device_sigma_deg`, or
/// why the fix is unreliable (see the [module docs](self)).
pub fn confidence_ellipse_with_floor<const N: usize, const L: usize>(
    track: &Track<N, L>,
    level: f64,
    sigma: SigmaSource,
    device_sigma_deg: f64,
) -> Result<ConfidenceEllipse, Unreliable> {
    let active: Vec<_> = track
        .history()
        .filter(|l| l.status == LobStatus::Active)
        .collect();
    let mut distinct: Vec<([u64; 2], u64)> = active
        .iter()
        .map(|l| {
            (
                [l.lob.position.x.to_bits(), l.lob.position.y.to_bits()],
                l.lob.bearing.wrapped().rad().to_bits(),
            )
        })
        .collect();
    distinct.sort_unstable();
    distinct.dedup();
    if active.len() >= 2 && 2 * distinct.len() < active.len() {
        return Err(Unreliable {
            status: EstimatorStatus::RepeatedBearings,
            reason: format!(
                "{} bearings are only {} distinct (sensor, bearing) pairs; \
                 repeated readings share one error and are not independent",
                active.len(),
                distinct.len()
            ),
        });
    }
    let mut c = track
        .confidence_ellipse(level, sigma)
        .map_err(|e| Unreliable {
            status: e.status(),
            reason: e.to_string(),
        })?;
    let centre = c.ellipse.center;
    if centre.norm() > MAX_ORIGIN_DISTANCE_M {
        return Err(Unreliable {
            status: EstimatorStatus::OutsideFrame,
            reason: format!(
                "the fix lies {:.0} km from the local frame's origin, beyond its \
                 limit of {:.0} km (near-parallel bearings?)",
                centre.norm() / 1000.0,
                MAX_ORIGIN_DISTANCE_M / 1000.0
            ),
        });
    }
    let n = active.len().max(1) as f64;
    let stated_rms = (active
        .iter()
        .map(|l| l.lob.sigma_rad * l.lob.sigma_rad)
        .sum::<f64>()
        / n)
        .sqrt();
    let floored = c.with_sigma_floor(device_sigma_deg.to_radians(), stated_rms);
    let e = c.ellipse;
    let floor_note = if floored {
        format!(", raised to the device σ floor {device_sigma_deg}°")
    } else {
        String::new()
    };
    let (basis, sigma_deg) = match c.sigma {
        SigmaUsed::Given => (
            format!("sigma given, chi2(2) scale{floor_note}"),
            floored.then_some(device_sigma_deg),
        ),
        SigmaUsed::Estimated { sigma_rad, .. } => (
            format!(
                "sigma estimated from the residuals (Lenth 1981), F(2, {}) scale{floor_note}",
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
        guarantee: crate::report::ELLIPSE_GUARANTEE.to_string(),
    })
}

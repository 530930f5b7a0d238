//! Confidence scaling for Gaussian ellipses and the circular error probable (SPEC §4.6).
//!
//! For a 2-D Gaussian with covariance P, the squared Mahalanobis distance is χ² with 2
//! degrees of freedom, so P(inside the k-scaled 1σ ellipse) = 1 − exp(−k²/2) and
//! k(p) = √(−2 ln(1 − p)) (p = 0.95 → 2.448, p = 0.5 → 1.177, p = 0.99 → 3.035).
//!
//! The CEP50 is the radius of the circle around the mean that holds half the probability.
//! [`cep50_m`] evaluates it exactly (numerical integration and root finding, accurate to
//! about 1e-9 relative); [`cep50_approx_m`] is the classic 0.5887·(σ₁ + σ₂), exact for a
//! circular Gaussian, between −12.8 % (as σ₂/σ₁ → 0) and +2.2 % (near σ₂/σ₁ = 0.35) of the
//! truth, and within ±2.2 % for σ₂/σ₁ ≥ 0.15 (measured against [`cep50_m`] in the tests).

use super::{Ellipse, EllipseError, SymmetricEigen2};
use crate::frame::{Matrix2, Point};
use crate::math;

/// The scale k(p) = √(−2 ln(1 − p)) that turns a Gaussian 1σ ellipse into the ellipse
/// holding probability p, for 0 ≤ p < 1.
///
/// ```
/// use lob_core::ellipse::confidence::confidence_scale;
/// assert_eq!(format!("{:.3}", confidence_scale(0.95)?), "2.448");
/// # Ok::<(), lob_core::ellipse::EllipseError>(())
/// ```
pub fn confidence_scale(p: f64) -> Result<f64, EllipseError> {
    if !(0.0..1.0).contains(&p) {
        return Err(EllipseError::InvalidParameter {
            what: "confidence probability",
            value: p,
        });
    }
    // ln(1 − p) accurately for small p as well.
    Ok(math::sqrt(-2.0 * ln_1m(p)))
}

/// The scale k that turns the 1σ ellipse of an estimate whose bearing σ was itself estimated
/// from residuals with `dof` degrees of freedom (n − 2 for n bearings) into the ellipse
/// holding probability p (SPEC §4.6, §6; Lenth 1981): k² = 2·F₂,ₘ(p), the F quantile with
/// (2, m = `dof`) degrees of freedom, which for two numerator degrees of freedom is
/// F₂,ₘ(p) = (m/2)·((1 − p)^(−2/m) − 1). It tends to [`confidence_scale`] as m → ∞.
///
/// ```
/// use lob_core::ellipse::confidence::{confidence_scale, small_sample_scale};
/// // One residual degree of freedom (3 bearings): k ≈ 19.97 at 95 %.
/// assert!((small_sample_scale(0.95, 1)? - 399.0_f64.sqrt()).abs() < 1e-9);
/// assert!((small_sample_scale(0.95, 100_000)? - confidence_scale(0.95)?).abs() < 1e-4);
/// # Ok::<(), lob_core::ellipse::EllipseError>(())
/// ```
pub fn small_sample_scale(p: f64, dof: u32) -> Result<f64, EllipseError> {
    if !(0.0..1.0).contains(&p) {
        return Err(EllipseError::InvalidParameter {
            what: "confidence probability",
            value: p,
        });
    }
    if dof == 0 {
        return Err(EllipseError::InvalidParameter {
            what: "residual degrees of freedom",
            value: 0.0,
        });
    }
    let m = f64::from(dof);
    Ok(math::sqrt(m * (math::exp(-2.0 / m * ln_1m(p)) - 1.0)))
}

/// The probability inside the k-scaled 1σ ellipse of a 2-D Gaussian: 1 − exp(−k²/2).
#[must_use]
pub fn probability_of_scale(k: f64) -> f64 {
    1.0 - math::exp(-0.5 * k * k)
}

/// The ellipse { x : (x − c)ᵀP⁻¹(x − c) ≤ k(p)² } holding probability p of the Gaussian
/// N(c, P).
pub fn confidence_ellipse(center: Point, cov: &Matrix2, p: f64) -> Result<Ellipse, EllipseError> {
    Ellipse::from_covariance(center, cov, confidence_scale(p)?)
}

/// Scale a 1σ Gaussian ellipse to confidence p.
pub fn scale_to_confidence(one_sigma: &Ellipse, p: f64) -> Result<Ellipse, EllipseError> {
    Ok(one_sigma.scaled(confidence_scale(p)?))
}

/// The exact CEP50 (metres) of a zero-mean Gaussian with principal standard deviations
/// σ₁, σ₂ ≥ 0 (either order): the radius R with P(‖x‖ ≤ R) = ½.
///
/// P(R) = ∫ over the major axis x of N(x; σ₁)·erf(√(R² − x²)/(√2σ₂)) dx, with x = R sin t
/// (a smooth integrand) and composite Simpson on 128 panels; R by bisection between the
/// bounds 0.6744σ₁ (σ₂ = 0) and 1.1775σ₁ (σ₂ = σ₁).
///
/// ```
/// use lob_core::ellipse::confidence::cep50_m;
/// // Circular: CEP = σ√(2 ln 2) = 1.1774σ.
/// assert!((cep50_m(2.0, 2.0)? - 2.0 * (2.0 * 2f64.ln()).sqrt()).abs() < 1e-8);
/// # Ok::<(), lob_core::ellipse::EllipseError>(())
/// ```
pub fn cep50_m(sigma_1: f64, sigma_2: f64) -> Result<f64, EllipseError> {
    let (s1, s2) = check_sigmas(sigma_1, sigma_2)?;
    if s1 == 0.0 {
        return Ok(0.0);
    }
    let mut lo = 0.6744 * s1;
    let mut hi = 1.1775 * s1;
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        if probability_in_circle(s1, s2, mid) < 0.5 {
            lo = mid;
        } else {
            hi = mid;
        }
        if hi - lo <= 1e-13 * s1 {
            break;
        }
    }
    Ok(0.5 * (lo + hi))
}

/// The classic approximation CEP50 ≈ 0.5887·(σ₁ + σ₂): exact for σ₁ = σ₂, low by up to
/// 12.8 % as σ₂/σ₁ → 0, within ±2.2 % for σ₂/σ₁ ≥ 0.15 (see the module docs).
pub fn cep50_approx_m(sigma_1: f64, sigma_2: f64) -> Result<f64, EllipseError> {
    let (s1, s2) = check_sigmas(sigma_1, sigma_2)?;
    Ok(0.5887 * (s1 + s2))
}

/// The exact CEP50 of a Gaussian with covariance `cov` (m²).
pub fn cep50_of_covariance_m(cov: &Matrix2) -> Result<f64, EllipseError> {
    let eig = SymmetricEigen2::of(cov)?;
    cep50_m(math::sqrt(eig.major), math::sqrt(eig.minor))
}

/// P(‖x‖ ≤ r) for x ~ N(0, diag(σ₁², σ₂²)), σ₁ ≥ σ₂ ≥ 0, σ₁ > 0.
#[must_use]
pub fn probability_in_circle(sigma_1: f64, sigma_2: f64, r: f64) -> f64 {
    if !(r > 0.0) {
        return 0.0;
    }
    let (s1, s2) = if sigma_1 >= sigma_2 {
        (sigma_1, sigma_2)
    } else {
        (sigma_2, sigma_1)
    };
    // P = 2 ∫₀^{π/2} (R cos t/σ₁)·φ(R sin t/σ₁)·erf(R cos t/(√2σ₂)) dt.
    let f = |t: f64| {
        let (st, ct) = math::sin_cos(t);
        let z = r * st / s1;
        let phi = math::exp(-0.5 * z * z) / math::sqrt(math::TAU);
        let e = if s2 > 0.0 {
            math::erf(r * ct / (core::f64::consts::SQRT_2 * s2))
        } else {
            1.0
        };
        r * ct / s1 * phi * e
    };
    const PANELS: usize = 128;
    let h = math::FRAC_PI_2 / PANELS as f64;
    let mut sum = f(0.0) + f(math::FRAC_PI_2);
    for i in 1..PANELS {
        let w = if i % 2 == 1 { 4.0 } else { 2.0 };
        sum += w * f(i as f64 * h);
    }
    2.0 * sum * h / 3.0
}

fn check_sigmas(s1: f64, s2: f64) -> Result<(f64, f64), EllipseError> {
    for (what, v) in [("σ₁", s1), ("σ₂", s2)] {
        if !(v.is_finite() && v >= 0.0) {
            return Err(EllipseError::InvalidParameter { what, value: v });
        }
    }
    Ok(if s1 >= s2 { (s1, s2) } else { (s2, s1) })
}

/// ln(1 − p) for 0 ≤ p < 1, without losing digits for small p (series below 1e-4).
fn ln_1m(p: f64) -> f64 {
    if p < 1e-4 {
        -(p + p * p / 2.0 + p * p * p / 3.0)
    } else {
        math::ln(1.0 - p)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::SimRng;

    #[test]
    fn scale_values() {
        assert!((confidence_scale(0.95).unwrap() - 2.447_746_830_680_816).abs() < 1e-12);
        assert_eq!(format!("{:.3}", confidence_scale(0.95).unwrap()), "2.448");
        assert!((confidence_scale(0.99).unwrap() - 3.034_854_258_770_293).abs() < 1e-12);
        assert_eq!(confidence_scale(0.0).unwrap(), 0.0);
        for p in [1e-9, 0.1, 0.5, 0.9, 0.999] {
            let k = confidence_scale(p).unwrap();
            assert!((probability_of_scale(k) - p).abs() < 1e-12 * p.max(1e-3));
        }
        for bad in [-0.1, 1.0, f64::NAN] {
            assert!(confidence_scale(bad).is_err());
        }
    }

    #[test]
    fn small_sample_scale_is_the_f_quantile() {
        // 2·F(2, m; 0.95) from tables: m = 1: 399.0, m = 2: 38.0, m = 3: 2·9.552, m = 10: 2·4.103.
        for (m, two_f) in [(1, 399.0), (2, 38.0), (3, 19.1045), (10, 8.2057)] {
            let k = small_sample_scale(0.95, m).unwrap();
            assert!((k * k - two_f).abs() < 2e-4 * two_f, "m = {m}: {}", k * k);
        }
        // Decreasing in m toward the χ²₂ scale.
        let chi = confidence_scale(0.95).unwrap();
        let mut last = f64::INFINITY;
        for m in [1, 2, 5, 20, 1000] {
            let k = small_sample_scale(0.95, m).unwrap();
            assert!(k < last && k > chi);
            last = k;
        }
        assert!(small_sample_scale(0.95, 0).is_err());
        assert!(small_sample_scale(1.0, 3).is_err());
    }

    #[test]
    fn confidence_ellipse_holds_p_by_monte_carlo() {
        let cov = Matrix2::new(9.0, 2.0, 2.0, 1.5);
        let e = confidence_ellipse(Point::zeros(), &cov, 0.95).unwrap();
        let l = cov.cholesky().unwrap().l();
        let mut rng = SimRng::new(11, 0);
        let n = 100_000;
        let mut inside = 0;
        for _ in 0..n {
            let z = Point::new(rng.gaussian(), rng.gaussian());
            if e.contains(l * z) {
                inside += 1;
            }
        }
        let frac = inside as f64 / n as f64;
        assert!((frac - 0.95).abs() < 0.003, "{frac}");
    }

    #[test]
    fn cep50_limits() {
        let circ = cep50_m(1.0, 1.0).unwrap();
        assert!((circ - (2.0 * 2f64.ln()).sqrt()).abs() < 1e-9);
        // σ₂ = 0: half-normal median 0.674 489 75σ₁.
        let line = cep50_m(1.0, 0.0).unwrap();
        assert!((line - 0.674_489_750_196_081_7).abs() < 1e-7, "{line}");
        assert_eq!(cep50_m(0.0, 0.0).unwrap(), 0.0);
        assert_eq!(cep50_m(2.0, 1.0).unwrap(), cep50_m(1.0, 2.0).unwrap());
        assert!(cep50_m(f64::NAN, 1.0).is_err());
    }

    #[test]
    fn cep50_matches_monte_carlo() {
        let mut rng = SimRng::new(5, 1);
        for (s1, s2) in [(1.0, 1.0), (3.0, 1.0), (10.0, 0.5)] {
            let cep = cep50_m(s1, s2).unwrap();
            let n = 200_000;
            let mut inside = 0;
            for _ in 0..n {
                let (x, y) = (s1 * rng.gaussian(), s2 * rng.gaussian());
                if x * x + y * y <= cep * cep {
                    inside += 1;
                }
            }
            let frac = inside as f64 / n as f64;
            // 4σ of a binomial proportion at n = 2e5 is 0.0045.
            assert!((frac - 0.5).abs() < 0.0045, "{s1},{s2}: {frac}");
        }
    }

    #[test]
    fn approximation_error_range_is_as_documented() {
        let (mut low, mut high, mut worst_above) = (0.0f64, 0.0f64, 0.0f64);
        for i in 0..=100 {
            let ratio = i as f64 / 100.0;
            let exact = cep50_m(1.0, ratio).unwrap();
            let approx = cep50_approx_m(1.0, ratio).unwrap();
            let rel = (approx - exact) / exact;
            low = low.min(rel);
            high = high.max(rel);
            if ratio >= 0.15 {
                worst_above = worst_above.max(rel.abs());
            }
        }
        assert!(low > -0.128 && low < -0.12, "{low}");
        assert!(high < 0.022 && high > 0.02, "{high}");
        assert!(worst_above < 0.022, "{worst_above}");
    }
}

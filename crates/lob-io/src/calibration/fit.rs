//! Maximum-likelihood fits of the bearing error models (SPEC §12).
//!
//! Both [`ErrorModelKind`]s are fitted by expectation–maximization over the two latent
//! variables of a wrapped-normal + uniform mixture: which component a bearing came from, and
//! the winding k of the wrapped normal (the error e is x + 360k for a normal x). Each EM step
//! cannot lower the likelihood; the fit runs from several deterministic starts (a circular
//! median and a MAD scale; tail weights 0.05, 0.15, 0.3) and keeps the best, so the same
//! errors always give the same model. σ is kept in [[`MIN_SIGMA_DEG`], [`MAX_SIGMA_DEG`]] and
//! w in [0, [`MAX_OUTLIER_FRACTION`]]: a mixture whose normal collapses onto one repeated
//! bearing is not a model of a direction finder.
//!
//! Models are compared by AIC = 2k − 2 ln L (k parameters): the lower is preferred.

use lob_core::calibration::{
    wrap_deg, CalibrationError, ErrorModel, ErrorModelKind, MAX_OUTLIER_FRACTION, MAX_SIGMA_DEG,
    MIN_SIGMA_DEG,
};
use serde::{Deserialize, Serialize};

/// The fewest errors a fit accepts.
pub const MIN_ERRORS: usize = 3;

/// EM iterations at most, per start.
pub const MAX_ITERATIONS: u32 = 2_000;

/// EM stops when the log-likelihood rises by less than this.
const TOLERANCE: f64 = 1e-10;

/// A model fitted to errors, with its likelihood.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct FittedModel {
    /// The maximum-likelihood model.
    pub model: ErrorModel,
    /// ln L (density per degree).
    pub log_likelihood: f64,
    /// 2k − 2 ln L.
    pub aic: f64,
    /// Number of free parameters k.
    pub parameters: u32,
    /// EM iterations of the best start.
    pub iterations: u32,
    /// Did the best start converge before [`MAX_ITERATIONS`]?
    pub converged: bool,
}

/// Every model fitted to the same errors, and the one AIC prefers.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ModelComparison {
    /// One fit per kind, in [`ErrorModelKind::ALL`] order.
    pub fits: Vec<FittedModel>,
    /// The kind with the lowest AIC.
    pub preferred: ErrorModelKind,
    /// AIC of the other model minus the preferred one's (≥ 0; above 2 is a clear preference).
    pub delta_aic: f64,
}

impl ModelComparison {
    /// The preferred fit.
    #[must_use]
    pub fn best(&self) -> &FittedModel {
        self.fit_of(self.preferred).unwrap_or(&self.fits[0])
    }

    /// The fit of `kind`.
    #[must_use]
    pub fn fit_of(&self, kind: ErrorModelKind) -> Option<&FittedModel> {
        self.fits.iter().find(|f| f.model.kind == kind)
    }
}

/// The errors cannot be fitted.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum FitError {
    /// Too few errors.
    #[error("{got} errors: a fit needs at least {needed}")]
    TooFew {
        /// The minimum.
        needed: usize,
        /// How many.
        got: usize,
    },
    /// An error is NaN or infinite.
    #[error("error #{index} is not finite")]
    NonFinite {
        /// 0-based index.
        index: usize,
    },
    /// The fit left the model's ranges.
    #[error("fit: {0}")]
    Model(#[from] CalibrationError),
}

/// The maximum-likelihood model of `kind` for `errors_deg` (see the [module docs](self)).
pub fn fit(errors_deg: &[f64], kind: ErrorModelKind) -> Result<FittedModel, FitError> {
    if errors_deg.len() < MIN_ERRORS {
        return Err(FitError::TooFew {
            needed: MIN_ERRORS,
            got: errors_deg.len(),
        });
    }
    if let Some(index) = errors_deg.iter().position(|e| !e.is_finite()) {
        return Err(FitError::NonFinite { index });
    }
    let errors: Vec<f64> = errors_deg.iter().map(|e| wrap_deg(*e)).collect();
    let mu0 = circular_median(&errors);
    let mut deviations: Vec<f64> = errors.iter().map(|e| wrap_deg(e - mu0).abs()).collect();
    let mad = median(&mut deviations);
    let sigma0 = (1.4826 * mad).clamp(MIN_SIGMA_DEG.max(1.0), MAX_SIGMA_DEG);
    let tails: &[f64] = match kind {
        ErrorModelKind::WrappedNormal => &[0.0],
        _ => &[0.05, 0.15, 0.3],
    };
    let mut best: Option<FittedModel> = None;
    for &w0 in tails {
        for s0 in [sigma0, (3.0 * sigma0).min(MAX_SIGMA_DEG)] {
            let f = em(&errors, kind, mu0, s0, w0)?;
            if best.is_none_or(|b| f.log_likelihood > b.log_likelihood + 1e-12) {
                best = Some(f);
            }
        }
    }
    best.ok_or(FitError::TooFew {
        needed: MIN_ERRORS,
        got: 0,
    })
}

/// Fit every kind and compare them by AIC.
pub fn compare_models(errors_deg: &[f64]) -> Result<ModelComparison, FitError> {
    let fits = ErrorModelKind::ALL
        .iter()
        .map(|k| fit(errors_deg, *k))
        .collect::<Result<Vec<_>, _>>()?;
    let mut order: Vec<&FittedModel> = fits.iter().collect();
    order.sort_by(|a, b| a.aic.total_cmp(&b.aic));
    let preferred = order[0].model.kind;
    let delta_aic = order.get(1).map_or(0.0, |o| o.aic - order[0].aic);
    Ok(ModelComparison {
        fits,
        preferred,
        delta_aic,
    })
}

/// Windings summed in the E step.
const WINDINGS: i32 = 3;

fn em(
    errors: &[f64],
    kind: ErrorModelKind,
    mu0: f64,
    sigma0: f64,
    w0: f64,
) -> Result<FittedModel, FitError> {
    let n = errors.len() as f64;
    let mixture = kind == ErrorModelKind::WrappedNormalUniform;
    let (mut mu, mut sigma, mut w) = (mu0, sigma0, if mixture { w0 } else { 0.0 });
    let mut ll_prev = f64::NEG_INFINITY;
    let mut iterations = 0;
    let mut converged = false;
    let norm = 1.0 / (2.0 * std::f64::consts::PI).sqrt();
    while iterations < MAX_ITERATIONS {
        iterations += 1;
        let (mut sum_r, mut sum_rx, mut sum_rxx, mut sum_u, mut ll) = (0.0, 0.0, 0.0, 0.0, 0.0);
        for &e in errors {
            let x = wrap_deg(e - mu);
            let mut a = [0.0; (2 * WINDINGS + 1) as usize];
            let mut core = 0.0;
            for (slot, k) in a.iter_mut().zip(-WINDINGS..=WINDINGS) {
                let z = (x + 360.0 * f64::from(k)) / sigma;
                if z.abs() < 40.0 {
                    *slot = (-0.5 * z * z).exp() * norm / sigma;
                    core += *slot;
                }
            }
            let total = (1.0 - w) * core + w / 360.0;
            if !(total > 0.0) {
                // Far in the tail of a model without one: the nearest winding carries it.
                let z = x / sigma;
                ll += -0.5 * z * z + (norm / sigma).ln();
                sum_r += 1.0;
                sum_rx += x;
                sum_rxx += x * x;
                continue;
            }
            ll += total.ln();
            sum_u += w / 360.0 / total;
            for (slot, k) in a.iter().zip(-WINDINGS..=WINDINGS) {
                let r = (1.0 - w) * slot / total;
                let y = x + 360.0 * f64::from(k);
                sum_r += r;
                sum_rx += r * y;
                sum_rxx += r * y * y;
            }
        }
        if (ll - ll_prev).abs() < TOLERANCE {
            converged = true;
            break;
        }
        ll_prev = ll;
        if sum_r > 0.0 {
            let shift = sum_rx / sum_r;
            mu = wrap_deg(mu + shift);
            let var = (sum_rxx / sum_r - shift * shift).max(0.0);
            sigma = var.sqrt().clamp(MIN_SIGMA_DEG, MAX_SIGMA_DEG);
        }
        if mixture {
            w = (sum_u / n).clamp(0.0, MAX_OUTLIER_FRACTION);
        }
    }
    let model = match kind {
        ErrorModelKind::WrappedNormal => ErrorModel::wrapped_normal(mu, sigma)?,
        _ => ErrorModel::wrapped_normal_uniform(mu, sigma, w)?,
    };
    let log_likelihood = model.log_likelihood(errors);
    let parameters = kind.parameter_count();
    Ok(FittedModel {
        model,
        log_likelihood,
        aic: 2.0 * f64::from(parameters) - 2.0 * log_likelihood,
        parameters,
        iterations,
        converged,
    })
}

/// The median of `values` (sorted in place); 0 for none.
pub(crate) fn median(values: &mut [f64]) -> f64 {
    values.sort_by(f64::total_cmp);
    let n = values.len();
    match n {
        0 => 0.0,
        _ if n % 2 == 1 => values[n / 2],
        _ => 0.5 * (values[n / 2 - 1] + values[n / 2]),
    }
}

/// The circular median: the data point minimizing Σ |wrap(eᵢ − m)| (the first on a tie).
pub(crate) fn circular_median(errors: &[f64]) -> f64 {
    let cost = |m: f64| errors.iter().map(|e| wrap_deg(e - m).abs()).sum::<f64>();
    let mut best = (f64::INFINITY, 0.0);
    for &m in errors {
        let c = cost(m);
        if c < best.0 {
            best = (c, m);
        }
    }
    best.1
}

#[cfg(test)]
mod tests {
    use super::*;
    use lob_core::sim::SimRng;

    fn draw(model: &ErrorModel, n: usize, seed: u64) -> Vec<f64> {
        let mut rng = SimRng::new(seed, 0);
        (0..n)
            .map(|_| {
                if rng.uniform() < model.outlier_fraction {
                    rng.uniform_range(-180.0, 180.0)
                } else {
                    wrap_deg(model.bias_deg + model.sigma_deg * rng.gaussian())
                }
            })
            .collect()
    }

    #[test]
    fn recovers_a_mixture_and_prefers_it() {
        let truth = ErrorModel::wrapped_normal_uniform(-12.0, 8.0, 0.15).unwrap();
        let e = draw(&truth, 4000, 1);
        let c = compare_models(&e).unwrap();
        assert_eq!(c.preferred, ErrorModelKind::WrappedNormalUniform);
        assert!(c.delta_aic > 10.0);
        let m = c.best().model;
        assert!((m.bias_deg + 12.0).abs() < 0.6, "{m:?}");
        assert!((m.sigma_deg - 8.0).abs() < 0.6, "{m:?}");
        assert!((m.outlier_fraction - 0.15).abs() < 0.03, "{m:?}");
        assert!(c.best().converged);
    }

    #[test]
    fn a_normal_prefers_the_normal_and_wraps_at_the_seam() {
        let truth = ErrorModel::wrapped_normal(175.0, 10.0).unwrap();
        let e = draw(&truth, 3000, 2);
        let c = compare_models(&e).unwrap();
        let wn = c.fit_of(ErrorModelKind::WrappedNormal).unwrap().model;
        assert!(wrap_deg(wn.bias_deg - 175.0).abs() < 1.0, "{wn:?}");
        assert!((wn.sigma_deg - 10.0).abs() < 0.5, "{wn:?}");
        // The tail weight of a pure normal fits near zero; AIC does not prefer it by much.
        let mix = c.fit_of(ErrorModelKind::WrappedNormalUniform).unwrap();
        assert!(mix.model.outlier_fraction < 0.02, "{mix:?}");
        assert!(c.preferred == ErrorModelKind::WrappedNormal || c.delta_aic < 2.0);
    }

    #[test]
    fn deterministic_and_checked() {
        let e = [3.0, -4.0, 10.0, 1.0, 90.0];
        let a = fit(&e, ErrorModelKind::WrappedNormalUniform).unwrap();
        let b = fit(&e, ErrorModelKind::WrappedNormalUniform).unwrap();
        assert_eq!(a, b);
        // Identical errors: σ stays at its floor instead of collapsing.
        let same = fit(&[5.0; 10], ErrorModelKind::WrappedNormal).unwrap();
        assert_eq!(same.model.sigma_deg, MIN_SIGMA_DEG);
        assert!(matches!(
            fit(&[1.0, 2.0], ErrorModelKind::WrappedNormal),
            Err(FitError::TooFew { .. })
        ));
        assert!(matches!(
            fit(&[1.0, f64::NAN, 2.0], ErrorModelKind::WrappedNormal),
            Err(FitError::NonFinite { index: 1 })
        ));
    }
}

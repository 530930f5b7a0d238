//! Maximum-likelihood fits of the bearing error models (SPEC §12).
//!
//! Every [`ErrorModelKind`] is fitted by expectation–maximization over the latent variables
//! of a wrapped-normal + uniform mixture: which component a bearing came from, the winding k
//! of the wrapped normal (the error e is x + 360k for a normal x) and, for the fix-offset
//! kinds, the offset δ of each fix, on the nodes of its fixed
//! [`OffsetQuadrature`] (so the likelihood maximized is the one the credible region uses).
//! Each EM step cannot lower the likelihood; the fit runs from several deterministic starts
//! (a circular median and a MAD scale; tail weights 0.05, 0.15, 0.3; for a fix-offset kind,
//! the independent fit of the same shape with half of its σ moved into τ, and that
//! independent fit itself at τ = 0) and keeps
//! the best, so the same errors always give the same model. σ is kept in [[`MIN_SIGMA_DEG`], [`MAX_SIGMA_DEG`]] and
//! w in [0, [`MAX_OUTLIER_FRACTION`]]: a mixture whose normal collapses onto one repeated
//! bearing is not a model of a direction finder.
//!
//! Models are compared by AIC = 2k − 2 ln L (k parameters): the lower is preferred.

use lob_core::calibration::{
    wrap_deg, CalibrationError, ErrorModel, ErrorModelKind, OffsetQuadrature,
    MAX_FIX_OFFSET_SIGMA_DEG, MAX_OUTLIER_FRACTION, MAX_SIGMA_DEG, MIN_SIGMA_DEG,
};
use serde::{Deserialize, Serialize};

/// The fewest errors a fit accepts.
pub const MIN_ERRORS: usize = 3;

/// EM iterations at most, per start.
pub const MAX_ITERATIONS: u32 = 2_000;

/// EM stops when the log-likelihood rises by less than this.
const TOLERANCE: f64 = 1e-10;

/// With a fix offset EM stops when the log-likelihood rises by less than this (EM creeps
/// toward τ = 0 when the fixes share no offset; the independent fit is then taken, below).
const OFFSET_TOLERANCE: f64 = 1e-6;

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

/// The maximum-likelihood model of `kind` for the errors of `fixes` (each fix's errors in
/// degrees; see the [module docs](self)). Without a fix offset the grouping does not matter;
/// with one, the bearings of a fix share its offset.
pub fn fit(fixes: &[Vec<f64>], kind: ErrorModelKind) -> Result<FittedModel, FitError> {
    let errors: Vec<f64> = fixes.iter().flatten().copied().collect();
    if errors.len() < MIN_ERRORS {
        return Err(FitError::TooFew {
            needed: MIN_ERRORS,
            got: errors.len(),
        });
    }
    if let Some(index) = errors.iter().position(|e| !e.is_finite()) {
        return Err(FitError::NonFinite { index });
    }
    let fixes: Vec<Vec<f64>> = fixes
        .iter()
        .filter(|f| !f.is_empty())
        .map(|f| f.iter().map(|e| wrap_deg(*e)).collect())
        .collect();
    let mut starts = Vec::new();
    let mut best: Option<FittedModel> = None;
    if kind.has_fix_offset() {
        // From the independent model of the same shape: its spread split between the
        // bearing and the fix. That model is the boundary τ = 0 of this one, where EM only
        // creeps: it is a candidate too.
        let independent = fit(&fixes, kind.without_fix_offset())?;
        let base = independent.model;
        let at_zero = ErrorModel::new(
            kind,
            base.bias_deg,
            base.sigma_deg,
            base.outlier_fraction,
            0.0,
        )?;
        let parameters = kind.parameter_count();
        best = Some(FittedModel {
            model: at_zero,
            aic: 2.0 * f64::from(parameters) - 2.0 * independent.log_likelihood,
            parameters,
            ..independent
        });
        let share: f64 = 0.5;
        starts.push(Start {
            mu: base.bias_deg,
            sigma: (base.sigma_deg * (1.0 - share * share).sqrt()).max(MIN_SIGMA_DEG),
            w: base
                .outlier_fraction
                .max(if kind.has_tail() { 0.02 } else { 0.0 }),
            tau: base.sigma_deg * share,
        });
    } else {
        let flat: Vec<f64> = fixes.concat();
        let mu0 = circular_median(&flat);
        let mut deviations: Vec<f64> = flat.iter().map(|e| wrap_deg(e - mu0).abs()).collect();
        let mad = median(&mut deviations);
        let sigma0 = (1.4826 * mad).clamp(MIN_SIGMA_DEG.max(1.0), MAX_SIGMA_DEG);
        let tails: &[f64] = if kind.has_tail() {
            &[0.05, 0.15, 0.3]
        } else {
            &[0.0]
        };
        for &w in tails {
            for sigma in [sigma0, (3.0 * sigma0).min(MAX_SIGMA_DEG)] {
                starts.push(Start {
                    mu: mu0,
                    sigma,
                    w,
                    tau: 0.0,
                });
            }
        }
    }
    // A start must beat the best by more than its tolerance (with a fix offset: more than EM's
    // creep toward the boundary τ = 0 gains).
    let margin = if kind.has_fix_offset() { 1e-4 } else { 1e-12 };
    for s in starts {
        let boundary = best.map_or(f64::NEG_INFINITY, |b| b.log_likelihood);
        let f = em(&fixes, errors.len(), kind, s, boundary)?;
        if best.is_none_or(|b| f.log_likelihood > b.log_likelihood + margin) {
            best = Some(f);
        }
    }
    best.ok_or(FitError::TooFew {
        needed: MIN_ERRORS,
        got: 0,
    })
}

/// Fit every kind to the errors of `fixes` and compare them by AIC.
pub fn compare_models(fixes: &[Vec<f64>]) -> Result<ModelComparison, FitError> {
    let fits = ErrorModelKind::ALL
        .iter()
        .map(|k| fit(fixes, *k))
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

/// Σ over fixes of [`ErrorModel::ln_fix_likelihood`].
#[must_use]
pub fn ln_likelihood(model: &ErrorModel, fixes: &[Vec<f64>]) -> f64 {
    fixes.iter().map(|f| model.ln_fix_likelihood(f)).sum()
}

/// Windings summed in the E step.
const WINDINGS: i32 = 3;

/// Nodes whose posterior weight is below this are skipped in the E step.
const NEGLIGIBLE_NODE: f64 = 1e-14;

#[derive(Debug, Clone, Copy)]
struct Start {
    mu: f64,
    sigma: f64,
    w: f64,
    tau: f64,
}

/// Below this τ (degrees), EM that has not beaten the independent fit (`boundary`) is
/// heading for τ = 0, where it only creeps: it stops, and the independent fit is kept.
const BOUNDARY_TAU_DEG: f64 = 1.0;

/// The parameters EM moves: μ, σ, w and τ, degrees (w a fraction).
#[derive(Debug, Clone, Copy, PartialEq)]
struct Params {
    mu: f64,
    sigma: f64,
    w: f64,
    tau: f64,
}

impl Params {
    /// The parameters as a vector, μ unwrapped around `origin` (for the extrapolation).
    fn vector(self, origin: f64) -> [f64; 4] {
        [
            origin + wrap_deg(self.mu - origin),
            self.sigma,
            self.w,
            self.tau,
        ]
    }

    /// Parameters from a vector, or `None` when one leaves its range (`mixture`, `offset`:
    /// which of w and τ are free; τ must stay positive: τ = 0 is a fixed point of EM).
    fn from_vector(v: [f64; 4], mixture: bool, offset: bool) -> Option<Params> {
        let [mu, sigma, w, tau] = v;
        let ok = mu.is_finite()
            && (MIN_SIGMA_DEG..=MAX_SIGMA_DEG).contains(&sigma)
            && (!mixture || (0.0..=MAX_OUTLIER_FRACTION).contains(&w))
            && (!offset || (tau > 0.0 && tau <= MAX_FIX_OFFSET_SIGMA_DEG));
        ok.then(|| Params {
            mu: wrap_deg(mu),
            sigma,
            w: if mixture { w } else { 0.0 },
            tau: if offset { tau } else { 0.0 },
        })
    }
}

/// Scratch space of [`em_step`]: a fix's quadrature nodes and their posterior weights.
#[derive(Default)]
struct Scratch {
    nodes: Vec<f64>,
    post: Vec<f64>,
}

/// One EM step from `at`: (ln L at `at`, the parameters the M step moves to).
fn em_step(
    fixes: &[Vec<f64>],
    count: usize,
    kind: ErrorModelKind,
    at: Params,
    scratch: &mut Scratch,
) -> (f64, Params) {
    let n = count as f64;
    let (mixture, offset) = (kind.has_tail(), kind.has_fix_offset());
    let Params { mu, sigma, w, tau } = at;
    let norm = 1.0 / (2.0 * std::f64::consts::PI).sqrt();
    let Scratch { nodes, post } = scratch;
    let current = ErrorModel {
        kind,
        bias_deg: mu,
        sigma_deg: sigma,
        outlier_fraction: w,
        fix_offset_sigma_deg: tau,
    };
    let (mut sum_r, mut sum_rx, mut sum_rxx, mut sum_u, mut sum_dd, mut ll) =
        (0.0, 0.0, 0.0, 0.0, 0.0, 0.0);
    for fix in fixes {
        // The posterior of the fix's offset on the quadrature nodes.
        nodes.clear();
        post.clear();
        if tau > 0.0 {
            let q = OffsetQuadrature::new(sigma, tau, fix.len());
            for k in 0..q.len() {
                let d = q.node_deg(k);
                nodes.push(d);
                post.push(
                    q.ln_weight(k)
                        + fix
                            .iter()
                            .map(|e| current.ln_density_given_offset_per_deg(*e, d))
                            .sum::<f64>(),
                );
            }
            let max = post.iter().copied().fold(f64::NEG_INFINITY, f64::max);
            let total: f64 = post.iter().map(|l| (l - max).exp()).sum();
            ll += max + total.ln();
            for p in post.iter_mut() {
                *p = (*p - max).exp() / total;
            }
        } else {
            nodes.push(0.0);
            post.push(1.0);
        }
        for (&d, &p) in nodes.iter().zip(post.iter()) {
            if p < NEGLIGIBLE_NODE {
                continue;
            }
            sum_dd += p * d * d;
            for &e in fix {
                let x = wrap_deg(e - d - mu);
                let mut a = [0.0; (2 * WINDINGS + 1) as usize];
                let mut core = 0.0;
                let cut = (x / sigma) * (x / sigma) + 80.0;
                for (slot, k) in a.iter_mut().zip(-WINDINGS..=WINDINGS) {
                    let z = (x + 360.0 * f64::from(k)) / sigma;
                    if z.abs() < 40.0 && z * z < cut {
                        *slot = (-0.5 * z * z).exp() * norm / sigma;
                        core += *slot;
                    }
                }
                let total = (1.0 - w) * core + w / 360.0;
                if !(total > 0.0) {
                    // Far in the tail of a model without one: the nearest winding carries it.
                    if tau == 0.0 {
                        let z = x / sigma;
                        ll += -0.5 * z * z + (norm / sigma).ln();
                    }
                    sum_r += p;
                    sum_rx += p * x;
                    sum_rxx += p * x * x;
                    continue;
                }
                if tau == 0.0 {
                    ll += total.ln();
                }
                sum_u += p * w / 360.0 / total;
                for (slot, k) in a.iter().zip(-WINDINGS..=WINDINGS) {
                    let r = p * (1.0 - w) * slot / total;
                    let y = x + 360.0 * f64::from(k);
                    sum_r += r;
                    sum_rx += r * y;
                    sum_rxx += r * y * y;
                }
            }
        }
    }
    let mut next = at;
    if sum_r > 0.0 {
        let shift = sum_rx / sum_r;
        next.mu = wrap_deg(mu + shift);
        let var = (sum_rxx / sum_r - shift * shift).max(0.0);
        next.sigma = var.sqrt().clamp(MIN_SIGMA_DEG, MAX_SIGMA_DEG);
    }
    if mixture {
        next.w = (sum_u / n).clamp(0.0, MAX_OUTLIER_FRACTION);
    }
    if offset {
        next.tau = (sum_dd / fixes.len().max(1) as f64)
            .sqrt()
            .clamp(0.0, MAX_FIX_OFFSET_SIGMA_DEG);
    }
    (ll, next)
}

/// The SQUAREM extrapolation (Varadhan & Roland 2008, scheme S3) of two EM steps
/// θ₀ → θ₁ → θ₂: θ' = θ₀ − 2αr + α²v with r = θ₁ − θ₀, v = θ₂ − 2θ₁ + θ₀,
/// α = −|r|/|v| ≤ −1, halved toward −1 (where θ' = θ₂) while θ' leaves the parameters' ranges;
/// `None` when no step beyond θ₂ is possible.
fn squarem_point(
    t0: Params,
    t1: Params,
    t2: Params,
    mixture: bool,
    offset: bool,
) -> Option<Params> {
    let origin = t0.mu;
    let (a, b, c) = (t0.vector(origin), t1.vector(origin), t2.vector(origin));
    let r: [f64; 4] = core::array::from_fn(|i| b[i] - a[i]);
    let v: [f64; 4] = core::array::from_fn(|i| c[i] - 2.0 * b[i] + a[i]);
    let (rr, vv) = (
        r.iter().map(|x| x * x).sum::<f64>().sqrt(),
        v.iter().map(|x| x * x).sum::<f64>().sqrt(),
    );
    if !(vv > 0.0 && rr > 0.0) {
        return None;
    }
    let mut alpha = (-rr / vv).min(-1.0);
    for _ in 0..SQUAREM_BACKTRACKS {
        if alpha > -1.0 - 1e-9 {
            return None;
        }
        let p: [f64; 4] =
            core::array::from_fn(|i| a[i] - 2.0 * alpha * r[i] + alpha * alpha * v[i]);
        if let Some(p) = Params::from_vector(p, mixture, offset) {
            return Some(p);
        }
        alpha = 0.5 * (alpha - 1.0);
    }
    None
}

/// Halvings of a SQUAREM step that leaves the parameters' ranges before plain EM is taken.
const SQUAREM_BACKTRACKS: u32 = 8;

/// Maximize the likelihood by EM over the mixture component, the winding and (with a fix
/// offset) the offset of each fix on the nodes of its [`OffsetQuadrature`] (the M step takes
/// τ² = the mean over fixes of E[δ²]), accelerated by SQUAREM ([`squarem_point`]: two EM
/// steps extrapolated, then one EM step from there, kept when its likelihood is at least
/// that after the first EM step, else the second EM step is kept), so the likelihood never
/// falls and the fixed point is EM's. Stops when ln L rises by less than the tolerance from
/// one accepted point to the next, or after [`MAX_ITERATIONS`] EM steps. `boundary` is the
/// log-likelihood at τ = 0 (see [`BOUNDARY_TAU_DEG`]).
fn em(
    fixes: &[Vec<f64>],
    count: usize,
    kind: ErrorModelKind,
    start: Start,
    boundary: f64,
) -> Result<FittedModel, FitError> {
    let (mixture, offset) = (kind.has_tail(), kind.has_fix_offset());
    let mut at = Params {
        mu: start.mu,
        sigma: start.sigma,
        w: if mixture { start.w } else { 0.0 },
        tau: if offset { start.tau } else { 0.0 },
    };
    let tolerance = if offset { OFFSET_TOLERANCE } else { TOLERANCE };
    let mut scratch = Scratch::default();
    let mut ll_prev = f64::NEG_INFINITY;
    let mut iterations = 0;
    let mut converged = false;
    while iterations < MAX_ITERATIONS {
        iterations += 1;
        let (ll0, t1) = em_step(fixes, count, kind, at, &mut scratch);
        if (ll0 - ll_prev).abs() < tolerance {
            converged = true;
            break;
        }
        if offset && at.tau < BOUNDARY_TAU_DEG && ll0 <= boundary {
            break;
        }
        ll_prev = ll0;
        if iterations >= MAX_ITERATIONS {
            at = t1;
            break;
        }
        iterations += 1;
        let (ll1, t2) = em_step(fixes, count, kind, t1, &mut scratch);
        let t0 = at;
        at = t2;
        if iterations >= MAX_ITERATIONS {
            break;
        }
        if let Some(p) = squarem_point(t0, t1, t2, mixture, offset) {
            iterations += 1;
            let (ll_p, next) = em_step(fixes, count, kind, p, &mut scratch);
            if ll_p >= ll1 {
                at = next;
            }
        }
    }
    let model = ErrorModel::new(kind, at.mu, at.sigma, at.w, at.tau)?;
    let log_likelihood = ln_likelihood(&model, fixes);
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

    /// Independent errors in fixes of 4.
    fn in_fixes(e: &[f64]) -> Vec<Vec<f64>> {
        e.chunks(4).map(<[f64]>::to_vec).collect()
    }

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
        let e = draw(&truth, 2000, 1);
        let c = compare_models(&in_fixes(&e)).unwrap();
        assert_eq!(c.preferred, ErrorModelKind::WrappedNormalUniform);
        let aic = |k| c.fit_of(k).unwrap().aic;
        assert!(
            aic(ErrorModelKind::WrappedNormal) - aic(ErrorModelKind::WrappedNormalUniform) > 10.0
        );
        let m = c.best().model;
        assert!((m.bias_deg + 12.0).abs() < 0.6, "{m:?}");
        assert!((m.sigma_deg - 8.0).abs() < 0.6, "{m:?}");
        assert!((m.outlier_fraction - 0.15).abs() < 0.03, "{m:?}");
        assert!(c.best().converged);
    }

    #[test]
    fn a_normal_prefers_the_normal_and_wraps_at_the_seam() {
        let truth = ErrorModel::wrapped_normal(175.0, 10.0).unwrap();
        let e = draw(&truth, 1500, 2);
        let c = compare_models(&in_fixes(&e)).unwrap();
        let wn = c.fit_of(ErrorModelKind::WrappedNormal).unwrap().model;
        assert!(wrap_deg(wn.bias_deg - 175.0).abs() < 1.0, "{wn:?}");
        assert!((wn.sigma_deg - 10.0).abs() < 0.5, "{wn:?}");
        // The tail weight of a pure normal fits near zero; AIC does not prefer it by much.
        let mix = c.fit_of(ErrorModelKind::WrappedNormalUniform).unwrap();
        assert!(mix.model.outlier_fraction < 0.02, "{mix:?}");
        assert!(c.preferred == ErrorModelKind::WrappedNormal || c.delta_aic < 2.0);
    }

    #[test]
    fn recovers_a_fix_offset_and_prefers_it() {
        let truth = ErrorModel::wrapped_normal_uniform_fix_offset(5.0, 12.0, 0.05, 9.0).unwrap();
        let mut rng = SimRng::new(3, 0);
        let fixes: Vec<Vec<f64>> = (0..150)
            .map(|_| {
                let d = truth.fix_offset_sigma_deg * rng.gaussian();
                (0..4)
                    .map(|_| {
                        if rng.uniform() < truth.outlier_fraction {
                            rng.uniform_range(-180.0, 180.0)
                        } else {
                            wrap_deg(truth.bias_deg + d + truth.sigma_deg * rng.gaussian())
                        }
                    })
                    .collect()
            })
            .collect();
        let c = compare_models(&fixes).unwrap();
        assert_eq!(c.preferred, ErrorModelKind::WrappedNormalUniformFixOffset);
        let m = c.best().model;
        assert!((m.bias_deg - 5.0).abs() < 1.0, "{m:?}");
        assert!((m.sigma_deg - 12.0).abs() < 0.8, "{m:?}");
        assert!((m.fix_offset_sigma_deg - 9.0).abs() < 1.0, "{m:?}");
        assert!((m.outlier_fraction - 0.05).abs() < 0.02, "{m:?}");
        // Independent errors: τ fits near zero and costs its AIC parameter.
        let flat: Vec<Vec<f64>> = (0..100)
            .map(|_| (0..4).map(|_| 12.0 * rng.gaussian()).collect())
            .collect();
        let c = compare_models(&flat).unwrap();
        let o = c.fit_of(ErrorModelKind::WrappedNormalFixOffset).unwrap();
        let wn = c.fit_of(ErrorModelKind::WrappedNormal).unwrap();
        assert!(o.model.fix_offset_sigma_deg < 4.0, "{o:?}");
        assert!(o.aic > wn.aic - 2.0, "{o:?} {wn:?}");
    }

    #[test]
    fn accelerated_em_stops_at_a_fixed_point_of_em() {
        let truth = ErrorModel::wrapped_normal_uniform_fix_offset(-3.0, 15.0, 0.05, 8.0).unwrap();
        let mut rng = SimRng::new(7, 0);
        let fixes: Vec<Vec<f64>> = (0..25)
            .map(|_| {
                let d = truth.fix_offset_sigma_deg * rng.gaussian();
                (0..3)
                    .map(|_| wrap_deg(truth.bias_deg + d + truth.sigma_deg * rng.gaussian()))
                    .collect()
            })
            .collect();
        for kind in ErrorModelKind::ALL {
            let f = fit(&fixes, kind).unwrap();
            let m = f.model;
            let at = Params {
                mu: m.bias_deg,
                sigma: m.sigma_deg,
                w: m.outlier_fraction,
                tau: m.fix_offset_sigma_deg,
            };
            // Plain EM from the fit moves neither the likelihood nor the parameters.
            let (ll, next) = em_step(&fixes, 75, kind, at, &mut Scratch::default());
            let (ll_next, _) = em_step(&fixes, 75, kind, next, &mut Scratch::default());
            assert!((ll - f.log_likelihood).abs() < 1e-9, "{kind:?}");
            assert!(ll_next - ll < 1e-5, "{kind:?}: {ll} → {ll_next}");
            assert!(
                (next.sigma - at.sigma).abs() < 0.01,
                "{kind:?} {at:?} {next:?}"
            );
            assert!((next.tau - at.tau).abs() < 0.02, "{kind:?} {at:?} {next:?}");
            assert!(
                wrap_deg(next.mu - at.mu).abs() < 0.01,
                "{kind:?} {at:?} {next:?}"
            );
        }
    }

    #[test]
    fn deterministic_and_checked() {
        let e = [3.0, -4.0, 10.0, 1.0, 90.0];
        let e = [e.to_vec()];
        let a = fit(&e, ErrorModelKind::WrappedNormalUniform).unwrap();
        let b = fit(&e, ErrorModelKind::WrappedNormalUniform).unwrap();
        assert_eq!(a, b);
        // Identical errors: σ stays at its floor instead of collapsing.
        let same = fit(&[vec![5.0; 10]], ErrorModelKind::WrappedNormal).unwrap();
        assert_eq!(same.model.sigma_deg, MIN_SIGMA_DEG);
        assert!(matches!(
            fit(&[vec![1.0], vec![2.0]], ErrorModelKind::WrappedNormal),
            Err(FitError::TooFew { .. })
        ));
        assert!(matches!(
            fit(
                &[vec![1.0, f64::NAN], vec![2.0]],
                ErrorModelKind::WrappedNormal
            ),
            Err(FitError::NonFinite { index: 1 })
        ));
    }
}

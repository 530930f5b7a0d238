//! Bootstrap intervals of a fitted error model, resampling whole fixes (SPEC §12).
//!
//! The bearings of one fix share an emitter, an observer and a session, so their errors are
//! not independent: the resampling unit is the fix. Each of `resamples` draws picks as many
//! fixes as there are, with replacement (PCG32 through [`SimRng`], so a seed gives the same
//! intervals everywhere), refits the model of the chosen kind and records its parameters and
//! ε(p). The interval is the percentile interval at `level` (linear interpolation between
//! order statistics). The resamples are drawn in order, then fitted on worker
//! threads (the available parallelism, [`super::MAX_THREADS`]): the intervals do not depend on the thread count.

use super::fit::{compare_models, fit};
use super::holdout::ModelChoice;
use lob_core::calibration::{CalibrationError, ErrorModel, ErrorModelKind};
use lob_core::sim::SimRng;
use serde::{Deserialize, Serialize};

/// How the bootstrap runs.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct BootstrapOptions {
    /// Number of resamples (default 1000).
    pub resamples: u32,
    /// Seed of the resampling RNG (default 20260916).
    pub seed: u64,
    /// Probability of the intervals (default 0.95).
    pub level: f64,
}

impl Default for BootstrapOptions {
    fn default() -> Self {
        BootstrapOptions {
            resamples: 1000,
            seed: 20_260_916,
            level: 0.95,
        }
    }
}

/// A percentile interval.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Interval {
    /// Lower end.
    pub low: f64,
    /// Upper end.
    pub high: f64,
}

/// The bootstrap of one model kind.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct BootstrapSummary {
    /// The kind refitted.
    pub kind: ErrorModelKind,
    /// The options used.
    pub options: BootstrapOptions,
    /// Resamples whose fit succeeded.
    pub fitted: u32,
    /// Interval of the bias, degrees.
    pub bias_deg: Interval,
    /// Interval of σ, degrees.
    pub sigma_deg: Interval,
    /// Interval of the tail weight w.
    pub outlier_fraction: Interval,
    /// Interval of the fix offset's σ τ, degrees (0 to 0 for a kind without one).
    pub fix_offset_sigma_deg: Interval,
    /// Interval of ε(p) at [`BootstrapSummary::epsilon_probability`], degrees; an
    /// unreachable ε counts as 90° (the upper end is then 90).
    pub epsilon_deg: Interval,
    /// The p of the ε interval.
    pub epsilon_probability: f64,
    /// Resamples whose ε(p) was unreachable (no wedge below 90° holds with probability p).
    pub epsilon_unreachable: u32,
}

/// Bootstrap the model of `kind` over fixes: `errors_by_fix` holds each fix's errors in
/// degrees. `epsilon_probability` is the p of the ε(p) interval.
pub fn bootstrap(
    errors_by_fix: &[Vec<f64>],
    kind: ErrorModelKind,
    epsilon_probability: f64,
    options: &BootstrapOptions,
) -> BootstrapSummary {
    let models = fit_resamples(errors_by_fix, ModelChoice::Kind(kind), options);
    let (mut bias, mut sigma, mut tail, mut offset, mut eps) =
        (vec![], vec![], vec![], vec![], vec![]);
    let mut unreachable = 0;
    for m in models.into_iter().flatten() {
        bias.push(m.bias_deg);
        sigma.push(m.sigma_deg);
        tail.push(m.outlier_fraction);
        offset.push(m.fix_offset_sigma_deg);
        match m.epsilon_deg(epsilon_probability) {
            Ok(e) => eps.push(e),
            Err(CalibrationError::Unreachable { .. }) => {
                unreachable += 1;
                eps.push(90.0);
            }
            Err(_) => {}
        }
    }
    let alpha = (1.0 - options.level) / 2.0;
    let interval = |v: &mut Vec<f64>| {
        v.sort_by(f64::total_cmp);
        Interval {
            low: percentile(v, alpha),
            high: percentile(v, 1.0 - alpha),
        }
    };
    BootstrapSummary {
        kind,
        options: *options,
        fitted: bias.len() as u32,
        bias_deg: interval(&mut centred_bias(bias)),
        sigma_deg: interval(&mut sigma),
        outlier_fraction: interval(&mut tail),
        fix_offset_sigma_deg: interval(&mut offset),
        epsilon_deg: interval(&mut eps),
        epsilon_probability,
        epsilon_unreachable: unreachable,
    }
}

/// The models refitted to `options.resamples` resamples of the fixes (the same resamples as
/// [`bootstrap`] draws; the ones whose fit failed are left out): with
/// [`ModelChoice::Preferred`], each resample's AIC choice among every kind (the model
/// selection is part of what is resampled), else the given kind. Parameter draws for a
/// predictive credible region.
#[must_use]
pub fn bootstrap_models(
    errors_by_fix: &[Vec<f64>],
    choice: ModelChoice,
    options: &BootstrapOptions,
) -> Vec<ErrorModel> {
    fit_resamples(errors_by_fix, choice, options)
        .into_iter()
        .flatten()
        .collect()
}

/// Each resample's refit (`None`: the fit failed), in resample order.
fn fit_resamples(
    errors_by_fix: &[Vec<f64>],
    choice: ModelChoice,
    options: &BootstrapOptions,
) -> Vec<Option<ErrorModel>> {
    let mut rng = SimRng::new(options.seed, 0);
    let n = errors_by_fix.len();
    // The resamples are drawn in order from one RNG, then fitted on worker threads: the
    // same seed gives the same fits, whatever the number of threads.
    let draws: Vec<Vec<usize>> = (0..options.resamples)
        .map(|_| {
            (0..n)
                .map(|_| ((rng.uniform() * n as f64) as usize).min(n.saturating_sub(1)))
                .collect()
        })
        .collect();
    let fit_one = |draw: &Vec<usize>| {
        let sample: Vec<Vec<f64>> = draw.iter().map(|i| errors_by_fix[*i].clone()).collect();
        match choice {
            ModelChoice::Kind(kind) => fit(&sample, kind).ok().map(|f| f.model),
            ModelChoice::Preferred => compare_models(&sample).ok().map(|c| c.best().model),
        }
    };
    super::map_on_threads(&draws, fit_one)
}

/// Biases unwrapped around their circular median, so an interval across ±180° is contiguous.
fn centred_bias(bias: Vec<f64>) -> Vec<f64> {
    let c = super::fit::circular_median(&bias);
    bias.iter()
        .map(|b| c + lob_core::calibration::wrap_deg(b - c))
        .collect()
}

/// The q quantile of sorted values (linear interpolation, type 7); NaN for none.
fn percentile(sorted: &[f64], q: f64) -> f64 {
    match sorted.len() {
        0 => f64::NAN,
        1 => sorted[0],
        n => {
            let h = q * (n - 1) as f64;
            let i = (h.floor() as usize).min(n - 2);
            sorted[i] + (h - i as f64) * (sorted[i + 1] - sorted[i])
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn intervals_hold_the_fit_and_repeat_with_the_seed() {
        let fixes: Vec<Vec<f64>> = (0..20)
            .map(|i| {
                let i = f64::from(i);
                vec![
                    (i * 7.3) % 20.0 - 10.0,
                    (i * 3.1) % 16.0 - 8.0,
                    (i * 5.7) % 24.0 - 12.0,
                ]
            })
            .collect();
        let f = fit(&fixes, ErrorModelKind::WrappedNormal).unwrap();
        let o = BootstrapOptions {
            resamples: 100,
            ..BootstrapOptions::default()
        };
        let a = bootstrap(&fixes, ErrorModelKind::WrappedNormal, 0.95, &o);
        let b = bootstrap(&fixes, ErrorModelKind::WrappedNormal, 0.95, &o);
        assert_eq!(a, b);
        assert_eq!(a.fitted, 100);
        assert!(a.sigma_deg.low < f.model.sigma_deg && f.model.sigma_deg < a.sigma_deg.high);
        assert!(a.bias_deg.low < f.model.bias_deg && f.model.bias_deg < a.bias_deg.high);
        assert!(a.epsilon_deg.low < a.epsilon_deg.high);
        assert_eq!(percentile(&[1.0, 2.0, 3.0], 0.5), 2.0);
        assert_eq!(percentile(&[1.0, 2.0], 0.25), 1.25);
    }
}

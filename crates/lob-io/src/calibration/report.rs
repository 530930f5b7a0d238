//! One calibration run and its report: the CLI's `calibrate` JSON and Python's
//! `lobcore.calibrate(...).to_dict()` (SPEC §12).

use super::bootstrap::{bootstrap, BootstrapOptions, BootstrapSummary};
use super::fit::{compare_models, median, FitError, ModelComparison, MIN_ERRORS};
use super::holdout::{
    leave_one_out, parameter_draws_of, synthetic_coverage, HoldoutReport, ModelChoice,
};
use super::model_file::{ErrorModelFile, Prior, Provenance};
use super::{bearing_errors, fixes_of, BearingError, CalibrationInputError, Truth};
use crate::log::Log;
use crate::options::BearingConvention;
use lob_core::calibration::{wrap_deg, CalibrationError, ErrorModel};
use serde::{Deserialize, Serialize};
use std::fmt::Write;

/// The probabilities of the ε table.
pub const EPSILON_TABLE: [f64; 5] = [0.5, 0.68, 0.9, 0.95, 0.99];

/// The prior's max range is this many times the calibration's largest range unless given.
pub const DEFAULT_RANGE_FACTOR: f64 = 2.0;

/// How [`calibrate`] runs.
#[derive(Debug, Clone, PartialEq)]
pub struct CalibrateOptions {
    /// Where the truth comes from.
    pub truth: Truth,
    /// The log's bearing convention.
    pub convention: BearingConvention,
    /// Declination added to every bearing without its own, degrees east.
    pub declination_deg: Option<f64>,
    /// The p of the reported ε(p) (default 0.95).
    pub epsilon_probability: f64,
    /// The bootstrap.
    pub bootstrap: BootstrapOptions,
    /// The credible region prior's max range, m (default [`DEFAULT_RANGE_FACTOR`] × the
    /// largest calibration range).
    pub max_range_m: Option<f64>,
    /// Also run the leave-one-fix-out check at this level (e.g. 0.95).
    pub leave_one_out: Option<f64>,
    /// Also locate this many synthetic fixes (real geometry, errors drawn from the preferred
    /// model, seeded by the bootstrap seed) at the leave-one-out level (else 0.95).
    pub synthetic: Option<usize>,
    /// The model the report, the file and the checks use: the one AIC prefers (default) or
    /// a kind.
    pub model: ModelChoice,
    /// Cells per side of the credible region's grid.
    pub grid: usize,
    /// The credible regions of the leave-one-out and synthetic checks average the posterior
    /// over this many bootstrap refits of the model (a predictive region that carries the
    /// calibration's parameter uncertainty); 0: the fitted model alone (default).
    pub parameter_draws: u32,
}

impl Default for CalibrateOptions {
    fn default() -> Self {
        CalibrateOptions {
            truth: Truth::Columns,
            convention: BearingConvention::Azimuth,
            declination_deg: None,
            epsilon_probability: 0.95,
            bootstrap: BootstrapOptions::default(),
            max_range_m: None,
            leave_one_out: None,
            synthetic: None,
            model: ModelChoice::Preferred,
            grid: crate::credible::DEFAULT_GRID,
            parameter_draws: 0,
        }
    }
}

/// The errors' summary.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ErrorSummary {
    /// Bearings.
    pub bearings: usize,
    /// Fixes.
    pub fixes: usize,
    /// Circular mean of the errors, degrees.
    pub circular_mean_deg: f64,
    /// Circular median, degrees.
    pub median_deg: f64,
    /// 1.4826 × the median absolute deviation from the median, degrees (a robust σ).
    pub robust_sigma_deg: f64,
    /// Root mean square error, degrees.
    pub rms_deg: f64,
    /// The largest |error|, degrees.
    pub max_abs_deg: f64,
    /// Bearings with |error − median| > 45°.
    pub beyond_45_deg: usize,
    /// Shortest and longest observer–emitter range, m.
    pub range_m: [f64; 2],
}

/// One row of the ε table.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct EpsilonRow {
    /// The probability the wedge holds the truth.
    pub probability: f64,
    /// ε, degrees (`null`: no wedge below 90° reaches it).
    pub epsilon_deg: Option<f64>,
    /// The hold probability of the widest wedge when unreachable.
    pub reachable: Option<f64>,
}

/// A calibration: errors, models, intervals, ε and the model file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CalibrationReport {
    /// The log.
    pub log: String,
    /// The errors' summary.
    pub summary: ErrorSummary,
    /// The models fitted and which the likelihood (AIC) prefers.
    pub comparison: ModelComparison,
    /// The model used (the preferred one unless a kind was asked for).
    pub model: ErrorModel,
    /// Bootstrap intervals over fixes, one per model kind.
    pub bootstrap: Vec<BootstrapSummary>,
    /// The asked p.
    pub epsilon_probability: f64,
    /// ε(p) of the preferred model, degrees (`null` when unreachable).
    pub epsilon_deg: Option<f64>,
    /// ε at [`EPSILON_TABLE`], preferred model.
    pub epsilon_table: Vec<EpsilonRow>,
    /// The error-model file's contents.
    pub model_file: ErrorModelFile,
    /// Leave-one-fix-out, when asked.
    pub leave_one_out: Option<HoldoutReport>,
    /// Synthetic fixes under the preferred model, when asked (without the per-fix list).
    pub synthetic: Option<HoldoutReport>,
    /// Every bearing with its error.
    pub errors: Vec<BearingError>,
}

/// A calibration failed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum CalibrateError {
    /// The log's bearings or truth.
    #[error(transparent)]
    Input(#[from] CalibrationInputError),
    /// The fit.
    #[error(transparent)]
    Fit(#[from] FitError),
    /// An option.
    #[error("{0}")]
    Option(String),
}

fn epsilon_row(model: &ErrorModel, p: f64) -> EpsilonRow {
    match model.epsilon_deg(p) {
        Ok(e) => EpsilonRow {
            probability: p,
            epsilon_deg: Some(e),
            reachable: None,
        },
        Err(CalibrationError::Unreachable { reachable, .. }) => EpsilonRow {
            probability: p,
            epsilon_deg: None,
            reachable: Some(reachable),
        },
        Err(_) => EpsilonRow {
            probability: p,
            epsilon_deg: None,
            reachable: None,
        },
    }
}

fn summary(errors: &[BearingError], fixes: usize) -> ErrorSummary {
    let e: Vec<f64> = errors.iter().map(|b| b.error_deg).collect();
    let (s, c) = e.iter().fold((0.0, 0.0), |(s, c), x| {
        (s + x.to_radians().sin(), c + x.to_radians().cos())
    });
    let med = super::fit::circular_median(&e);
    let mut dev: Vec<f64> = e.iter().map(|x| wrap_deg(x - med).abs()).collect();
    let beyond = dev.iter().filter(|d| **d > 45.0).count();
    let mad = median(&mut dev);
    let n = e.len().max(1) as f64;
    let ranges = errors.iter().map(|b| b.range_m);
    ErrorSummary {
        bearings: e.len(),
        fixes,
        circular_mean_deg: s.atan2(c).to_degrees(),
        median_deg: med,
        robust_sigma_deg: 1.4826 * mad,
        rms_deg: (e.iter().map(|x| x * x).sum::<f64>() / n).sqrt(),
        max_abs_deg: e.iter().fold(0.0, |m: f64, x| m.max(x.abs())),
        beyond_45_deg: beyond,
        range_m: [
            ranges.clone().fold(f64::INFINITY, f64::min),
            ranges.fold(0.0, f64::max),
        ],
    }
}

/// Calibrate from `log` (named `file`): errors, every model kind by maximum likelihood
/// (the bearings grouped by fix) compared by AIC, bootstrap intervals over fixes, ε(p) and the error-model file of the preferred model.
pub fn calibrate(
    file: &str,
    log: &Log,
    options: &CalibrateOptions,
) -> Result<CalibrationReport, CalibrateError> {
    let p = options.epsilon_probability;
    if !(p.is_finite() && p > 0.0 && p < 1.0) {
        return Err(CalibrateError::Option(format!(
            "epsilon probability must satisfy 0 < p < 1, got {p}"
        )));
    }
    if !(options.bootstrap.level > 0.0 && options.bootstrap.level < 1.0) {
        return Err(CalibrateError::Option(format!(
            "bootstrap level must satisfy 0 < p < 1, got {}",
            options.bootstrap.level
        )));
    }
    if options.parameter_draws as usize > crate::credible::MAX_PARAMETER_DRAWS {
        return Err(CalibrateError::Option(format!(
            "parameter draws must be at most {}, got {}",
            crate::credible::MAX_PARAMETER_DRAWS,
            options.parameter_draws
        )));
    }
    if let Some(r) = options.max_range_m {
        if !(r.is_finite() && r > 0.0) {
            return Err(CalibrateError::Option(format!(
                "max range must be finite and > 0 m, got {r}"
            )));
        }
    }
    let errors = bearing_errors(
        log,
        options.truth,
        options.convention,
        options.declination_deg,
    )?;
    if errors.len() < MIN_ERRORS {
        return Err(CalibrationInputError::TooFew {
            needed: MIN_ERRORS,
            got: errors.len(),
        }
        .into());
    }
    let fixes = fixes_of(&errors);
    let by_fix: Vec<Vec<f64>> = fixes
        .iter()
        .map(|(_, idx)| idx.iter().map(|i| errors[*i].error_deg).collect())
        .collect();
    let comparison = compare_models(&by_fix)?;
    let model = match options.model {
        ModelChoice::Preferred => comparison.best().model,
        ModelChoice::Kind(k) => comparison.fit_of(k).unwrap_or(comparison.best()).model,
    };
    let boot = comparison
        .fits
        .iter()
        .map(|f| bootstrap(&by_fix, f.model.kind, p, &options.bootstrap))
        .collect();
    let summary = summary(&errors, fixes.len());
    let epsilon = epsilon_row(&model, p);
    let max_range_m = options
        .max_range_m
        .unwrap_or(DEFAULT_RANGE_FACTOR * summary.range_m[1]);
    let model_file = ErrorModelFile::new(
        model,
        Prior { max_range_m },
        Some(Provenance {
            log: file.to_string(),
            fixes: fixes.len(),
            bearings: errors.len(),
            epsilon_probability: Some(p),
            epsilon_deg: epsilon.epsilon_deg,
        }),
    );
    let leave_one_out = options.leave_one_out.map(|level| {
        leave_one_out(
            &errors,
            options.model,
            DEFAULT_RANGE_FACTOR,
            level,
            options.grid,
            options.parameter_draws,
        )
    });
    let synthetic = options.synthetic.map(|count| {
        let draws = parameter_draws_of(&by_fix, options.model, options.parameter_draws);
        let credible = crate::credible::CredibleOptions {
            level: options.leave_one_out.unwrap_or(0.95),
            prior: model_file.prior,
            grid: options.grid,
        };
        let mut h = synthetic_coverage(
            &errors,
            &model,
            &draws,
            &credible,
            count,
            options.bootstrap.seed,
        );
        h.fixes.clear();
        h
    });
    Ok(CalibrationReport {
        synthetic,
        log: file.to_string(),
        summary,
        model,
        bootstrap: boot,
        epsilon_probability: p,
        epsilon_deg: epsilon.epsilon_deg,
        epsilon_table: EPSILON_TABLE
            .iter()
            .map(|q| epsilon_row(&model, *q))
            .collect(),
        comparison,
        model_file,
        leave_one_out,
        errors,
    })
}

impl CalibrationReport {
    /// The readable summary.
    #[must_use]
    pub fn to_text(&self) -> String {
        let mut t = String::new();
        let s = &self.summary;
        let _ = writeln!(
            t,
            "calibration of {}: {} bearings in {} fixes, ranges {:.0}–{:.0} m",
            self.log, s.bearings, s.fixes, s.range_m[0], s.range_m[1]
        );
        let _ = writeln!(
            t,
            "errors (measured − true azimuth): median {:+.1}°, circular mean {:+.1}°, robust σ {:.1}°, RMS {:.1}°, max |e| {:.1}°, {} beyond 45° of the median",
            s.median_deg, s.circular_mean_deg, s.robust_sigma_deg, s.rms_deg, s.max_abs_deg, s.beyond_45_deg
        );
        let _ = writeln!(
            t,
            "models (maximum likelihood; lower AIC is preferred; τ: σ of the offset shared by a fix's bearings):"
        );
        for f in &self.comparison.fits {
            let m = f.model;
            let b = self.bootstrap.iter().find(|b| b.kind == m.kind);
            let iv = |x: Option<crate::calibration::Interval>| {
                x.map_or(String::new(), |i| format!(" [{:.2}, {:.2}]", i.low, i.high))
            };
            let mark = if m.kind == self.comparison.preferred {
                " ← preferred"
            } else {
                ""
            };
            let offset = if m.kind.has_fix_offset() {
                format!(
                    "  τ {:.2}°{}",
                    m.fix_offset_sigma_deg,
                    iv(b.map(|b| b.fix_offset_sigma_deg))
                )
            } else {
                String::new()
            };
            let _ = writeln!(
                t,
                "  {:<34} ln L {:8.2}  AIC {:7.2}  bias {:+.2}°{}  σ {:.2}°{}  w {:.3}{}{offset}{}",
                m.kind.name(),
                f.log_likelihood,
                f.aic,
                m.bias_deg,
                iv(b.map(|b| b.bias_deg)),
                m.sigma_deg,
                iv(b.map(|b| b.sigma_deg)),
                m.outlier_fraction,
                iv(b.map(|b| b.outlier_fraction)),
                mark
            );
        }
        if let Some(b) = self.bootstrap.first() {
            let _ = writeln!(
                t,
                "  (intervals: {:.0} % percentile bootstrap over fixes, {} resamples, seed {}; ΔAIC {:.2})",
                100.0 * b.options.level,
                b.options.resamples,
                b.options.seed,
                self.comparison.delta_aic
            );
        }
        let _ = writeln!(t, "wedge half-width ε that holds the truth with probability p (preferred model, bias corrected):");
        for r in &self.epsilon_table {
            match (r.epsilon_deg, r.reachable) {
                (Some(e), _) => {
                    let _ = writeln!(t, "  p = {:.2}: ε = {e:.1}°", r.probability);
                }
                (None, Some(q)) => {
                    let _ = writeln!(
                        t,
                        "  p = {:.2}: unreachable (ε → 90° holds with {q:.3})",
                        r.probability
                    );
                }
                _ => {}
            }
        }
        if let Some(b) = self.bootstrap.iter().find(|b| b.kind == self.model.kind) {
            let _ = writeln!(
                t,
                "  ε({:.2}) interval [{:.1}, {:.1}]° ({} of {} resamples unreachable)",
                b.epsilon_probability,
                b.epsilon_deg.low,
                b.epsilon_deg.high,
                b.epsilon_unreachable,
                b.fitted
            );
        }
        if let Some(h) = &self.leave_one_out {
            let _ = writeln!(
                t,
                "leave-one-fix-out at {:.0} %: credible region holds the truth in {} of {} fixes; calibrated-σ ellipse in {} of {} ({} answered); median miss: posterior mode {:.1} m, posterior mean {:.1} m, least squares {:.1} m",
                100.0 * h.level,
                h.credible.holds,
                h.credible.fixes,
                h.ellipse.holds,
                h.ellipse.fixes,
                h.ellipse.answered,
                h.median_mode_miss_m.unwrap_or(f64::NAN),
                h.median_mean_miss_m.unwrap_or(f64::NAN),
                h.median_least_squares_miss_m.unwrap_or(f64::NAN)
            );
        }
        if let Some(h) = &self.synthetic {
            let _ = writeln!(
                t,
                "synthetic fixes (real geometry, errors from the preferred model, seed {}): credible region holds the truth in {} of {} ({:.1} %)",
                self.bootstrap.first().map_or(0, |b| b.options.seed),
                h.credible.holds,
                h.credible.fixes,
                100.0 * h.credible.holds as f64 / h.credible.fixes.max(1) as f64
            );
        }
        t
    }

    /// One line per bearing: fix, row, observer, emitter, measured and true azimuth, error,
    /// range.
    #[must_use]
    pub fn errors_csv(&self) -> String {
        let mut t = String::from("fix,row,line,lat,lon,true_lat,true_lon,measured_azimuth_deg,true_azimuth_deg,error_deg,range_m\n");
        for b in &self.errors {
            let _ = writeln!(
                t,
                "{},{},{},{},{},{},{},{},{:.4},{:.4},{:.2}",
                csv_field(&b.fix),
                b.row,
                b.line,
                b.observer[0],
                b.observer[1],
                b.emitter[0],
                b.emitter[1],
                b.measured_azimuth_deg,
                b.true_azimuth_deg,
                b.error_deg,
                b.range_m
            );
        }
        t
    }

    /// One line per fix: bearings, median error, and (with leave-one-out) the held-out
    /// location's results.
    #[must_use]
    pub fn fixes_csv(&self) -> String {
        let mut t = String::from("fix,bearings,median_error_deg,max_abs_error_deg,credible_holds,credible_area_m2,truth_mass,outside_by_m,mode_miss_m,ellipse_holds,ellipse_semi_major_m,least_squares_miss_m\n");
        let opt = |v: Option<f64>| v.map_or(String::new(), |x| format!("{x:.1}"));
        let optb = |v: Option<bool>| v.map_or(String::new(), |x| x.to_string());
        for (name, idx) in fixes_of(&self.errors) {
            let mut e: Vec<f64> = idx.iter().map(|i| self.errors[*i].error_deg).collect();
            let max_abs = e.iter().fold(0.0, |m: f64, x| m.max(x.abs()));
            let med = median(&mut e);
            let held = self
                .leave_one_out
                .as_ref()
                .and_then(|h| h.fixes.iter().find(|f| f.fix == name));
            let _ = writeln!(
                t,
                "{},{},{med:.1},{max_abs:.1},{},{},{},{},{},{},{},{}",
                csv_field(&name),
                idx.len(),
                optb(held.and_then(|h| h.credible_holds)),
                opt(held.and_then(|h| h.credible_area_m2)),
                held.and_then(|h| h.truth_mass)
                    .map_or(String::new(), |x| format!("{x:.4}")),
                opt(held.and_then(|h| h.outside_by_m)),
                opt(held.and_then(|h| h.mode_miss_m)),
                optb(held.and_then(|h| h.ellipse_holds)),
                opt(held.and_then(|h| h.ellipse_semi_major_m)),
                opt(held.and_then(|h| h.least_squares_miss_m)),
            );
        }
        t
    }
}

/// A CSV field, quoted when it needs it.
fn csv_field(s: &str) -> String {
    if s.contains([',', '"', '\n', '\r']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_string()
    }
}

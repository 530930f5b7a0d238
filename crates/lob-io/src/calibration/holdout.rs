//! The measures of a calibration's honesty (SPEC §12): the coverage of credible regions and
//! ellipses on fixes the model did not see.
//!
//! - [`locate_fix`]: one fix located under a model — its credible region (does it hold the
//!   truth?), the confidence ellipse with the calibrated σ (one bearing's σ' = √(σ² + τ²)
//!   with a fix offset) around Stansfield's fix of the bias-corrected bearings (σ given, χ²₂
//!   scale), and the misses of plain least squares
//!   (PLE of the bearings as measured) and of the posterior mode.
//! - [`leave_one_out`]: each fix located under the model fitted to all the other fixes.
//! - [`synthetic_coverage`]: fixes with the geometry of real ones and errors drawn from a
//!   model, located under that model.

use super::bootstrap::{bootstrap_models, BootstrapOptions};
use super::fit::{compare_models, fit, median};
use super::model_file::Prior;
use super::{fixes_of, BearingError};
use crate::credible::{
    posterior_mass_above, predictive_credible_region, CredibleOptions, CredibleRegion,
};
use lob_core::angle::{Angle, Azimuth, HalfWidth};
use lob_core::calibration::{wrap_deg, ErrorModel, ErrorModelKind};
use lob_core::estimate::confidence::{fix_confidence, ConfidenceOptions, SigmaSource};
use lob_core::estimate::{ple, Estimator};
use lob_core::frame::Point;
use lob_core::geodesy::{GeoFrame, LatLon};
use lob_core::lob::Lob;
use lob_core::sim::SimRng;
use serde::{Deserialize, Serialize};

/// Which model a held-out fix is located under.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ModelChoice {
    /// The kind AIC prefers on the training fixes.
    Preferred,
    /// Always this kind.
    Kind(ErrorModelKind),
}

/// One fix located under a model.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FixLocation {
    /// The fix label.
    pub fix: String,
    /// Its bearings.
    pub bearings: usize,
    /// The model it was located under.
    pub model: ErrorModel,
    /// Does the credible region hold the truth? (`null`: no region, see `credible_error`.)
    pub credible_holds: Option<bool>,
    /// The credible region's area, m².
    pub credible_area_m2: Option<f64>,
    /// Why there is no credible region.
    pub credible_error: Option<String>,
    /// The posterior mass of the positions denser than the truth: the smallest level whose
    /// credible region holds it (a region of level p holds it when this is at most p).
    pub truth_mass: Option<f64>,
    /// How far the truth lies outside the credible region (to its outline), m (`null` when
    /// inside).
    pub outside_by_m: Option<f64>,
    /// The parameter draws the credible region averaged over (1: the fitted model alone).
    pub parameter_draws: usize,
    /// Distance from the posterior mode to the truth, m.
    pub mode_miss_m: Option<f64>,
    /// Distance from the posterior mean to the truth, m.
    pub mean_miss_m: Option<f64>,
    /// Does the calibrated-σ ellipse hold the truth? (`null`: a verdict, see `ellipse_error`.)
    pub ellipse_holds: Option<bool>,
    /// Its semi-major axis, m.
    pub ellipse_semi_major_m: Option<f64>,
    /// The verdict instead of an ellipse.
    pub ellipse_error: Option<String>,
    /// Distance from the plain least-squares fix (PLE, bearings as measured) to the truth, m.
    pub least_squares_miss_m: Option<f64>,
}

/// A coverage count.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Coverage {
    /// Fixes whose region held the truth.
    pub holds: usize,
    /// Fixes that got a region.
    pub answered: usize,
    /// Fixes in all.
    pub fixes: usize,
}

fn coverage(fixes: &[FixLocation], pick: impl Fn(&FixLocation) -> Option<bool>) -> Coverage {
    Coverage {
        holds: fixes.iter().filter(|f| pick(f) == Some(true)).count(),
        answered: fixes.iter().filter(|f| pick(f).is_some()).count(),
        fixes: fixes.len(),
    }
}

fn median_of(fixes: &[FixLocation], pick: impl Fn(&FixLocation) -> Option<f64>) -> Option<f64> {
    let mut v: Vec<f64> = fixes.iter().filter_map(pick).collect();
    (!v.is_empty()).then(|| median(&mut v))
}

/// Coverage and misses over a set of located fixes.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct HoldoutReport {
    /// The stated probability of the regions.
    pub level: f64,
    /// Credible-region coverage.
    pub credible: Coverage,
    /// Calibrated-σ ellipse coverage.
    pub ellipse: Coverage,
    /// Median miss of the posterior mode, m.
    pub median_mode_miss_m: Option<f64>,
    /// Median miss of the posterior mean, m.
    pub median_mean_miss_m: Option<f64>,
    /// Median miss of plain least squares, m.
    pub median_least_squares_miss_m: Option<f64>,
    /// Every fix.
    pub fixes: Vec<FixLocation>,
}

impl HoldoutReport {
    fn of(level: f64, fixes: Vec<FixLocation>) -> Self {
        HoldoutReport {
            level,
            credible: coverage(&fixes, |f| f.credible_holds),
            ellipse: coverage(&fixes, |f| f.ellipse_holds),
            median_mode_miss_m: median_of(&fixes, |f| f.mode_miss_m),
            median_mean_miss_m: median_of(&fixes, |f| f.mean_miss_m),
            median_least_squares_miss_m: median_of(&fixes, |f| f.least_squares_miss_m),
            fixes,
        }
    }
}

/// The bearings of one fix in a local frame at its first observer: (LOBs as measured, the
/// truth).
fn fix_lobs(
    bearings: &[&BearingError],
    bias_deg: f64,
    sigma_deg: f64,
) -> Option<(Vec<Lob>, Point)> {
    let first = bearings.first()?;
    let origin = LatLon::new(first.observer[0], first.observer[1]).ok()?;
    let frame = GeoFrame::try_new(origin).ok()?;
    let eps = HalfWidth::from_deg(45.0).ok()?;
    let mut lobs = Vec::with_capacity(bearings.len());
    for b in bearings {
        let at = LatLon::new(b.observer[0], b.observer[1]).ok()?;
        let bearing: Angle =
            frame.bearing_at(at, Azimuth::from_deg(b.measured_azimuth_deg - bias_deg));
        lobs.push(
            Lob::with_sigma(frame.local_point(at), bearing, eps, sigma_deg.to_radians()).ok()?,
        );
    }
    let truth = frame.local_point(LatLon::new(first.emitter[0], first.emitter[1]).ok()?);
    Some((lobs, truth))
}

/// Locate one fix (its bearings) under `model`, the credible region at `options` (its
/// level, prior and grid; see the [module docs](self)). With
/// parameter `draws` (e.g. bootstrap refits of the model), the credible region is the
/// predictive one, the posterior averaged over them
/// ([`predictive_credible_region`]); without, it is `model`'s.
#[must_use]
pub fn locate_fix(
    fix: &str,
    bearings: &[&BearingError],
    model: &ErrorModel,
    draws: &[ErrorModel],
    options: &CredibleOptions,
) -> FixLocation {
    let level = options.level;
    let region_models = if draws.is_empty() {
        std::slice::from_ref(model)
    } else {
        draws
    };
    let mut out = FixLocation {
        fix: fix.to_string(),
        bearings: bearings.len(),
        model: *model,
        credible_holds: None,
        credible_area_m2: None,
        credible_error: None,
        truth_mass: None,
        outside_by_m: None,
        parameter_draws: region_models.len(),
        mode_miss_m: None,
        mean_miss_m: None,
        ellipse_holds: None,
        ellipse_semi_major_m: None,
        ellipse_error: None,
        least_squares_miss_m: None,
    };
    let (Some((raw, truth)), Some((corrected, _))) = (
        fix_lobs(bearings, 0.0, model.bearing_sigma_deg()),
        fix_lobs(bearings, model.bias_deg, model.bearing_sigma_deg()),
    ) else {
        out.credible_error = Some("invalid positions".to_string());
        return out;
    };
    match predictive_credible_region(region_models, &raw, options) {
        Ok(c) => record_credible(&mut out, &c, region_models, &raw, truth),
        Err(e) => out.credible_error = Some(e.to_string()),
    }
    out.truth_mass = posterior_mass_above(region_models, &raw, options, truth).ok();
    let ellipse_options = ConfidenceOptions {
        level,
        sigma: SigmaSource::Given,
    };
    match fix_confidence(&corrected, &[], Estimator::Stansfield, &ellipse_options) {
        Ok(c) => {
            let d = truth - c.ellipse.center;
            let inside = c
                .covariance
                .try_inverse()
                .map(|inv| (d.transpose() * inv * d)[(0, 0)] <= c.scale * c.scale);
            out.ellipse_holds = inside;
            out.ellipse_semi_major_m = Some(c.ellipse.semi_major_m);
        }
        Err(e) => out.ellipse_error = Some(format!("unreliable: {}", e.status())),
    }
    out.least_squares_miss_m = ple(&raw).ok().map(|p| (p.position - truth).norm());
    out
}

fn record_credible(
    out: &mut FixLocation,
    c: &CredibleRegion,
    models: &[ErrorModel],
    lobs: &[Lob],
    truth: Point,
) {
    let holds = c.contains_predictive(models, lobs, truth);
    out.credible_holds = Some(holds);
    out.outside_by_m = (!holds).then(|| c.distance_to_outline_m(truth));
    out.credible_area_m2 = Some(c.area_m2);
    out.mode_miss_m = Some((Point::new(c.mode[0], c.mode[1]) - truth).norm());
    out.mean_miss_m = Some((Point::new(c.mean[0], c.mean[1]) - truth).norm());
}

/// Leave one fix out: each fix located under the model fitted to the others (`choice`), with
/// the prior's max range `range_factor` × the training fixes' largest range. With
/// `parameter_draws` > 0 the held-out fix's credible region is the predictive one over
/// that many bootstrap refits (over the training fixes, seeded by [`PARAMETER_DRAW_SEED`]) of the
/// fold's model kind.
#[must_use]
pub fn leave_one_out(
    errors: &[BearingError],
    choice: ModelChoice,
    range_factor: f64,
    level: f64,
    grid: usize,
    parameter_draws: u32,
) -> HoldoutReport {
    let fixes = fixes_of(errors);
    let folds: Vec<usize> = (0..fixes.len()).collect();
    let located = super::map_on_threads(&folds, |&held| {
        let (name, idx) = &fixes[held];
        let train: Vec<&BearingError> = fixes
            .iter()
            .enumerate()
            .filter(|(k, _)| *k != held)
            .flat_map(|(_, (_, v))| v.iter().map(|i| &errors[*i]))
            .collect();
        let e: Vec<Vec<f64>> = fixes
            .iter()
            .enumerate()
            .filter(|(k, _)| *k != held)
            .map(|(_, (_, v))| v.iter().map(|i| errors[*i].error_deg).collect())
            .collect();
        let model = match choice {
            ModelChoice::Preferred => compare_models(&e).map(|c| c.best().model),
            ModelChoice::Kind(k) => fit(&e, k).map(|f| f.model),
        };
        let bearings: Vec<&BearingError> = idx.iter().map(|i| &errors[*i]).collect();
        let model = model.ok()?;
        let draws = parameter_draws_of(&e, choice, parameter_draws);
        let max_range = train.iter().map(|b| b.range_m).fold(0.0, f64::max);
        let prior = Prior {
            max_range_m: range_factor * max_range,
        };
        let options = CredibleOptions { level, prior, grid };
        Some(locate_fix(name, &bearings, &model, &draws, &options))
    });
    HoldoutReport::of(level, located.into_iter().flatten().collect())
}

/// The seed of the parameter draws of a predictive credible region.
pub const PARAMETER_DRAW_SEED: u64 = 20_260_916;

/// `count` parameter draws: bootstrap refits over the fixes `errors_by_fix` (seeded by
/// [`PARAMETER_DRAW_SEED`]) of the kind `choice` names, or with
/// [`ModelChoice::Preferred`] each resample's AIC choice
/// ([`bootstrap_models`]); none for `count` = 0.
#[must_use]
pub fn parameter_draws_of(
    errors_by_fix: &[Vec<f64>],
    choice: ModelChoice,
    count: u32,
) -> Vec<ErrorModel> {
    if count == 0 {
        return Vec::new();
    }
    let options = BootstrapOptions {
        resamples: count,
        seed: PARAMETER_DRAW_SEED,
        ..BootstrapOptions::default()
    };
    bootstrap_models(errors_by_fix, choice, &options)
}

/// Draw the error of one bearing from `model` given its fix's offset `offset_deg`, degrees
/// (portable: the uniform tail, else the normal around μ + δ).
#[must_use]
pub fn draw_error_deg(model: &ErrorModel, offset_deg: f64, rng: &mut SimRng) -> f64 {
    let tail = rng.uniform();
    let z = rng.gaussian();
    let u = rng.uniform_range(-180.0, 180.0);
    if tail < model.outlier_fraction {
        u
    } else {
        wrap_deg(model.bias_deg + offset_deg + model.sigma_deg * z)
    }
}

/// Draw the offset of one fix from `model`, degrees: N(0, τ²), or 0 without drawing for a
/// model without a fix offset.
#[must_use]
pub fn draw_fix_offset_deg(model: &ErrorModel, rng: &mut SimRng) -> f64 {
    if model.fix_offset_sigma_deg > 0.0 {
        model.fix_offset_sigma_deg * rng.gaussian()
    } else {
        0.0
    }
}

/// `count` synthetic fixes: fix i has the geometry (observers, emitter) of real fix
/// i mod (number of fixes) and errors drawn from `model` (seeded; one offset per fix when the
/// model has one); each is located under `model` with the credible region at `options` (the
/// predictive one over `draws` when there are any).
#[must_use]
pub fn synthetic_coverage(
    geometry: &[BearingError],
    model: &ErrorModel,
    draws: &[ErrorModel],
    options: &CredibleOptions,
    count: usize,
    seed: u64,
) -> HoldoutReport {
    let level = options.level;
    let fixes = fixes_of(geometry);
    let mut rng = SimRng::new(seed, 1);
    if fixes.is_empty() {
        return HoldoutReport::of(level, Vec::new());
    }
    // The errors are drawn in order from one RNG, then the fixes located on worker threads.
    let drawn: Vec<(String, Vec<BearingError>)> = (0..count)
        .map(|i| {
            let (name, idx) = &fixes[i % fixes.len()];
            let offset = draw_fix_offset_deg(model, &mut rng);
            let bearings = idx
                .iter()
                .map(|k| {
                    let b = &geometry[*k];
                    let e = draw_error_deg(model, offset, &mut rng);
                    BearingError {
                        measured_azimuth_deg: (b.true_azimuth_deg + e).rem_euclid(360.0),
                        error_deg: e,
                        ..b.clone()
                    }
                })
                .collect();
            (format!("{name}#{i}"), bearings)
        })
        .collect();
    let located = super::map_on_threads(&drawn, |(name, bearings)| {
        let refs: Vec<&BearingError> = bearings.iter().collect();
        locate_fix(name, &refs, model, draws, options)
    });
    HoldoutReport::of(level, located)
}

//! A replay under a calibrated error model (`lob-cli replay --error-model FILE`,
//! SPEC §12): the bearings corrected by the model's bias, the confidence ellipse with the
//! model's σ of one bearing (σ given), ε the model's ε(level) unless one is given, and each
//! target's credible region beside the wedge region and the ellipse (a target's bearings
//! are one fix: they share the fix offset when the model has one).

use super::model_file::ErrorModelFile;
use crate::credible::{credible_region, CredibleOptions, DEFAULT_GRID};
use crate::log::Log;
use crate::options::{BearingConvention, ReplayError, ReplayOptions};
use crate::report::{FinalReport, ReplayReport, RowStatus};
use lob_core::angle::{Angle, HalfWidth};
use lob_core::estimate::confidence::SigmaSource;
use lob_core::frame::Point;
use lob_core::geodesy::{GeoFrame, LatLon};
use lob_core::lob::Lob;

/// Row statuses whose bearings enter the credible region (every measured bearing the replay
/// read; the model's tail weighs the inconsistent ones).
pub const CREDIBLE_ROW_STATUSES: [RowStatus; 3] =
    [RowStatus::Ok, RowStatus::Unbounded, RowStatus::Inconsistent];

/// The log with every bearing corrected by the model's bias and, where a row states no σ,
/// the σ of one bearing under the model ([`ErrorModel::bearing_sigma_deg`]: the core σ, with
/// the fix offset's τ added in quadrature).
///
/// [`ErrorModel::bearing_sigma_deg`]: lob_core::calibration::ErrorModel::bearing_sigma_deg
#[must_use]
pub fn corrected_log(log: &Log, model: &ErrorModelFile, convention: BearingConvention) -> Log {
    let mut out = log.clone();
    let bias = model.model.bias_deg;
    for r in &mut out.rows {
        r.bearing_deg = match convention {
            BearingConvention::Azimuth => r.bearing_deg - bias,
            BearingConvention::Math => r.bearing_deg + bias,
        };
        r.sigma_deg = r.sigma_deg.or(Some(model.model.bearing_sigma_deg()));
    }
    out
}

/// Replay `log` under `model` (see the [module docs](self)): `options.epsilon_deg` defaults to
/// the model's ε(`options.confidence_level`); the ellipse's σ is the model's (given).
pub fn replay_with_model(
    name: &str,
    log: &Log,
    options: &ReplayOptions,
    model: &ErrorModelFile,
) -> Result<ReplayReport, ReplayError> {
    let mut o = *options;
    o.sigma = SigmaSource::Given;
    if o.epsilon_deg.is_none() && log.rows.iter().all(|r| r.epsilon_deg.is_none()) {
        o.epsilon_deg = Some(model.model.epsilon_deg(o.confidence_level).map_err(|e| {
            ReplayError::InvalidOption(format!(
                "the error model gives no wedge ε: {e}; give --epsilon-deg"
            ))
        })?);
    }
    let corrected = corrected_log(log, model, o.convention);
    let mut report = crate::replay(name, &corrected, &o)?;
    report.warnings.push(format!(
        "error model ({}): bearings corrected by its bias {:+.2}°, ellipse σ {:.2}° (given), \
         credible regions at {:.0} %",
        model.model.kind.name(),
        model.model.bias_deg,
        model.model.bearing_sigma_deg(),
        100.0 * o.confidence_level
    ));
    let frame = GeoFrame::new(LatLon {
        lat_deg: report.origin[0],
        lon_deg: report.origin[1],
    });
    let centred = model.model.centered();
    let credible_options = CredibleOptions {
        level: o.confidence_level,
        prior: model.prior,
        grid: DEFAULT_GRID,
    };
    let mut notes = Vec::new();
    let rows = report.rows.clone();
    let mut attach = |t: &mut FinalReport| {
        let eps = HalfWidth::from_deg(45.0).ok();
        let lobs: Vec<Lob> = rows
            .iter()
            .filter(|r| r.target == t.target && CREDIBLE_ROW_STATUSES.contains(&r.status))
            .filter_map(|r| {
                Lob::new(
                    Point::new(r.position[0], r.position[1]),
                    Angle::from_deg(r.bearing_local_deg),
                    eps?,
                )
                .ok()
            })
            .collect();
        match credible_region(&centred, &lobs, &credible_options) {
            Ok(mut c) => {
                c.polygons_latlon = c
                    .polygons
                    .iter()
                    .map(|ring| {
                        ring.iter()
                            .map(|p| {
                                let ll = frame.to_latlon(*p);
                                [ll.lat_deg, ll.lon_deg]
                            })
                            .collect()
                    })
                    .collect();
                t.credible_region = Some(c);
            }
            Err(e) => notes.push(format!("target {}: no credible region: {e}", t.target)),
        }
    };
    for t in &mut report.targets {
        attach(t);
    }
    attach(&mut report.final_);
    notes.dedup();
    report.warnings.extend(notes);
    Ok(report)
}

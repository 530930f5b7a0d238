//! The end of a replay: the final answer per target ([`final_of`]), the report's `final`
//! target (the core's [`final_target`] rule) and its warnings ([`summarize`]).

use super::row::{latlon, xy, TargetState};
use super::FULL_CONFIDENCE;
use crate::confidence::confidence_ellipse_with_floor;
use crate::log::{compact_rows, LogFormat};
use crate::options::{ReplayError, ReplayOptions};
use crate::report::{
    EstimatorStatus, EstimatorVerdict, FinalReport, ReplayReport, RowReport, RowStatus,
};
use lob_core::geodesy::GeoFrame;
use lob_core::integrity::LobStatus;
use lob_core::track::final_target;
use lob_core::vocabulary::Named;
use std::collections::BTreeMap;

/// Everything the report is made of.
pub(super) struct SummaryInput<'a> {
    pub(super) name: &'a str,
    pub(super) format: LogFormat,
    pub(super) options: &'a ReplayOptions,
    pub(super) frame: &'a GeoFrame,
    pub(super) origin_source: &'a str,
    pub(super) ignored_columns: &'a [String],
    pub(super) hdop_unused: bool,
    pub(super) states: &'a BTreeMap<String, TargetState>,
    pub(super) rows: &'a [RowReport],
    pub(super) not_processed: &'a BTreeMap<String, Vec<usize>>,
    pub(super) stopped: bool,
    /// Warnings so far (the frame's), first in the report.
    pub(super) warnings: Vec<String>,
}

fn final_of(
    frame: &GeoFrame,
    o: &ReplayOptions,
    name: &str,
    st: &TargetState,
    rows: &[RowReport],
) -> FinalReport {
    let track = &st.track;
    let ellipse = track.ellipse();
    let lobs_used = track
        .history()
        .filter(|l| l.status == LobStatus::Active)
        .count();
    let estimate = track.point_estimate().map(|e| xy(e.position));
    let confidence = estimate.map(|_| {
        confidence_ellipse_with_floor(track, o.confidence_level, o.sigma, o.device_sigma_deg)
    });
    let verts: Vec<[f64; 2]> = track.region().vertices().iter().map(|v| xy(*v)).collect();
    FinalReport {
        target: name.to_string(),
        lobs_used,
        estimate,
        estimate_latlon: estimate.map(|e| latlon(frame, e)),
        estimator_status: match (&confidence, lobs_used) {
            (Some(Ok(_)), _) => EstimatorVerdict::of(EstimatorStatus::Ok),
            (Some(Err(why)), _) => EstimatorVerdict::unreliable(why.status, why.reason.clone()),
            (None, n) if n < 2 => EstimatorVerdict::of(EstimatorStatus::TooFewLobs),
            (None, _) => EstimatorVerdict::of(EstimatorStatus::Failed),
        },
        semi_major: ellipse.map(|e| e.semi_major_m),
        semi_minor: ellipse.map(|e| e.semi_minor_m),
        orientation_deg: ellipse.map(|e| e.orientation.deg()),
        ellipse_center: ellipse.map(|e| xy(e.center)),
        bounded: track.is_bounded(),
        region_latlon: verts.iter().map(|v| latlon(frame, *v)).collect(),
        region: verts,
        region_guarantee: crate::report::REGION_GUARANTEE.to_string(),
        confidence_ellipse: confidence.and_then(Result::ok),
        credible_region: None,
        inconsistent: rows
            .iter()
            .filter(|r| r.target == name && r.status == RowStatus::Inconsistent)
            .map(|r| r.row)
            .collect(),
    }
}

/// One warning per kind of row kept out or flagged, then per target whose estimate is
/// missing or unreliable.
fn row_warnings(
    input: &SummaryInput<'_>,
    targets: &[FinalReport],
    pick: &dyn Fn(RowStatus) -> Vec<usize>,
    warnings: &mut Vec<String>,
) {
    let o = input.options;
    for (why, at) in input.not_processed {
        warnings.push(format!(
            "{} row(s) not processed ({why}): rows {}",
            at.len(),
            compact_rows(at)
        ));
    }
    let near_field = pick(RowStatus::NearField);
    if !near_field.is_empty() {
        warnings.push(format!(
            "{} near-field LOB(s) (closer than {} m to the estimate) dropped: rows {}",
            near_field.len(),
            o.near_field_m.unwrap_or(0.0),
            compact_rows(&near_field)
        ));
    }
    let low_confidence = pick(RowStatus::LowConfidence);
    if !low_confidence.is_empty() {
        warnings.push(format!(
            "{} low-confidence LOB(s) (confidence < {}) dropped: rows {}",
            low_confidence.len(),
            o.min_confidence,
            compact_rows(&low_confidence)
        ));
    }
    if input
        .rows
        .iter()
        .any(|r| r.status == RowStatus::Ok && r.weight < 1.0 && r.weight > 0.0)
    {
        warnings.push(format!("LOBs with confidence below {FULL_CONFIDENCE} are down-weighted in the point estimate (weight = confidence/{FULL_CONFIDENCE})"));
    }
    let duplicate = pick(RowStatus::Duplicate);
    if !duplicate.is_empty() {
        warnings.push(format!("{} duplicate row(s) (same position, bearing and time as the previous row) ignored: rows {}", duplicate.len(), compact_rows(&duplicate)));
    }
    let inconsistent = pick(RowStatus::Inconsistent);
    if !inconsistent.is_empty() {
        warnings.push(format!(
            "{} inconsistent LOB(s) flagged (SPEC §6): rows {}",
            inconsistent.len(),
            compact_rows(&inconsistent)
        ));
    }
    for t in targets {
        if t.estimate.is_some() && !t.estimator_status.is_ok() {
            warnings.push(format!(
                "target {}: the fix is {} — no confidence ellipse",
                t.target, t.estimator_status
            ));
        }
        if t.lobs_used >= 2 && t.estimate.is_none() {
            warnings.push(format!(
                "target {}: the {} estimator gave no estimate ({})",
                t.target,
                o.estimator.name(),
                t.estimator_status
            ));
        }
    }
}

/// The report of a replay's rows and tracks.
pub(super) fn summarize(input: SummaryInput<'_>) -> Result<ReplayReport, ReplayError> {
    let o = input.options;
    let frame = input.frame;
    let targets: Vec<FinalReport> = input
        .states
        .iter()
        .map(|(name, st)| final_of(frame, o, name, st, input.rows))
        .collect();
    // The core's rule (SPEC §5.8): the largest semi-major, a missing one infinite.
    let final_ = final_target(targets.iter().map(|t| t.semi_major))
        .and_then(|i| targets.get(i))
        .cloned()
        .ok_or_else(|| ReplayError::Internal("no target".to_string()))?;
    let pick = |status: RowStatus| {
        input
            .rows
            .iter()
            .filter(|r| r.status == status)
            .map(|r| r.row)
            .collect::<Vec<_>>()
    };
    let mut warnings = input.warnings.clone();
    if !input.ignored_columns.is_empty() {
        warnings.push(format!(
            "unknown column(s) not read: {} (known: {}; map one with --column NAME=HEADER, refuse them with --strict-columns)",
            input.ignored_columns.join(", "),
            crate::log::COLUMNS.join(", ")
        ));
    }
    if input.hdop_unused {
        warnings
            .push("the hdop column is not used: give --uere-m (σ_pos = hdop × UERE)".to_string());
    }
    row_warnings(&input, &targets, &pick, &mut warnings);
    let origin = frame.origin();
    Ok(ReplayReport {
        log: input.name.to_string(),
        format: match input.format {
            LogFormat::Generic => "generic",
            LogFormat::Kraken => "krakensdr",
        }
        .to_string(),
        origin: [origin.lat_deg, origin.lon_deg],
        origin_source: input.origin_source.to_string(),
        bearing_convention: o.convention.name().to_string(),
        ellipse: o.ellipse.name().to_string(),
        estimator: o.estimator.name().to_string(),
        policy: o.policy.name().to_string(),
        near_field_m: o.near_field_m,
        ignored_columns: input.ignored_columns.to_vec(),
        rows: input.rows.to_vec(),
        final_,
        targets,
        inconsistent: pick(RowStatus::Inconsistent),
        near_field: pick(RowStatus::NearField),
        low_confidence: pick(RowStatus::LowConfidence),
        duplicate: pick(RowStatus::Duplicate),
        warnings,
        stopped: input.stopped,
    })
}

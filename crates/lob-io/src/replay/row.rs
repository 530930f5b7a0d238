//! One row of a replay: its report before the track sees it ([`row_report`]), the rows kept
//! out of the track ([`classify`]), its status from the track's answer ([`apply_outcome`],
//! with the earlier rows a recovery drops) and its target's estimate after it
//! ([`fill_estimate`]).

use super::ReplayTrack;
use crate::log::LogRow;
use crate::options::{BearingConvention, ReplayOptions};
use crate::report::{RowReport, RowStatus};
use lob_core::frame::Point;
use lob_core::geodesy::{GeoFrame, LatLon};
use lob_core::integrity::Policy;
use lob_core::track::{IntegrityAction, LobFate, LobOutcome, RejectReason};
use std::collections::BTreeMap;

/// One target's track and its latest row.
pub(super) struct TargetState {
    pub(super) track: Box<ReplayTrack>,
    /// Position, local bearing and time of the latest row given to the track.
    pub(super) last: Option<(Point, f64, f64)>,
}

pub(super) fn xy(p: Point) -> [f64; 2] {
    [p.x, p.y]
}

pub(super) fn latlon(frame: &GeoFrame, p: [f64; 2]) -> [f64; 2] {
    let ll = frame.to_latlon(p);
    [ll.lat_deg, ll.lon_deg]
}

/// The row's 1σ sensor-position error, m: its `position_sigma_m`, else its `hdop` × UERE,
/// else [`ReplayOptions::position_sigma_m`] (SPEC §6).
pub(super) fn position_sigma_m(o: &ReplayOptions, r: &LogRow) -> f64 {
    r.position_sigma_m
        .or_else(|| r.hdop.zip(o.uere_m).map(|(h, u)| h * u))
        .unwrap_or(o.position_sigma_m)
}

/// The row's report with its position and bearing in the local frame (convention,
/// declination and meridian convergence applied, SPEC §2) and status `ok`.
pub(super) fn row_report(
    o: &ReplayOptions,
    frame: &GeoFrame,
    r: &LogRow,
    target: String,
    eps_deg: f64,
) -> RowReport {
    let at = LatLon {
        lat_deg: r.lat,
        lon_deg: r.lon,
    };
    let declination = r.declination_deg.or(o.declination_deg).unwrap_or(0.0);
    let to_local = |deg: f64| {
        let azimuth = match o.convention {
            BearingConvention::Azimuth => deg,
            BearingConvention::Math => 90.0 - deg,
        } + declination;
        frame.azimuth_to_local_bearing_deg(at, azimuth)
    };
    RowReport {
        row: r.row,
        line: r.line,
        target,
        lat: r.lat,
        lon: r.lon,
        position: frame.to_local(at),
        bearing_deg: r.bearing_deg,
        bearing_local_deg: to_local(r.bearing_deg),
        time: r.time,
        heading_local_deg: r.heading_deg.map(to_local),
        epsilon_deg: eps_deg,
        sigma_deg: r.sigma_deg.unwrap_or(eps_deg / 3.0),
        position_sigma_m: position_sigma_m(o, r),
        status: RowStatus::Ok,
        note: None,
        weight: 0.0,
        estimate: None,
        estimate_latlon: None,
        semi_major: None,
        bounded: false,
    }
}

/// The data-row numbers of LOB ids (ids are indices into `rows`; `current` is the row
/// being added, not yet in `rows`).
fn row_numbers(ids: &[u32], rows: &[RowReport], current: &RowReport) -> Vec<String> {
    ids.iter()
        .map(|&id| {
            rows.get(id as usize)
                .map_or(current.row, |r| r.row)
                .to_string()
        })
        .collect()
}

pub(super) const AFTER_STOP: &str = "after the inconsistent LOB that stopped the replay";

/// Sets the row's status and note (and those of earlier rows a recovery dropped) from the
/// track's outcome. Returns whether the replay stops here and the indices in `rows` of the
/// earlier rows it changed.
pub(super) fn apply_outcome(
    outcome: &LobOutcome,
    policy: Policy,
    row: &mut RowReport,
    rows: &mut [RowReport],
    not_processed: &mut BTreeMap<String, Vec<usize>>,
) -> (bool, Vec<usize>) {
    match outcome.fate {
        LobFate::Used | LobFate::Unbounded => (false, Vec::new()),
        LobFate::Inconsistent {
            conflicts_with,
            action,
        } => {
            let with = row_numbers(conflicts_with.as_slice(), rows, row);
            match action {
                IntegrityAction::Refused => {
                    let stop = matches!(policy, Policy::Stop);
                    row.status = RowStatus::Inconsistent;
                    row.weight = 0.0;
                    row.note = Some(format!(
                        "would empty the region (conflicts with rows {}); refused, region kept as before{}",
                        with.join(", "),
                        if stop { "; replay stopped" } else { "" }
                    ));
                    (stop, Vec::new())
                }
                IntegrityAction::Dropped { lobs, .. } => {
                    let all: Vec<u32> = std::iter::once(outcome.id)
                        .chain(conflicts_with.as_slice().iter().copied())
                        .collect();
                    let mut changed = Vec::new();
                    for &dropped in lobs.as_slice() {
                        let others: Vec<u32> =
                            all.iter().copied().filter(|x| *x != dropped).collect();
                        let note = format!(
                            "inconsistent with rows {}: dropped from the region (minimal violation), the rest stays consistent",
                            row_numbers(&others, rows, row).join(", ")
                        );
                        if dropped == outcome.id {
                            row.status = RowStatus::Inconsistent;
                            row.weight = 0.0;
                            row.note = Some(note);
                        } else if let Some(earlier) = rows.get_mut(dropped as usize) {
                            earlier.status = RowStatus::Inconsistent;
                            earlier.weight = 0.0;
                            earlier.note = Some(format!("{note} (found at row {})", row.row));
                            changed.push(dropped as usize);
                        }
                    }
                    (false, changed)
                }
                IntegrityAction::Inflated {
                    lobs,
                    max_epsilon_deg,
                } => {
                    row.status = RowStatus::Inconsistent;
                    row.note = Some(format!(
                        "inconsistent with rows {}: recovered by widening ε of rows {} to at most {max_epsilon_deg:.2}°; used",
                        with.join(", "),
                        row_numbers(lobs.as_slice(), rows, row).join(", "),
                    ));
                    (false, Vec::new())
                }
            }
        }
        LobFate::Rejected { reason } => {
            row.weight = 0.0;
            match reason {
                RejectReason::Input(e) => {
                    row.status = RowStatus::Invalid;
                    row.note = Some(e.to_string());
                }
                RejectReason::Stopped { .. } => {
                    row.status = RowStatus::NotProcessed;
                    row.note = Some(AFTER_STOP.to_string());
                }
                RejectReason::HistoryFull { capacity } => {
                    row.status = RowStatus::NotProcessed;
                    let why = format!("the target's history is full ({capacity} LOBs)");
                    row.note = Some(format!("{why}: not used"));
                    not_processed.entry(why).or_default().push(row.row);
                }
            }
            (false, Vec::new())
        }
    }
}

/// Decides rows that are not given to the track (low confidence, duplicate, near field);
/// returns true when decided.
pub(super) fn classify(
    o: &ReplayOptions,
    r: &LogRow,
    p: [f64; 2],
    beta: f64,
    state: &TargetState,
    row: &mut RowReport,
) -> bool {
    if let Some(c) = r.confidence {
        if c < o.min_confidence {
            row.status = RowStatus::LowConfidence;
            row.note = Some(format!("confidence {c} < {}: dropped", o.min_confidence));
            return true;
        }
    }
    if let Some((q, b, t)) = state.last {
        let same_time = r
            .time
            .is_none_or(|rt| rt == t || (rt.is_nan() && t.is_nan()));
        if (q.x - p[0]).hypot(q.y - p[1]) < 1e-6 && (b - beta).abs() < 1e-9 && same_time {
            row.status = RowStatus::Duplicate;
            row.note = Some(
                "same position, bearing and time as the previous row of this target: ignored"
                    .to_string(),
            );
            return true;
        }
    }
    if let Some(near) = o.near_field_m.filter(|d| *d > 0.0) {
        if state.track.is_bounded() {
            if let Some(e) = state.track.point_estimate() {
                let d = (e.position.x - p[0]).hypot(e.position.y - p[1]);
                if d < near {
                    row.status = RowStatus::NearField;
                    row.note = Some(format!("{d:.1} m from the current estimate (< near-field {near} m of the device): dropped"));
                    return true;
                }
            }
        }
    }
    false
}

/// The target's estimate, semi-major and boundedness after the row; a used row of an
/// unbounded region becomes `unbounded`.
pub(super) fn fill_estimate(frame: &GeoFrame, state: &TargetState, row: &mut RowReport) {
    let track = &state.track;
    row.bounded = track.is_bounded();
    if let Some(e) = track.point_estimate() {
        row.estimate = Some(xy(e.position));
        row.estimate_latlon = Some(latlon(frame, xy(e.position)));
    }
    row.semi_major = track.semi_major_m();
    if row.status == RowStatus::Ok && !row.bounded {
        row.status = RowStatus::Unbounded;
        row.note = Some("used; the region is not bounded yet".to_string());
    }
}

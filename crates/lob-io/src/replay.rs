//! The replay engine: a parsed [`Log`] through [`Track`] (SPEC §10), one track per target
//! (or fix) label. Every row gets a status: inconsistent LOBs are detected and recovered by
//! the track's integrity policy (SPEC §6) and flagged; low-confidence, duplicate and (when
//! the device has a near-field distance) near-field rows are kept out and listed; nothing
//! is dropped silently.

use crate::confidence::confidence_ellipse_with_floor;
use crate::log::{compact_rows, Log, LogFormat, LogRow};
use crate::options::{frame_at, BearingConvention, ReplayError, ReplayOptions};
use crate::report::{FinalReport, ReplayReport, RowReport};
use lob_core::angle::{Angle, HalfWidth};
use lob_core::frame::Point;
use lob_core::geometry::SearchArea;
use lob_core::integrity::{LobStatus, Policy};
use lob_core::track::{
    IntegrityAction, LobFate, LobOutcome, Observation, RejectReason, Track, TrackConfig,
};
use lob_core::vocabulary::Named;
use lob_scenario::limits::{MAX_LOG_ROWS_PER_TARGET, MAX_ORIGIN_DISTANCE_M};
use lob_scenario::{GeoFrame, LatLonDeg};
use std::collections::BTreeMap;

/// Region vertex capacity of a replay track.
pub const REGION_VERTICES: usize = 64;
/// LOB history capacity per target: the stated limit of rows per target
/// ([`MAX_LOG_ROWS_PER_TARGET`]); a log with more rows of one target is refused
/// ([`ReplayError::Limit`]) before any row is replayed.
pub const HISTORY: usize = MAX_LOG_ROWS_PER_TARGET;
/// Confidence at and above which a KrakenSDR LOB has full weight.
pub const FULL_CONFIDENCE: f64 = 10.0;
/// The label of rows without a `target` (or `fix`) value.
pub const DEFAULT_TARGET: &str = "T1";

/// The track of one replayed target.
pub type ReplayTrack = Track<REGION_VERTICES, HISTORY>;

struct TargetState {
    track: Box<ReplayTrack>,
    /// Position, local bearing and time of the latest row given to the track.
    last: Option<(Point, f64, f64)>,
}

/// Every row must lie within [`MAX_ORIGIN_DISTANCE_M`] of the frame's origin: farther (an
/// `--origin` with lat/lon swapped, a log spanning continents) the tangent-plane frame
/// distorts the geometry and the answer is unreliable. An error
/// ([`ReplayError::FarFromOrigin`]) unless [`ReplayOptions::allow_far_origin`], which makes
/// it a warning.
fn check_frame(
    o: &ReplayOptions,
    frame: &GeoFrame,
    log: &Log,
    origin_source: &str,
    warnings: &mut Vec<String>,
) -> Result<(), ReplayError> {
    let far: Vec<(usize, f64)> = log
        .rows
        .iter()
        .map(|r| {
            let d = frame.distance_m(LatLonDeg {
                lat_deg: r.lat,
                lon_deg: r.lon,
            });
            (r.row, d)
        })
        .filter(|(_, d)| !(*d <= MAX_ORIGIN_DISTANCE_M))
        .collect();
    if far.is_empty() {
        return Ok(());
    }
    let worst = far.iter().map(|(_, d)| *d).fold(0.0f64, f64::max);
    let rows: Vec<usize> = far.iter().map(|(r, _)| *r).collect();
    let origin = frame.origin();
    let summary = format!(
        "{} row(s) lie beyond the local frame's limit of {:.0} km from the origin {},{} ({origin_source}), up to {}: rows {}",
        far.len(),
        MAX_ORIGIN_DISTANCE_M / 1000.0,
        origin.lat_deg,
        origin.lon_deg,
        lob_scenario::geo::km(worst),
        compact_rows(&rows)
    );
    if o.allow_far_origin {
        warnings.push(format!(
            "{summary}; distances and bearings there are distorted (--allow-far-origin)"
        ));
        Ok(())
    } else {
        Err(ReplayError::FarFromOrigin { summary })
    }
}

/// The rows of each target must fit its track's history ([`HISTORY`]): one error at the
/// first row beyond, never rows quietly left out.
fn check_rows_per_target(log: &Log) -> Result<(), ReplayError> {
    let mut per_target: BTreeMap<&str, usize> = BTreeMap::new();
    for r in &log.rows {
        let target = r.target.as_deref().unwrap_or(DEFAULT_TARGET);
        let n = per_target.entry(target).or_default();
        *n += 1;
        if *n > HISTORY {
            return Err(ReplayError::Limit(format!(
                "target `{target}` has more than {HISTORY} rows (row {} is the first beyond): the limit of rows per target; split the log",
                r.row
            )));
        }
    }
    Ok(())
}

fn xy(p: Point) -> [f64; 2] {
    [p.x, p.y]
}

fn latlon(frame: &GeoFrame, p: [f64; 2]) -> [f64; 2] {
    let ll = frame.to_latlon(p);
    [ll.lat_deg, ll.lon_deg]
}

/// Replays a parsed log; `name` is what the report calls it (a path, `<dataframe>`).
pub fn replay(name: &str, log: &Log, o: &ReplayOptions) -> Result<ReplayReport, ReplayError> {
    o.validate()?;
    let first = log.rows.first().ok_or(ReplayError::Empty)?;
    let (origin, origin_source) = match o.origin {
        Some(p) => (p, "--origin"),
        None => (
            LatLonDeg {
                lat_deg: first.lat,
                lon_deg: first.lon,
            },
            "first_row",
        ),
    };
    let frame = frame_at(origin, origin_source)?;
    let mut warnings = Vec::new();
    check_frame(o, &frame, log, origin_source, &mut warnings)?;
    check_rows_per_target(log)?;
    let config = TrackConfig {
        policy: o.policy,
        estimator: o.estimator,
        ellipse: o.ellipse,
        position_sigma_k: o.position_sigma_k,
        ..TrackConfig::default()
    };
    if !log.ignored_columns.is_empty() {
        warnings.push(format!(
            "unknown column(s) not read: {} (known: {}; map one with --column NAME=HEADER, refuse them with --strict-columns)",
            log.ignored_columns.join(", "),
            crate::log::COLUMNS.join(", ")
        ));
    }
    if o.uere_m.is_none()
        && log
            .rows
            .iter()
            .any(|r| r.hdop.is_some() && r.position_sigma_m.is_none())
    {
        warnings
            .push("the hdop column is not used: give --uere-m (σ_pos = hdop × UERE)".to_string());
    }
    // Rows the track could not take, by cause (one warning line per cause).
    let mut not_processed: BTreeMap<String, Vec<usize>> = BTreeMap::new();
    let mut states: BTreeMap<String, TargetState> = BTreeMap::new();
    let mut rows: Vec<RowReport> = Vec::with_capacity(log.rows.len());
    let mut stopped = false;
    for r in &log.rows {
        let eps_deg = r
            .epsilon_deg
            .or(o.epsilon_deg)
            .ok_or(ReplayError::MissingEpsilon { row: r.row })?;
        let target = r
            .target
            .clone()
            .unwrap_or_else(|| DEFAULT_TARGET.to_string());
        let at = LatLonDeg {
            lat_deg: r.lat,
            lon_deg: r.lon,
        };
        let p = frame.to_local(at);
        let declination = r.declination_deg.or(o.declination_deg).unwrap_or(0.0);
        let to_local = |deg: f64| {
            let azimuth = match o.convention {
                BearingConvention::Azimuth => deg,
                BearingConvention::Math => 90.0 - deg,
            } + declination;
            frame.azimuth_to_local_bearing_deg(at, azimuth)
        };
        let beta = to_local(r.bearing_deg);
        let heading_local_deg = r.heading_deg.map(to_local);
        let position_sigma_m = r
            .position_sigma_m
            .or_else(|| r.hdop.zip(o.uere_m).map(|(h, u)| h * u))
            .unwrap_or(o.position_sigma_m);
        let mut row = RowReport {
            row: r.row,
            line: r.line,
            target: target.clone(),
            lat: r.lat,
            lon: r.lon,
            position: p,
            bearing_deg: r.bearing_deg,
            bearing_local_deg: beta,
            time: r.time,
            heading_local_deg,
            epsilon_deg: eps_deg,
            sigma_deg: r.sigma_deg.unwrap_or(eps_deg / 3.0),
            position_sigma_m,
            status: "ok".to_string(),
            note: None,
            weight: 0.0,
            estimate: None,
            estimate_latlon: None,
            semi_major: None,
            bounded: false,
        };
        if stopped {
            row.status = "not_processed".to_string();
            row.note = Some("after the inconsistent LOB that stopped the replay".to_string());
            rows.push(row);
            continue;
        }
        let state = match states.get_mut(&target) {
            Some(s) => s,
            None => {
                let area = SearchArea::default_around(Point::new(p[0], p[1]));
                let track = ReplayTrack::new(&area, config)
                    .map_err(|e| ReplayError::Internal(e.to_string()))?;
                states.entry(target.clone()).or_insert(TargetState {
                    track: Box::new(track),
                    last: None,
                })
            }
        };
        // The LOB id is the row's index in `rows`.
        let id = u32::try_from(rows.len()).unwrap_or(u32::MAX);
        if classify(o, r, p, beta, state, &mut row) {
            fill_estimate(&frame, state, &mut row);
            rows.push(row);
            continue;
        }
        let Ok(half_width) = HalfWidth::from_deg(eps_deg) else {
            row.status = "invalid".to_string();
            row.note = Some(format!("ε = {eps_deg}° is out of range (0, 90)"));
            rows.push(row);
            continue;
        };
        let sigma_rad = r.sigma_deg.map_or(half_width.rad() / 3.0, f64::to_radians);
        let weight = r
            .confidence
            .map_or(1.0, |c| (c / FULL_CONFIDENCE).clamp(f64::MIN_POSITIVE, 1.0));
        let time_s = r.time.unwrap_or(0.0);
        let obs = Observation::new(
            id,
            Point::new(p[0], p[1]),
            Angle::from_deg(beta),
            half_width,
        )
        .with_time_s(time_s)
        .with_sigma_rad(sigma_rad)
        .with_weight(weight)
        .with_position_sigma_m(position_sigma_m);
        state.last = Some((Point::new(p[0], p[1]), beta, r.time.unwrap_or(f64::NAN)));
        row.weight = weight;
        match state.track.add(&obs) {
            Ok(outcome) => {
                stopped |=
                    apply_outcome(&outcome, o.policy, &mut row, &mut rows, &mut not_processed);
            }
            Err(e) => {
                row.status = "not_processed".to_string();
                row.weight = 0.0;
                row.note = Some(format!("integrity: {e}"));
                not_processed.entry(e.to_string()).or_default().push(r.row);
            }
        }
        fill_estimate(&frame, state, &mut row);
        rows.push(row);
    }
    let targets: Vec<FinalReport> = states
        .iter()
        .map(|(name, st)| final_of(&frame, o, name, st, &rows))
        .collect();
    let final_ = targets
        .iter()
        .max_by(|x, y| {
            let a = x.semi_major.unwrap_or(f64::INFINITY);
            let b = y.semi_major.unwrap_or(f64::INFINITY);
            a.total_cmp(&b)
        })
        .cloned()
        .ok_or_else(|| ReplayError::Internal("no target".to_string()))?;
    let pick = |status: &str| {
        rows.iter()
            .filter(|r| r.status == status)
            .map(|r| r.row)
            .collect::<Vec<_>>()
    };
    for (why, at) in &not_processed {
        warnings.push(format!(
            "{} row(s) not processed ({why}): rows {}",
            at.len(),
            compact_rows(at)
        ));
    }
    let inconsistent = pick("inconsistent");
    let near_field = pick("near_field");
    let low_confidence = pick("low_confidence");
    let duplicate = pick("duplicate");
    if !near_field.is_empty() {
        warnings.push(format!(
            "{} near-field LOB(s) (closer than {} m to the estimate) dropped: rows {}",
            near_field.len(),
            o.near_field_m.unwrap_or(0.0),
            compact_rows(&near_field)
        ));
    }
    if !low_confidence.is_empty() {
        warnings.push(format!(
            "{} low-confidence LOB(s) (confidence < {}) dropped: rows {}",
            low_confidence.len(),
            o.min_confidence,
            compact_rows(&low_confidence)
        ));
    }
    if rows
        .iter()
        .any(|r| r.status == "ok" && r.weight < 1.0 && r.weight > 0.0)
    {
        warnings.push(format!("LOBs with confidence below {FULL_CONFIDENCE} are down-weighted in the point estimate (weight = confidence/{FULL_CONFIDENCE})"));
    }
    if !duplicate.is_empty() {
        warnings.push(format!("{} duplicate row(s) (same position, bearing and time as the previous row) ignored: rows {}", duplicate.len(), compact_rows(&duplicate)));
    }
    if !inconsistent.is_empty() {
        warnings.push(format!(
            "{} inconsistent LOB(s) flagged (SPEC §6): rows {}",
            inconsistent.len(),
            compact_rows(&inconsistent)
        ));
    }
    for t in &targets {
        if t.estimate.is_some() && t.estimator_status != "ok" {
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
    Ok(ReplayReport {
        log: name.to_string(),
        format: match log.format {
            LogFormat::Generic => "generic",
            LogFormat::Kraken => "krakensdr",
        }
        .to_string(),
        origin: [origin.lat_deg, origin.lon_deg],
        origin_source: origin_source.to_string(),
        bearing_convention: o.convention.name().to_string(),
        ellipse: o.ellipse.name().to_string(),
        estimator: o.estimator.name().to_string(),
        policy: o.policy.name().to_string(),
        near_field_m: o.near_field_m,
        ignored_columns: log.ignored_columns.clone(),
        rows,
        final_,
        targets,
        inconsistent,
        near_field,
        low_confidence,
        duplicate,
        warnings,
        stopped,
    })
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

/// Sets the row's status and note (and those of earlier rows a recovery dropped) from the
/// track's outcome; true when the replay stops here.
fn apply_outcome(
    outcome: &LobOutcome,
    policy: Policy,
    row: &mut RowReport,
    rows: &mut [RowReport],
    not_processed: &mut BTreeMap<String, Vec<usize>>,
) -> bool {
    match outcome.fate {
        LobFate::Used | LobFate::Unbounded => false,
        LobFate::Inconsistent {
            conflicts_with,
            action,
        } => {
            let with = row_numbers(conflicts_with.as_slice(), rows, row);
            match action {
                IntegrityAction::Refused => {
                    let stop = matches!(policy, Policy::Stop);
                    row.status = "inconsistent".to_string();
                    row.weight = 0.0;
                    row.note = Some(format!(
                        "would empty the region (conflicts with rows {}); refused, region kept as before{}",
                        with.join(", "),
                        if stop { "; replay stopped" } else { "" }
                    ));
                    stop
                }
                IntegrityAction::Dropped { lobs, .. } => {
                    let all: Vec<u32> = std::iter::once(outcome.id)
                        .chain(conflicts_with.as_slice().iter().copied())
                        .collect();
                    for &dropped in lobs.as_slice() {
                        let others: Vec<u32> =
                            all.iter().copied().filter(|x| *x != dropped).collect();
                        let note = format!(
                            "inconsistent with rows {}: dropped from the region (minimal violation), the rest stays consistent",
                            row_numbers(&others, rows, row).join(", ")
                        );
                        if dropped == outcome.id {
                            row.status = "inconsistent".to_string();
                            row.weight = 0.0;
                            row.note = Some(note);
                        } else if let Some(earlier) = rows.get_mut(dropped as usize) {
                            earlier.status = "inconsistent".to_string();
                            earlier.weight = 0.0;
                            earlier.note = Some(format!("{note} (found at row {})", row.row));
                        }
                    }
                    false
                }
                IntegrityAction::Inflated {
                    lobs,
                    max_epsilon_deg,
                } => {
                    row.status = "inconsistent".to_string();
                    row.note = Some(format!(
                        "inconsistent with rows {}: recovered by widening ε of rows {} to at most {max_epsilon_deg:.2}°; used",
                        with.join(", "),
                        row_numbers(lobs.as_slice(), rows, row).join(", "),
                    ));
                    false
                }
            }
        }
        LobFate::Rejected { reason } => {
            row.weight = 0.0;
            match reason {
                RejectReason::Input(e) => {
                    row.status = "invalid".to_string();
                    row.note = Some(e.to_string());
                }
                RejectReason::Stopped { .. } => {
                    row.status = "not_processed".to_string();
                    row.note =
                        Some("after the inconsistent LOB that stopped the replay".to_string());
                }
                RejectReason::HistoryFull { capacity } => {
                    row.status = "not_processed".to_string();
                    let why = format!("the target's history is full ({capacity} LOBs)");
                    row.note = Some(format!("{why}: not used"));
                    not_processed.entry(why).or_default().push(row.row);
                }
            }
            false
        }
    }
}

/// Decides rows that are not given to the track; returns true when decided.
fn classify(
    o: &ReplayOptions,
    r: &LogRow,
    p: [f64; 2],
    beta: f64,
    state: &TargetState,
    row: &mut RowReport,
) -> bool {
    if let Some(c) = r.confidence {
        if c < o.min_confidence {
            row.status = "low_confidence".to_string();
            row.note = Some(format!("confidence {c} < {}: dropped", o.min_confidence));
            return true;
        }
    }
    if let Some((q, b, t)) = state.last {
        let same_time = r
            .time
            .is_none_or(|rt| rt == t || (rt.is_nan() && t.is_nan()));
        if (q.x - p[0]).hypot(q.y - p[1]) < 1e-6 && (b - beta).abs() < 1e-9 && same_time {
            row.status = "duplicate".to_string();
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
                    row.status = "near_field".to_string();
                    row.note = Some(format!("{d:.1} m from the current estimate (< near-field {near} m of the device): dropped"));
                    return true;
                }
            }
        }
    }
    false
}

fn fill_estimate(frame: &GeoFrame, state: &TargetState, row: &mut RowReport) {
    let track = &state.track;
    row.bounded = track.is_bounded();
    if let Some(e) = track.point_estimate() {
        row.estimate = Some(xy(e.position));
        row.estimate_latlon = Some(latlon(frame, xy(e.position)));
    }
    row.semi_major = track.semi_major_m();
    if row.status == "ok" && !row.bounded {
        row.status = "unbounded".to_string();
        row.note = Some("used; the region is not bounded yet".to_string());
    }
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
            (Some(Ok(_)), _) => "ok".to_string(),
            (Some(Err(why)), _) => format!("unreliable: {why}"),
            (None, n) if n < 2 => "too_few_lobs".to_string(),
            (None, _) => "failed".to_string(),
        },
        semi_major: ellipse.map(|e| e.semi_major_m),
        semi_minor: ellipse.map(|e| e.semi_minor_m),
        orientation_deg: ellipse.map(|e| e.orientation.deg()),
        ellipse_center: ellipse.map(|e| xy(e.center)),
        bounded: track.is_bounded(),
        region_latlon: verts.iter().map(|v| latlon(frame, *v)).collect(),
        region: verts,
        confidence_ellipse: confidence.and_then(Result::ok),
        credible_region: None,
        inconsistent: rows
            .iter()
            .filter(|r| r.target == name && r.status == "inconsistent")
            .map(|r| r.row)
            .collect(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::log;

    /// Rows from sensors at `points` toward `truth` (local metres around 47, 8), with
    /// `errors_deg` added.
    fn log_toward(truth: [f64; 2], points: &[[f64; 2]], errors_deg: &[f64], extra: &str) -> Log {
        let frame = GeoFrame::new(LatLonDeg {
            lat_deg: 47.0,
            lon_deg: 8.0,
        });
        let mut text = format!("lat,lon,bearing_deg{extra}\n");
        for (i, p) in points.iter().enumerate() {
            let at = frame.to_latlon(*p);
            let math = (truth[1] - p[1]).atan2(truth[0] - p[0]).to_degrees();
            let az = frame.local_bearing_to_azimuth_deg(at, math)
                + errors_deg.get(i).copied().unwrap_or(0.0);
            let az = az.rem_euclid(360.0);
            let suffix = if extra.is_empty() {
                String::new()
            } else {
                ",2.0".to_string()
            };
            text.push_str(&format!(
                "{:.9},{:.9},{az:.6}{suffix}\n",
                at.lat_deg, at.lon_deg
            ));
        }
        log::parse("t.csv", &text).unwrap()
    }

    fn options(eps: f64) -> ReplayOptions {
        ReplayOptions {
            epsilon_deg: Some(eps),
            origin: Some(LatLonDeg {
                lat_deg: 47.0,
                lon_deg: 8.0,
            }),
            ..ReplayOptions::default()
        }
    }

    fn ring(n: usize, r: f64) -> Vec<[f64; 2]> {
        (0..n)
            .map(|i| {
                let a = i as f64 * std::f64::consts::TAU / n as f64;
                [r * a.cos(), r * a.sin()]
            })
            .collect()
    }

    #[test]
    fn every_row_of_a_close_range_log_is_used_without_a_near_field_distance() {
        let log = log_toward([3.0, -2.0], &ring(20, 15.0), &[], "");
        let r = replay("t", &log, &options(10.0)).unwrap();
        assert!(r
            .rows
            .iter()
            .all(|row| matches!(row.status.as_str(), "ok" | "unbounded")));
        assert_eq!(r.final_.lobs_used, 20);
        let e = r.final_.estimate.unwrap();
        assert!((e[0] - 3.0).hypot(e[1] + 2.0) < 0.05, "{e:?}");
        // With a near-field distance of the device the close rows are listed and dropped.
        let o = ReplayOptions {
            near_field_m: Some(50.0),
            ..options(10.0)
        };
        let r = replay("t", &log, &o).unwrap();
        assert!(!r.near_field.is_empty());
        assert!(r.warnings.iter().any(|w| w.contains("near-field")));
    }

    #[test]
    fn position_sigma_widens_the_region() {
        let log = log_toward([0.0, 0.0], &ring(12, 20.0), &[], "");
        let exact = replay("t", &log, &options(3.0)).unwrap();
        let o = ReplayOptions {
            position_sigma_m: 2.0,
            ..options(3.0)
        };
        let gps = replay("t", &log, &o).unwrap();
        let (a, b) = (
            exact.final_.semi_major.unwrap(),
            gps.final_.semi_major.unwrap(),
        );
        assert!(b > a + 1.0, "{a} → {b}");
        assert_eq!(gps.rows[0].position_sigma_m, 2.0);
        // The per-row column overrides the global value.
        let log = log_toward([0.0, 0.0], &ring(12, 20.0), &[], ",position_sigma_m");
        let col = replay("t", &log, &options(3.0)).unwrap();
        assert_eq!(col.final_.semi_major, gps.final_.semi_major);
    }

    #[test]
    fn an_outlier_row_is_flagged_with_its_conflict() {
        let pts: Vec<[f64; 2]> = (0..10)
            .map(|i| [-1000.0 + 200.0 * f64::from(i), -1000.0])
            .collect();
        let mut errs = vec![0.0; 10];
        errs[7] = 25.0;
        let log = log_toward([0.0, 0.0], &pts, &errs, "");
        let r = replay("t", &log, &options(3.0)).unwrap();
        assert_eq!(r.inconsistent, vec![8]);
        assert!(r.rows[7]
            .note
            .as_deref()
            .unwrap()
            .contains("inconsistent with rows"));
        assert_eq!(r.rows[7].weight, 0.0);
        assert_eq!(r.final_.inconsistent, vec![8]);
        assert_eq!(r.final_.estimator_status, "ok");
        let c = r.final_.confidence_ellipse.unwrap();
        assert_eq!(c.level, 0.95);
        assert!(c.semi_major >= c.semi_minor && c.semi_minor > 0.0);
    }

    #[test]
    fn every_estimator_runs_and_declination_turns_the_bearings() {
        let pts = ring(8, 500.0);
        let log = log_toward([10.0, 20.0], &pts, &[], "");
        for est in lob_core::estimate::Estimator::ALL {
            let o = ReplayOptions {
                estimator: *est,
                ..options(2.0)
            };
            let r = replay("t", &log, &o).unwrap();
            assert_eq!(r.estimator, est.name());
            let e = r.final_.estimate.unwrap();
            assert!((e[0] - 10.0).hypot(e[1] - 20.0) < 1.0, "{est:?}: {e:?}");
        }
        // Bearings that are magnetic with a declination of +3° read 3° too small; the
        // declination puts them back.
        let errs = vec![-3.0; pts.len()];
        let log = log_toward([10.0, 20.0], &pts, &errs, "");
        let o = ReplayOptions {
            declination_deg: Some(3.0),
            ..options(2.0)
        };
        let e = replay("t", &log, &o).unwrap().final_.estimate.unwrap();
        assert!((e[0] - 10.0).hypot(e[1] - 20.0) < 1e-3, "{e:?}");
    }

    #[test]
    fn rows_far_from_the_origin_are_refused_unless_allowed() {
        let log = log_toward([0.0, 0.0], &ring(6, 300.0), &[], "");
        // Lat and lon swapped: every row is ~4,500 km away.
        let swapped = ReplayOptions {
            origin: Some(LatLonDeg {
                lat_deg: 8.0,
                lon_deg: 47.0,
            }),
            ..options(3.0)
        };
        let e = replay("t", &log, &swapped).unwrap_err();
        assert!(matches!(e, ReplayError::FarFromOrigin { .. }), "{e:?}");
        let m = e.to_string();
        assert!(
            m.contains("6 row(s) lie beyond the local frame's limit of 200 km")
                && m.contains("rows 1–6")
                && m.contains("--allow-far-origin"),
            "{m}"
        );
        let allowed = ReplayOptions {
            allow_far_origin: true,
            ..swapped
        };
        let r = replay("t", &log, &allowed).unwrap();
        assert!(
            r.warnings
                .iter()
                .any(|w| w.contains("distorted (--allow-far-origin)")),
            "{:?}",
            r.warnings
        );
    }

    #[test]
    fn more_rows_of_one_target_than_its_history_is_one_limit_error() {
        let points: Vec<[f64; 2]> = (0..=HISTORY)
            .map(|i| [i as f64, 1000.0 + (i % 7) as f64])
            .collect();
        let log = log_toward([0.0, 0.0], &points, &[], "");
        let e = replay("t", &log, &options(3.0)).unwrap_err();
        assert!(matches!(e, ReplayError::Limit(_)), "{e:?}");
        let m = e.to_string();
        assert!(
            m.contains(&format!("more than {HISTORY} rows"))
                && m.contains(&format!("row {} is the first beyond", HISTORY + 1)),
            "{m}"
        );
        // Exactly at the limit the whole log is replayed.
        let log = log_toward([0.0, 0.0], &points[..HISTORY], &[], "");
        let r = replay("t", &log, &options(3.0)).unwrap();
        assert!(r.rows.iter().all(|row| row.status != "not_processed"));
    }

    #[test]
    fn a_warning_about_many_rows_names_them_compactly() {
        let mut text = String::from("lat,lon,bearing_deg,time\n47.0,8.0,45,0\n");
        for _ in 0..6 {
            text.push_str("47.001,8.0,90,1\n");
        }
        let log = log::parse("t.csv", &text).unwrap();
        let r = replay("t", &log, &options(3.0)).unwrap();
        let dup: Vec<&String> = r
            .warnings
            .iter()
            .filter(|w| w.contains("duplicate"))
            .collect();
        assert_eq!(dup.len(), 1, "{:?}", r.warnings);
        assert!(dup[0].ends_with("rows 3–7"), "{dup:?}");
    }

    #[test]
    fn fixes_csv_has_one_line_per_fix() {
        let log = log_toward([0.0, 0.0], &ring(6, 300.0), &[], "");
        let r = replay("t", &log, &options(3.0)).unwrap();
        let csv = r.fixes_csv();
        let lines: Vec<&str> = csv.lines().collect();
        assert_eq!(lines.len(), 2);
        assert!(lines[1].starts_with("T1,6,6,"));
        assert!(lines[1].contains(",stansfield,ok,"), "{}", lines[1]);
    }
}

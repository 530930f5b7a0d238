//! `lob-cli replay`: localize from a recorded log. Every row gets a status; inconsistent
//! LOBs are detected and recovered by the core's integrity module (SPEC §6) and flagged,
//! near-field and low-confidence LOBs are dropped (and said so), nothing is dropped
//! silently.

use crate::args::{BearingConvention, Format, OnInconsistent, ReplayArgs};
use crate::error::CliError;
use crate::log::{self, LogFormat, LogRow};
use crate::output;
use lob_core::angle::{Angle, HalfWidth};
use lob_core::ellipse::{ellipse_of, EllipseMethod};
use lob_core::estimate::PleAccumulator;
use lob_core::frame::Point;
use lob_core::geometry::SearchArea;
use lob_core::integrity::{AddReport, ConsistentRegion, Policy, Recovery};
use lob_core::lob::Lob;
use lob_scenario::{GeoFrame, LatLonDeg};
use serde::Serialize;
use std::collections::BTreeMap;
use std::fmt::Write;

/// Region vertex capacity.
const REGION_VERTICES: usize = 64;
/// LOB history capacity per target (a stated limit: more rows of one target are an error).
const HISTORY: usize = lob_scenario::limits::MAX_LOG_ROWS_PER_TARGET;
/// Confidence at and above which a KrakenSDR LOB has full weight.
const FULL_CONFIDENCE: f64 = 10.0;

type Region = ConsistentRegion<REGION_VERTICES, HISTORY>;

/// One input row in the report.
#[derive(Debug, Clone, Serialize)]
pub struct RowReport {
    /// 1-based data row.
    pub row: usize,
    /// File line.
    pub line: usize,
    /// Target label.
    pub target: String,
    /// Latitude, longitude, degrees.
    pub lat: f64,
    /// Longitude, degrees.
    pub lon: f64,
    /// Position in the local frame, m.
    pub position: [f64; 2],
    /// Bearing as given, degrees.
    pub bearing_deg: f64,
    /// Bearing in the local frame (math convention, meridian convergence applied), degrees.
    pub bearing_local_deg: f64,
    /// The log's time, s (`null` when the log has none).
    pub time: Option<f64>,
    /// The log's vehicle heading in the local frame (math convention, converted like the
    /// bearing), degrees (`null` when the log has none).
    pub heading_local_deg: Option<f64>,
    /// ε used, degrees.
    pub epsilon_deg: f64,
    /// σ assumed, degrees (the log's, else ε/3).
    pub sigma_deg: f64,
    /// `ok`, `unbounded`, `inconsistent`, `near_field`, `low_confidence`, `duplicate`,
    /// `not_processed`.
    pub status: String,
    /// Why, for every status but `ok`.
    pub note: Option<String>,
    /// Weight in the point estimate (0 = not used).
    pub weight: f64,
    /// Estimate of this row's target after the row, m.
    pub estimate: Option<[f64; 2]>,
    /// The same as [lat, lon].
    pub estimate_latlon: Option<[f64; 2]>,
    /// Semi-major axis of the region's ellipse after the row (bounded regions), m.
    pub semi_major: Option<f64>,
    /// Is the target's region bounded after the row?
    pub bounded: bool,
}

/// The final answer for one target.
#[derive(Debug, Clone, Serialize)]
pub struct FinalReport {
    /// Target label.
    pub target: String,
    /// LOBs used in the region.
    pub lobs_used: usize,
    /// Point estimate (weighted PLE of the consistent LOBs), m.
    pub estimate: Option<[f64; 2]>,
    /// The same as [lat, lon].
    pub estimate_latlon: Option<[f64; 2]>,
    /// Semi-major axis of the region's ellipse, m (`null` while unbounded).
    pub semi_major: Option<f64>,
    /// Semi-minor axis, m.
    pub semi_minor: Option<f64>,
    /// Orientation of the major axis, degrees (math).
    pub orientation_deg: Option<f64>,
    /// Ellipse centre, m.
    pub ellipse_center: Option<[f64; 2]>,
    /// Is the region bounded?
    pub bounded: bool,
    /// Region vertices, m, counter-clockwise.
    pub region: Vec<[f64; 2]>,
    /// Region vertices as [lat, lon].
    pub region_latlon: Vec<[f64; 2]>,
}

/// The whole replay report.
#[derive(Debug, Clone, Serialize)]
pub struct ReplayReport {
    /// The log.
    pub log: String,
    /// `generic` or `krakensdr`.
    pub format: String,
    /// Origin of the local frame.
    pub origin: [f64; 2],
    /// Where the origin came from: `--origin` or `first_row`.
    pub origin_source: String,
    /// `azimuth` or `math`.
    pub bearing_convention: String,
    /// Ellipse method.
    pub ellipse: String,
    /// One per input row, in order.
    pub rows: Vec<RowReport>,
    /// The target with the largest semi-major (the only one for one target).
    #[serde(rename = "final")]
    pub final_: FinalReport,
    /// Every target.
    pub targets: Vec<FinalReport>,
    /// Rows flagged inconsistent (1-based data rows).
    pub inconsistent: Vec<usize>,
    /// Rows dropped as near-field.
    pub near_field: Vec<usize>,
    /// Rows dropped as low-confidence.
    pub low_confidence: Vec<usize>,
    /// Rows dropped as duplicates.
    pub duplicate: Vec<usize>,
    /// Remarks.
    pub warnings: Vec<String>,
    /// Did an inconsistent LOB stop the replay (`--policy stop`)?
    pub stopped: bool,
}

struct TargetState {
    region: Box<Region>,
    /// (row index in `rows`, LOB, weight, still active)
    lobs: Vec<(usize, Lob, f64, bool)>,
    /// Sequence number in `region` → row index.
    seq_rows: Vec<usize>,
    last: Option<(Point, f64, f64)>,
}

fn ple(lobs: &[(usize, Lob, f64, bool)]) -> Option<Point> {
    let mut acc = PleAccumulator::new();
    let mut n = 0;
    for (_, lob, w, active) in lobs {
        if *active && acc.add_with_weight(lob, *w).is_ok() {
            n += 1;
        }
    }
    if n < 2 {
        return None;
    }
    acc.estimate()
        .ok()
        .map(|e| e.position)
        .filter(|p| p.x.is_finite() && p.y.is_finite())
}

fn parse_origin(s: &str) -> Result<LatLonDeg, CliError> {
    let parts: Vec<&str> = s.split(',').map(str::trim).collect();
    let bad = || CliError::Usage(format!("--origin must be LAT,LON in degrees, got `{s}`"));
    let [lat, lon] = parts.as_slice() else {
        return Err(bad());
    };
    let (lat, lon): (f64, f64) = (
        lat.parse().map_err(|_| bad())?,
        lon.parse().map_err(|_| bad())?,
    );
    if !((-90.0..=90.0).contains(&lat) && (-180.0..=180.0).contains(&lon)) {
        return Err(CliError::Usage(format!(
            "--origin {lat},{lon} is out of range (lat in [-90, 90], lon in [-180, 180])"
        )));
    }
    Ok(LatLonDeg {
        lat_deg: lat,
        lon_deg: lon,
    })
}

/// Every row must lie within [`MAX_ORIGIN_DISTANCE_M`](lob_scenario::limits::MAX_ORIGIN_DISTANCE_M)
/// of the frame's origin: farther (an `--origin` with lat/lon swapped, a log spanning
/// continents) the tangent-plane frame distorts the geometry and the answer is unreliable.
/// Refused unless `--allow-far-origin`, which turns it into a warning.
fn check_frame(
    a: &ReplayArgs,
    frame: &GeoFrame,
    log: &log::Log,
    origin_source: &str,
    warnings: &mut Vec<String>,
) -> Result<(), CliError> {
    let limit = lob_scenario::limits::MAX_ORIGIN_DISTANCE_M;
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
        .filter(|(_, d)| !(*d <= limit))
        .collect();
    if far.is_empty() {
        return Ok(());
    }
    let worst = far.iter().map(|(_, d)| *d).fold(0.0f64, f64::max);
    let rows: Vec<usize> = far.iter().map(|(r, _)| *r).collect();
    let o = frame.origin();
    let msg = format!(
        "{} row(s) lie beyond the local frame's limit of {:.0} km from the origin {},{} ({origin_source}), up to {}: rows {}",
        far.len(),
        limit / 1000.0,
        o.lat_deg,
        o.lon_deg,
        lob_scenario::geo::km(worst),
        log::compact_rows(&rows)
    );
    if a.allow_far_origin {
        warnings.push(format!(
            "{msg}; distances and bearings there are distorted (--allow-far-origin)"
        ));
        Ok(())
    } else {
        Err(CliError::Usage(format!(
            "{msg}. Check --origin (LAT,LON order) or split the log; --allow-far-origin accepts the distortion"
        )))
    }
}

fn xy(p: Point) -> [f64; 2] {
    [p.x, p.y]
}

/// Replays a parsed log.
pub fn replay(a: &ReplayArgs, name: &str, log: &log::Log) -> Result<ReplayReport, CliError> {
    if let Some(e) = a.epsilon_deg {
        if !(e > 0.0 && e < 90.0) {
            return Err(CliError::Usage(format!(
                "--epsilon-deg {e} is out of range: must satisfy 0 < ε < 90"
            )));
        }
    }
    if !(a.near_field_m >= 0.0) {
        return Err(CliError::Usage("--near-field-m must be ≥ 0".to_string()));
    }
    let (origin, origin_source) = match &a.origin {
        Some(s) => (parse_origin(s)?, "--origin"),
        None => {
            let r = &log.rows[0];
            (
                LatLonDeg {
                    lat_deg: r.lat,
                    lon_deg: r.lon,
                },
                "first_row",
            )
        }
    };
    let frame = GeoFrame::try_new(origin).map_err(|e| {
        CliError::Usage(format!(
            "origin {},{} ({origin_source}) cannot anchor a local frame: {e}",
            origin.lat_deg, origin.lon_deg
        ))
    })?;
    let mut warnings = Vec::new();
    check_frame(a, &frame, log, origin_source, &mut warnings)?;
    let mut per_target: BTreeMap<&str, usize> = BTreeMap::new();
    for r in &log.rows {
        let n = per_target
            .entry(r.target.as_deref().unwrap_or("T1"))
            .or_default();
        *n += 1;
        if *n > HISTORY {
            return Err(CliError::Limit(format!(
                "target `{}` has more than {HISTORY} rows (row {} is the first beyond): the limit of rows per target; split the log",
                crate::console::printable(r.target.as_deref().unwrap_or("T1")),
                r.row
            )));
        }
    }
    let method = a.ellipse;
    let policy = match a.policy {
        OnInconsistent::Drop | OnInconsistent::DropLp if !(1..=2).contains(&a.max_drops) => {
            return Err(CliError::Usage(format!(
                "--max-drops {} is out of range: must be 1 or 2",
                a.max_drops
            )))
        }
        OnInconsistent::Drop => Policy::DropOffending {
            max_drops: a.max_drops,
        },
        OnInconsistent::DropLp => Policy::DropOffendingLp {
            max_drops: a.max_drops,
        },
        OnInconsistent::Inflate => {
            if !(a.inflate_factor.is_finite() && a.inflate_factor > 1.0) {
                return Err(CliError::Usage(format!(
                    "--inflate-factor {} is out of range: must be > 1",
                    a.inflate_factor
                )));
            }
            if !(a.inflate_max_deg > 0.0 && a.inflate_max_deg < 90.0) {
                return Err(CliError::Usage(format!(
                    "--inflate-max-deg {} is out of range: must satisfy 0 < cap < 90",
                    a.inflate_max_deg
                )));
            }
            Policy::InflateEpsilon {
                factor: a.inflate_factor,
                max_deg: a.inflate_max_deg,
            }
        }
        OnInconsistent::Stop => Policy::Stop,
    };
    let mut not_processed: BTreeMap<String, Vec<usize>> = BTreeMap::new();
    let mut states: BTreeMap<String, TargetState> = BTreeMap::new();
    let mut rows: Vec<RowReport> = Vec::with_capacity(log.rows.len());
    let mut stopped = false;
    for r in &log.rows {
        let eps_deg = match r.epsilon_deg.or(a.epsilon_deg) {
            Some(e) => e,
            None => {
                return Err(CliError::Usage(format!(
                    "row {} has no epsilon_deg column value and --epsilon-deg was not given",
                    r.row
                )))
            }
        };
        let target = r.target.clone().unwrap_or_else(|| "T1".to_string());
        let at = LatLonDeg {
            lat_deg: r.lat,
            lon_deg: r.lon,
        };
        let p = frame.to_local(at);
        let azimuth = match a.bearing_convention {
            BearingConvention::Azimuth => r.bearing_deg,
            BearingConvention::Math => 90.0 - r.bearing_deg,
        };
        let beta = frame.azimuth_to_local_bearing_deg(at, azimuth);
        let heading_local_deg = r.heading_deg.map(|h| {
            let az = match a.bearing_convention {
                BearingConvention::Azimuth => h,
                BearingConvention::Math => 90.0 - h,
            };
            frame.azimuth_to_local_bearing_deg(at, az)
        });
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
                let region = Region::new(&area).map_err(|e| CliError::Internal(e.to_string()))?;
                states.entry(target.clone()).or_insert(TargetState {
                    region: Box::new(region),
                    lobs: Vec::new(),
                    seq_rows: Vec::new(),
                    last: None,
                })
            }
        };
        let row_index = rows.len();
        let decided = classify(a, r, p, beta, state, &mut row);
        if decided {
            fill_estimate(&frame, method, state, &mut row);
            rows.push(row);
            continue;
        }
        let sigma_deg = r.sigma_deg.unwrap_or(eps_deg / 3.0);
        let lob = HalfWidth::from_deg(eps_deg).and_then(|hw| {
            Lob::with_sigma(
                Point::new(p[0], p[1]),
                Angle::from_deg(beta),
                hw,
                sigma_deg.to_radians(),
            )
        });
        let lob = match lob {
            Ok(l) => l,
            Err(e) => {
                row.status = "invalid".to_string();
                row.note = Some(e.to_string());
                rows.push(row);
                continue;
            }
        };
        let weight = r.confidence.map_or(1.0, |c| (c / FULL_CONFIDENCE).min(1.0));
        row.weight = weight;
        state.last = Some((Point::new(p[0], p[1]), beta, r.time.unwrap_or(f64::NAN)));
        match state.region.add(&lob, policy) {
            Ok(AddReport::Accepted { .. }) => {
                state.seq_rows.push(row_index);
                state.lobs.push((row_index, lob, weight, true));
            }
            Ok(AddReport::Rejected { conflict, .. }) => {
                state.seq_rows.push(row_index);
                state.lobs.push((row_index, lob, weight, false));
                row.status = "inconsistent".to_string();
                row.weight = 0.0;
                let with: Vec<String> = conflict
                    .earlier_lobs()
                    .as_slice()
                    .iter()
                    .filter_map(|s| state.seq_rows.get(*s as usize))
                    .map(|ri| {
                        rows.get(*ri)
                            .map_or(String::new(), |rr: &RowReport| rr.row.to_string())
                    })
                    .collect();
                row.note = Some(format!(
                    "would empty the region (conflicts with rows {}); refused, region kept as before{}",
                    with.join(", "),
                    if matches!(a.policy, OnInconsistent::Stop) { "; replay stopped" } else { "" }
                ));
                if matches!(a.policy, OnInconsistent::Stop) {
                    stopped = true;
                }
            }
            Ok(AddReport::Recovered {
                conflict, recovery, ..
            }) => {
                state.seq_rows.push(row_index);
                state.lobs.push((row_index, lob, weight, true));
                let with: Vec<usize> = conflict
                    .earlier_lobs()
                    .as_slice()
                    .iter()
                    .filter_map(|s| state.seq_rows.get(*s as usize).copied())
                    .collect();
                if let Recovery::Dropped { lobs, .. } = recovery {
                    for s in lobs.as_slice() {
                        let Some(&ri) = state.seq_rows.get(*s as usize) else {
                            continue;
                        };
                        if let Some(l) = state.lobs.iter_mut().find(|l| l.0 == ri) {
                            l.3 = false;
                        }
                        let conflict_rows: Vec<String> = std::iter::once(row_index)
                            .chain(with.iter().copied())
                            .filter(|x| *x != ri)
                            .map(|x| {
                                if x == row_index {
                                    r.row.to_string()
                                } else {
                                    rows.get(x).map_or(String::new(), |rr| rr.row.to_string())
                                }
                            })
                            .collect();
                        let note = format!(
                            "inconsistent with rows {}: dropped from the region (minimal violation), the rest stays consistent",
                            conflict_rows.join(", ")
                        );
                        if ri == row_index {
                            row.status = "inconsistent".to_string();
                            row.weight = 0.0;
                            row.note = Some(note);
                        } else if let Some(earlier) = rows.get_mut(ri) {
                            earlier.status = "inconsistent".to_string();
                            earlier.weight = 0.0;
                            earlier.note = Some(format!("{note} (found at row {})", r.row));
                        }
                    }
                } else if let Recovery::Inflated {
                    lobs,
                    max_half_width,
                    ..
                } = recovery
                {
                    let widened: Vec<String> = lobs
                        .as_slice()
                        .iter()
                        .filter_map(|s| state.seq_rows.get(*s as usize).copied())
                        .map(|ri| {
                            if ri == row_index {
                                r.row.to_string()
                            } else {
                                rows.get(ri).map_or(String::new(), |rr| rr.row.to_string())
                            }
                        })
                        .collect();
                    row.status = "inconsistent".to_string();
                    row.note = Some(format!(
                        "inconsistent with rows {}: recovered by widening ε of rows {} to at most {:.2}°; used",
                        with.iter()
                            .filter_map(|ri| rows.get(*ri).map(|rr| rr.row.to_string()))
                            .collect::<Vec<_>>()
                            .join(", "),
                        widened.join(", "),
                        max_half_width.deg()
                    ));
                } else {
                    row.status = "inconsistent".to_string();
                    row.note = Some("inconsistent; recovered by the integrity policy".to_string());
                }
            }
            Ok(_) => {}
            Err(e) => {
                row.status = "not_processed".to_string();
                row.weight = 0.0;
                row.note = Some(format!("integrity: {e}"));
                not_processed.entry(e.to_string()).or_default().push(r.row);
            }
        }
        fill_estimate(&frame, method, state, &mut row);
        rows.push(row);
    }
    let mut targets: Vec<FinalReport> = states
        .iter()
        .map(|(name, st)| final_of(&frame, method, name, st))
        .collect();
    targets.sort_by(|x, y| x.target.cmp(&y.target));
    let final_ = targets
        .iter()
        .max_by(|x, y| {
            let a = x.semi_major.unwrap_or(f64::INFINITY);
            let b = y.semi_major.unwrap_or(f64::INFINITY);
            a.total_cmp(&b)
        })
        .cloned()
        .ok_or_else(|| CliError::Internal("no target".to_string()))?;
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
            log::compact_rows(at)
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
            a.near_field_m,
            log::compact_rows(&near_field)
        ));
    }
    if !low_confidence.is_empty() {
        warnings.push(format!(
            "{} low-confidence LOB(s) (confidence < {}) dropped: rows {}",
            low_confidence.len(),
            a.min_confidence,
            log::compact_rows(&low_confidence)
        ));
    }
    if rows
        .iter()
        .any(|r| r.status == "ok" && r.weight < 1.0 && r.weight > 0.0)
    {
        warnings.push(format!("LOBs with confidence below {FULL_CONFIDENCE} are down-weighted in the point estimate (weight = confidence/{FULL_CONFIDENCE})"));
    }
    if !duplicate.is_empty() {
        warnings.push(format!("{} duplicate row(s) (same position, bearing and time as the previous row) ignored: rows {}", duplicate.len(), log::compact_rows(&duplicate)));
    }
    if !inconsistent.is_empty() {
        warnings.push(format!(
            "{} inconsistent LOB(s) flagged (SPEC §6): rows {}",
            inconsistent.len(),
            log::compact_rows(&inconsistent)
        ));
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
        bearing_convention: match a.bearing_convention {
            BearingConvention::Azimuth => "azimuth",
            BearingConvention::Math => "math",
        }
        .to_string(),
        ellipse: format!("{method:?}").to_ascii_lowercase(),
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

/// Decides rows that are not added to the region; returns true when decided.
fn classify(
    a: &ReplayArgs,
    r: &LogRow,
    p: [f64; 2],
    beta: f64,
    state: &TargetState,
    row: &mut RowReport,
) -> bool {
    if let Some(c) = r.confidence {
        if c < a.min_confidence {
            row.status = "low_confidence".to_string();
            row.note = Some(format!("confidence {c} < {}: dropped", a.min_confidence));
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
    if a.near_field_m > 0.0 && state.region.region().is_bounded() {
        if let Some(e) = ple(&state.lobs) {
            let d = (e.x - p[0]).hypot(e.y - p[1]);
            if d < a.near_field_m {
                row.status = "near_field".to_string();
                row.note = Some(format!("{d:.1} m from the current estimate (< {} m): the bearing is unreliable this close; dropped", a.near_field_m));
                return true;
            }
        }
    }
    false
}

fn fill_estimate(
    frame: &GeoFrame,
    method: EllipseMethod,
    state: &TargetState,
    row: &mut RowReport,
) {
    let region = state.region.region();
    row.bounded = region.is_bounded();
    if let Some(e) = ple(&state.lobs) {
        row.estimate = Some(xy(e));
        let ll = frame.to_latlon(xy(e));
        row.estimate_latlon = Some([ll.lat_deg, ll.lon_deg]);
    }
    if row.bounded {
        row.semi_major = ellipse_of(method, region.vertices())
            .ok()
            .map(|el| el.semi_major_m);
    }
    if row.status == "ok" && !row.bounded {
        row.status = "unbounded".to_string();
        row.note = Some("used; the region is not bounded yet".to_string());
    }
}

fn final_of(frame: &GeoFrame, method: EllipseMethod, name: &str, st: &TargetState) -> FinalReport {
    let region = st.region.region();
    let bounded = region.is_bounded();
    let ellipse = if bounded {
        ellipse_of(method, region.vertices()).ok()
    } else {
        None
    };
    let estimate = ple(&st.lobs).map(xy);
    let verts: Vec<[f64; 2]> = region.vertices().iter().map(|v| xy(*v)).collect();
    FinalReport {
        target: name.to_string(),
        lobs_used: st.lobs.iter().filter(|l| l.3).count(),
        estimate,
        estimate_latlon: estimate.map(|e| {
            let ll = frame.to_latlon(e);
            [ll.lat_deg, ll.lon_deg]
        }),
        semi_major: ellipse.map(|e| e.semi_major_m),
        semi_minor: ellipse.map(|e| e.semi_minor_m),
        orientation_deg: ellipse.map(|e| e.orientation.deg()),
        ellipse_center: ellipse.map(|e| xy(e.center)),
        bounded,
        region_latlon: verts
            .iter()
            .map(|v| {
                let ll = frame.to_latlon(*v);
                [ll.lat_deg, ll.lon_deg]
            })
            .collect(),
        region: verts,
    }
}

fn text(r: &ReplayReport) -> String {
    let mut o = String::new();
    let opt = |v: Option<f64>| v.map_or("-".to_string(), |x| format!("{x:.2}"));
    let _ = writeln!(
        o,
        "lob-cli replay — {} ({} format, {} bearings, {} rows)",
        r.log,
        r.format,
        r.bearing_convention,
        r.rows.len()
    );
    let _ = writeln!(
        o,
        "origin {:.7}°, {:.7}° ({})",
        r.origin[0], r.origin[1], r.origin_source
    );
    for t in &r.targets {
        let _ = writeln!(
            o,
            "target {}: {} LOBs used; estimate {} ; semi-major {} m ({} ellipse){}",
            t.target,
            t.lobs_used,
            t.estimate_latlon
                .map_or("-".to_string(), |e| format!("{:.7}°, {:.7}°", e[0], e[1])),
            opt(t.semi_major),
            r.ellipse,
            if t.bounded {
                ""
            } else {
                " — region NOT bounded yet"
            }
        );
        if let Some(e) = t.estimate {
            let _ = writeln!(o, "          local ({:.1}, {:.1}) m", e[0], e[1]);
        }
    }
    let _ = writeln!(
        o,
        "inconsistent rows: {}",
        if r.inconsistent.is_empty() {
            "none".to_string()
        } else {
            log::compact_rows(&r.inconsistent)
        }
    );
    for w in &r.warnings {
        let _ = writeln!(o, "warning: {w}");
    }
    let _ = writeln!(
        o,
        "\n  row  target        x_m        y_m  bearing°  semi-major_m  status"
    );
    for row in &r.rows {
        let _ = writeln!(
            o,
            "{:>5}  {:<8} {:>10.1} {:>10.1} {:>9.2} {:>13}  {}{}",
            row.row,
            row.target,
            row.position[0],
            row.position[1],
            row.bearing_local_deg,
            opt(row.semi_major),
            row.status,
            row.note
                .as_ref()
                .filter(|_| row.status != "unbounded")
                .map_or(String::new(), |n| format!(" — {n}"))
        );
    }
    o
}

/// The command.
pub fn run(a: &ReplayArgs) -> Result<(), CliError> {
    let log = log::load(&a.log)?;
    let name = a.log.display().to_string();
    let report = replay(a, &name, &log)?;
    let written = match &a.out {
        Some(dir) => {
            output::write_run_outputs(&super::replay_run::run_report(&report), dir, a.force)?
        }
        None => Vec::new(),
    };
    match a.format {
        Format::Json => crate::console::outln(
            &serde_json::to_string_pretty(&report)
                .map_err(|e| CliError::Internal(e.to_string()))?,
        )?,
        Format::Text => {
            let mut t = text(&report);
            if !written.is_empty() {
                t.push_str("\nwrote:\n");
                for p in &written {
                    t.push_str(&format!("  {}\n", p.display()));
                }
            }
            crate::console::out_text(&t)?;
        }
    }
    if report.stopped {
        let at = report.inconsistent.first().copied().unwrap_or(0);
        return Err(CliError::Inconsistent(format!(
            "replay stopped at inconsistent row {at} (--policy stop)"
        )));
    }
    Ok(())
}

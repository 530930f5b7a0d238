//! [`ReplayEngine`]: replay as a push engine. Rows go in one at a time
//! ([`ReplayEngine::push`]), each answered with its [`RowReport`] and the earlier rows whose
//! status it changed; [`ReplayEngine::finish`] gives the [`ReplayReport`] that
//! [`replay()`](super::replay) gives for the same rows. A live source pushes rows as the
//! receiver sends them; nothing needs the whole log first.
//!
//! ```
//! use lob_io::log::LogRow;
//! use lob_io::replay::{FrameAnchor, ReplayEngine};
//! use lob_io::{ReplayOptions, RowStatus};
//! let options = ReplayOptions { epsilon_deg: Some(3.0), ..ReplayOptions::default() };
//! // No origin: the frame is anchored at the first row pushed.
//! let mut engine = ReplayEngine::new(&options, FrameAnchor::FirstRow)?;
//! for (i, (lat, lon, az)) in [(47.0, 8.0, 34.3), (47.0, 8.02, 325.7), (47.02, 8.01, 180.0)]
//!     .into_iter()
//!     .enumerate()
//! {
//!     let out = engine.push(&LogRow::new(i + 1, lat, lon, az))?;
//!     assert_eq!(out.row.row, i + 1);
//!     assert!(out.changed.is_empty());
//! }
//! let report = engine.finish()?;
//! assert_eq!(report.origin_source, "first_row");
//! assert_eq!(report.rows[2].status, RowStatus::Ok);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

use super::row::{
    apply_outcome, classify, fill_estimate, position_sigma_m, row_report, TargetState, AFTER_STOP,
};
use super::summary::{summarize, SummaryInput};
use super::{ReplayTrack, DEFAULT_TARGET, FULL_CONFIDENCE, HISTORY, SEARCH_HALF_SIDE_M};
use crate::log::{compact_rows, LogFormat, LogRow, LogWarning};
use crate::options::{frame_at, ReplayError, ReplayOptions, MAX_POSITION_SIGMA_M};
use crate::report::{ReplayReport, RowReport, RowStatus};
use lob_core::angle::{Angle, HalfWidth};
use lob_core::frame::Point;
use lob_core::geodesy::MAX_ORIGIN_DISTANCE_M;
use lob_core::geodesy::{GeoFrame, LatLon};
use lob_core::geometry::SearchArea;
use lob_core::track::{Observation, TrackConfig};
use std::collections::BTreeMap;

/// How far a row beyond the frame's limit may land from itself when its local position is
/// mapped back to lat/lon, m (farther: refused, even with
/// [`ReplayOptions::allow_far_origin`]).
pub const ROUND_TRIP_TOLERANCE_M: f64 = 1.0;

/// The report's `origin_source` of a frame anchored at the first row.
pub const FIRST_ROW: &str = "first_row";
/// The mean Earth radius of the distortion estimate, m.
const EARTH_RADIUS_M: f64 = 6_371_000.0;
/// The report's `origin_source` of [`ReplayOptions::origin`].
pub const ORIGIN_OPTION: &str = "--origin";

/// Where the local frame of a replay is anchored.
#[derive(Debug, Clone, PartialEq)]
pub enum FrameAnchor {
    /// At `origin`; `source` is the report's `origin_source` (`--origin`, or what a live
    /// loop calls it: `scenario`, `home`).
    At {
        /// The origin.
        origin: LatLon,
        /// What the report calls it.
        source: String,
    },
    /// At the first row pushed (`first_row`).
    FirstRow,
}

impl FrameAnchor {
    /// [`ReplayOptions::origin`] (`--origin`) when given, else the first row.
    #[must_use]
    pub fn of_options(o: &ReplayOptions) -> Self {
        match o.origin {
            Some(origin) => FrameAnchor::At {
                origin,
                source: ORIGIN_OPTION.to_string(),
            },
            None => FrameAnchor::FirstRow,
        }
    }
}

/// What happened to one pushed row.
#[derive(Debug, Clone, PartialEq)]
pub struct PushOutcome {
    /// The row's report: its status and note, its target's estimate after the row.
    pub row: RowReport,
    /// Earlier rows whose status this row changed, as they are now (an integrity recovery
    /// that dropped an earlier LOB flags that row `inconsistent`).
    pub changed: Vec<RowReport>,
    /// Has the replay stopped (policy `stop` at an inconsistent LOB)? Every later row is
    /// `not_processed`.
    pub stopped: bool,
}

/// Replay as a push engine (see the [module](self) docs).
pub struct ReplayEngine {
    options: ReplayOptions,
    config: TrackConfig,
    name: String,
    format: LogFormat,
    ignored_columns: Vec<String>,
    /// The log reader's remarks on the source (first among the report's warnings).
    log_warnings: Vec<LogWarning>,
    /// The frame and what the report calls its origin; `None` until the first row when
    /// anchored at it.
    frame: Option<(GeoFrame, String)>,
    states: BTreeMap<String, TargetState>,
    rows: Vec<RowReport>,
    /// Rows the track could not take, by cause (one warning line per cause).
    not_processed: BTreeMap<String, Vec<usize>>,
    /// Rows replayed per target label.
    rows_of: BTreeMap<String, usize>,
    /// Rows beyond [`MAX_ORIGIN_DISTANCE_M`] and their distances, m.
    far: Vec<(usize, f64)>,
    /// Rows without a target label (replayed as [`DEFAULT_TARGET`]).
    unlabelled: Vec<usize>,
    /// The first row labelled [`DEFAULT_TARGET`] explicitly.
    default_labelled: Option<usize>,
    /// Did a row carry an `hdop` that no UERE turned into σ_pos?
    hdop_unused: bool,
    stopped: bool,
}

impl ReplayEngine {
    /// An engine with validated `options` and its frame at `anchor` (at a given origin now,
    /// or at the first row pushed). Errors: an option out of range, an origin that cannot
    /// anchor a frame.
    pub fn new(options: &ReplayOptions, anchor: FrameAnchor) -> Result<Self, ReplayError> {
        options.validate()?;
        let frame = match anchor {
            FrameAnchor::At { origin, source } => Some((frame_at(origin, &source)?, source)),
            FrameAnchor::FirstRow => None,
        };
        Ok(ReplayEngine {
            options: *options,
            config: TrackConfig {
                policy: options.policy,
                estimator: options.estimator,
                ellipse: options.ellipse,
                position_sigma_k: options.position_sigma_k,
                ..TrackConfig::default()
            },
            name: String::new(),
            format: LogFormat::Generic,
            ignored_columns: Vec::new(),
            log_warnings: Vec::new(),
            frame,
            states: BTreeMap::new(),
            rows: Vec::new(),
            not_processed: BTreeMap::new(),
            rows_of: BTreeMap::new(),
            far: Vec::new(),
            unlabelled: Vec::new(),
            default_labelled: None,
            hdop_unused: false,
            stopped: false,
        })
    }

    /// What the report calls the source (`log`: a path, `<dataframe>`, a receiver URL) and
    /// its format.
    #[must_use]
    pub fn with_source(mut self, name: &str, format: LogFormat) -> Self {
        self.name = name.to_string();
        self.format = format;
        self
    }

    /// The source's columns that are not lob columns and were not read (one warning).
    #[must_use]
    pub fn with_ignored_columns(mut self, columns: Vec<String>) -> Self {
        self.ignored_columns = columns;
        self
    }

    /// The log reader's remarks on the source ([`Log::warnings`](crate::log::Log::warnings),
    /// e.g. times read as UTC): the report's warnings start with them, in their words.
    #[must_use]
    pub fn with_log_warnings(mut self, warnings: Vec<LogWarning>) -> Self {
        self.log_warnings = warnings;
        self
    }

    /// Gathers the log reader's remarks on a pushed row (see
    /// [`from_record`](crate::log::from_record)) into the report's, one per column with the
    /// count and the first row. Returns the ones that were new (a front end shows those now).
    pub fn note_log_warnings(&mut self, warnings: Vec<LogWarning>) -> Vec<LogWarning> {
        let mut new = Vec::new();
        for w in warnings {
            if LogWarning::gather(&mut self.log_warnings, w.clone()) {
                new.push(w);
            }
        }
        new
    }

    /// The options in use.
    #[must_use]
    pub fn options(&self) -> &ReplayOptions {
        &self.options
    }

    /// The local frame and what the report calls its origin (`None` before the first row
    /// when anchored at it).
    #[must_use]
    pub fn frame(&self) -> Option<(&GeoFrame, &str)> {
        self.frame.as_ref().map(|(f, s)| (f, s.as_str()))
    }

    /// Every row pushed so far, in order, with its current status.
    #[must_use]
    pub fn rows(&self) -> &[RowReport] {
        &self.rows
    }

    /// The track of a target label (`None` before its first row).
    #[must_use]
    pub fn track(&self, target: &str) -> Option<&ReplayTrack> {
        self.states.get(target).map(|s| &*s.track)
    }

    /// Has an inconsistent LOB stopped the replay (policy `stop`)?
    #[must_use]
    pub fn is_stopped(&self) -> bool {
        self.stopped
    }

    /// The frame, anchored at `r` when it is the first row and no origin was given.
    fn frame_for(&mut self, r: &LogRow) -> Result<GeoFrame, ReplayError> {
        if let Some((f, _)) = &self.frame {
            return Ok(*f);
        }
        let origin = LatLon {
            lat_deg: r.lat,
            lon_deg: r.lon,
        };
        let f = frame_at(origin, FIRST_ROW)?;
        self.frame = Some((f, FIRST_ROW.to_string()));
        Ok(f)
    }

    /// The one-line summary of rows beyond the frame's limit.
    fn far_summary(&self, far: &[(usize, f64)]) -> String {
        let worst = far.iter().map(|(_, d)| *d).fold(0.0f64, f64::max);
        let rows: Vec<usize> = far.iter().map(|(r, _)| *r).collect();
        let (origin, source) = self.frame.as_ref().map_or(
            (
                LatLon {
                    lat_deg: f64::NAN,
                    lon_deg: f64::NAN,
                },
                "",
            ),
            |(f, s)| (f.origin(), s.as_str()),
        );
        format!(
            "{} row(s) lie beyond the local frame's limit of {:.0} km from the origin {},{} ({source}), up to {}: rows {}",
            far.len(),
            MAX_ORIGIN_DISTANCE_M / 1000.0,
            origin.lat_deg,
            origin.lon_deg,
            lob_core::geodesy::Km(worst),
            compact_rows(&rows)
        )
    }

    /// Every row pushed so far that lies beyond the frame's limit
    /// ([`MAX_ORIGIN_DISTANCE_M`]), as one [`ReplayError::FarFromOrigin`] naming them all;
    /// `None` when there is none or [`ReplayOptions::allow_far_origin`] accepts them.
    #[must_use]
    pub fn far_from_origin_error(&self) -> Option<ReplayError> {
        (!self.far.is_empty() && !self.options.allow_far_origin).then(|| {
            ReplayError::FarFromOrigin {
                summary: self.far_summary(&self.far),
            }
        })
    }

    /// Checks that do not need the track: the frame's limit, the rows per target, ε. An
    /// error leaves the engine as it was, except that a far row is remembered for
    /// [`ReplayEngine::far_from_origin_error`].
    fn precheck(&mut self, r: &LogRow, frame: &GeoFrame, target: &str) -> Result<f64, ReplayError> {
        let d = frame.distance_m(LatLon {
            lat_deg: r.lat,
            lon_deg: r.lon,
        });
        // Every row must lie within the frame's limit: farther (an `--origin` with lat/lon
        // swapped, a log spanning continents) the tangent plane distorts the geometry.
        if !(d <= MAX_ORIGIN_DISTANCE_M) {
            if !self.options.allow_far_origin {
                self.far.push((r.row, d));
                return Err(ReplayError::FarFromOrigin {
                    summary: self.far_summary(&[(r.row, d)]),
                });
            }
            // Accepted with its distortion stated, but never mapped to a wrong place: the
            // tangent plane folds back beyond 90° of arc (near the antipode a row lands
            // ~40 km from the origin), so a row whose local position does not map back to
            // it is refused even with --allow-far-origin.
            let at = LatLon {
                lat_deg: r.lat,
                lon_deg: r.lon,
            };
            let back = frame.to_latlon(frame.to_local(at));
            let miss_m = GeoFrame::new(at).distance_m(back);
            if !(miss_m <= ROUND_TRIP_TOLERANCE_M) {
                return Err(ReplayError::Row {
                    row: r.row,
                    message: format!(
                        "it lies {} from the origin {},{}, where the local frame cannot place it (its local position maps back {} away); --allow-far-origin accepts distortion, not a wrong place: give an --origin near the log",
                        lob_core::geodesy::Km(d),
                        frame.origin().lat_deg,
                        frame.origin().lon_deg,
                        lob_core::geodesy::Km(miss_m)
                    ),
                });
            }
            self.far.push((r.row, d));
        }
        // The rows of each target must fit its track's history: an error at the first row
        // beyond, never rows quietly left out.
        if self.rows_of.get(target).copied().unwrap_or(0) >= HISTORY {
            return Err(ReplayError::Limit(format!(
                "target `{target}` has more than {HISTORY} rows (row {} is the first beyond): the limit of rows per target; split the log",
                r.row
            )));
        }
        let eps = r
            .epsilon_deg
            .or(self.options.epsilon_deg)
            .ok_or(ReplayError::MissingEpsilon { row: r.row })?;
        let sigma = position_sigma_m(&self.options, r);
        if !(sigma <= MAX_POSITION_SIGMA_M) {
            return Err(ReplayError::Row {
                row: r.row,
                message: format!(
                    "σ_pos = {} m (position_sigma_m, or hdop × --uere-m) is out of range [0, {MAX_POSITION_SIGMA_M}] m",
                    crate::options::number_text(sigma)
                ),
            });
        }
        self.check_label(r)?;
        match r.target.as_deref() {
            None => self.unlabelled.push(r.row),
            Some(DEFAULT_TARGET) => {
                self.default_labelled.get_or_insert(r.row);
            }
            Some(_) => {}
        }
        Ok(eps)
    }

    /// Rows without a label are replayed as [`DEFAULT_TARGET`]; a row labelled so
    /// explicitly beside unlabelled rows would merge two emitters into one, silently: an
    /// error naming both rows.
    fn check_label(&self, r: &LogRow) -> Result<(), ReplayError> {
        let clash = match r.target.as_deref() {
            None => self.default_labelled.map(|at| (r.row, at)),
            Some(DEFAULT_TARGET) => self.unlabelled.first().map(|&at| (at, r.row)),
            Some(_) => None,
        };
        match clash {
            Some((unlabelled, labelled)) => Err(ReplayError::Row {
                row: r.row,
                message: format!(
                    "row {unlabelled} has no target label and row {labelled} is labelled `{DEFAULT_TARGET}`, the name unlabelled rows are given: they would merge into one emitter; label every row (or use another label than `{DEFAULT_TARGET}`)"
                ),
            }),
            None => Ok(()),
        }
    }

    /// Replays one row. `Ok`: the row's report and the earlier rows it changed. `Err`: the
    /// row is refused and the engine is as before (a row beyond the frame's limit without
    /// [`ReplayOptions::allow_far_origin`]: [`ReplayError::FarFromOrigin`]; more rows of
    /// one target than [`HISTORY`]: [`ReplayError::Limit`]; no ε:
    /// [`ReplayError::MissingEpsilon`]; a first row that cannot anchor the frame:
    /// [`ReplayError::UnusableOrigin`], and the next row is tried as the origin).
    pub fn push(&mut self, r: &LogRow) -> Result<PushOutcome, ReplayError> {
        let frame = self.frame_for(r)?;
        let target = r
            .target
            .clone()
            .unwrap_or_else(|| DEFAULT_TARGET.to_string());
        let eps_deg = self.precheck(r, &frame, &target)?;
        let o = self.options;
        if o.uere_m.is_none() && r.hdop.is_some() && r.position_sigma_m.is_none() {
            self.hdop_unused = true;
        }
        let mut row = row_report(&o, &frame, r, target.clone(), eps_deg);
        if self.stopped {
            row.status = RowStatus::NotProcessed;
            row.note = Some(AFTER_STOP.to_string());
            return Ok(self.record(row, Vec::new()));
        }
        if !self.states.contains_key(&target) {
            let area = SearchArea::square(
                Point::new(row.position[0], row.position[1]),
                SEARCH_HALF_SIDE_M,
            );
            let track = ReplayTrack::new(&area, self.config)
                .map_err(|e| ReplayError::Internal(e.to_string()))?;
            self.states.insert(
                target.clone(),
                TargetState {
                    track: Box::new(track),
                    last: None,
                },
            );
        }
        let Some(state) = self.states.get_mut(&target) else {
            return Err(ReplayError::Internal(format!("no track for `{target}`")));
        };
        // The LOB id is the row's index in `rows`.
        let id = u32::try_from(self.rows.len()).unwrap_or(u32::MAX);
        let (p, beta) = (row.position, row.bearing_local_deg);
        if classify(&o, r, p, beta, state, &mut row) {
            fill_estimate(&frame, state, &mut row);
            return Ok(self.record(row, Vec::new()));
        }
        let Ok(half_width) = HalfWidth::from_deg(eps_deg) else {
            row.status = RowStatus::Invalid;
            row.note = Some(format!("ε = {eps_deg}° is out of range (0, 90)"));
            return Ok(self.record(row, Vec::new()));
        };
        let sigma_rad = r.sigma_deg.map_or(half_width.rad() / 3.0, f64::to_radians);
        let weight = r
            .confidence
            .map_or(1.0, |c| (c / FULL_CONFIDENCE).clamp(f64::MIN_POSITIVE, 1.0));
        let obs = Observation::new(
            id,
            Point::new(p[0], p[1]),
            Angle::from_deg(beta),
            half_width,
        )
        .with_time_s(r.time.unwrap_or(0.0))
        .with_sigma_rad(sigma_rad)
        .with_weight(weight)
        .with_position_sigma_m(row.position_sigma_m);
        state.last = Some((Point::new(p[0], p[1]), beta, r.time.unwrap_or(f64::NAN)));
        row.weight = weight;
        let mut changed = Vec::new();
        match state.track.add(&obs) {
            Ok(outcome) => {
                let (stop, earlier) = apply_outcome(
                    &outcome,
                    o.policy,
                    &mut row,
                    &mut self.rows,
                    &mut self.not_processed,
                );
                self.stopped |= stop;
                changed = earlier;
            }
            Err(e) => {
                row.status = RowStatus::NotProcessed;
                row.weight = 0.0;
                row.note = Some(format!("integrity: {e}"));
                self.not_processed
                    .entry(e.to_string())
                    .or_default()
                    .push(r.row);
            }
        }
        fill_estimate(&frame, state, &mut row);
        let changed = changed
            .into_iter()
            .filter_map(|i| self.rows.get(i).cloned())
            .collect();
        Ok(self.record(row, changed))
    }

    fn record(&mut self, row: RowReport, changed: Vec<RowReport>) -> PushOutcome {
        *self.rows_of.entry(row.target.clone()).or_default() += 1;
        self.rows.push(row.clone());
        PushOutcome {
            row,
            changed,
            stopped: self.stopped,
        }
    }

    /// The report of the rows so far (what [`ReplayEngine::finish`] would return now).
    pub fn report(&self) -> Result<ReplayReport, ReplayError> {
        let Some((frame, source)) = &self.frame else {
            return Err(ReplayError::Empty);
        };
        if self.rows.is_empty() {
            return Err(ReplayError::Empty);
        }
        let mut warnings: Vec<String> = self.log_warnings.iter().map(ToString::to_string).collect();
        if !self.far.is_empty() {
            // The orthographic tangent plane shrinks radial distances by cos c at an arc c
            // from the origin (chord d = 2R sin(c/2)).
            let worst = self.far.iter().map(|(_, d)| *d).fold(0.0f64, f64::max);
            let arc = 2.0 * (worst / (2.0 * EARTH_RADIUS_M)).min(1.0).asin();
            warnings.push(format!(
                "{}; distances and bearings there are distorted (--allow-far-origin): radial distances up to {:.1} % short, and bearing lines curve away from the true great circles",
                self.far_summary(&self.far),
                100.0 * (1.0 - arc.cos())
            ));
        }
        if !self.unlabelled.is_empty() && self.states.keys().any(|t| t != DEFAULT_TARGET) {
            warnings.push(format!(
                "{} row(s) have no target label: replayed as target `{DEFAULT_TARGET}`: rows {}",
                self.unlabelled.len(),
                compact_rows(&self.unlabelled)
            ));
        }
        summarize(SummaryInput {
            name: &self.name,
            format: self.format,
            options: &self.options,
            frame,
            origin_source: source,
            ignored_columns: &self.ignored_columns,
            hdop_unused: self.hdop_unused,
            states: &self.states,
            rows: &self.rows,
            not_processed: &self.not_processed,
            stopped: self.stopped,
            warnings,
        })
    }

    /// The report: every row in order, the final answer per target, the flagged rows and
    /// the warnings (SPEC §9). [`ReplayError::Empty`] when no row was replayed.
    pub fn finish(self) -> Result<ReplayReport, ReplayError> {
        self.report()
    }
}

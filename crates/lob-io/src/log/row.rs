//! One row of a log ([`LogRow`]) and the range checks every format shares.

use super::problems::Ctx;
use crate::options::MAX_POSITION_SIGMA_M;

/// One row of a log.
#[derive(Debug, Clone, PartialEq)]
pub struct LogRow {
    /// 1-based data row number (header and comments not counted).
    pub row: usize,
    /// 1-based line in the file.
    pub line: usize,
    /// Latitude, degrees.
    pub lat: f64,
    /// Longitude, degrees.
    pub lon: f64,
    /// Bearing as given, degrees (convention per the command line; Kraken rows are
    /// absolute azimuths after adding the heading).
    pub bearing_deg: f64,
    /// Time, s (Kraken: Unix epoch ms / 1000).
    pub time: Option<f64>,
    /// Heading, degrees.
    pub heading_deg: Option<f64>,
    /// ε of this row, degrees.
    pub epsilon_deg: Option<f64>,
    /// σ of this row, degrees.
    pub sigma_deg: Option<f64>,
    /// Target label.
    pub target: Option<String>,
    /// KrakenSDR confidence (0–99).
    pub confidence: Option<f64>,
    /// 1σ error of the sensor position, metres (column `position_sigma_m`).
    pub position_sigma_m: Option<f64>,
    /// Horizontal dilution of precision of the fix (column `hdop`; × UERE gives σ_pos).
    pub hdop: Option<f64>,
    /// Magnetic declination at the row, degrees east of true north (column
    /// `declination_deg`; added to a magnetic bearing).
    pub declination_deg: Option<f64>,
    /// The emitter's surveyed latitude, degrees (column `true_lat`: calibration data, SPEC §12).
    pub true_lat: Option<f64>,
    /// The emitter's surveyed longitude, degrees (column `true_lon`).
    pub true_lon: Option<f64>,
}

impl LogRow {
    /// A row with a position and a bearing and no optional value; `row` is its 1-based
    /// number and also its line (a row that comes from no file).
    #[must_use]
    pub fn new(row: usize, lat: f64, lon: f64, bearing_deg: f64) -> Self {
        LogRow {
            row,
            line: row,
            lat,
            lon,
            bearing_deg,
            time: None,
            heading_deg: None,
            epsilon_deg: None,
            sigma_deg: None,
            target: None,
            confidence: None,
            position_sigma_m: None,
            hdop: None,
            declination_deg: None,
            true_lat: None,
            true_lon: None,
        }
    }
}

/// Range checks shared by every format: each value out of range is a problem at its field
/// (`idx` gives a column name's field index); true when the row is clean.
pub(super) fn check_row(
    ctx: &mut Ctx<'_>,
    r: &LogRow,
    idx: &dyn Fn(&str) -> Option<usize>,
) -> bool {
    let before = ctx.problems.len();
    if !(-90.0..=90.0).contains(&r.lat) {
        ctx.problem(
            r.row,
            r.line,
            idx("lat"),
            format!("latitude {} is out of range [-90, 90]", r.lat),
            "latitude out of range",
        );
    }
    if !(-180.0..=180.0).contains(&r.lon) {
        ctx.problem(
            r.row,
            r.line,
            idx("lon"),
            format!("longitude {} is out of range [-180, 180]", r.lon),
            "longitude out of range",
        );
    }
    if !(-360.0..=360.0).contains(&r.bearing_deg) {
        ctx.problem(
            r.row,
            r.line,
            idx("bearing_deg"),
            format!(
                "bearing_deg = {} is out of range [-360, 360]",
                r.bearing_deg
            ),
            "bearing out of range",
        );
    }
    if let Some(h) = r.heading_deg {
        if !(-360.0..=360.0).contains(&h) {
            ctx.problem(
                r.row,
                r.line,
                idx("heading_deg"),
                format!("heading_deg = {h} is out of range [-360, 360]"),
                "heading out of range",
            );
        }
    }
    if let Some(e) = r.epsilon_deg {
        if !(e > 0.0 && e < 90.0) {
            ctx.problem(
                r.row,
                r.line,
                idx("epsilon_deg"),
                format!("epsilon_deg = {e} is out of range: must satisfy 0 < ε < 90"),
                "ε out of range",
            );
        }
    }
    if let Some(s) = r.sigma_deg {
        if !(s > 0.0 && s < 90.0) {
            ctx.problem(
                r.row,
                r.line,
                idx("sigma_deg"),
                format!("sigma_deg = {s} is out of range (0, 90)"),
                "σ out of range",
            );
        }
    }
    if let Some(s) = r.position_sigma_m {
        if s < 0.0 {
            ctx.problem(
                r.row,
                r.line,
                idx("position_sigma_m"),
                format!("position_sigma_m = {s} must be >= 0"),
                "negative σ_pos",
            );
        } else if s > MAX_POSITION_SIGMA_M {
            ctx.problem(
                r.row,
                r.line,
                idx("position_sigma_m"),
                format!(
                    "position_sigma_m = {} is out of range [0, {MAX_POSITION_SIGMA_M}] m",
                    crate::options::number_text(s)
                ),
                "σ_pos out of range",
            );
        }
    }
    if let Some(h) = r.hdop {
        if h < 0.0 {
            ctx.problem(
                r.row,
                r.line,
                idx("hdop"),
                format!("hdop = {h} must be >= 0"),
                "negative HDOP",
            );
        }
    }
    if let Some(d) = r.declination_deg {
        if !(-180.0..=180.0).contains(&d) {
            ctx.problem(
                r.row,
                r.line,
                idx("declination_deg"),
                format!("declination_deg = {d} is out of range [-180, 180]"),
                "declination out of range",
            );
        }
    }
    if r.true_lat.is_some() != r.true_lon.is_some() {
        ctx.problem(
            r.row,
            r.line,
            idx(if r.true_lat.is_some() {
                "true_lon"
            } else {
                "true_lat"
            }),
            "true_lat and true_lon come together (the emitter's surveyed position)".to_string(),
            "half a truth",
        );
    }
    for (name, value, limit) in [
        ("true_lat", r.true_lat, 90.0),
        ("true_lon", r.true_lon, 180.0),
    ] {
        if let Some(v) = value.filter(|v| !(-limit..=limit).contains(v)) {
            ctx.problem(
                r.row,
                r.line,
                idx(name),
                format!("{name} = {v} is out of range [-{limit}, {limit}]"),
                "truth out of range",
            );
        }
    }
    ctx.problems.len() == before
}

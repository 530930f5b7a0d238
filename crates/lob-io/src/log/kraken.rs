//! KrakenSDR DoA lines (SPEC §11): the CSV line its `DOA_value.html` serves (port 8081) and
//! its logs hold, one reading a line, no header. Fields: epoch ms, DoA (360 − θ: degrees
//! clockwise, relative to the array), confidence (0–99), RSSI dB, frequency Hz, array type
//! (`UCA`, `ULA`, `Custom`), latency ms, station id, latitude, longitude, GPS heading,
//! compass heading, … then the per-degree values.
//!
//! [`parse_line`] reads one line — the one parser of the log reader and of a live
//! receiver — into a [`KrakenLine`] or a [`KrakenLineError`] that names each bad field
//! with its column.
//!
//! ```
//! use lob_io::log::kraken;
//! let k = kraken::parse_line("1700000000123,30,12.5,-20,433920000,UCA,150,st1,47.0,8.0,90,,0", 1)?;
//! assert_eq!(k.epoch_ms, 1_700_000_000_123);
//! assert_eq!(k.azimuth_deg(), 120.0); // DoA 30° relative to the array + heading 90°
//! let e = kraken::parse_line("1700000000123,7230.5,12.5,-20,433920000,UCA,150,st1,47.0,8.0,90,,0", 3)
//!     .unwrap_err();
//! assert_eq!(e.to_string(), "line 3, column 15: `doa_deg` = 7230.5 is out of range [0, 360]");
//! # Ok::<(), kraken::KrakenLineError>(())
//! ```

use super::problems::Ctx;
use super::LogRow;

/// The latest receiver time accepted, epoch ms (9999-12-31T23:59:59.999Z).
pub const MAX_EPOCH_MS: u64 = 253_402_300_799_999;
/// The largest KrakenSDR confidence accepted (it reports 0–99).
pub const MAX_CONFIDENCE: f64 = 100.0;
/// Fields a DoA line has at least (up to the compass heading).
pub const MIN_FIELDS: usize = 12;

/// Field names, by index, as messages name them.
const FIELD_NAMES: [&str; MIN_FIELDS] = [
    "epoch_ms",
    "doa_deg",
    "confidence",
    "rssi_db",
    "frequency_hz",
    "array",
    "latency_ms",
    "station_id",
    "latitude",
    "longitude",
    "gps_heading_deg",
    "compass_heading_deg",
];

/// One KrakenSDR DoA line, range-checked.
#[derive(Debug, Clone, PartialEq)]
pub struct KrakenLine {
    /// 1-based line number (as given to [`parse_line`]).
    pub line: usize,
    /// The receiver's timestamp, Unix epoch milliseconds (field 1).
    pub epoch_ms: u64,
    /// DoA relative to the array, degrees clockwise from the array's 0° (field 2:
    /// KrakenSDR's 360 − θ), in [0, 360].
    pub doa_deg: f64,
    /// Confidence, 0–[`MAX_CONFIDENCE`] (field 3).
    pub confidence: f64,
    /// RSSI, dB (field 4; `None` when not a finite number: lob does not use it).
    pub rssi_db: Option<f64>,
    /// Frequency, Hz (field 5; `None` when not a finite number: lob does not use it).
    pub frequency_hz: Option<f64>,
    /// Array type: `UCA`, `ULA` or `Custom` (field 6).
    pub array: String,
    /// Processing latency, ms (field 7; `None` when not a finite number).
    pub latency_ms: Option<f64>,
    /// Station id (field 8): the receiver, not the emitter.
    pub station_id: String,
    /// Latitude of the receiver's GPS, degrees (field 9).
    pub lat_deg: f64,
    /// Longitude of the receiver's GPS, degrees (field 10).
    pub lon_deg: f64,
    /// The receiver GPS's heading, degrees clockwise from north (field 11; a course over
    /// ground, not the airframe's heading; `None` when empty).
    pub gps_heading_deg: Option<f64>,
    /// Compass heading, degrees clockwise from north (field 12; `None` when empty).
    pub compass_heading_deg: Option<f64>,
}

impl KrakenLine {
    /// The heading the DoA is relative to: the compass heading when present, else the GPS
    /// heading; `None` (neither): the DoA is an azimuth already (a fixed, north-aligned
    /// station).
    #[must_use]
    pub fn heading_deg(&self) -> Option<f64> {
        self.compass_heading_deg.or(self.gps_heading_deg)
    }

    /// The DoA as an azimuth, degrees clockwise from north in [0, 360): the DoA plus
    /// [`KrakenLine::heading_deg`].
    #[must_use]
    pub fn azimuth_deg(&self) -> f64 {
        (self.doa_deg + self.heading_deg().unwrap_or(0.0)).rem_euclid(360.0)
    }

    /// The receiver's time, Unix seconds.
    #[must_use]
    pub fn time_s(&self) -> f64 {
        self.epoch_ms as f64 / 1000.0
    }

    /// The log row of this line (data row `row`): the azimuth as its bearing, the heading,
    /// the time in seconds and the confidence; no target (the station id names the
    /// receiver).
    #[must_use]
    pub fn to_log_row(&self, row: usize) -> LogRow {
        LogRow {
            line: self.line,
            time: Some(self.time_s()),
            heading_deg: self.heading_deg(),
            confidence: Some(self.confidence),
            ..LogRow::new(row, self.lat_deg, self.lon_deg, self.azimuth_deg())
        }
    }
}

/// One bad field of a KrakenSDR line.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct KrakenFieldProblem {
    /// 0-based field index (`None`: the whole line).
    pub field: Option<usize>,
    /// Byte range of the field in the line.
    pub span: std::ops::Range<usize>,
    /// 1-based column (characters) of the field.
    pub column: usize,
    /// What is wrong.
    pub message: String,
    /// A short label for a snippet.
    pub label: &'static str,
}

/// A KrakenSDR line that cannot be used: every bad field, located.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct KrakenLineError {
    /// 1-based line number.
    pub line: usize,
    /// Every problem (at least one).
    pub problems: Vec<KrakenFieldProblem>,
}

impl std::fmt::Display for KrakenLineError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        for (i, p) in self.problems.iter().enumerate() {
            if i > 0 {
                f.write_str("\n")?;
            }
            write!(f, "line {}, column {}: {}", self.line, p.column, p.message)?;
        }
        Ok(())
    }
}

impl std::error::Error for KrakenLineError {}

/// Does a line look like a KrakenSDR DoA line (≥ 12 fields, a ≥ 12-digit epoch ms, an
/// array type)? The reader's format detection.
pub(super) fn is_kraken(fields: &[&str]) -> bool {
    fields.len() >= MIN_FIELDS
        && fields[0].trim().len() >= 12
        && fields[0].trim().bytes().all(|b| b.is_ascii_digit())
        && matches!(fields[5].trim(), "UCA" | "ULA" | "Custom")
}

const NOT_KRAKEN: &str = "not a KrakenSDR DoA line (expected ≥ 12 fields: epoch ms, DoA, confidence, RSSI, frequency, UCA/ULA/Custom, latency, station, lat, lon, GPS heading, compass heading)";

struct Fields<'a> {
    line: &'a str,
    fields: Vec<&'a str>,
    problems: Vec<KrakenFieldProblem>,
}

impl Fields<'_> {
    fn problem(&mut self, field: Option<usize>, message: String, label: &'static str) {
        let (span, column) = match field {
            None => (0..self.line.len(), 1),
            Some(i) => {
                let start: usize = self.fields[..i].iter().map(|f| f.len() + 1).sum();
                let len = self.fields[i].len();
                (start..start + len, self.line[..start].chars().count() + 1)
            }
        };
        self.problems.push(KrakenFieldProblem {
            field,
            span,
            column,
            message,
            label,
        });
    }

    /// A finite number in field `i`.
    fn num(&mut self, i: usize) -> Option<f64> {
        let name = FIELD_NAMES[i];
        let t = self.fields[i].trim();
        match t.parse::<f64>() {
            Ok(v) if v.is_finite() => Some(v),
            Ok(_) => {
                self.problem(
                    Some(i),
                    format!("`{name}` must be finite, got `{t}`"),
                    "not finite",
                );
                None
            }
            Err(_) => {
                self.problem(
                    Some(i),
                    format!("`{name}` is not a number: `{t}`"),
                    "not a number",
                );
                None
            }
        }
    }

    /// A number in field `i` within `[lo, hi]`.
    fn ranged(&mut self, i: usize, lo: f64, hi: f64, label: &'static str) -> Option<f64> {
        let v = self.num(i)?;
        if (lo..=hi).contains(&v) {
            Some(v)
        } else {
            self.problem(
                Some(i),
                format!("`{}` = {v} is out of range [{lo}, {hi}]", FIELD_NAMES[i]),
                label,
            );
            None
        }
    }

    /// An optional heading (empty: `None`; present: must parse — `N/A` is an error, never
    /// heading 0, which would silently turn the DoA by the vehicle's heading).
    fn heading(&mut self, i: usize) -> Option<Option<f64>> {
        match self.fields.get(i) {
            Some(s) if !s.trim().is_empty() => self
                .ranged(i, -360.0, 360.0, "heading out of range")
                .map(Some),
            _ => Some(None),
        }
    }

    /// A number lob does not use: `None` unless finite.
    fn unused(&self, i: usize) -> Option<f64> {
        self.fields[i]
            .trim()
            .parse::<f64>()
            .ok()
            .filter(|v| v.is_finite())
    }
}

/// Parses one KrakenSDR DoA line (numbered `line_no` in messages; a trailing `\r` is
/// ignored). Every field lob uses is checked: the epoch ms an integer up to
/// [`MAX_EPOCH_MS`], the DoA in [0, 360], the confidence in [0, [`MAX_CONFIDENCE`]],
/// latitude and longitude in range, a heading that is present a number in [−360, 360].
pub fn parse_line(line: &str, line_no: usize) -> Result<KrakenLine, KrakenLineError> {
    let line = line.trim_end_matches(['\r', '\n']);
    let mut f = Fields {
        line,
        fields: line.split(',').collect(),
        problems: Vec::new(),
    };
    if !is_kraken(&f.fields) {
        f.problem(None, NOT_KRAKEN.to_string(), "not a KrakenSDR line");
        return Err(KrakenLineError {
            line: line_no,
            problems: f.problems,
        });
    }
    let epoch_ms = match f.fields[0].trim().parse::<u64>() {
        Ok(t) if t <= MAX_EPOCH_MS => Some(t),
        _ => {
            let t = f.fields[0].trim().to_string();
            f.problem(
                Some(0),
                format!("`epoch_ms` = {t} is out of range [0, {MAX_EPOCH_MS}] (Unix epoch milliseconds up to the year 9999)"),
                "time out of range",
            );
            None
        }
    };
    let doa = f.ranged(1, 0.0, 360.0, "DoA out of range");
    let confidence = f.ranged(2, 0.0, MAX_CONFIDENCE, "confidence out of range");
    let lat = f.ranged(8, -90.0, 90.0, "latitude out of range");
    let lon = f.ranged(9, -180.0, 180.0, "longitude out of range");
    let gps = f.heading(10);
    let compass = f.heading(11);
    match (epoch_ms, doa, confidence, lat, lon, gps, compass) {
        (
            Some(epoch_ms),
            Some(doa_deg),
            Some(confidence),
            Some(lat_deg),
            Some(lon_deg),
            Some(gps_heading_deg),
            Some(compass_heading_deg),
        ) if f.problems.is_empty() => Ok(KrakenLine {
            line: line_no,
            epoch_ms,
            doa_deg,
            confidence,
            rssi_db: f.unused(3),
            frequency_hz: f.unused(4),
            array: f.fields[5].trim().to_string(),
            latency_ms: f.unused(6),
            station_id: f.fields[7].trim().to_string(),
            lat_deg,
            lon_deg,
            gps_heading_deg,
            compass_heading_deg,
        }),
        _ => Err(KrakenLineError {
            line: line_no,
            problems: f.problems,
        }),
    }
}

/// The rows of a KrakenSDR log: `lines` are its data lines (number, text); every bad field
/// is a problem at its column.
pub(super) fn kraken_rows(ctx: &mut Ctx<'_>, lines: &[(usize, &str)]) -> Vec<LogRow> {
    let mut rows = Vec::new();
    for (n, &(line, text)) in lines.iter().enumerate() {
        let row = n + 1;
        match parse_line(text, line) {
            Ok(k) => rows.push(k.to_log_row(row)),
            Err(e) => {
                for p in e.problems {
                    ctx.problem(row, line, p.field, p.message, p.label);
                }
            }
        }
    }
    rows
}

#[cfg(test)]
mod tests {
    use super::*;

    const GOOD: &str =
        "1700000000123,30,12.5,-20,433920000,UCA,150,station1,47.0,8.0,90,,0,0,0,0,0";

    fn with_field(i: usize, v: &str) -> String {
        let mut f: Vec<&str> = GOOD.split(',').collect();
        f[i] = v;
        f.join(",")
    }

    #[test]
    fn a_line_gives_every_field_the_live_loop_needs() {
        let k = parse_line(GOOD, 7).unwrap();
        assert_eq!(k.line, 7);
        assert_eq!(k.epoch_ms, 1_700_000_000_123);
        assert_eq!((k.doa_deg, k.confidence), (30.0, 12.5));
        assert_eq!((k.lat_deg, k.lon_deg), (47.0, 8.0));
        assert_eq!(
            (k.gps_heading_deg, k.compass_heading_deg),
            (Some(90.0), None)
        );
        assert_eq!(
            (k.rssi_db, k.frequency_hz, k.latency_ms),
            (Some(-20.0), Some(433_920_000.0), Some(150.0))
        );
        assert_eq!(
            (k.array.as_str(), k.station_id.as_str()),
            ("UCA", "station1")
        );
        assert_eq!(k.azimuth_deg(), 120.0);
        let r = k.to_log_row(3);
        assert_eq!(
            (r.row, r.line, r.bearing_deg, r.heading_deg),
            (3, 7, 120.0, Some(90.0))
        );
        assert!((r.time.unwrap() - 1_700_000_000.123).abs() < 1e-6);
        // CRLF line ends are accepted.
        assert_eq!(parse_line(&format!("{GOOD}\r\n"), 7).unwrap(), k);
    }

    /// Issue 21 item 17: absurd DoA and confidence values are errors naming line and field.
    #[test]
    fn doa_and_confidence_out_of_range_are_errors_naming_line_and_field() {
        for (i, v, name) in [
            (1, "1e308", "doa_deg"),
            (1, "7230.5", "doa_deg"),
            (1, "-400", "doa_deg"),
            (2, "1e9", "confidence"),
            (2, "-1", "confidence"),
            (8, "95", "latitude"),
            (11, "1e300", "compass_heading_deg"),
        ] {
            let line = with_field(i, v);
            let e = parse_line(&line, 4).unwrap_err();
            assert_eq!(e.problems.len(), 1, "{e}");
            let p = &e.problems[0];
            assert_eq!(p.field, Some(i));
            assert_eq!(&line[p.span.clone()], v);
            assert_eq!(p.column, line.find(&format!(",{v}")).unwrap() + 2);
            let m = e.to_string();
            assert!(
                m.starts_with(&format!("line 4, column {}: `{name}` = ", p.column))
                    && m.contains("out of range"),
                "{m}"
            );
        }
        // Two bad fields: both reported.
        let line = with_field(2, "1e9").replace(",47.0,", ",-91,");
        assert_eq!(parse_line(&line, 1).unwrap_err().problems.len(), 2);
        // A time past the year 9999.
        let line = with_field(0, "99999999999999999999");
        assert!(parse_line(&line, 1)
            .unwrap_err()
            .to_string()
            .contains("`epoch_ms`"));
        // Not a KrakenSDR line at all.
        let e = parse_line("lat,lon,bearing_deg", 1).unwrap_err();
        assert!(e.to_string().contains("not a KrakenSDR DoA line"), "{e}");
    }
}

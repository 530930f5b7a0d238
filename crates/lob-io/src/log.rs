//! Recorded bearing logs (CSV): the generic `lat,lon,bearing_deg[,time,heading_deg,
//! epsilon_deg,sigma_deg,target,confidence,position_sigma_m,hdop,declination_deg,true_lat,
//! true_lon]` format
//! with a header row (columns in any order, `#` comment lines allowed; `fix` is another name
//! for `target`; a log's own headers map to these names with [`ReadOptions::columns`];
//! unknown columns are kept out and named in [`Log::ignored_columns`], or refused with
//! [`ReadOptions::strict_columns`]), and KrakenSDR DoA lines (no header; fields: epoch ms, DoA in
//! compass degrees, confidence 0–99, RSSI dB, frequency Hz, array, latency ms, station id,
//! latitude, longitude, GPS heading, compass heading, …). Every bad value is reported with
//! its row, file line and column.

use miette::{Diagnostic, NamedSource, SourceSpan};

/// Where a log row came from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LogFormat {
    /// Generic CSV with a header.
    Generic,
    /// KrakenSDR DoA lines.
    Kraken,
}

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

/// How a generic log's header is read.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct ReadOptions {
    /// `(name, header)` pairs: the log's column `header` holds lob's column `name` (one of
    /// [`COLUMNS`]), e.g. `("bearing_deg", "doa")`. Headers are compared case-insensitively.
    pub columns: Vec<(String, String)>,
    /// Refuse a log with a column that is not one of [`COLUMNS`] (default: keep it out and
    /// name it in [`Log::ignored_columns`]).
    pub strict_columns: bool,
}

/// A parsed log.
#[derive(Debug, Clone)]
pub struct Log {
    /// Format detected.
    pub format: LogFormat,
    /// Rows in order.
    pub rows: Vec<LogRow>,
    /// Header names that are not lob columns and were not read (generic logs).
    pub ignored_columns: Vec<String>,
}

/// One problem in a log.
#[derive(Debug, Clone, thiserror::Error, Diagnostic)]
#[error("{file}:{line}:{column}: row {row}: {message}")]
pub struct LogProblem {
    /// File name as given.
    pub file: String,
    /// 1-based data row.
    pub row: usize,
    /// 1-based file line.
    pub line: usize,
    /// 1-based column (characters) of the offending field.
    pub column: usize,
    /// What is wrong.
    pub message: String,
    /// Span of the field.
    #[label("{label}")]
    pub span: SourceSpan,
    /// Label text.
    pub label: String,
}

/// A log could not be used.
#[derive(Debug, thiserror::Error)]
pub enum LogError {
    /// Cannot read the file.
    #[error("cannot read log {path}: {source}")]
    Io {
        /// The path.
        path: String,
        /// The error.
        #[source]
        source: std::io::Error,
    },
    /// Problems in the contents (every one found).
    #[error("{}", summary(.problems))]
    Invalid {
        /// The file for snippets.
        src: NamedSource<String>,
        /// Every problem.
        problems: Vec<LogProblem>,
    },
}

fn summary(problems: &[LogProblem]) -> String {
    problems
        .iter()
        .map(|p| p.to_string())
        .collect::<Vec<_>>()
        .join("\n")
}

impl LogError {
    /// Is this a read failure (exit 5) rather than bad contents (exit 4)?
    pub fn is_io(&self) -> bool {
        matches!(self, LogError::Io { .. })
    }

    /// The problems (empty for I/O).
    pub fn problems(&self) -> &[LogProblem] {
        match self {
            LogError::Invalid { problems, .. } => problems,
            LogError::Io { .. } => &[],
        }
    }

    /// Every problem rendered with its snippet (miette), one message each; the caller
    /// prints them (and escapes control characters for a terminal).
    pub fn rendered(&self) -> Vec<String> {
        match self {
            LogError::Io { .. } => vec![format!("{:?}", miette::Report::msg(self.to_string()))],
            LogError::Invalid { src, problems } => problems
                .iter()
                .map(|p| {
                    let r = miette::Report::new(p.clone()).with_source_code(src.clone());
                    format!("{r:?}")
                })
                .collect(),
        }
    }
}

/// Columns of the generic format.
pub const COLUMNS: [&str; 14] = [
    "lat",
    "lon",
    "bearing_deg",
    "time",
    "heading_deg",
    "epsilon_deg",
    "sigma_deg",
    "target",
    "confidence",
    "position_sigma_m",
    "hdop",
    "declination_deg",
    "true_lat",
    "true_lon",
];

/// Other names of columns: `fix` is the `target` column (one result per fix).
pub const COLUMN_ALIASES: [(&str, &str); 1] = [("fix", "target")];

struct Ctx<'a> {
    file: &'a str,
    text: &'a str,
    line_starts: Vec<usize>,
    problems: Vec<LogProblem>,
}

impl Ctx<'_> {
    /// Byte span and 1-based column of field `idx` on file line `line`.
    fn field_span(&self, line: usize, idx: Option<usize>) -> (std::ops::Range<usize>, usize) {
        let start = self
            .line_starts
            .get(line.saturating_sub(1))
            .copied()
            .unwrap_or(0);
        let end = self.text[start..]
            .find('\n')
            .map_or(self.text.len(), |e| start + e);
        let raw = &self.text[start..end];
        let Some(idx) = idx else {
            return (start..end, 1);
        };
        let mut off = 0;
        for (i, f) in raw.split(',').enumerate() {
            if i == idx {
                let col = raw[..off].chars().count() + 1;
                return (start + off..start + off + f.len(), col);
            }
            off += f.len() + 1;
        }
        (start..end, 1)
    }

    fn problem(
        &mut self,
        row: usize,
        line: usize,
        idx: Option<usize>,
        message: String,
        label: &str,
    ) {
        let (span, column) = self.field_span(line, idx);
        self.problems.push(LogProblem {
            file: self.file.to_string(),
            row,
            line,
            column,
            message,
            span: SourceSpan::from(span),
            label: label.to_string(),
        });
    }
}

/// Row numbers as compact ranges for a one-line message: `[5, 6, 7, 8, 9, 12]` →
/// `"5–9, 12"`; past 20 ranges the rest is counted (`"…, and 37 more rows"`).
pub fn compact_rows(rows: &[usize]) -> String {
    const SHOWN: usize = 20;
    let mut sorted = rows.to_vec();
    sorted.sort_unstable();
    sorted.dedup();
    let mut ranges: Vec<(usize, usize)> = Vec::new();
    for r in sorted {
        match ranges.last_mut() {
            Some((_, hi)) if *hi + 1 == r => *hi = r,
            _ => ranges.push((r, r)),
        }
    }
    let mut parts: Vec<String> = ranges
        .iter()
        .take(SHOWN)
        .map(|&(lo, hi)| {
            if lo == hi {
                lo.to_string()
            } else {
                format!("{lo}–{hi}")
            }
        })
        .collect();
    if ranges.len() > SHOWN {
        let rest: usize = ranges[SHOWN..].iter().map(|(lo, hi)| hi - lo + 1).sum();
        parts.push(format!("and {rest} more rows"));
    }
    parts.join(", ")
}

/// Reads and parses a log file with the default [`ReadOptions`].
pub fn load(path: &std::path::Path) -> Result<Log, LogError> {
    load_with(path, &ReadOptions::default())
}

/// Reads and parses a log file.
pub fn load_with(path: &std::path::Path, options: &ReadOptions) -> Result<Log, LogError> {
    let shown = path.display().to_string();
    let text = std::fs::read_to_string(path).map_err(|source| LogError::Io {
        path: shown.clone(),
        source,
    })?;
    parse_with(&shown, &text, options)
}

fn is_kraken(fields: &[&str]) -> bool {
    fields.len() >= 12
        && fields[0].trim().len() >= 12
        && fields[0].trim().bytes().all(|b| b.is_ascii_digit())
        && matches!(fields[5].trim(), "UCA" | "ULA" | "Custom")
}

/// Parses log text with the default [`ReadOptions`]; `file` names it in messages.
pub fn parse(file: &str, text: &str) -> Result<Log, LogError> {
    parse_with(file, text, &ReadOptions::default())
}

/// Parses log text; `file` names it in messages.
/// A leading UTF-8 byte-order mark (as spreadsheet exports write) is skipped; CRLF line
/// ends are accepted.
pub fn parse_with(file: &str, text: &str, options: &ReadOptions) -> Result<Log, LogError> {
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let mut line_starts = vec![0];
    line_starts.extend(text.match_indices('\n').map(|(i, _)| i + 1));
    let mut ctx = Ctx {
        file,
        text,
        line_starts,
        problems: Vec::new(),
    };
    // Data lines: not empty, not comments.
    let lines: Vec<(usize, &str)> = text
        .lines()
        .enumerate()
        .map(|(i, l)| (i + 1, l.trim_end_matches('\r')))
        .filter(|(_, l)| !l.trim().is_empty() && !l.trim_start().starts_with('#'))
        .collect();
    let Some(&(first_line, first)) = lines.first() else {
        ctx.problem(0, 1, None, "the log has no rows".to_string(), "empty");
        return Err(invalid(ctx));
    };
    let first_fields: Vec<&str> = first.split(',').collect();
    let mut ignored_columns = Vec::new();
    let (format, rows) = if is_kraken(&first_fields) {
        (LogFormat::Kraken, kraken_rows(&mut ctx, &lines))
    } else {
        let header: Vec<String> = first_fields
            .iter()
            .map(|h| h.trim().to_ascii_lowercase())
            .collect();
        (
            LogFormat::Generic,
            generic_rows(
                &mut ctx,
                first_line,
                &header,
                &lines[1..],
                options,
                &mut ignored_columns,
            ),
        )
    };
    let max_rows = lob_scenario::limits::MAX_LOG_ROWS;
    if rows.len() > max_rows {
        ctx.problem(
            0,
            first_line,
            None,
            format!(
                "the log has {} data rows, more than the limit of {max_rows}; split it",
                rows.len()
            ),
            "too many rows",
        );
    }
    let mut labels = std::collections::BTreeSet::new();
    for r in &rows {
        labels.insert(r.target.as_deref());
        if labels.len() > lob_scenario::limits::MAX_LOG_TARGETS {
            ctx.problem(
                r.row,
                r.line,
                None,
                format!(
                    "row {} brings the log past the limit of {} distinct target labels",
                    r.row,
                    lob_scenario::limits::MAX_LOG_TARGETS
                ),
                "too many targets",
            );
            break;
        }
    }
    if ctx.problems.is_empty() && rows.is_empty() {
        ctx.problem(
            0,
            first_line,
            None,
            "the log has a header but no data rows".to_string(),
            "no data",
        );
    }
    if ctx.problems.is_empty() {
        Ok(Log {
            format,
            rows,
            ignored_columns,
        })
    } else {
        Err(invalid(ctx))
    }
}

fn invalid(ctx: Ctx<'_>) -> LogError {
    LogError::Invalid {
        src: NamedSource::new(ctx.file, ctx.text.to_string()),
        problems: ctx.problems,
    }
}

fn num(
    ctx: &mut Ctx<'_>,
    row: usize,
    line: usize,
    idx: usize,
    name: &str,
    raw: &str,
) -> Option<f64> {
    let t = raw.trim();
    if name == "time" {
        if let Some(v) = iso_time_s(t) {
            return Some(v);
        }
    }
    match t.parse::<f64>() {
        Ok(v) if v.is_finite() => Some(v),
        Ok(_) => {
            ctx.problem(
                row,
                line,
                Some(idx),
                format!("`{name}` must be finite, got `{t}`"),
                "not finite",
            );
            None
        }
        Err(_) => {
            ctx.problem(
                row,
                line,
                Some(idx),
                format!("`{name}` is not a number: `{t}`"),
                "not a number",
            );
            None
        }
    }
}

/// An ISO 8601 date-time `YYYY-MM-DDTHH:MM:SS[.f]` in a `time` column, as Unix seconds:
/// with `Z` or a `±HH:MM` offset exactly; without a zone it is read as UTC (differences
/// between rows, which is what a replay uses, are exact either way).
fn iso_time_s(t: &str) -> Option<f64> {
    if t.len() < 19 || t.as_bytes().get(10) != Some(&b'T') {
        return None;
    }
    let split = t.len() - 6;
    let (clock, offset_s) = match (t.get(..split), t.get(split..)) {
        (Some(c), Some(o))
            if (o.starts_with('+') || o.starts_with('-')) && o.get(3..4) == Some(":") =>
        {
            let sign = if o.starts_with('-') { -1.0 } else { 1.0 };
            let (h, m): (f64, f64) = (o.get(1..3)?.parse().ok()?, o.get(4..6)?.parse().ok()?);
            (c, sign * (h * 3600.0 + m * 60.0))
        }
        _ => (t.strip_suffix('Z').unwrap_or(t), 0.0),
    };
    lob_scenario::time::parse_utc(&format!("{clock}Z")).map(|s| s - offset_s)
}

fn check_row(ctx: &mut Ctx<'_>, r: &LogRow, idx: &dyn Fn(&str) -> Option<usize>) -> bool {
    let before = ctx.problems.len();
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
    for (name, value, limit) in [
        ("true_lat", r.true_lat, 90.0),
        ("true_lon", r.true_lon, 180.0),
    ] {
        if value.is_some_and(|v| !(-limit..=limit).contains(&v)) {
            ctx.problem(
                r.row,
                r.line,
                idx(name),
                format!(
                    "{name} = {} is out of range [-{limit}, {limit}]",
                    value.unwrap_or(0.0)
                ),
                "truth out of range",
            );
        }
    }
    ctx.problems.len() == before
}

/// The lob column a (lower-cased) header holds: a mapping of [`ReadOptions::columns`]
/// first, then the name itself, then an alias.
fn column_of(header: &str, options: &ReadOptions) -> Option<usize> {
    let name = options
        .columns
        .iter()
        .find(|(_, h)| h.trim().eq_ignore_ascii_case(header))
        .map(|(n, _)| n.trim().to_ascii_lowercase())
        .unwrap_or_else(|| header.to_string());
    let name = COLUMN_ALIASES
        .iter()
        .find(|(alias, _)| *alias == name)
        .map_or(name.as_str(), |(_, to)| to);
    COLUMNS.iter().position(|c| *c == name)
}

fn generic_rows(
    ctx: &mut Ctx<'_>,
    header_line: usize,
    header: &[String],
    lines: &[(usize, &str)],
    options: &ReadOptions,
    ignored: &mut Vec<String>,
) -> Vec<LogRow> {
    for (name, h) in &options.columns {
        if !COLUMNS.contains(&name.trim().to_ascii_lowercase().as_str()) {
            ctx.problem(
                0,
                header_line,
                None,
                format!(
                    "column mapping {name}={h}: `{name}` is not a lob column (known: {})",
                    COLUMNS.join(", ")
                ),
                "column mapping",
            );
        } else if !header.iter().any(|x| x.eq_ignore_ascii_case(h.trim())) {
            ctx.problem(
                0,
                header_line,
                None,
                format!("column mapping {name}={h}: the header has no column `{h}`"),
                "column mapping",
            );
        }
    }
    let mut cols: Vec<Option<usize>> = vec![None; COLUMNS.len()];
    for (i, h) in header.iter().enumerate() {
        match column_of(h, options) {
            Some(k) if cols[k].is_none() => cols[k] = Some(i),
            Some(_) => ctx.problem(
                0,
                header_line,
                Some(i),
                format!("column `{h}` appears twice"),
                "duplicate column",
            ),
            None if options.strict_columns => ctx.problem(
                0,
                header_line,
                Some(i),
                format!(
                    "unknown column `{h}` (known: {}; map a header with --column NAME=HEADER)",
                    COLUMNS.join(", ")
                ),
                "unknown column",
            ),
            None => ignored.push(h.clone()),
        }
    }
    for required in ["lat", "lon", "bearing_deg"] {
        let k = COLUMNS.iter().position(|c| *c == required).unwrap_or(0);
        if cols[k].is_none() {
            ctx.problem(0, header_line, None, format!("the header has no `{required}` column (a header row naming lat,lon,bearing_deg is required)"), "header");
        }
    }
    if !ctx.problems.is_empty() {
        return Vec::new();
    }
    let col = |name: &str| {
        COLUMNS
            .iter()
            .position(|c| *c == name)
            .and_then(|k| cols[k])
    };
    let mut rows = Vec::new();
    for (n, &(line, text)) in lines.iter().enumerate() {
        let row = n + 1;
        let fields: Vec<&str> = text.split(',').collect();
        if fields.len() != header.len() {
            ctx.problem(
                row,
                line,
                None,
                format!(
                    "has {} fields, the header has {}",
                    fields.len(),
                    header.len()
                ),
                "wrong field count",
            );
            continue;
        }
        let get = |ctx: &mut Ctx<'_>, name: &str| -> Option<Option<f64>> {
            match col(name) {
                None => Some(None),
                Some(i)
                    if fields[i].trim().is_empty()
                        && !matches!(name, "lat" | "lon" | "bearing_deg") =>
                {
                    Some(None)
                }
                Some(i) => num(ctx, row, line, i, name, fields[i]).map(Some),
            }
        };
        let (lat, lon, b) = (get(ctx, "lat"), get(ctx, "lon"), get(ctx, "bearing_deg"));
        let (time, heading, eps, sigma, conf) = (
            get(ctx, "time"),
            get(ctx, "heading_deg"),
            get(ctx, "epsilon_deg"),
            get(ctx, "sigma_deg"),
            get(ctx, "confidence"),
        );
        let (pos_sigma, hdop, decl) = (
            get(ctx, "position_sigma_m"),
            get(ctx, "hdop"),
            get(ctx, "declination_deg"),
        );
        let (Some(true_lat), Some(true_lon)) = (get(ctx, "true_lat"), get(ctx, "true_lon")) else {
            continue;
        };
        let (
            Some(Some(lat)),
            Some(Some(lon)),
            Some(Some(bearing_deg)),
            Some(time),
            Some(heading_deg),
            Some(epsilon_deg),
            Some(sigma_deg),
            Some(confidence),
            Some(position_sigma_m),
            Some(hdop),
            Some(declination_deg),
        ) = (
            lat, lon, b, time, heading, eps, sigma, conf, pos_sigma, hdop, decl,
        )
        else {
            continue;
        };
        let r = LogRow {
            row,
            line,
            lat,
            lon,
            bearing_deg,
            time,
            heading_deg,
            epsilon_deg,
            sigma_deg,
            target: col("target")
                .map(|i| fields[i].trim().to_string())
                .filter(|t| !t.is_empty()),
            confidence,
            position_sigma_m,
            hdop,
            declination_deg,
            true_lat,
            true_lon,
        };
        if check_row(ctx, &r, &col) {
            rows.push(r);
        }
    }
    rows
}

fn kraken_rows(ctx: &mut Ctx<'_>, lines: &[(usize, &str)]) -> Vec<LogRow> {
    let mut rows = Vec::new();
    for (n, &(line, text)) in lines.iter().enumerate() {
        let row = n + 1;
        let f: Vec<&str> = text.split(',').collect();
        if !is_kraken(&f) {
            ctx.problem(row, line, None, "not a KrakenSDR DoA line (expected ≥ 12 fields: epoch ms, DoA, confidence, RSSI, frequency, UCA/ULA/Custom, latency, station, lat, lon, GPS heading, compass heading)".to_string(), "not a KrakenSDR line");
            continue;
        }
        let t = num(ctx, row, line, 0, "epoch_ms", f[0]);
        let doa = num(ctx, row, line, 1, "doa_deg", f[1]);
        let conf = num(ctx, row, line, 2, "confidence", f[2]);
        let lat = num(ctx, row, line, 8, "latitude", f[8]);
        let lon = num(ctx, row, line, 9, "longitude", f[9]);
        // A heading field that is present must parse: `N/A` is a row error, never heading 0
        // (that would silently turn the DoA by the vehicle's heading).
        let heading = |ctx: &mut Ctx<'_>, i: usize, name: &str| match f.get(i) {
            Some(s) if !s.trim().is_empty() => num(ctx, row, line, i, name, s).map(Some),
            _ => Some(None),
        };
        let gps = heading(ctx, 10, "gps_heading_deg");
        let compass = heading(ctx, 11, "compass_heading_deg");
        let (Some(t), Some(doa), Some(conf), Some(lat), Some(lon), Some(gps), Some(compass)) =
            (t, doa, conf, lat, lon, gps, compass)
        else {
            continue;
        };
        // The compass heading (field 12) when present, else the GPS heading (field 11);
        // neither: the DoA is taken as an azimuth already (a fixed, north-aligned station).
        let hdg = compass.or(gps);
        let r = LogRow {
            row,
            line,
            lat,
            lon,
            bearing_deg: (doa + hdg.unwrap_or(0.0)).rem_euclid(360.0),
            time: Some(t / 1000.0),
            heading_deg: hdg,
            epsilon_deg: None,
            sigma_deg: None,
            // Field 8 names the receiving station, not the emitter.
            target: None,
            confidence: Some(conf),
            position_sigma_m: None,
            hdop: None,
            declination_deg: None,
            true_lat: None,
            true_lon: None,
        };
        let idx = |name: &str| match name {
            "lat" => Some(8),
            "lon" => Some(9),
            _ => None,
        };
        if check_row(ctx, &r, &idx) {
            rows.push(r);
        }
    }
    rows
}

/// One cell of a table handed over in memory (a pandas DataFrame, a spreadsheet).
#[derive(Debug, Clone, PartialEq)]
pub enum Cell {
    /// A number (written with the shortest representation that reads back exactly).
    Number(f64),
    /// Text (a target label; a number as text is read as a number).
    Text(String),
    /// No value (an empty field).
    Missing,
}

/// A log from an in-memory table: `headers` name the columns, `columns[i]` holds column
/// `i` top to bottom. The table is written as the CSV text the reader takes (numbers in
/// their exact shortest form, missing values empty) and read by [`parse_with`], so a table
/// and the same CSV file give identical rows and identical messages (`file` names the table;
/// lines count from the header, line 1).
pub fn from_table(
    file: &str,
    headers: &[String],
    columns: &[Vec<Cell>],
    options: &ReadOptions,
) -> Result<Log, LogError> {
    let bad = |message: String| LogError::Invalid {
        src: NamedSource::new(file, String::new()),
        problems: vec![LogProblem {
            file: file.to_string(),
            row: 0,
            line: 1,
            column: 1,
            message,
            span: SourceSpan::from(0..0),
            label: "table".to_string(),
        }],
    };
    if headers.len() != columns.len() {
        return Err(bad(format!(
            "{} headers but {} columns",
            headers.len(),
            columns.len()
        )));
    }
    let rows = columns.first().map_or(0, Vec::len);
    if let Some((h, c)) = headers.iter().zip(columns).find(|(_, c)| c.len() != rows) {
        return Err(bad(format!(
            "column `{h}` has {} values, the first column {rows}",
            c.len()
        )));
    }
    let plain = |t: &str| !t.contains([',', '\n', '\r']);
    if let Some(h) = headers.iter().find(|h| !plain(h) || h.trim().is_empty()) {
        return Err(bad(format!(
            "header `{h}` is empty or holds a comma or a line break"
        )));
    }
    let mut text = headers.join(",");
    text.push('\n');
    for r in 0..rows {
        for (i, c) in columns.iter().enumerate() {
            if i > 0 {
                text.push(',');
            }
            match &c[r] {
                Cell::Number(v) if v.is_nan() => {}
                Cell::Number(v) => text.push_str(&v.to_string()),
                Cell::Text(t) if plain(t) => text.push_str(t),
                Cell::Text(t) => {
                    return Err(bad(format!(
                        "row {}: `{}` value `{t}` holds a comma or a line break",
                        r + 1,
                        headers[i]
                    )))
                }
                Cell::Missing => {}
            }
        }
        text.push('\n');
    }
    parse_with(file, &text, options)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn generic_header_in_any_order_with_comments() {
        let t = "# a log\nbearing_deg,lon,lat,target\n45,8.0,47.0,A\n\n50,8.001,47.0,B\n";
        let log = parse("l.csv", t).unwrap();
        assert_eq!(log.format, LogFormat::Generic);
        assert_eq!(log.rows.len(), 2);
        assert_eq!(log.rows[1].row, 2);
        assert_eq!(log.rows[1].line, 5);
        assert_eq!(log.rows[1].target.as_deref(), Some("B"));
    }

    #[test]
    fn bad_values_name_row_line_and_column() {
        let t = "lat,lon,bearing_deg\n47.0,8.0,45\n47.0,x,45\n95.0,8.0,45\n";
        let e = parse("l.csv", t).unwrap_err();
        let p = e.problems();
        assert_eq!(p.len(), 2);
        assert_eq!((p[0].row, p[0].line, p[0].column), (2, 3, 6));
        assert!(p[0].message.contains("`lon` is not a number"));
        assert!(p[1].message.contains("latitude 95"));
        assert!(p[0].to_string().starts_with("l.csv:3:6: row 2:"));
    }

    #[test]
    fn unknown_columns_are_kept_out_and_named_or_refused_when_strict() {
        let t = "lat,lon,bearing_deg,n,psi_deg\n47.0,8.0,45,1,2\n";
        let log = parse("l.csv", t).unwrap();
        assert_eq!(log.ignored_columns, vec!["n", "psi_deg"]);
        let strict = ReadOptions {
            strict_columns: true,
            ..ReadOptions::default()
        };
        let e = parse_with("l.csv", t, &strict).unwrap_err();
        assert_eq!(e.problems().len(), 2);
        assert!(e.problems()[0].message.contains("unknown column `n`"));
    }

    #[test]
    fn column_mapping_and_the_fix_alias() {
        let t = "Latitude,Longitude,DoA,fix,HDOP\n47.0,8.0,45,F1,1.5\n";
        let o = ReadOptions {
            columns: vec![
                ("lat".into(), "latitude".into()),
                ("lon".into(), "Longitude".into()),
                ("bearing_deg".into(), "doa".into()),
            ],
            strict_columns: true,
        };
        let log = parse_with("l.csv", t, &o).unwrap();
        assert_eq!(log.rows[0].bearing_deg, 45.0);
        assert_eq!(log.rows[0].target.as_deref(), Some("F1"));
        assert_eq!(log.rows[0].hdop, Some(1.5));
        let bad = ReadOptions {
            columns: vec![("azimuth".into(), "doa".into())],
            strict_columns: false,
        };
        let e = parse_with("l.csv", t, &bad).unwrap_err();
        assert!(e.problems()[0]
            .message
            .contains("`azimuth` is not a lob column"));
    }

    #[test]
    fn a_table_reads_as_the_same_csv() {
        let headers: Vec<String> = ["lat", "lon", "bearing_deg", "target"]
            .map(String::from)
            .to_vec();
        let cols = vec![
            vec![Cell::Number(47.000_000_1), Cell::Number(47.1)],
            vec![Cell::Number(8.0), Cell::Number(8.1)],
            vec![Cell::Number(0.1 + 0.2), Cell::Number(f64::NAN)],
            vec![Cell::Text("A".into()), Cell::Missing],
        ];
        let e = from_table("df", &headers, &cols, &ReadOptions::default()).unwrap_err();
        assert!(e.problems()[0]
            .message
            .contains("`bearing_deg` is not a number"));
        let mut cols = cols;
        cols[2][1] = Cell::Number(90.0);
        let log = from_table("df", &headers, &cols, &ReadOptions::default()).unwrap();
        assert_eq!(log.rows[0].bearing_deg, 0.1 + 0.2);
        assert_eq!(log.rows[0].lat, 47.000_000_1);
        assert_eq!(log.rows[1].target, None);
    }

    #[test]
    fn missing_required_column() {
        let e = parse("l.csv", "lat,lon\n1,2\n").unwrap_err();
        assert!(e.problems()[0].message.contains("no `bearing_deg` column"));
    }

    /// Issue 11: a heading field that does not parse (`N/A`) used to be taken as heading 0
    /// (estimate 1 km off); now it is a row error naming the field's column.
    #[test]
    fn kraken_heading_that_does_not_parse_is_a_row_error() {
        let t = "1700000000123,30,12.5,-20,433920000,UCA,150,station1,47.0,8.0,N/A,,0,0,0,0,0\n";
        let e = parse("k.csv", t).unwrap_err();
        let p = e.problems();
        assert_eq!(p.len(), 1, "{p:?}");
        assert!(
            p[0].message
                .contains("`gps_heading_deg` is not a number: `N/A`"),
            "{}",
            p[0]
        );
        assert_eq!((p[0].row, p[0].column), (1, t.find("N/A").unwrap() + 1));
        let t = "1700000000123,30,12.5,-20,433920000,UCA,150,station1,47.0,8.0,90,inf,0\n";
        let e = parse("k.csv", t).unwrap_err();
        assert!(e.problems()[0]
            .message
            .contains("`compass_heading_deg` must be finite"));
    }

    #[test]
    fn rows_are_named_compactly() {
        assert_eq!(compact_rows(&[12, 5, 6, 7, 8, 9]), "5–9, 12");
        assert_eq!(compact_rows(&[3]), "3");
        let many: Vec<usize> = (1..=100).map(|i| 2 * i).collect();
        let s = compact_rows(&many);
        assert!(
            s.starts_with("2, 4, 6") && s.ends_with("and 80 more rows"),
            "{s}"
        );
    }

    #[test]
    fn too_many_target_labels_is_a_limit_error() {
        let mut t = String::from("lat,lon,bearing_deg,target\n");
        for i in 0..=lob_scenario::limits::MAX_LOG_TARGETS {
            t.push_str(&format!("47.0,8.0,45,T{i}\n"));
        }
        let e = parse("l.csv", &t).unwrap_err();
        assert!(e.problems()[0]
            .message
            .contains("limit of 64 distinct target labels"));
    }

    #[test]
    fn kraken_lines_add_the_heading() {
        let t = "1700000000123,30,12.5,-20,433920000,UCA,150,station1,47.0,8.0,90,,0,0,0,0,0\n";
        let log = parse("k.csv", t).unwrap();
        assert_eq!(log.format, LogFormat::Kraken);
        assert_eq!(log.rows[0].bearing_deg, 120.0);
        assert_eq!(log.rows[0].confidence, Some(12.5));
        assert!((log.rows[0].time.unwrap() - 1_700_000_000.123).abs() < 1e-6);
    }
}

//! Recorded bearing logs (CSV): the generic `lat,lon,bearing_deg[,time,heading_deg,
//! epsilon_deg,sigma_deg,target]` format with a header row (columns in any order, `#`
//! comment lines allowed), and KrakenSDR DoA lines (no header; fields: epoch ms, DoA in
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
}

/// A parsed log.
#[derive(Debug, Clone)]
pub struct Log {
    /// Format detected.
    pub format: LogFormat,
    /// Rows in order.
    pub rows: Vec<LogRow>,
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
    #[cfg_attr(not(test), allow(dead_code))]
    pub fn problems(&self) -> &[LogProblem] {
        match self {
            LogError::Invalid { problems, .. } => problems,
            LogError::Io { .. } => &[],
        }
    }

    /// Prints every problem with its snippet.
    pub fn render(&self) {
        match self {
            LogError::Io { .. } => crate::console::errln(&format!(
                "{:?}",
                miette::Report::msg(crate::console::printable(&self.to_string()).into_owned())
            )),
            LogError::Invalid { src, problems } => {
                for p in problems {
                    let r = miette::Report::new(p.clone()).with_source_code(src.clone());
                    crate::console::errln(&format!("{r:?}"));
                }
            }
        }
    }
}

/// Columns of the generic format.
pub const COLUMNS: [&str; 9] = [
    "lat",
    "lon",
    "bearing_deg",
    "time",
    "heading_deg",
    "epsilon_deg",
    "sigma_deg",
    "target",
    "confidence",
];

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

/// Reads and parses a log file.
pub fn load(path: &std::path::Path) -> Result<Log, LogError> {
    let shown = path.display().to_string();
    let text = std::fs::read_to_string(path).map_err(|source| LogError::Io {
        path: shown.clone(),
        source,
    })?;
    parse(&shown, &text)
}

fn is_kraken(fields: &[&str]) -> bool {
    fields.len() >= 12
        && fields[0].trim().len() >= 12
        && fields[0].trim().bytes().all(|b| b.is_ascii_digit())
        && matches!(fields[5].trim(), "UCA" | "ULA" | "Custom")
}

/// Parses log text; `file` names it in messages. A leading UTF-8 byte-order mark (as
/// spreadsheet exports write) is skipped; CRLF line ends are accepted.
pub fn parse(file: &str, text: &str) -> Result<Log, LogError> {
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
    let (format, rows) = if is_kraken(&first_fields) {
        (LogFormat::Kraken, kraken_rows(&mut ctx, &lines))
    } else {
        let header: Vec<String> = first_fields
            .iter()
            .map(|h| h.trim().to_ascii_lowercase())
            .collect();
        (
            LogFormat::Generic,
            generic_rows(&mut ctx, first_line, &header, &lines[1..]),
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
        Ok(Log { format, rows })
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

fn check_row(ctx: &mut Ctx<'_>, r: &LogRow, idx: &dyn Fn(&str) -> Option<usize>) -> bool {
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
    ctx.problems.len() == before
}

fn generic_rows(
    ctx: &mut Ctx<'_>,
    header_line: usize,
    header: &[String],
    lines: &[(usize, &str)],
) -> Vec<LogRow> {
    let mut cols: Vec<Option<usize>> = vec![None; COLUMNS.len()];
    for (i, h) in header.iter().enumerate() {
        match COLUMNS.iter().position(|c| c == h) {
            Some(k) if cols[k].is_none() => cols[k] = Some(i),
            Some(_) => ctx.problem(
                0,
                header_line,
                Some(i),
                format!("column `{h}` appears twice"),
                "duplicate column",
            ),
            None => ctx.problem(
                0,
                header_line,
                Some(i),
                format!("unknown column `{h}` (known: {})", COLUMNS.join(", ")),
                "unknown column",
            ),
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
        let (
            Some(Some(lat)),
            Some(Some(lon)),
            Some(Some(bearing_deg)),
            Some(time),
            Some(heading_deg),
            Some(epsilon_deg),
            Some(sigma_deg),
            Some(confidence),
        ) = (lat, lon, b, time, heading, eps, sigma, conf)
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

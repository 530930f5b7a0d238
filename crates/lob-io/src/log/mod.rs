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

use miette::{NamedSource, SourceSpan};

mod generic;
pub mod kraken;
mod problems;
mod row;
mod warnings;

pub use problems::{compact_rows, LogError, LogProblem};
use problems::{invalid, Ctx};
pub use row::LogRow;
pub use warnings::LogWarning;

/// Where a log row came from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LogFormat {
    /// Generic CSV with a header.
    Generic,
    /// KrakenSDR DoA lines.
    Kraken,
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
    /// What the reader assumed where the log left it open (e.g. a time without a zone),
    /// one per column; a replay passes them on into its report's warnings.
    pub warnings: Vec<LogWarning>,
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

/// Reads and parses a log file with the default [`ReadOptions`].
pub fn load(path: &std::path::Path) -> Result<Log, LogError> {
    load_with(path, &ReadOptions::default())
}

/// Reads and parses a log file.
pub fn load_with(path: &std::path::Path, options: &ReadOptions) -> Result<Log, LogError> {
    let shown = path.display().to_string();
    let text = lob_scenario::limits::read_input(path, lob_scenario::limits::InputKind::LogCsv)
        .map_err(|source| LogError::Io {
            path: shown.clone(),
            source,
        })?;
    parse_with(&shown, &text, options)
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
        warnings: Vec::new(),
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
    let (format, rows) = if kraken::is_kraken(&first_fields) {
        // A KrakenSDR line has fixed fields and no header: a column mapping or
        // `--strict-columns` cannot apply, and is refused rather than ignored.
        if !options.columns.is_empty() || options.strict_columns {
            let what = if options.columns.is_empty() {
                "--strict-columns"
            } else {
                "--column"
            };
            ctx.problem(
                0,
                first_line,
                None,
                format!("{what} applies to generic CSV logs with a header; this is a KrakenSDR log (fixed fields, no header): leave it out"),
                "KrakenSDR log",
            );
            return Err(invalid(ctx));
        }
        (LogFormat::Kraken, kraken::kraken_rows(&mut ctx, &lines))
    } else {
        let header: Vec<String> = first_fields
            .iter()
            .map(|h| h.trim().to_ascii_lowercase())
            .collect();
        (
            LogFormat::Generic,
            generic::generic_rows(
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
            warnings: ctx.warnings,
        })
    } else {
        Err(invalid(ctx))
    }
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

/// One row handed over in memory (a dict of column → value, a row a live source decoded)
/// as data row `row` of a table: `headers[i]` names `cells[i]`. Read exactly as
/// [`from_table`] reads a table row (the same columns, checks and messages); the row's
/// line is `row + 1`, as in a table whose header is line 1. With the row come the reader's
/// warnings about it (e.g. a time without a zone); a push engine gathers them per column
/// ([`ReplayEngine::note_log_warnings`](crate::ReplayEngine::note_log_warnings)).
pub fn from_record(
    file: &str,
    row: usize,
    headers: &[String],
    cells: &[Cell],
    options: &ReadOptions,
) -> Result<(LogRow, Vec<LogWarning>), LogError> {
    let columns: Vec<Vec<Cell>> = cells.iter().map(|c| vec![c.clone()]).collect();
    let shift = row.saturating_sub(1);
    match from_table(file, headers, &columns, options) {
        Ok(mut log) => {
            let mut r = log.rows.pop().ok_or_else(|| LogError::Invalid {
                src: NamedSource::new(file, String::new()),
                problems: vec![LogProblem {
                    file: file.to_string(),
                    row,
                    line: row + 1,
                    column: 1,
                    message: "the record gave no row".to_string(),
                    span: SourceSpan::from(0..0),
                    label: "record".to_string(),
                }],
            })?;
            r.row += shift;
            r.line += shift;
            for w in &mut log.warnings {
                w.shift_rows(shift);
            }
            Ok((r, log.warnings))
        }
        Err(LogError::Invalid { src, mut problems }) => {
            for p in &mut problems {
                if p.row > 0 {
                    p.row += shift;
                    p.line += shift;
                }
            }
            Err(LogError::Invalid { src, problems })
        }
        Err(e) => Err(e),
    }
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

    /// Issue 21 item 17: `--column lat=X --column time=X` used to drop the second mapping
    /// silently; a header or a column mapped twice is now an error.
    #[test]
    fn a_header_or_a_column_mapped_twice_is_an_error() {
        let t = "X,lon,bearing_deg\n47.0,8.0,45\n";
        let twice = |columns: &[(&str, &str)]| ReadOptions {
            columns: columns
                .iter()
                .map(|(n, h)| (n.to_string(), h.to_string()))
                .collect(),
            strict_columns: false,
        };
        let e = parse_with("l.csv", t, &twice(&[("lat", "X"), ("time", "X")])).unwrap_err();
        let m = &e.problems()[0].message;
        assert!(
            m.contains("column mapping time=X: header `X` is already mapped to `lat`"),
            "{m}"
        );
        let e = parse_with("l.csv", t, &twice(&[("lat", "X"), ("lat", "lon")])).unwrap_err();
        assert!(e.problems()[0]
            .message
            .contains("`lat` is already mapped to header `X`"));
        assert!(parse_with("l.csv", t, &twice(&[("lat", "X")])).is_ok());
    }

    /// Issue 21 item 17: `--column` and `--strict-columns` were ignored for KrakenSDR logs;
    /// they are refused.
    #[test]
    fn column_options_are_refused_for_a_kraken_log() {
        let t = "1700000000123,30,12.5,-20,433920000,UCA,150,station1,47.0,8.0,90,,0\n";
        assert!(parse("k.csv", t).is_ok());
        for o in [
            ReadOptions {
                columns: vec![("lat".into(), "x".into())],
                strict_columns: false,
            },
            ReadOptions {
                columns: Vec::new(),
                strict_columns: true,
            },
        ] {
            let e = parse_with("k.csv", t, &o).unwrap_err();
            let m = &e.problems()[0].message;
            assert!(
                m.contains("applies to generic CSV logs") && m.contains("KrakenSDR"),
                "{m}"
            );
        }
    }

    /// Issue 21 item 17: KrakenSDR fields out of range are row errors at their column.
    #[test]
    fn kraken_values_out_of_range_are_row_errors() {
        let t = "1700000000123,7230.5,1e9,-20,433920000,UCA,150,station1,47.0,8.0,90,,0\n";
        let e = parse("k.csv", t).unwrap_err();
        let p = e.problems();
        assert_eq!(p.len(), 2, "{p:?}");
        assert_eq!((p[0].row, p[0].line, p[0].column), (1, 1, 15));
        assert!(p[0]
            .to_string()
            .starts_with("k.csv:1:15: row 1: `doa_deg` = 7230.5 is out of range"));
        assert!(p[1]
            .message
            .contains("`confidence` = 1000000000 is out of range [0, 100]"));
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
    fn a_record_reads_as_that_row_of_a_table() {
        let headers: Vec<String> = ["lat", "lon", "bearing_deg", "target"]
            .map(String::from)
            .to_vec();
        let cells = vec![
            Cell::Number(47.0),
            Cell::Number(8.0),
            Cell::Number(45.0),
            Cell::Text("F1".into()),
        ];
        let (r, warnings) =
            from_record("df", 7, &headers, &cells, &ReadOptions::default()).unwrap();
        assert!(warnings.is_empty());
        assert_eq!((r.row, r.line, r.bearing_deg), (7, 8, 45.0));
        assert_eq!(r.target.as_deref(), Some("F1"));
        let mut bad = cells;
        bad[0] = Cell::Number(95.0);
        let e = from_record("df", 7, &headers, &bad, &ReadOptions::default()).unwrap_err();
        let p = &e.problems()[0];
        assert_eq!((p.row, p.line), (7, 8));
        assert!(
            p.to_string().starts_with("df:8:1: row 7: latitude 95"),
            "{p}"
        );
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

    /// Issue 20: an ISO time without a zone was read as UTC silently; it is one warning per
    /// column naming file:line:column, the count and the first row, what was assumed and
    /// how to make it explicit. Times with `Z` or `±HH:MM` give none.
    #[test]
    fn iso_times_without_a_zone_are_one_warning_per_column() {
        let t = "lat,lon,bearing_deg,time\n\
                 47.0,8.0,45,2018-05-25T15:01:39Z\n\
                 47.0,8.001,50,2018-05-25T15:01:49\n\
                 # a comment\n\
                 47.0,8.002,55,2018-05-25T15:01:59\n\
                 47.0,8.003,60,2018-05-25T17:32:09+02:30\n";
        let log = parse("l.csv", t).unwrap();
        assert_eq!(log.rows.len(), 4);
        assert_eq!(
            log.warnings,
            vec![LogWarning::TimeWithoutZone {
                file: "l.csv".into(),
                header: "time".into(),
                first_line: 3,
                column: 15,
                first_row: 2,
                first_value: "2018-05-25T15:01:49".into(),
                count: 2,
            }]
        );
        let text = log.warnings[0].to_string();
        assert!(
            text.starts_with(
                "l.csv:3:15: column `time`: 2 ISO 8601 time(s) without a zone (first: row 2,"
            ),
            "{text}"
        );
        assert!(
            text.contains("read as UTC") && text.contains("append Z or +HH:MM"),
            "{text}"
        );
        // The rows are still read, as UTC: 10 s apart as written.
        assert_eq!(log.rows[1].time.unwrap() - log.rows[0].time.unwrap(), 10.0);
        let zoned = "lat,lon,bearing_deg,time\n47.0,8.0,45,2018-05-25T15:01:39Z\n47.0,8.0,45,1527260509.5\n";
        assert!(parse("l.csv", zoned).unwrap().warnings.is_empty());
        // A table gives the same warning (its lines counted from the header, line 1).
        let headers: Vec<String> = ["lat", "lon", "bearing_deg", "time"]
            .map(String::from)
            .to_vec();
        let cols = vec![
            vec![Cell::Number(47.0)],
            vec![Cell::Number(8.0)],
            vec![Cell::Number(45.0)],
            vec![Cell::Text("2018-05-25T15:01:39".into())],
        ];
        let log = from_table("df", &headers, &cols, &ReadOptions::default()).unwrap();
        assert!(
            log.warnings[0]
                .to_string()
                .starts_with("df:2:9: column `time`: 1 ISO"),
            "{}",
            log.warnings[0]
        );
        // A record (row 7 of a stream) names its own row and line.
        let cells: Vec<Cell> = cols.iter().map(|c| c[0].clone()).collect();
        let (_, warnings) =
            from_record("df", 7, &headers, &cells, &ReadOptions::default()).unwrap();
        assert!(
            warnings[0].to_string().starts_with(
                "df:8:9: column `time`: 1 ISO 8601 time(s) without a zone (first: row 7,"
            ),
            "{}",
            warnings[0]
        );
    }
}

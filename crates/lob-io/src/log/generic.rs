//! The generic CSV format: a header row naming lob's columns ([`COLUMNS`], in any order,
//! mapped from a log's own names with [`ReadOptions::columns`]) and one row per line.

use super::problems::{num, Ctx};
use super::row::check_row;
use super::{LogRow, ReadOptions, COLUMNS, COLUMN_ALIASES};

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

/// Checks the `--column NAME=HEADER` mappings against the header: each a lob column, each
/// header and each column mapped once, each header present.
fn check_mappings(ctx: &mut Ctx<'_>, header_line: usize, header: &[String], options: &ReadOptions) {
    for (i, (name, h)) in options.columns.iter().enumerate() {
        let earlier = &options.columns[..i];
        if let Some((other, _)) = earlier
            .iter()
            .find(|(_, x)| x.trim().eq_ignore_ascii_case(h.trim()))
        {
            ctx.problem(
                0,
                header_line,
                None,
                format!("column mapping {name}={h}: header `{h}` is already mapped to `{other}`; map each header once"),
                "column mapping",
            );
            continue;
        }
        if let Some((_, other)) = earlier
            .iter()
            .find(|(n, _)| n.trim().eq_ignore_ascii_case(name.trim()))
        {
            ctx.problem(
                0,
                header_line,
                None,
                format!("column mapping {name}={h}: `{name}` is already mapped to header `{other}`; map each column once"),
                "column mapping",
            );
            continue;
        }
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
}

/// The field index of each of [`COLUMNS`] (`None`: not in the log), or `None` when the
/// header has a problem; unknown headers go to `ignored` (or are problems when strict).
fn resolve_header(
    ctx: &mut Ctx<'_>,
    header_line: usize,
    header: &[String],
    options: &ReadOptions,
    ignored: &mut Vec<String>,
) -> Option<Vec<Option<usize>>> {
    check_mappings(ctx, header_line, header, options);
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
    ctx.problems.is_empty().then_some(cols)
}

/// The rows of a generic log: `header` (lower-cased) is on line `header_line`, `lines` are
/// the data lines (number, text); unknown columns go to `ignored`.
pub(super) fn generic_rows(
    ctx: &mut Ctx<'_>,
    header_line: usize,
    header: &[String],
    lines: &[(usize, &str)],
    options: &ReadOptions,
    ignored: &mut Vec<String>,
) -> Vec<LogRow> {
    let Some(cols) = resolve_header(ctx, header_line, header, options, ignored) else {
        return Vec::new();
    };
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
                Some(i) if name == "time" => match iso_time(fields[i].trim()) {
                    Some(t) => {
                        if !t.zone_given {
                            ctx.time_without_zone(row, line, i, &header[i], fields[i].trim());
                        }
                        Some(Some(t.unix_s))
                    }
                    None => num(ctx, row, line, i, name, fields[i]).map(Some),
                },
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

/// An ISO 8601 date-time of a `time` column.
#[derive(Debug, Clone, Copy, PartialEq)]
struct IsoTime {
    /// Unix seconds.
    unix_s: f64,
    /// Did the text give its zone (`Z` or `±HH:MM`)? Without one it is read as UTC.
    zone_given: bool,
}

/// An ISO 8601 date-time `YYYY-MM-DDTHH:MM:SS[.f]` in a `time` column, as Unix seconds:
/// with `Z` or a `±HH:MM` offset exactly; without a zone it is read as UTC and says so
/// ([`IsoTime::zone_given`]; the reader warns: differences between rows, which is what a
/// replay uses, are exact either way, the absolute time is not).
fn iso_time(t: &str) -> Option<IsoTime> {
    if t.len() < 19 || t.as_bytes().get(10) != Some(&b'T') {
        return None;
    }
    let split = t.len() - 6;
    let (clock, offset_s, zone_given) = match (t.get(..split), t.get(split..)) {
        (Some(c), Some(o))
            if (o.starts_with('+') || o.starts_with('-')) && o.get(3..4) == Some(":") =>
        {
            let sign = if o.starts_with('-') { -1.0 } else { 1.0 };
            let (h, m): (f64, f64) = (o.get(1..3)?.parse().ok()?, o.get(4..6)?.parse().ok()?);
            (c, sign * (h * 3600.0 + m * 60.0), true)
        }
        _ => match t.strip_suffix('Z') {
            Some(c) => (c, 0.0, true),
            None => (t, 0.0, false),
        },
    };
    let unix_s = lob_scenario::time::parse_utc(&format!("{clock}Z"))? - offset_s;
    Some(IsoTime { unix_s, zone_given })
}

#[cfg(test)]
mod iso_time_tests {
    use super::iso_time;

    #[test]
    fn iso_times_with_and_without_a_zone() {
        let utc = iso_time("2018-05-25T15:01:39Z").unwrap();
        assert!(utc.zone_given);
        let local = iso_time("2018-05-25T15:01:39").unwrap();
        assert_eq!((local.unix_s, local.zone_given), (utc.unix_s, false));
        let offset = iso_time("2018-05-25T12:31:39-02:30").unwrap();
        assert_eq!((offset.unix_s, offset.zone_given), (utc.unix_s, true));
        assert_eq!(iso_time("2018-05-25T15:01:3é"), None);
        assert_eq!(iso_time("12.5"), None);
    }
}

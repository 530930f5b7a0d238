//! UTC time stamps: ISO 8601 text ↔ Unix seconds (proleptic Gregorian calendar, no leap
//! seconds), for `[vehicle] start_time` and the time stamps of map and track outputs.

/// Days since 1970-01-01 of a civil date (H. Hinnant's `days_from_civil`).
fn days_from_civil(y: i64, m: i64, d: i64) -> i64 {
    let y = if m <= 2 { y - 1 } else { y };
    let era = y.div_euclid(400);
    let yoe = y - era * 400;
    let mp = (m + 9) % 12;
    let doy = (153 * mp + 2) / 5 + d - 1;
    let doe = yoe * 365 + yoe / 4 - yoe / 100 + doy;
    era * 146_097 + doe - 719_468
}

/// The civil date of a day count since 1970-01-01.
fn civil_from_days(z: i64) -> (i64, i64, i64) {
    let z = z + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z - era * 146_097;
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let d = doy - (153 * mp + 2) / 5 + 1;
    let m = if mp < 10 { mp + 3 } else { mp - 9 };
    (yoe + era * 400 + i64::from(m <= 2), m, d)
}

fn days_in_month(y: i64, m: i64) -> i64 {
    days_from_civil(
        if m == 12 { y + 1 } else { y },
        if m == 12 { 1 } else { m + 1 },
        1,
    ) - days_from_civil(y, m, 1)
}

/// Parses `YYYY-MM-DDTHH:MM:SS[.fff]Z` (or `+00:00`) into Unix seconds; `None` for anything
/// else (other offsets, out-of-range fields, years outside 1900–2200).
pub fn parse_utc(text: &str) -> Option<f64> {
    let t = text.trim();
    let body = t.strip_suffix('Z').or_else(|| t.strip_suffix("+00:00"))?;
    let (date, clock) = body.split_once('T')?;
    let mut d = date.split('-');
    let (y, mo, da) = (d.next()?, d.next()?, d.next()?);
    if d.next().is_some() || y.len() != 4 || mo.len() != 2 || da.len() != 2 {
        return None;
    }
    let (y, mo, da): (i64, i64, i64) = (y.parse().ok()?, mo.parse().ok()?, da.parse().ok()?);
    let mut c = clock.split(':');
    let (h, mi, s) = (c.next()?, c.next()?, c.next()?);
    if c.next().is_some() || h.len() != 2 || mi.len() != 2 || s.len() < 2 {
        return None;
    }
    let (h, mi): (i64, i64) = (h.parse().ok()?, mi.parse().ok()?);
    let s: f64 = s.parse().ok()?;
    let ok = (1900..=2200).contains(&y)
        && (1..=12).contains(&mo)
        && (1..=days_in_month(y, mo)).contains(&da)
        && (0..24).contains(&h)
        && (0..60).contains(&mi)
        && (0.0..60.0).contains(&s);
    ok.then(|| (days_from_civil(y, mo, da) * 86_400 + h * 3600 + mi * 60) as f64 + s)
}

/// Formats Unix seconds as `YYYY-MM-DDTHH:MM:SSZ`, with milliseconds when the time has a
/// fraction; `None` for a non-finite time or one outside years 1–9999.
pub fn format_utc(unix_s: f64) -> Option<String> {
    if !unix_s.is_finite() || !(-62_135_596_800.0..253_402_300_800.0).contains(&unix_s) {
        return None;
    }
    let ms = (unix_s * 1000.0).round() as i64;
    let (secs, frac) = (ms.div_euclid(1000), ms.rem_euclid(1000));
    let (days, rest) = (secs.div_euclid(86_400), secs.rem_euclid(86_400));
    let (y, m, d) = civil_from_days(days);
    let (h, mi, s) = (rest / 3600, rest % 3600 / 60, rest % 60);
    Some(if frac == 0 {
        format!("{y:04}-{m:02}-{d:02}T{h:02}:{mi:02}:{s:02}Z")
    } else {
        format!("{y:04}-{m:02}-{d:02}T{h:02}:{mi:02}:{s:02}.{frac:03}Z")
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn known_instants() {
        assert_eq!(parse_utc("1970-01-01T00:00:00Z"), Some(0.0));
        assert_eq!(parse_utc("2000-01-01T00:00:00Z"), Some(946_684_800.0));
        assert_eq!(
            format_utc(1_700_000_000.123).as_deref(),
            Some("2023-11-14T22:13:20.123Z")
        );
        assert_eq!(
            format_utc(951_782_400.0).as_deref(),
            Some("2000-02-29T00:00:00Z")
        );
    }

    #[test]
    fn round_trip_and_rejects() {
        for t in [0.0, 946_684_800.0, 1_709_164_800.5, 4_102_444_799.0] {
            let s = format_utc(t).unwrap();
            assert_eq!(parse_utc(&s), Some(t), "{s}");
        }
        for bad in [
            "2026-02-30T00:00:00Z",
            "2026-01-01 00:00:00Z",
            "2026-01-01T24:00:00Z",
            "2026-01-01T00:00:00+02:00",
            "yesterday",
        ] {
            assert_eq!(parse_utc(bad), None, "{bad}");
        }
        assert_eq!(format_utc(f64::NAN), None);
    }
}

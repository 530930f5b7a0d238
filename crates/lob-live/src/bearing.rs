//! One receiver line → one [`ReceivedBearing`], or a clear error naming what is wrong.
//!
//! Two line formats ([`LineFormat`]):
//! - **KrakenSDR** (`DOA_value.html`, SPEC §11): `epoch_ms, doa, confidence, rssi,
//!   frequency_hz, array, latency_ms, station, lat, lon, gps_heading, compass_heading, …`.
//!   The DoA is KrakenSDR's `360 − θ`: clockwise, relative to the array (its 0° is the
//!   vehicle's nose unless `array_offset_deg` says otherwise). The receiver's own GPS
//!   fields (position, heading = course over ground) are kept for the log only: the live
//!   loop places the bearing with the *autopilot's* position and heading (ATTITUDE yaw) at
//!   the bearing's time — in wind the course and the heading differ by the crab angle.
//!   The line is read by `lob_io::log::kraken::parse_line` (the reader of `lob-cli replay`).
//! - **Generic** (docs/live.md): NDJSON `{"time_s": …, "bearing_deg": …, "reference":
//!   "airframe" | "north", "confidence": …, "target": …}` or CSV
//!   `time_s,bearing_deg,reference[,confidence[,target]]` (a header line starting with
//!   `time_s` is skipped). `time_s` is Unix seconds on the autopilot's clock (the clock of
//!   its `SYSTEM_TIME`); `bearing_deg` is clockwise, from the nose (`airframe`) or from
//!   true north (`north`).

use lob_core::vocabulary::Named;
use lob_io::log::kraken;

/// What a bearing is measured from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Reference {
    /// Clockwise from the vehicle's nose: it becomes an azimuth with the vehicle's heading
    /// (ATTITUDE yaw) at the bearing's time.
    Airframe,
    /// Clockwise from true north (an azimuth already).
    North,
}

/// The names of the generic line's `reference` field (its serde names).
impl Named for Reference {
    const CONCEPT: &'static str = "bearing reference";
    const ALL: &'static [Self] = &[Reference::Airframe, Reference::North];
    fn name(&self) -> &'static str {
        match self {
            Reference::Airframe => "airframe",
            Reference::North => "north",
        }
    }
}

/// One bearing as the receiver reported it.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct ReceivedBearing {
    /// The receiver's time stamp, Unix seconds.
    pub time_unix_s: f64,
    /// The bearing, degrees clockwise from [`ReceivedBearing::reference`].
    pub bearing_deg: f64,
    /// What the bearing is measured from.
    pub reference: Reference,
    /// The receiver's confidence (KrakenSDR 0–99), when given.
    pub confidence: Option<f64>,
    /// The target (emitter) label, when given.
    pub target: Option<String>,
    /// The receiver's own GPS position `[lat, lon]` (KrakenSDR), kept for the log.
    pub receiver_latlon: Option<[f64; 2]>,
    /// The receiver's own GPS heading (a course over ground), kept for the log.
    pub receiver_course_deg: Option<f64>,
}

/// Reads one line; the error says what is wrong with it.
pub trait LineParser: Send {
    /// Parses one line (without its line break).
    fn parse_line(&self, line: &str) -> Result<Option<ReceivedBearing>, String>;
}

/// The line formats.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum LineFormat {
    /// KrakenSDR `DOA_value.html` lines; the array's 0° is `array_offset_deg` clockwise
    /// from the nose.
    Kraken {
        /// Clockwise angle of the array's 0° from the vehicle's nose, degrees.
        array_offset_deg: f64,
    },
    /// The generic NDJSON/CSV line stream.
    Generic,
}

impl LineParser for LineFormat {
    fn parse_line(&self, line: &str) -> Result<Option<ReceivedBearing>, String> {
        match *self {
            LineFormat::Kraken { array_offset_deg } => parse_kraken(line, array_offset_deg),
            LineFormat::Generic => parse_generic(line),
        }
    }
}

/// A KrakenSDR line (lob-io's per-line reader, the one `replay` uses for a KrakenSDR log).
/// Returns `Ok(None)` for an empty line.
pub fn parse_kraken(line: &str, array_offset_deg: f64) -> Result<Option<ReceivedBearing>, String> {
    let line = line.trim();
    if line.is_empty() {
        return Ok(None);
    }
    let k = kraken::parse_line(line, 1).map_err(|e| e.to_string())?;
    Ok(Some(ReceivedBearing {
        time_unix_s: k.epoch_ms as f64 / 1000.0,
        bearing_deg: (k.doa_deg + array_offset_deg).rem_euclid(360.0),
        reference: Reference::Airframe,
        confidence: Some(k.confidence),
        target: None,
        receiver_latlon: Some([k.lat_deg, k.lon_deg]),
        receiver_course_deg: k.gps_heading_deg,
    }))
}

#[derive(serde::Deserialize)]
#[serde(deny_unknown_fields)]
struct GenericJson {
    time_s: f64,
    bearing_deg: f64,
    reference: String,
    #[serde(default)]
    confidence: Option<f64>,
    #[serde(default)]
    target: Option<String>,
}

fn reference(s: &str) -> Result<Reference, String> {
    let s = s.trim();
    Reference::from_name(s).ok_or_else(|| {
        let names: Vec<String> = Reference::names().map(|n| format!("`{n}`")).collect();
        format!(
            "reference `{s}` is not a {} (one of {})",
            Reference::CONCEPT,
            names.join(", ")
        )
    })
}

/// The confidence on KrakenSDR's scale, 0 to [`kraken::MAX_CONFIDENCE`] (the range the
/// KrakenSDR line reader checks).
fn confidence_in_range(c: f64) -> Result<f64, String> {
    let c = finite("confidence", c)?;
    if (0.0..=kraken::MAX_CONFIDENCE).contains(&c) {
        Ok(c)
    } else {
        Err(format!(
            "confidence {c} is outside [0, {}] (KrakenSDR's scale)",
            kraken::MAX_CONFIDENCE
        ))
    }
}

fn finite(name: &str, v: f64) -> Result<f64, String> {
    if v.is_finite() {
        Ok(v)
    } else {
        Err(format!("{name} must be a finite number"))
    }
}

/// A generic NDJSON or CSV line. Returns `Ok(None)` for an empty line, a `#` comment or the
/// CSV header.
///
/// ```
/// use lob_live::bearing::{parse_generic, Reference};
/// let b = parse_generic(r#"{"time_s": 1700000000.5, "bearing_deg": -10, "reference": "airframe"}"#)?.unwrap();
/// assert_eq!((b.bearing_deg, b.reference), (350.0, Reference::Airframe));
/// assert_eq!(parse_generic("1700000000.5,350,airframe")?, Some(b));
/// assert!(parse_generic("1700000000.5,350").is_err());
/// # Ok::<(), String>(())
/// ```
pub fn parse_generic(line: &str) -> Result<Option<ReceivedBearing>, String> {
    let line = line.trim();
    if line.is_empty() || line.starts_with('#') || line.starts_with("time_s") {
        return Ok(None);
    }
    let (time_s, bearing_deg, reference, confidence, target) = if line.starts_with('{') {
        let j: GenericJson =
            serde_json::from_str(line).map_err(|e| format!("not a bearing JSON object: {e}"))?;
        (
            j.time_s,
            j.bearing_deg,
            reference(&j.reference)?,
            j.confidence,
            j.target,
        )
    } else {
        let f: Vec<&str> = line.split(',').map(str::trim).collect();
        if !(3..=5).contains(&f.len()) {
            return Err(format!(
                "{} fields: expected time_s,bearing_deg,reference[,confidence[,target]]",
                f.len()
            ));
        }
        let num = |i: usize, name: &str| -> Result<f64, String> {
            f[i].parse::<f64>()
                .map_err(|_| format!("field {} ({name}) `{}` is not a number", i + 1, f[i]))
        };
        let confidence = match f.get(3) {
            Some(s) if !s.is_empty() => Some(num(3, "confidence")?),
            _ => None,
        };
        let target = f.get(4).filter(|s| !s.is_empty()).map(|s| s.to_string());
        (
            num(0, "time_s")?,
            num(1, "bearing_deg")?,
            reference(f[2])?,
            confidence,
            target,
        )
    };
    if let Some(t) = &target {
        if t.contains(',') || t.contains('"') {
            return Err(format!("target `{t}` holds a comma or a quote"));
        }
    }
    Ok(Some(ReceivedBearing {
        time_unix_s: finite("time_s", time_s)?,
        bearing_deg: finite("bearing_deg", bearing_deg)?.rem_euclid(360.0),
        reference,
        confidence: confidence.map(confidence_in_range).transpose()?,
        target,
        receiver_latlon: None,
        receiver_course_deg: None,
    }))
}

#[cfg(test)]
mod tests {
    use super::*;

    const KRAKEN: &str =
        "1700000000123,350.5,42.0,-30.1,433000000,UCA,120,lob-test,-20.2,-67.5,88.0,,0";

    #[test]
    fn a_kraken_line_is_relative_to_the_array() {
        let b = parse_kraken(KRAKEN, 0.0).unwrap().unwrap();
        assert_eq!(b.time_unix_s, 1_700_000_000.123);
        assert_eq!(b.bearing_deg, 350.5);
        assert_eq!(b.reference, Reference::Airframe);
        assert_eq!(b.confidence, Some(42.0));
        assert_eq!(b.receiver_course_deg, Some(88.0));
        let turned = parse_kraken(KRAKEN, 20.0).unwrap().unwrap();
        assert!((turned.bearing_deg - 10.5).abs() < 1e-9);
    }

    #[test]
    fn a_malformed_kraken_line_is_a_clear_error() {
        let e = parse_kraken(
            "1700000000123,abc,42,-30,433000000,UCA,1,s,-20.2,-67.5,,,",
            0.0,
        )
        .unwrap_err();
        assert!(e.contains("doa"), "{e}");
        let e = parse_kraken("hello world", 0.0).unwrap_err();
        assert!(e.contains("KrakenSDR"), "{e}");
    }

    #[test]
    fn generic_lines_in_json_and_csv_agree() {
        let j = parse_generic(
            r#"{"time_s": 12.5, "bearing_deg": 370, "reference": "north", "confidence": 50}"#,
        )
        .unwrap()
        .unwrap();
        let c = parse_generic("12.5,370,north,50").unwrap().unwrap();
        assert_eq!(j, c);
        assert_eq!(c.bearing_deg, 10.0);
        assert_eq!(parse_generic("time_s,bearing_deg,reference").unwrap(), None);
        assert_eq!(parse_generic("").unwrap(), None);
        let t = parse_generic("1,2,airframe,,T2").unwrap().unwrap();
        assert_eq!(t.target.as_deref(), Some("T2"));
        assert_eq!(t.confidence, None);
    }

    #[test]
    fn bad_generic_lines_say_what_is_wrong() {
        assert!(parse_generic("1,2").unwrap_err().contains("2 fields"));
        assert!(parse_generic("1,x,north")
            .unwrap_err()
            .contains("bearing_deg"));
        assert!(parse_generic("1,2,up")
            .unwrap_err()
            .contains("reference `up`"));
        assert!(parse_generic(r#"{"time_s": 1}"#)
            .unwrap_err()
            .contains("JSON"));
        assert!(parse_generic("nan,2,north").unwrap_err().contains("finite"));
        let e = parse_generic("1,2,up").unwrap_err();
        assert!(e.contains("`airframe`, `north`"), "{e}");
    }

    #[test]
    fn a_generic_confidence_is_range_checked_like_krakensdrs() {
        assert_eq!(
            parse_generic("1,2,north,0").unwrap().unwrap().confidence,
            Some(0.0)
        );
        assert_eq!(
            parse_generic("1,2,north,100").unwrap().unwrap().confidence,
            Some(100.0)
        );
        for bad in ["1,2,north,-1", "1,2,north,100.5", "1,2,north,1e9"] {
            let e = parse_generic(bad).unwrap_err();
            assert!(
                e.contains("confidence") && e.contains("[0, 100]"),
                "{bad}: {e}"
            );
        }
        let e = parse_generic(
            r#"{"time_s": 1, "bearing_deg": 2, "reference": "north", "confidence": 101}"#,
        )
        .unwrap_err();
        assert!(e.contains("outside [0, 100]"), "{e}");
    }

    #[test]
    fn the_reference_names_are_its_serde_names() {
        for r in Reference::ALL {
            let json = serde_json::to_string(r).unwrap();
            assert_eq!(json, format!("\"{}\"", r.name()));
            assert_eq!(Reference::from_name(r.name()), Some(*r));
        }
    }
}

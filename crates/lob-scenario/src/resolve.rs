//! File → [`Scenario`]: applies [`crate::defaults`], checks every value and collects *all*
//! problems (not only the first) with their spans.

use crate::defaults as d;
use crate::error::{Problem, ProblemKind, ScenarioError};
use crate::geo::GeoFrame;
use crate::model::*;
use crate::schema::*;
use lob_core::integrity::Policy;
use lob_core::plan::PlanError;
use lob_core::sim::config::{MAX_CIRCLES, MAX_POLYGONS, MAX_POLYGON_VERTICES, MAX_TARGETS};
use lob_core::sim::mission::MAX_LOBS_PER_TARGET;
use lob_core::vocabulary::Named;
use miette::NamedSource;
use std::ops::Range;
use toml::Spanned;

/// The closest of `options` to `key`, when it is close enough to be a likely misspelling.
pub fn did_you_mean<'a>(key: &str, options: &[&'a str]) -> Option<&'a str> {
    options
        .iter()
        .map(|o| (strsim::jaro_winkler(key, o), *o))
        .filter(|(score, _)| *score >= 0.8)
        .max_by(|a, b| a.0.total_cmp(&b.0))
        .map(|(_, o)| o)
}

/// The value span of the key whose span is `key` anywhere in the document.
fn value_span_of(t: &toml::de::DeTable<'_>, key: &Range<usize>) -> Option<(Range<usize>, bool)> {
    fn in_value(v: &toml::de::DeValue<'_>, key: &Range<usize>) -> Option<(Range<usize>, bool)> {
        match v {
            toml::de::DeValue::Table(t) => value_span_of(t, key),
            toml::de::DeValue::Array(a) => a.iter().find_map(|x| in_value(x.get_ref(), key)),
            _ => None,
        }
    }
    for (k, v) in t.iter() {
        if k.span() == *key {
            let is_table = matches!(v.get_ref(), toml::de::DeValue::Table(_))
                || matches!(v.get_ref(), toml::de::DeValue::Array(a)
                    if a.iter().any(|x| matches!(x.get_ref(), toml::de::DeValue::Table(_))));
            return Some((v.span(), is_table));
        }
        if let Some(r) = in_value(v.get_ref(), key) {
            return Some(r);
        }
    }
    None
}

/// Blanks `key = value` (and a comma after it) with spaces, keeping every byte offset and
/// line of the text, so that later errors still point into the original file.
fn blank_key(text: &mut [u8], key: &Range<usize>, value: &Range<usize>) {
    let end = value.end.min(text.len());
    for b in text.iter_mut().take(end).skip(key.start) {
        if *b != b'\n' {
            *b = b' ';
        }
    }
    let mut i = end;
    while i < text.len() && (text[i] == b' ' || text[i] == b'\t') {
        i += 1;
    }
    if i < text.len() && text[i] == b',' {
        text[i] = b' ';
    }
}

/// The fields listed by serde's "unknown field `x`, expected one of `a`, `b`" message.
fn expected_fields(message: &str) -> Vec<&str> {
    message
        .split_once("expected")
        .map(|(_, list)| list.split('`').skip(1).step_by(2).collect())
        .unwrap_or_default()
}

/// A one-token TOML value of the type a serde "invalid type: …, expected T" message names,
/// to stand in for a wrongly typed value so that the rest of the file is still checked;
/// `None` for a type without one (a table, an array, a vocabulary word).
fn stand_in(message: &str) -> Option<&'static str> {
    let expected = message.rsplit_once("expected ")?.1.trim();
    let integer = |e: &str| {
        e.len() > 1
            && (e.starts_with('u') || e.starts_with('i'))
            && e[1..].bytes().all(|b| b.is_ascii_digit())
    };
    Some(match expected {
        // A TOML integer reads as a float too.
        "f64" | "f32" => "0",
        "a boolean" => "true",
        "a string" | "a borrowed string" => "''",
        e if integer(e) => "0",
        _ => return None,
    })
}

/// The span in the file of `span` in a working copy into which `inserted` bytes were put
/// ((offset in the copy as it is now, count)).
fn to_file_span(inserted: &[(usize, usize)], span: &Range<usize>) -> Range<usize> {
    let before = |at: usize| -> usize {
        inserted
            .iter()
            .filter(|(offset, _)| *offset <= at)
            .map(|(_, count)| count)
            .sum()
    };
    span.start.saturating_sub(before(span.start))..span.end.saturating_sub(before(span.end))
}

/// Most problems set aside (unknown keys, wrongly typed values) before the file is resolved.
const MAX_SET_ASIDE: usize = 64;

/// Parses and resolves the text of a scenario file; `file` names it in messages. Every
/// problem is reported at once: unknown keys (each with "did you mean" when one is close)
/// are collected and set aside, and a wrongly typed number, integer, boolean or string gets
/// a stand-in of its type, so that the rest of the file is still checked.
pub fn parse_str(file: &str, text: &str) -> Result<Scenario, ScenarioError> {
    let mut work: Vec<u8> = text.as_bytes().to_vec();
    // Bytes inserted into `work` by stand-ins longer than the value they replace: (offset in
    // `work`, count). Spans in `work` map back to the file through them.
    let mut inserted: Vec<(usize, usize)> = Vec::new();
    let mut early: Vec<Problem> = Vec::new();
    let raw: Option<ScenarioFile> = loop {
        let current = String::from_utf8_lossy(&work).into_owned();
        let e = match toml::from_str::<ScenarioFile>(&current) {
            Ok(raw) => break Some(raw),
            Err(e) => e,
        };
        let work_span = e.span().unwrap_or(0..0);
        let span = to_file_span(&inserted, &work_span);
        let message = e.message().trim().to_string();
        let kind = if message.starts_with("unknown field") {
            ProblemKind::UnknownKey
        } else if message.starts_with("invalid type")
            || message.starts_with("missing field")
            || message.starts_with("invalid length")
            || message.starts_with("invalid value")
        {
            ProblemKind::Type
        } else {
            ProblemKind::Syntax
        };
        let label = match kind {
            ProblemKind::UnknownKey => "unknown key",
            ProblemKind::Type => "wrong type or missing key",
            _ => "here",
        };
        let help = match kind {
            ProblemKind::UnknownKey => {
                let key = text
                    .get(span.clone())
                    .unwrap_or("")
                    .trim_matches(['"', '\'']);
                Some(match did_you_mean(key, &expected_fields(&message)) {
                    Some(m) => {
                        format!("did you mean `{m}`? (docs/scenario-format.md lists every key)")
                    }
                    None => "see docs/scenario-format.md for every key of each table".to_string(),
                })
            }
            _ => None,
        };
        let replacement = (kind == ProblemKind::Type)
            .then(|| stand_in(&message))
            .flatten();
        early.push(Problem::at(
            kind,
            file,
            text,
            span.clone(),
            message,
            label,
            help,
        ));
        if early.len() >= MAX_SET_ASIDE {
            break None;
        }
        match kind {
            // Set the unknown key aside and parse again; stop where that is not possible.
            ProblemKind::UnknownKey => {
                let Ok(doc) = toml::de::DeTable::parse(&current) else {
                    break None;
                };
                match value_span_of(doc.get_ref(), &work_span) {
                    Some((value, false)) => blank_key(&mut work, &work_span, &value),
                    _ => break None,
                }
            }
            // A value of the wrong type (the span is the value): a stand-in of the expected
            // type, padded with spaces (or, when longer, with the extra bytes noted), and
            // parse again for the file's other type errors and unknown keys. The values are
            // then not resolved, so no stand-in is ever judged as the file's value.
            ProblemKind::Type => {
                let slot = work_span.clone();
                let fits_on_its_line = !slot.is_empty()
                    && slot.end <= work.len()
                    && !work[slot.clone()].contains(&b'\n');
                match replacement.filter(|_| fits_on_its_line) {
                    Some(v) => {
                        let mut value = v.as_bytes().to_vec();
                        if value.len() < slot.len() {
                            value.resize(slot.len(), b' ');
                        } else if value.len() > slot.len() {
                            let count = value.len() - slot.len();
                            // Earlier insertions after this one move along with the text.
                            for (offset, _) in &mut inserted {
                                if *offset > slot.end {
                                    *offset += count;
                                }
                            }
                            inserted.push((slot.end, count));
                        }
                        work.splice(slot, value);
                    }
                    None => break None,
                }
            }
            _ => break None,
        }
    };
    // Stand-ins are not the file's values: with one, the values are not judged further.
    let stood_in = early.iter().any(|p| p.kind == ProblemKind::Type);
    let Some(raw) = raw.filter(|_| !stood_in) else {
        early.sort_by_key(|p| (p.line, p.column));
        return Err(invalid(file, text, early));
    };
    let default_name = std::path::Path::new(file)
        .file_stem()
        .and_then(|s| s.to_str())
        .unwrap_or("scenario")
        .to_string();
    let mut r = Resolver {
        file,
        text,
        problems: Vec::new(),
    };
    let scenario = r.scenario(raw, default_name);
    if r.problems.is_empty() && early.is_empty() {
        if let Some(s) = scenario {
            return Ok(s);
        }
    }
    let mut problems = early;
    problems.extend(r.problems);
    problems.sort_by_key(|p| (p.line, p.column));
    Err(invalid(file, text, problems))
}

/// Reads and resolves a scenario file.
pub fn load(path: &std::path::Path) -> Result<Scenario, ScenarioError> {
    let shown = path.display().to_string();
    let text = std::fs::read_to_string(path).map_err(|source| ScenarioError::Io {
        path: shown.clone(),
        source,
    })?;
    parse_str(&shown, &text)
}

fn invalid(file: &str, text: &str, problems: Vec<Problem>) -> ScenarioError {
    ScenarioError::Invalid {
        src: NamedSource::new(file, text.to_string()).with_language("TOML"),
        problems,
    }
}

struct Resolver<'a> {
    file: &'a str,
    text: &'a str,
    problems: Vec<Problem>,
}

impl Resolver<'_> {
    fn problem(&mut self, span: Range<usize>, message: impl Into<String>, label: &str) {
        let p = Problem::at(
            ProblemKind::Semantic,
            self.file,
            self.text,
            span,
            message,
            label,
            None,
        );
        self.problems.push(p);
    }

    fn problem_help(
        &mut self,
        span: Range<usize>,
        message: impl Into<String>,
        label: &str,
        help: &str,
    ) {
        let p = Problem::at(
            ProblemKind::Semantic,
            self.file,
            self.text,
            span,
            message,
            label,
            Some(help.to_string()),
        );
        self.problems.push(p);
    }

    /// A finite number satisfying `ok`, or the default.
    /// An optional angle offset in degrees that must lie in (−90°, 90°) (bias, noise bounds).
    fn offset_deg(&mut self, v: &Option<Spanned<f64>>, default: f64, key: &str) -> f64 {
        self.num(v, default, key, |x| x.abs() < 90.0, "must be in (-90, 90)")
    }

    fn num(
        &mut self,
        v: &Option<Spanned<f64>>,
        default: f64,
        key: &str,
        ok: impl Fn(f64) -> bool,
        rule: &str,
    ) -> f64 {
        match v {
            None => default,
            Some(s) => {
                let x = *s.get_ref();
                if !x.is_finite() {
                    self.problem(
                        s.span(),
                        format!("`{key}` must be a finite number, got {x}"),
                        "not finite",
                    );
                    default
                } else if !ok(x) {
                    self.problem(
                        s.span(),
                        format!("`{key}` = {x} is out of range: {rule}"),
                        rule,
                    );
                    default
                } else {
                    x
                }
            }
        }
    }

    fn count(&mut self, v: &Option<Spanned<i64>>, default: u32, key: &str, min: i64) -> u32 {
        match v {
            None => default,
            Some(s) => {
                let x = *s.get_ref();
                if x < min || x > i64::from(u32::MAX) {
                    self.problem(
                        s.span(),
                        format!("`{key}` = {x} is out of range: must be an integer ≥ {min}"),
                        "out of range",
                    );
                    default
                } else {
                    x as u32
                }
            }
        }
    }

    fn count_in(&mut self, v: &Option<Spanned<i64>>, min: i64, max: i64, key: &str) -> u32 {
        match v {
            None => min as u32,
            Some(s) => {
                let x = *s.get_ref();
                if x < min || x > max {
                    self.problem(
                        s.span(),
                        format!(
                            "`{key}` = {x} is out of range: must be an integer in [{min}, {max}]"
                        ),
                        "out of range",
                    );
                    min as u32
                } else {
                    x as u32
                }
            }
        }
    }

    fn seed(&mut self, v: &Option<Spanned<i64>>, default: u64, key: &str) -> u64 {
        match v {
            None => default,
            Some(s) => {
                let x = *s.get_ref();
                if x < 0 {
                    self.problem(s.span(), format!("`{key}` = {x} must be ≥ 0"), "negative");
                    default
                } else {
                    x as u64
                }
            }
        }
    }

    /// A core vocabulary value ([`Named`]) by its name: the accepted names are the enum's.
    fn choice<T: Named>(
        &mut self,
        v: &Option<Spanned<String>>,
        default: &str,
        key: &str,
        options: &[T],
    ) -> Option<T> {
        let named: Vec<(&str, T)> = options.iter().map(|o| (o.name(), *o)).collect();
        self.choice_of(v, default, key, &named)
    }

    /// One of `options` (name, value) by its name.
    fn choice_of<T: Copy>(
        &mut self,
        v: &Option<Spanned<String>>,
        default: &str,
        key: &str,
        options: &[(&str, T)],
    ) -> Option<T> {
        let (name, span) = match v {
            None => (default.to_string(), None),
            Some(s) => (s.get_ref().clone(), Some(s.span())),
        };
        if let Some((_, t)) = options.iter().find(|(n, _)| *n == name) {
            return Some(*t);
        }
        let list = options
            .iter()
            .map(|(n, _)| format!("`{n}`"))
            .collect::<Vec<_>>()
            .join(", ");
        self.problem(
            span.unwrap_or(0..0),
            format!("`{key}` = \"{name}\" is not one of {list}"),
            "unknown choice",
        );
        None
    }

    fn xy(&mut self, p: &Spanned<Pair>, key: &str) -> Option<Xy> {
        let [x, y] = *p.get_ref();
        if x.is_finite() && y.is_finite() {
            self.in_frame(p.span(), key, [x, y])
        } else {
            self.problem(
                p.span(),
                format!("`{key}` must be two finite numbers [x, y]"),
                "not finite",
            );
            None
        }
    }

    fn latlon(&mut self, p: [f64; 2], span: Range<usize>, key: &str) -> Option<LatLonDeg> {
        let [lat, lon] = p;
        if !(lat.is_finite() && (-90.0..=90.0).contains(&lat)) {
            self.problem(
                span,
                format!("`{key}`: latitude {lat} is out of range [-90, 90]"),
                "latitude out of range",
            );
            return None;
        }
        if !(lon.is_finite() && (-180.0..=180.0).contains(&lon)) {
            self.problem(
                span,
                format!("`{key}`: longitude {lon} is out of range [-180, 180]"),
                "longitude out of range",
            );
            return None;
        }
        Some(LatLonDeg {
            lat_deg: lat,
            lon_deg: lon,
        })
    }

    /// A point given as either `key = [x, y]` or `key_latlon = [lat, lon]`.
    fn point(
        &mut self,
        xy: &Option<Spanned<Pair>>,
        ll: &Option<Spanned<Pair>>,
        geo: Option<&GeoFrame>,
        key: &str,
        table_span: Range<usize>,
        required: bool,
    ) -> Option<Xy> {
        match (xy, ll) {
            (Some(a), Some(b)) => {
                let span = a.span().start.min(b.span().start)..a.span().end.max(b.span().end);
                self.problem(
                    span,
                    format!("give `{key}` either in metres or as lat/lon, not both"),
                    "given twice",
                );
                None
            }
            (Some(a), None) => self.xy(a, key),
            (None, Some(b)) => self.latlon_point(b, geo, key),
            (None, None) => {
                if required {
                    self.problem(
                        table_span,
                        format!(
                            "missing the position `{key}` (local [x, y] in metres, or lat/lon)"
                        ),
                        "in this table",
                    );
                }
                None
            }
        }
    }

    /// A local point within the frame's stated range of the origin.
    fn in_frame(&mut self, span: Range<usize>, key: &str, p: Xy) -> Option<Xy> {
        let limit = crate::limits::MAX_ORIGIN_DISTANCE_M;
        let d = p[0].hypot(p[1]);
        if d <= limit {
            Some(p)
        } else {
            self.problem(
                span,
                format!(
                    "`{key}` is {} from the origin, beyond the local frame's limit of {:.0} km",
                    crate::geo::km(d),
                    limit / 1000.0
                ),
                "too far from the origin",
            );
            None
        }
    }

    fn geo_point(
        &mut self,
        g: &GeoFrame,
        ll: LatLonDeg,
        span: Range<usize>,
        key: &str,
    ) -> Option<Xy> {
        match g.to_local_checked(ll) {
            Ok(xy) => Some(xy),
            Err(msg) => {
                self.problem(span, format!("`{key}`: {msg}"), "too far from the origin");
                None
            }
        }
    }

    fn latlon_point(&mut self, b: &Spanned<Pair>, geo: Option<&GeoFrame>, key: &str) -> Option<Xy> {
        let ll = self.latlon(*b.get_ref(), b.span(), key)?;
        match geo {
            Some(g) => self.geo_point(g, ll, b.span(), key),
            None => {
                self.problem_help(
                    b.span(),
                    format!("`{key}` is lat/lon but the scenario has no `[origin]`"),
                    "needs an origin",
                    "add `[origin]` with `lat_deg` and `lon_deg`",
                );
                None
            }
        }
    }

    fn polygon(
        &mut self,
        xy: &Option<Spanned<Vec<Pair>>>,
        ll: &Option<Spanned<Vec<Pair>>>,
        geo: Option<&GeoFrame>,
        key: &str,
        table_span: Range<usize>,
    ) -> Option<Vec<Xy>> {
        let (span, pts): (Range<usize>, Vec<Xy>) = match (xy, ll) {
            (Some(_), Some(b)) => {
                self.problem(
                    b.span(),
                    format!("give `{key}` either in metres or as lat/lon, not both"),
                    "given twice",
                );
                return None;
            }
            (Some(a), None) => {
                if a.get_ref()
                    .iter()
                    .any(|p| !(p[0].is_finite() && p[1].is_finite()))
                {
                    self.problem(
                        a.span(),
                        format!("`{key}` must be finite numbers"),
                        "not finite",
                    );
                    return None;
                }
                for p in a.get_ref() {
                    self.in_frame(a.span(), key, *p)?;
                }
                (a.span(), a.get_ref().clone())
            }
            (None, Some(b)) => {
                let Some(g) = geo else {
                    self.problem_help(
                        b.span(),
                        format!("`{key}_latlon` is lat/lon but the scenario has no `[origin]`"),
                        "needs an origin",
                        "add `[origin]` with `lat_deg` and `lon_deg`",
                    );
                    return None;
                };
                let mut out = Vec::new();
                for p in b.get_ref() {
                    let ll = self.latlon(*p, b.span(), key)?;
                    out.push(self.geo_point(g, ll, b.span(), key)?);
                }
                (b.span(), out)
            }
            (None, None) => {
                self.problem(table_span, format!("missing `{key}`"), "in this table");
                return None;
            }
        };
        if pts.len() > MAX_POLYGON_VERTICES {
            self.problem(
                span,
                format!(
                    "`{key}` has {} vertices; at most {MAX_POLYGON_VERTICES} are supported",
                    pts.len()
                ),
                "too many vertices",
            );
            return None;
        }
        if pts.len() < 3 {
            self.problem(
                span,
                format!("`{key}` needs at least 3 vertices, got {}", pts.len()),
                "too few vertices",
            );
            return None;
        }
        let area2: f64 = (0..pts.len())
            .map(|i| {
                let a = pts[i];
                let b = pts[(i + 1) % pts.len()];
                a[0] * b[1] - b[0] * a[1]
            })
            .sum();
        if !(area2.abs() > 0.0) {
            self.problem(
                span,
                format!("`{key}` encloses no area"),
                "degenerate polygon",
            );
            return None;
        }
        if let Some((i, j)) = self_intersection(&pts) {
            self.problem(
                span,
                format!(
                    "`{key}` is self-intersecting: edge {}–{} crosses edge {}–{} (vertices numbered from 1); give the outline in order",
                    i + 1,
                    (i + 1) % pts.len() + 1,
                    j + 1,
                    (j + 1) % pts.len() + 1
                ),
                "self-intersecting polygon",
            );
            return None;
        }
        // Store counter-clockwise (SPEC §3 polygons are CCW).
        let mut pts = pts;
        if area2 < 0.0 {
            pts.reverse();
        }
        Some(pts)
    }

    fn scenario(&mut self, raw: ScenarioFile, default_name: String) -> Option<Scenario> {
        // Origin first: later positions may be lat/lon.
        let origin = raw.origin.as_ref().and_then(|o| {
            let lat = o.get_ref().lat_deg.clone();
            let lon = o.get_ref().lon_deg.clone();
            let span = lat.span().start.min(lon.span().start)..lat.span().end.max(lon.span().end);
            self.latlon([*lat.get_ref(), *lon.get_ref()], span, "origin")
        });
        if let (Some(o), Some(raw_origin)) = (origin, raw.origin.as_ref()) {
            if let Err(e) = GeoFrame::try_new(o) {
                self.problem(
                    raw_origin.span(),
                    format!("`[origin]` cannot anchor a local frame: {e}"),
                    "unusable origin",
                );
            }
        }
        let geo = origin.map(GeoFrame::new);
        let geo = geo.as_ref();

        let seed = self.seed(&raw.seed, d::SEED, "seed");

        // [agent]
        let agent_span = raw.agent.span();
        let a = raw.agent.into_inner();
        let start = self.point(
            &a.start,
            &a.start_latlon,
            geo,
            "start",
            agent_span.clone(),
            true,
        );
        let heading_deg = match (&a.heading_deg, &a.heading_azimuth_deg) {
            (Some(_), Some(z)) => {
                self.problem(
                    z.span(),
                    "give `heading_deg` or `heading_azimuth_deg`, not both",
                    "given twice",
                );
                d::HEADING_DEG
            }
            (None, Some(z)) => {
                90.0 - self.num(
                    &Some(z.clone()),
                    0.0,
                    "heading_azimuth_deg",
                    |v| (-360.0..=360.0).contains(&v),
                    "must be in [-360, 360] degrees",
                )
            }
            (h, None) => self.num(
                h,
                d::HEADING_DEG,
                "heading_deg",
                |v| (-360.0..=360.0).contains(&v),
                "must be in [-360, 360] degrees",
            ),
        };
        let second_fix = self.point(
            &a.second_fix,
            &a.second_fix_latlon,
            geo,
            "second_fix",
            agent_span.clone(),
            false,
        );
        let speed_mps = self.num(
            &a.speed_mps,
            d::SPEED_MPS,
            "speed_mps",
            |v| v > 0.0,
            "must be > 0",
        );
        let dt_s = self.num(&a.dt_s, d::DT_S, "dt_s", |v| v > 0.0, "must be > 0");
        let max_turn_rate_deg_s = self.num(
            &a.max_turn_rate_deg_s,
            d::MAX_TURN_RATE_DEG_S,
            "max_turn_rate_deg_s",
            |v| v > 0.0 && v <= 360.0,
            "must be in (0, 360]",
        );
        let motion = self.choice(&a.motion, d::MOTION, "motion", Motion::ALL);
        let altitude_m = self.num(
            &a.altitude_m,
            d::ALTITUDE_M,
            "altitude_m",
            |v| v > 0.0,
            "must be > 0",
        );

        // [vehicle]
        let vehicle = self.vehicle(raw.vehicle.as_ref(), altitude_m);

        // [sensor]
        let s = raw.sensor.unwrap_or(SensorFile {
            epsilon_deg: None,
            noise: None,
            bias_deg: None,
            outlier_rate: None,
            outlier_magnitude_deg: None,
            sigma_deg: None,
            position_sigma_m: None,
        });
        let epsilon_deg = self.num(
            &s.epsilon_deg,
            d::EPSILON_DEG,
            "epsilon_deg",
            |v| v > 0.0 && v < 90.0,
            "must satisfy 0 < ε < 90",
        );
        let noise = match &s.noise {
            None => Some(NoiseModel::Uniform {
                low_deg: d::NOISE_LOW_DEG,
                high_deg: d::NOISE_HIGH_DEG,
            }),
            Some(n) => self.noise(n),
        };
        let bias_deg = self.offset_deg(&s.bias_deg, d::BIAS_DEG, "bias_deg");
        let outlier_rate = self.num(
            &s.outlier_rate,
            d::OUTLIER_RATE,
            "outlier_rate",
            |v| (0.0..=1.0).contains(&v),
            "must be in [0, 1]",
        );
        let outlier_magnitude_deg = self.num(
            &s.outlier_magnitude_deg,
            d::OUTLIER_MAGNITUDE_DEG,
            "outlier_magnitude_deg",
            |v| (0.0..180.0).contains(&v),
            "must be in [0, 180)",
        );
        let position_sigma_m = self.num(
            &s.position_sigma_m,
            0.0,
            "position_sigma_m",
            |v| (0.0..=1000.0).contains(&v),
            "must be in [0, 1000] m",
        );
        let sigma_deg = s.sigma_deg.as_ref().map(|_| {
            self.num(
                &s.sigma_deg,
                1.0,
                "sigma_deg",
                |v| v > 0.0 && v < 90.0,
                "must be in (0, 90)",
            )
        });

        // [[targets]]
        let targets_span = raw.targets.span();
        let mut targets = Vec::new();
        if raw.targets.get_ref().is_empty() {
            self.problem(
                targets_span.clone(),
                "a scenario needs at least one `[[targets]]` entry",
                "no targets",
            );
        }
        for (i, t) in raw.targets.get_ref().iter().enumerate() {
            let span = t.span();
            let tf = t.get_ref();
            if let Some(p) = self.point(&tf.xy, &tf.latlon, geo, "xy", span.clone(), true) {
                if let Some((j, _)) = targets
                    .iter()
                    .enumerate()
                    .find(|(_, o): &(usize, &Target)| dist(o.position, p) < d::DUPLICATE_FIX_M)
                {
                    self.problem(
                        span.clone(),
                        format!(
                            "target {} is at the same position as target {}",
                            i + 1,
                            j + 1
                        ),
                        "duplicate target",
                    );
                }
                let name = tf.name.clone().unwrap_or_else(|| format!("T{}", i + 1));
                targets.push(Target { name, position: p });
            }
        }
        if targets.len() > MAX_TARGETS {
            self.problem(
                targets_span.clone(),
                format!(
                    "{} targets given; at most {MAX_TARGETS} are supported",
                    targets.len()
                ),
                "too many targets",
            );
        }
        if let Some(st) = start {
            for t in &targets {
                if dist(t.position, st) < d::MIN_TARGET_DISTANCE_M {
                    let span = a
                        .start
                        .as_ref()
                        .or(a.start_latlon.as_ref())
                        .map_or(agent_span.clone(), |s| s.span());
                    self.problem(span, format!("the start is on top of target `{}` (closer than {} m): its bearing is undefined", t.name, d::MIN_TARGET_DISTANCE_M), "start on a target");
                }
            }
        }
        if let (Some(sf), Some(st)) = (second_fix, start) {
            let span = a
                .second_fix
                .as_ref()
                .or(a.second_fix_latlon.as_ref())
                .map_or(agent_span.clone(), |s| s.span());
            if dist(sf, st) < d::DUPLICATE_FIX_M {
                self.problem(
                    span.clone(),
                    "`second_fix` is the start position again (duplicate fix)",
                    "duplicate fix",
                );
            }
            for t in &targets {
                if dist(t.position, sf) < d::MIN_TARGET_DISTANCE_M {
                    self.problem(
                        span.clone(),
                        format!("`second_fix` is on top of target `{}`", t.name),
                        "on a target",
                    );
                }
            }
        }

        // [planner]
        let p = raw.planner.unwrap_or(PlannerFile {
            preset: None,
            path: None,
            cost: None,
            ellipse: None,
            strategy: None,
            samples: None,
            horizon: None,
            thesis_filter: None,
            estimator: None,
            guidance: None,
            pass_by_m: None,
            keep_out_margin: None,
            keep_out_margin_m: None,
            keep_out_margin_k: None,
            keep_out_margin_min_m: None,
            keep_out_m: None,
            orbit_center: None,
            orbit_radius_m: None,
            shrink_per_turn_m: None,
        });
        let preset = self.choice(&p.preset, d::PRESET, "preset", Preset::ALL);
        let path = self.path(&p, start, &targets);
        let cost = match &p.cost {
            None => Some(None),
            Some(_) => self.choice(&p.cost, "", "cost", CostKind::ALL).map(Some),
        };
        let ellipse = match &p.ellipse {
            None => Some(None),
            Some(_) => self
                .choice(&p.ellipse, "", "ellipse", EllipseMethod::ALL)
                .map(Some),
        };
        let estimator = match &p.estimator {
            None => Some(None),
            Some(_) => self
                .choice(&p.estimator, "", "estimator", Estimator::ALL)
                .map(Some),
        };
        // The parameters left out are the preset's; after an unknown preset (reported
        // above) they are not checked against a preset the file did not ask for.
        let (guidance, keep_out_margin) = match preset {
            Some(base) => (self.guidance(&p, base), self.keep_out_margin(&p, base)),
            None => (None, None),
        };
        let strategy = self.choice(
            &p.strategy,
            d::STRATEGY,
            "strategy",
            MultiTargetStrategy::ALL,
        );
        let samples = p
            .samples
            .as_ref()
            .map(|_| self.count(&p.samples, 0, "samples", 2));
        let horizon = p
            .horizon
            .as_ref()
            .map(|_| self.count_in(&p.horizon, 1, 8, "horizon"));
        let keep_out_m = self.num(
            &p.keep_out_m,
            d::KEEP_OUT_M,
            "keep_out_m",
            |v| v >= 0.0,
            "must be ≥ 0",
        );

        // [goal]
        let g = raw.goal.unwrap_or(GoalFile {
            semi_major_m: None,
            max_measurements: None,
            max_time_s: None,
            ellipse: None,
        });
        let goal_ellipse = self.choice(&g.ellipse, d::GOAL_ELLIPSE, "ellipse", EllipseMethod::ALL);
        let goal = Goal {
            semi_major_m: self.num(
                &g.semi_major_m,
                d::GOAL_SEMI_MAJOR_M,
                "semi_major_m",
                |v| v > 0.0,
                "must be > 0",
            ),
            max_measurements: match &g.max_measurements {
                None => d::MAX_MEASUREMENTS,
                Some(_) => self.count_in(
                    &g.max_measurements,
                    2,
                    MAX_LOBS_PER_TARGET as i64,
                    "max_measurements",
                ),
            },
            max_time_s: g
                .max_time_s
                .as_ref()
                .map(|_| self.num(&g.max_time_s, 0.0, "max_time_s", |v| v > 0.0, "must be > 0")),
            ellipse: goal_ellipse?,
        };

        // [search_area]
        let search_area = match &raw.search_area {
            None => SearchArea::Square {
                center: None,
                half_side_m: d::SEARCH_HALF_SIDE_M,
            },
            Some(sa) => {
                let span = sa.span();
                let f = sa.get_ref();
                if let Some(poly) = &f.polygon {
                    if f.half_side_m.is_some() || f.center.is_some() {
                        self.problem(span.clone(), "`[search_area]` is either a square (`half_side_m`, `center`) or a `polygon`, not both", "mixed");
                    }
                    let verts = self
                        .polygon(&Some(poly.clone()), &None, geo, "polygon", span)
                        .unwrap_or_default();
                    SearchArea::Polygon { vertices: verts }
                } else {
                    let center = f.center.as_ref().and_then(|c| self.xy(c, "center"));
                    let half_side_m = self.num(
                        &f.half_side_m,
                        d::SEARCH_HALF_SIDE_M,
                        "half_side_m",
                        |v| v > 0.0,
                        "must be > 0",
                    );
                    SearchArea::Square {
                        center,
                        half_side_m,
                    }
                }
            }
        };

        // [[zones]]
        let mut zones = Vec::new();
        for z in raw.zones.iter().flatten() {
            let span = z.span();
            let f = z.get_ref();
            let is_circle = f.center.is_some() || f.center_latlon.is_some() || f.radius_m.is_some();
            let is_polygon = f.vertices.is_some() || f.vertices_latlon.is_some();
            if is_circle && is_polygon {
                self.problem(span, "a zone is either a circle (`center` + `radius_m`) or a polygon (`vertices`), not both", "mixed zone");
                continue;
            }
            if is_polygon {
                if let Some(v) =
                    self.polygon(&f.vertices, &f.vertices_latlon, geo, "vertices", span)
                {
                    zones.push(Zone::Polygon {
                        name: f.name.clone(),
                        vertices: v,
                    });
                }
                continue;
            }
            let center = self.point(
                &f.center,
                &f.center_latlon,
                geo,
                "center",
                span.clone(),
                true,
            );
            let radius = match &f.radius_m {
                None => {
                    self.problem(
                        span.clone(),
                        "a circular zone needs `radius_m`",
                        "no radius",
                    );
                    None
                }
                Some(_) => Some(self.num(&f.radius_m, 0.0, "radius_m", |v| v > 0.0, "must be > 0")),
            };
            if let (Some(c), Some(r)) = (center, radius) {
                if r > 0.0 {
                    if let Some(st) = start {
                        if dist(c, st) <= r {
                            self.problem(
                                span,
                                format!("the start lies inside this no-fly zone (radius {r} m)"),
                                "start inside zone",
                            );
                        }
                    }
                    zones.push(Zone::Circle {
                        name: f.name.clone(),
                        center: c,
                        radius_m: r,
                    });
                }
            }
        }

        let circles = zones
            .iter()
            .filter(|z| matches!(z, Zone::Circle { .. }))
            .count();
        let polygons = zones.len() - circles;
        if circles > MAX_CIRCLES || polygons > MAX_POLYGONS {
            let span = raw.zones.iter().flatten().next().map_or(0..0, |z| z.span());
            self.problem(span, format!("{circles} circular and {polygons} polygonal zones given; at most {MAX_CIRCLES} circles and {MAX_POLYGONS} polygons are supported"), "too many zones");
        }

        // [fence]
        let fence = raw.fence.as_ref().and_then(|f| {
            let span = f.span();
            let v = f.get_ref();
            self.polygon(&v.vertices, &v.vertices_latlon, geo, "vertices", span)
        });

        // [integrity]
        let integrity = self.integrity(raw.integrity.as_ref(), epsilon_deg);

        // [montecarlo]
        let (mc_runs, mc_seed) = match &raw.montecarlo {
            None => (d::MONTECARLO_RUNS, seed),
            Some(m) => (
                self.count(&m.runs, d::MONTECARLO_RUNS, "runs", 1),
                self.seed(&m.seed, seed, "seed"),
            ),
        };

        // [sweep]
        let sweep = raw.sweep.as_ref().and_then(|sw| self.sweep(sw));

        let scenario = Scenario {
            name: raw.name.unwrap_or(default_name),
            description: raw.description,
            seed,
            origin,
            agent: Agent {
                start: start?,
                heading_deg,
                second_fix,
                speed_mps,
                dt_s,
                max_turn_rate_deg_s,
                motion: motion?,
                altitude_m,
            },
            vehicle: vehicle?,
            sensor: Sensor {
                epsilon_deg,
                noise: noise?,
                bias_deg,
                outlier_rate,
                outlier_magnitude_deg,
                sigma_deg,
                position_sigma_m,
            },
            targets,
            planner: Planner {
                preset: preset?,
                path: path?,
                cost: cost?,
                ellipse: ellipse?,
                strategy: strategy?,
                samples,
                horizon,
                thesis_filter: p.thesis_filter,
                estimator: estimator?,
                guidance: guidance?,
                keep_out_margin: keep_out_margin?,
                keep_out_m,
            },
            goal,
            search_area,
            zones,
            fence,
            integrity: integrity?,
            montecarlo_runs: mc_runs,
            montecarlo_seed: mc_seed,
            sweep,
            warnings: Vec::new(),
        };
        Some(with_warnings(scenario))
    }

    fn vehicle(&mut self, v: Option<&VehicleFile>, altitude_m: f64) -> Option<Vehicle> {
        let none = VehicleFile {
            kind: None,
            firmware: None,
            home_altitude_amsl_m: None,
            takeoff_altitude_m: None,
            start_time: None,
        };
        let v = v.unwrap_or(&none);
        let kind = self.choice(&v.kind, d::VEHICLE_TYPE, "type", VehicleType::ALL);
        let firmware = self.choice(&v.firmware, d::VEHICLE_FIRMWARE, "firmware", Firmware::ALL);
        let home_altitude_amsl_m = self.num(
            &v.home_altitude_amsl_m,
            d::HOME_ALTITUDE_AMSL_M,
            "home_altitude_amsl_m",
            |h| (-500.0..=9000.0).contains(&h),
            "must be in [-500, 9000] m",
        );
        let takeoff_altitude_m = self.num(
            &v.takeoff_altitude_m,
            altitude_m,
            "takeoff_altitude_m",
            |h| h > 0.0,
            "must be > 0",
        );
        let start_unix_s = match &v.start_time {
            None => None,
            Some(t) => match crate::time::parse_utc(t.get_ref()) {
                Some(s) => Some(s),
                None => {
                    self.problem(
                        t.span(),
                        format!(
                            "`start_time` = \"{}\" is not an ISO 8601 UTC time like 2026-05-01T09:30:00Z",
                            t.get_ref()
                        ),
                        "not a UTC time",
                    );
                    None
                }
            },
        };
        Some(Vehicle {
            kind: kind?,
            firmware: firmware?,
            home_altitude_amsl_m,
            takeoff_altitude_m,
            start_unix_s,
        })
    }

    fn noise(&mut self, n: &Spanned<NoiseFile>) -> Option<NoiseModel> {
        let span = n.span();
        let f = n.get_ref();
        let kind = f.kind.get_ref().as_str();
        let allowed: &[&str] = match kind {
            "none" => &[],
            "uniform" => &["low_deg", "high_deg"],
            "gaussian" => &["sigma_deg"],
            "truncated_gaussian" => &["sigma_deg", "k"],
            other => {
                self.problem(f.kind.span(), format!("noise `kind` = \"{other}\" is not one of `none`, `uniform`, `gaussian`, `truncated_gaussian`"), "unknown noise kind");
                return None;
            }
        };
        let given: [(&str, &Option<Spanned<f64>>); 4] = [
            ("low_deg", &f.low_deg),
            ("high_deg", &f.high_deg),
            ("sigma_deg", &f.sigma_deg),
            ("k", &f.k),
        ];
        for (key, v) in given {
            if let Some(v) = v {
                if !allowed.contains(&key) {
                    self.problem(
                        v.span(),
                        format!("`{key}` does not apply to `{kind}` noise"),
                        "not used by this noise kind",
                    );
                }
            }
        }
        let sigma = |r: &mut Self| {
            if f.sigma_deg.is_none() {
                r.problem(
                    span.clone(),
                    format!("`{kind}` noise needs `sigma_deg`"),
                    "missing sigma_deg",
                );
            }
            r.num(&f.sigma_deg, 1.0, "sigma_deg", |v| v > 0.0, "must be > 0")
        };
        match kind {
            "none" => Some(NoiseModel::None),
            "uniform" => {
                let low = self.offset_deg(&f.low_deg, d::NOISE_LOW_DEG, "low_deg");
                let high = self.offset_deg(&f.high_deg, d::NOISE_HIGH_DEG, "high_deg");
                if !(low < high) {
                    self.problem(
                        span,
                        format!("uniform noise needs low_deg < high_deg, got [{low}, {high})"),
                        "empty interval",
                    );
                    return None;
                }
                Some(NoiseModel::Uniform {
                    low_deg: low,
                    high_deg: high,
                })
            }
            "gaussian" => Some(NoiseModel::Gaussian {
                sigma_deg: sigma(self),
            }),
            _ => {
                let s = sigma(self);
                let k = self.num(&f.k, d::NOISE_TRUNCATION_K, "k", |v| v > 0.0, "must be > 0");
                Some(NoiseModel::TruncatedGaussian { sigma_deg: s, k })
            }
        }
    }

    fn path(&mut self, p: &PlannerFile, start: Option<Xy>, targets: &[Target]) -> Option<PathKind> {
        let kind = self.choice_of(
            &p.path,
            d::PATH,
            "path",
            &[
                ("optimized", 0u8),
                ("straight", 1),
                ("circle", 2),
                ("spiral", 3),
            ],
        )?;
        let extras: [(&str, Option<Range<usize>>); 3] = [
            ("orbit_center", p.orbit_center.as_ref().map(|s| s.span())),
            (
                "orbit_radius_m",
                p.orbit_radius_m.as_ref().map(|s| s.span()),
            ),
            (
                "shrink_per_turn_m",
                p.shrink_per_turn_m.as_ref().map(|s| s.span()),
            ),
        ];
        let allowed: &[&str] = match kind {
            2 => &["orbit_center", "orbit_radius_m"],
            3 => &["orbit_center", "shrink_per_turn_m"],
            _ => &[],
        };
        for (key, span) in extras {
            if let Some(span) = span {
                if !allowed.contains(&key) {
                    self.problem(
                        span,
                        format!("`{key}` does not apply to this `path`"),
                        "not used by this path",
                    );
                }
            }
        }
        match kind {
            0 => Some(PathKind::Optimized),
            1 => Some(PathKind::Straight),
            _ => {
                let center = match &p.orbit_center {
                    Some(c) => Some(self.xy(c, "orbit_center")?),
                    None => None,
                };
                let c = center.or_else(|| targets.first().map(|t| t.position));
                if let (Some(c), Some(st), None) = (c, start, &p.orbit_radius_m) {
                    if dist(c, st) < d::MIN_TARGET_DISTANCE_M {
                        let span = p.orbit_center.as_ref().map_or(0..0, |s| s.span());
                        self.problem(span, "the orbit centre is at the start: the orbit radius (the start's distance from it) would be 0", "zero radius");
                        return None;
                    }
                }
                if kind == 2 {
                    let radius_m = p.orbit_radius_m.as_ref().map(|_| {
                        self.num(
                            &p.orbit_radius_m,
                            1.0,
                            "orbit_radius_m",
                            |v| v > 0.0,
                            "must be > 0",
                        )
                    });
                    Some(PathKind::Circle { center, radius_m })
                } else {
                    if p.shrink_per_turn_m.is_none() {
                        let span = p.path.as_ref().map_or(0..0, |s| s.span());
                        self.problem(span, "`path = \"spiral\"` needs `shrink_per_turn_m` (radius lost per revolution, m)", "missing shrink_per_turn_m");
                        return None;
                    }
                    let shrink_per_turn_m = self.num(
                        &p.shrink_per_turn_m,
                        1.0,
                        "shrink_per_turn_m",
                        |v| v > 0.0,
                        "must be > 0",
                    );
                    Some(PathKind::Spiral {
                        center,
                        shrink_per_turn_m,
                    })
                }
            }
        }
    }

    /// `guidance` and `pass_by_m`: `Some(None)` when neither is given (the preset decides),
    /// `None` after a problem. The core builds and checks the guidance
    /// ([`Guidance::from_parts`]); a parameter left out is the preset's.
    fn guidance(&mut self, p: &PlannerFile, preset: Preset) -> Option<Option<Guidance>> {
        if p.guidance.is_none() && p.pass_by_m.is_none() {
            return Some(None);
        }
        let name = match &p.guidance {
            None => None,
            Some(_) => Some(self.choice_of(
                &p.guidance,
                "",
                "guidance",
                &Guidance::NAMES.map(|n| (n, n)),
            )?),
        };
        let base = preset.settings().guidance;
        let params = [("guidance.pass_by_m", "pass_by_m", &p.pass_by_m)];
        self.setting(&params, "guidance", &p.guidance, base.name(), preset, |v| {
            Guidance::from_parts(name, v[0], base)
        })
    }

    /// `keep_out_margin`, `keep_out_margin_m`, `keep_out_margin_k`, `keep_out_margin_min_m`:
    /// `Some(None)` when none is given (the preset decides), `None` after a problem. The
    /// core builds and checks the margin ([`KeepOutMargin::from_parts`]); a parameter left
    /// out is the preset's.
    fn keep_out_margin(
        &mut self,
        p: &PlannerFile,
        preset: Preset,
    ) -> Option<Option<KeepOutMargin>> {
        if p.keep_out_margin.is_none()
            && p.keep_out_margin_m.is_none()
            && p.keep_out_margin_k.is_none()
            && p.keep_out_margin_min_m.is_none()
        {
            return Some(None);
        }
        let name = match &p.keep_out_margin {
            None => None,
            Some(_) => Some(self.choice_of(
                &p.keep_out_margin,
                "",
                "keep_out_margin",
                &KeepOutMargin::NAMES.map(|n| (n, n)),
            )?),
        };
        let base = preset.settings().keep_out_margin;
        let params = [
            (
                "keep_out_margin.margin_m",
                "keep_out_margin_m",
                &p.keep_out_margin_m,
            ),
            (
                "keep_out_margin.factor",
                "keep_out_margin_k",
                &p.keep_out_margin_k,
            ),
            (
                "keep_out_margin.min_m",
                "keep_out_margin_min_m",
                &p.keep_out_margin_min_m,
            ),
        ];
        self.setting(
            &params,
            "keep_out_margin",
            &p.keep_out_margin,
            base.name(),
            preset,
            |v| KeepOutMargin::from_parts(name, v[0], v[1], v[2], base),
        )
    }

    /// A setting with parameters built by the core's `build` from the values of `params`
    /// (core parameter name, file key, value). Every problem is reported: the parameter
    /// the core names is reported and set aside, and the rest are built again, so the
    /// core's one validator finds each bad key of the table.
    fn setting<T, const N: usize>(
        &mut self,
        params: &[(&str, &str, &Option<Spanned<f64>>); N],
        kind_key: &str,
        kind: &Option<Spanned<String>>,
        base_kind: &str,
        preset: Preset,
        build: impl Fn([Option<f64>; N]) -> Result<T, PlanError>,
    ) -> Option<Option<T>> {
        let mut live = params.map(|(_, _, v)| v.as_ref().map(|v| *v.get_ref()));
        let mut failed = false;
        // Each round sets one parameter aside; one more round for an error without one.
        for _ in 0..=N {
            match build(live) {
                Ok(t) => return (!failed).then_some(Some(t)),
                Err(e) => {
                    failed = true;
                    self.setting_problem(e, params, kind_key, kind, base_kind, preset);
                    let named = match e {
                        PlanError::InvalidParameter { parameter, .. }
                        | PlanError::ParameterNotApplicable { parameter, .. } => {
                            params.iter().position(|(core, _, _)| *core == parameter)
                        }
                        _ => None,
                    };
                    match named {
                        Some(i) if live[i].is_some() => live[i] = None,
                        _ => return None,
                    }
                }
            }
        }
        None
    }

    /// Reports the core's error `e` about a setting with parameters at the key it names:
    /// `params` maps the core's parameter names to the file's keys and values; `kind_key`
    /// is the key of the setting's kind name (left out: the preset's kind `base_kind`).
    fn setting_problem(
        &mut self,
        e: PlanError,
        params: &[(&str, &str, &Option<Spanned<f64>>)],
        kind_key: &str,
        kind: &Option<Spanned<String>>,
        base_kind: &str,
        preset: Preset,
    ) {
        let at = |parameter: &str| {
            params
                .iter()
                .find(|(core, _, _)| *core == parameter)
                .and_then(|(_, key, v)| v.as_ref().map(|v| (*key, *v.get_ref(), v.span())))
        };
        match e {
            PlanError::InvalidParameter { parameter, rule } => match at(parameter) {
                Some((key, x, span)) => {
                    self.problem(span, format!("`{key}` = {x} is out of range: {rule}"), rule)
                }
                None => self.problem(
                    kind.as_ref().map_or(0..0, |k| k.span()),
                    format!("`{kind_key}` {rule}"),
                    rule,
                ),
            },
            PlanError::ParameterNotApplicable {
                parameter,
                applies_to,
            } => {
                let Some((key, _, span)) = at(parameter) else {
                    let span = kind.as_ref().map_or(0..0, |k| k.span());
                    self.problem(span, format!("`{kind_key}`: {e}"), "invalid");
                    return;
                };
                match kind {
                    Some(k) => self.problem(
                        span,
                        format!(
                            "`{key}` applies only to `{kind_key} = \"{applies_to}\"`, not to `{kind_key} = \"{}\"`",
                            k.get_ref()
                        ),
                        "not used by this kind",
                    ),
                    None => self.problem_help(
                        span,
                        format!(
                            "`{key}` applies only to `{kind_key} = \"{applies_to}\"`; the `{}` preset's {kind_key} is \"{base_kind}\"",
                            preset.name()
                        ),
                        "not used by the preset's kind",
                        &format!("set `{kind_key} = \"{applies_to}\"` in [planner], or leave `{key}` out"),
                    ),
                }
            }
            other => {
                let span = kind.as_ref().map_or(0..0, |k| k.span());
                self.problem(span, format!("`{kind_key}`: {other}"), "invalid");
            }
        }
    }

    /// `[integrity]`: the policy and its parameters; a parameter of another policy is an
    /// error.
    fn integrity(&mut self, f: Option<&IntegrityFile>, epsilon_deg: f64) -> Option<Policy> {
        // The choices are the core's policy names, in its order (0 skip … 4 inflate).
        let choices: [(&str, u8); 5] = [
            (Policy::NAMES[0], 0),
            (Policy::NAMES[1], 1),
            (Policy::NAMES[2], 2),
            (Policy::NAMES[3], 3),
            (Policy::NAMES[4], 4),
        ];
        let kind = self.choice_of(
            &f.and_then(|i| i.policy.clone()),
            d::INTEGRITY_POLICY,
            "policy",
            &choices,
        )?;
        let Some(f) = f else {
            return Some(Policy::default());
        };
        let extras: [(&str, Option<Range<usize>>, bool); 3] = [
            (
                "max_drops",
                f.max_drops.as_ref().map(|s| s.span()),
                kind == 2 || kind == 3,
            ),
            (
                "inflate_factor",
                f.inflate_factor.as_ref().map(|s| s.span()),
                kind == 4,
            ),
            (
                "inflate_max_deg",
                f.inflate_max_deg.as_ref().map(|s| s.span()),
                kind == 4,
            ),
        ];
        for (key, span, allowed) in extras {
            if let (Some(span), false) = (span, allowed) {
                self.problem(
                    span,
                    format!("`{key}` does not apply to this integrity `policy`"),
                    "not used by this policy",
                );
            }
        }
        Some(match kind {
            0 => Policy::SkipLob,
            1 => Policy::Stop,
            2 | 3 => {
                let max_drops = match &f.max_drops {
                    None => d::INTEGRITY_MAX_DROPS,
                    Some(_) => self.count_in(&f.max_drops, 1, 2, "max_drops"),
                } as u8;
                if kind == 2 {
                    Policy::DropOffending { max_drops }
                } else {
                    Policy::DropOffendingLp { max_drops }
                }
            }
            _ => {
                let factor = self.num(
                    &f.inflate_factor,
                    d::INFLATE_FACTOR,
                    "inflate_factor",
                    |v| v > 1.0,
                    "must be > 1",
                );
                let max_deg = self.num(
                    &f.inflate_max_deg,
                    d::INFLATE_MAX_DEG,
                    "inflate_max_deg",
                    |v| v > epsilon_deg && v < 90.0,
                    "must satisfy ε < inflate_max_deg < 90",
                );
                Policy::InflateEpsilon { factor, max_deg }
            }
        })
    }

    fn sweep(&mut self, sw: &Spanned<SweepFile>) -> Option<Sweep> {
        let f = sw.get_ref();
        let param = match SweepParam::parse(f.param.get_ref()) {
            Some(p) => p,
            None => {
                self.problem(
                    f.param.span(),
                    format!(
                        "sweep `param` = \"{}\" is not one of {}",
                        f.param.get_ref(),
                        SweepParam::names()
                    ),
                    "unknown parameter",
                );
                return None;
            }
        };
        let from = self.num(&Some(f.from.clone()), 0.0, "from", |_| true, "");
        let to = self.num(&Some(f.to.clone()), 0.0, "to", |_| true, "");
        let step = self.num(
            &Some(f.step.clone()),
            1.0,
            "step",
            |v| v > 0.0,
            "must be > 0",
        );
        if !(from <= to) {
            self.problem(
                sw.span(),
                format!("sweep needs from ≤ to, got from = {from}, to = {to}"),
                "empty range",
            );
            return None;
        }
        let runs = self.count(&f.runs, d::MONTECARLO_RUNS, "runs", 1);
        let sweep = Sweep {
            param,
            from,
            to,
            step,
            runs,
        };
        let values = match sweep.values() {
            Ok(v) => v,
            Err(msg) => {
                self.problem(sw.span(), msg, "unusable range");
                return None;
            }
        };
        if u64::from(runs).saturating_mul(values.len() as u64) > crate::limits::MAX_SWEEP_MISSIONS
            || runs > crate::limits::MAX_RUNS
        {
            self.problem(
                sw.span(),
                format!(
                    "sweep of {} values × {runs} runs exceeds the limit of {} runs per value or {} missions in all",
                    values.len(),
                    crate::limits::MAX_RUNS,
                    crate::limits::MAX_SWEEP_MISSIONS
                ),
                "too many missions",
            );
            return None;
        }
        for v in values {
            if let Err(msg) = check_param(param, v) {
                self.problem(
                    sw.span(),
                    format!("sweep value {v}: {msg}"),
                    "value out of range",
                );
                return None;
            }
        }
        Some(sweep)
    }
}

/// The first pair of non-adjacent edges (by their first vertex) of the closed polygon `p`
/// that touch or cross; `None` for a simple polygon. O(n²) for n ≤ 32 vertices.
fn self_intersection(p: &[Xy]) -> Option<(usize, usize)> {
    let n = p.len();
    let orient =
        |a: Xy, b: Xy, c: Xy| (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
    let on = |a: Xy, b: Xy, c: Xy| {
        c[0] >= a[0].min(b[0])
            && c[0] <= a[0].max(b[0])
            && c[1] >= a[1].min(b[1])
            && c[1] <= a[1].max(b[1])
    };
    let cross = |a: Xy, b: Xy, c: Xy, d: Xy| {
        let (o1, o2, o3, o4) = (
            orient(a, b, c),
            orient(a, b, d),
            orient(c, d, a),
            orient(c, d, b),
        );
        if o1 * o2 < 0.0 && o3 * o4 < 0.0 {
            return true;
        }
        (o1 == 0.0 && on(a, b, c))
            || (o2 == 0.0 && on(a, b, d))
            || (o3 == 0.0 && on(c, d, a))
            || (o4 == 0.0 && on(c, d, b))
    };
    for i in 0..n {
        for j in i + 1..n {
            // Adjacent edges share a vertex by construction.
            if j == i + 1 || (i == 0 && j == n - 1) {
                continue;
            }
            if cross(p[i], p[(i + 1) % n], p[j], p[(j + 1) % n]) {
                return Some((i, j));
            }
        }
    }
    None
}

fn dist(a: Xy, b: Xy) -> f64 {
    (a[0] - b[0]).hypot(a[1] - b[1])
}

/// Whether `value` is allowed for `param` (the same rules as in a file).
pub fn check_param(param: SweepParam, value: f64) -> Result<(), String> {
    let ok = value.is_finite()
        && match param {
            SweepParam::EpsilonDeg => value > 0.0 && value < 90.0,
            SweepParam::KeepOutM => value >= 0.0,
            SweepParam::MaxTurnRateDegS => value > 0.0 && value <= 360.0,
            _ => value > 0.0,
        };
    if ok {
        Ok(())
    } else {
        let rule = match param {
            SweepParam::EpsilonDeg => "must satisfy 0 < ε < 90",
            SweepParam::KeepOutM => "must be ≥ 0",
            SweepParam::MaxTurnRateDegS => "must be in (0, 360]",
            _ => "must be > 0",
        };
        Err(format!(
            "`{}` = {value} is out of range: {rule}",
            param.name()
        ))
    }
}

fn with_warnings(mut s: Scenario) -> Scenario {
    s.warnings = warnings(&s);
    s
}

/// The non-fatal remarks on a resolved scenario.
pub fn warnings(s: &Scenario) -> Vec<String> {
    let mut w = Vec::new();
    let limit = s.loop_limit_m();
    if matches!(s.planner.path, PathKind::Optimized) && s.goal.semi_major_m < limit {
        w.push(format!(
            "goal semi-major {} m is below the loop limit (V/ω_max)·ε ≈ {:.1} m (SPEC §5.7): the agent may circle without reaching it",
            s.goal.semi_major_m, limit
        ));
    }
    if let (Some(sig), NoiseModel::Gaussian { .. }) = (s.sensor.noise.sigma_deg(), s.sensor.noise) {
        if s.sensor.epsilon_deg < 3.0 * sig {
            w.push(format!(
                "ε = {}° is below 3σ = {:.2}°: wedges will often miss the target",
                s.sensor.epsilon_deg,
                3.0 * sig
            ));
        }
    }
    w
}

impl Scenario {
    /// The scenario with one parameter set to `value` (for sweeps); checked like a file value.
    pub fn with_param(&self, param: SweepParam, value: f64) -> Result<Scenario, String> {
        check_param(param, value)?;
        let mut s = self.clone();
        match param {
            SweepParam::GoalSemiMajorM => s.goal.semi_major_m = value,
            SweepParam::EpsilonDeg => {
                if let Policy::InflateEpsilon { max_deg, .. } = s.integrity {
                    if value >= max_deg {
                        return Err(format!(
                            "`epsilon_deg` = {value} must stay below the integrity `inflate_max_deg` = {max_deg}"
                        ));
                    }
                }
                s.sensor.epsilon_deg = value
            }
            SweepParam::SpeedMps => s.agent.speed_mps = value,
            SweepParam::DtS => s.agent.dt_s = value,
            SweepParam::MaxTurnRateDegS => s.agent.max_turn_rate_deg_s = value,
            SweepParam::KeepOutM => s.planner.keep_out_m = value,
            SweepParam::SigmaDeg => match &mut s.sensor.noise {
                NoiseModel::Gaussian { sigma_deg }
                | NoiseModel::TruncatedGaussian { sigma_deg, .. } => *sigma_deg = value,
                _ => return Err("`sigma_deg` can only be swept for gaussian noise".to_string()),
            },
        }
        Ok(with_warnings(s))
    }
}

//! A resolved [`Scenario`] written back as its scenario file (TOML, positions as local
//! `[x, y]` metres), and [`Scenario::checked`]: a scenario edited as data (by Python, or a
//! `summary.json`) is judged by the file resolver itself — every range check, the frame's
//! 200 km rule ([`crate::limits::MAX_ORIGIN_DISTANCE_M`]), every cross-check — so a
//! scenario has one validator, whatever form it arrives in.
//!
//! ```
//! let text = "[agent]\nstart = [-2000.0, -2000.0]\n[[targets]]\nxy = [0.0, 0.0]\n";
//! let s = lob_scenario::parse_str("example.toml", text).unwrap();
//! assert_eq!(s.checked().unwrap(), s);
//!
//! let mut far = s.clone();
//! far.targets[0].position = [250_000.0, 0.0];
//! let err = far.checked().unwrap_err();
//! assert!(err.to_string().contains("beyond the local frame's limit of 200 km"), "{err}");
//! ```

use toml::{Table, Value};

use crate::model::{PathKind, Scenario, SearchArea, Xy, Zone};
use crate::{Guidance, KeepOutMargin, NoiseModel, ScenarioError};
use lob_core::integrity::Policy;
use lob_core::vocabulary::Named;

fn float(v: f64) -> Value {
    Value::Float(v)
}

fn point(p: Xy) -> Value {
    Value::Array(vec![float(p[0]), float(p[1])])
}

fn points(v: &[Xy]) -> Value {
    Value::Array(v.iter().copied().map(point).collect())
}

fn text(s: &str) -> Value {
    Value::String(s.to_owned())
}

/// An unsigned integer as TOML has it (a signed 64-bit integer); one beyond `i64::MAX`
/// is written as a float, which the resolver refuses as "not an integer" at its key.
fn integer(v: u64) -> Value {
    i64::try_from(v).map_or(Value::Float(v as f64), Value::Integer)
}

fn table(entries: impl IntoIterator<Item = (&'static str, Option<Value>)>) -> Value {
    let mut t = Table::new();
    for (k, v) in entries {
        if let Some(v) = v {
            t.insert(k.to_owned(), v);
        }
    }
    Value::Table(t)
}

impl Scenario {
    /// The scenario as a scenario file (TOML): every value explicit, positions as local
    /// `[x, y]` metres under the scenario's `[origin]`. Resolving the text gives this
    /// scenario again (the reference scenarios are tested for it); the derived `warnings`
    /// are not part of a file.
    pub fn to_toml(&self) -> String {
        let s = self;
        let mut root = Table::new();
        root.insert("name".into(), text(&s.name));
        if let Some(d) = &s.description {
            root.insert("description".into(), text(d));
        }
        root.insert("seed".into(), integer(s.seed));
        if let Some(o) = s.origin {
            root.insert(
                "origin".into(),
                table([
                    ("lat_deg", Some(float(o.lat_deg))),
                    ("lon_deg", Some(float(o.lon_deg))),
                ]),
            );
        }
        let a = &s.agent;
        root.insert(
            "agent".into(),
            table([
                ("start", Some(point(a.start))),
                ("heading_deg", Some(float(a.heading_deg))),
                ("second_fix", a.second_fix.map(point)),
                ("speed_mps", Some(float(a.speed_mps))),
                ("dt_s", Some(float(a.dt_s))),
                ("max_turn_rate_deg_s", Some(float(a.max_turn_rate_deg_s))),
                ("motion", Some(text(a.motion.name()))),
                ("altitude_m", Some(float(a.altitude_m))),
            ]),
        );
        let v = &s.vehicle;
        root.insert(
            "vehicle".into(),
            table([
                ("type", Some(text(v.kind.name()))),
                ("firmware", Some(text(v.firmware.name()))),
                ("home_altitude_amsl_m", Some(float(v.home_altitude_amsl_m))),
                ("takeoff_altitude_m", Some(float(v.takeoff_altitude_m))),
                (
                    "start_time",
                    // A time outside years 1–9999 is written as the number, which the
                    // resolver refuses at `start_time`.
                    v.start_unix_s
                        .map(|t| crate::time::format_utc(t).map_or(float(t), |u| text(&u))),
                ),
                ("heading_lag_s", Some(float(v.heading_lag_s))),
            ]),
        );
        let e = &s.environment;
        root.insert(
            "environment".into(),
            table([
                ("wind_speed_mps", Some(float(e.wind_speed_mps))),
                ("wind_from_deg", Some(float(e.wind_from_deg))),
                ("gust_sigma_mps", Some(float(e.gust_sigma_mps))),
                ("gust_time_constant_s", Some(float(e.gust_time_constant_s))),
            ]),
        );
        root.insert("sensor".into(), sensor(s));
        let targets = s
            .targets
            .iter()
            .map(|t| {
                table([
                    ("name", Some(text(&t.name))),
                    ("xy", Some(point(t.position))),
                ])
            })
            .collect();
        root.insert("targets".into(), Value::Array(targets));
        root.insert("planner".into(), planner(s));
        let g = &s.goal;
        root.insert(
            "goal".into(),
            table([
                ("semi_major_m", Some(float(g.semi_major_m))),
                (
                    "max_measurements",
                    Some(integer(u64::from(g.max_measurements))),
                ),
                ("max_time_s", g.max_time_s.map(float)),
                ("ellipse", Some(text(g.ellipse.name()))),
            ]),
        );
        let area = match &s.search_area {
            SearchArea::Square {
                center,
                half_side_m,
            } => table([
                ("half_side_m", Some(float(*half_side_m))),
                ("center", center.map(point)),
            ]),
            SearchArea::Polygon { vertices } => table([("polygon", Some(points(vertices)))]),
        };
        root.insert("search_area".into(), area);
        if !s.zones.is_empty() {
            let zones = s
                .zones
                .iter()
                .map(|z| match z {
                    Zone::Circle {
                        name,
                        center,
                        radius_m,
                    } => table([
                        ("name", name.as_deref().map(text)),
                        ("center", Some(point(*center))),
                        ("radius_m", Some(float(*radius_m))),
                    ]),
                    Zone::Polygon { name, vertices } => table([
                        ("name", name.as_deref().map(text)),
                        ("vertices", Some(points(vertices))),
                    ]),
                })
                .collect();
            root.insert("zones".into(), Value::Array(zones));
        }
        if let Some(f) = &s.fence {
            root.insert("fence".into(), table([("vertices", Some(points(f)))]));
        }
        root.insert("integrity".into(), integrity(&s.integrity));
        root.insert(
            "montecarlo".into(),
            table([
                ("runs", Some(integer(u64::from(s.montecarlo_runs)))),
                ("seed", Some(integer(s.montecarlo_seed))),
            ]),
        );
        if let Some(w) = &s.sweep {
            root.insert(
                "sweep".into(),
                table([
                    ("param", Some(text(w.param.name()))),
                    ("from", Some(float(w.from))),
                    ("to", Some(float(w.to))),
                    ("step", Some(float(w.step))),
                    ("runs", Some(integer(u64::from(w.runs)))),
                ]),
            );
        }
        // A table of TOML values always serializes.
        toml::to_string(&root).unwrap_or_default()
    }

    /// The scenario judged by the file resolver: written as its file ([`Scenario::to_toml`])
    /// and resolved again, so every check a file passes applies (ranges, the frame's 200 km
    /// rule, positions on top of each other, policy against ε, …). Returns the resolved
    /// scenario (with its warnings) or the resolver's problems, located in the text of
    /// [`Scenario::to_toml`] (named `<scenario>`), each message naming its key.
    pub fn checked(&self) -> Result<Scenario, ScenarioError> {
        crate::resolve::parse_str("<scenario>", &self.to_toml())
    }
}

/// The field of the resolved scenario that line `line` (1-based) of a
/// [`Scenario::to_toml`] text holds, as a dotted key of the resolved scenario's data (`targets.1.position`,
/// `sensor.noise.sigma_deg`, `montecarlo_runs`): where a problem [`Scenario::checked`]
/// reports is in the edited data. None for a line beyond the text.
pub fn field_at(toml_text: &str, line: usize) -> Option<String> {
    let mut table = String::new();
    let mut counts: Vec<(String, usize)> = Vec::new();
    for (i, l) in toml_text.lines().enumerate() {
        let l = l.trim();
        if let Some(name) = l.strip_prefix("[[").and_then(|r| r.strip_suffix("]]")) {
            let n = match counts.iter_mut().find(|(k, _)| k == name) {
                Some((_, n)) => {
                    *n += 1;
                    *n
                }
                None => {
                    counts.push((name.to_owned(), 0));
                    0
                }
            };
            table = format!("{name}.{n}");
        } else if let Some(name) = l.strip_prefix('[').and_then(|r| r.strip_suffix(']')) {
            table = name.to_owned();
        }
        if i + 1 == line {
            let key = l
                .split_once('=')
                .map(|(k, _)| k.trim())
                .filter(|_| !l.starts_with('['));
            return Some(resolved_field(&table, key));
        }
    }
    None
}

/// A file key (in its table) by the name the resolved scenario gives it.
fn resolved_field(table: &str, key: Option<&str>) -> String {
    let base = table.split('.').next().unwrap_or(table);
    let join = |k: &str| {
        if table.is_empty() {
            k.to_owned()
        } else {
            format!("{table}.{k}")
        }
    };
    let Some(key) = key else {
        return table.to_owned();
    };
    match (base, key) {
        ("targets", "xy") => join("position"),
        ("search_area", "polygon") => join("vertices"),
        ("planner", "path") => join("path.kind"),
        ("planner", "orbit_center") => join("path.center"),
        ("planner", "orbit_radius_m") => join("path.radius_m"),
        ("planner", "shrink_per_turn_m") => join("path.shrink_per_turn_m"),
        ("planner", "pass_by_m") => join("guidance"),
        ("planner", k) if k.starts_with("keep_out_margin") => join("keep_out_margin"),
        ("fence", _) => "fence".to_owned(),
        ("montecarlo", k) => format!("montecarlo_{k}"),
        ("vehicle", "start_time") => join("start_unix_s"),
        ("integrity", _) => "integrity".to_owned(),
        _ => join(key),
    }
}

fn sensor(s: &Scenario) -> Value {
    let n = &s.sensor;
    let noise = match n.noise {
        NoiseModel::None => table([("kind", Some(text("none")))]),
        NoiseModel::Uniform { low_deg, high_deg } => table([
            ("kind", Some(text("uniform"))),
            ("low_deg", Some(float(low_deg))),
            ("high_deg", Some(float(high_deg))),
        ]),
        NoiseModel::Gaussian { sigma_deg } => table([
            ("kind", Some(text("gaussian"))),
            ("sigma_deg", Some(float(sigma_deg))),
        ]),
        NoiseModel::TruncatedGaussian { sigma_deg, k } => table([
            ("kind", Some(text("truncated_gaussian"))),
            ("sigma_deg", Some(float(sigma_deg))),
            ("k", Some(float(k))),
        ]),
    };
    table([
        ("epsilon_deg", Some(float(n.epsilon_deg))),
        ("sigma_deg", n.sigma_deg.map(float)),
        ("noise", Some(noise)),
        ("bias_deg", Some(float(n.bias_deg))),
        ("outlier_rate", Some(float(n.outlier_rate))),
        (
            "outlier_magnitude_deg",
            Some(float(n.outlier_magnitude_deg)),
        ),
        ("position_sigma_m", Some(float(n.position_sigma_m))),
    ])
}

fn planner(s: &Scenario) -> Value {
    let p = &s.planner;
    let (path, orbit_center, orbit_radius_m, shrink_per_turn_m) = match p.path {
        PathKind::Optimized => ("optimized", None, None, None),
        PathKind::Straight => ("straight", None, None, None),
        PathKind::Circle { center, radius_m } => ("circle", center, radius_m, None),
        PathKind::Spiral {
            center,
            shrink_per_turn_m,
        } => ("spiral", center, None, Some(shrink_per_turn_m)),
    };
    let (guidance, pass_by_m) = match p.guidance {
        None => (None, None),
        Some(g @ Guidance::StandOff { pass_by_m }) => (Some(g.name()), Some(pass_by_m)),
        Some(g) => (Some(g.name()), None),
    };
    let (margin, margin_m, margin_k, margin_min_m) = match p.keep_out_margin {
        None => (None, None, None, None),
        Some(m @ KeepOutMargin::Fixed { margin_m }) => (Some(m.name()), Some(margin_m), None, None),
        Some(m @ KeepOutMargin::Uncertainty { factor, min_m }) => {
            (Some(m.name()), None, Some(factor), Some(min_m))
        }
    };
    table([
        ("preset", Some(text(p.preset.name()))),
        ("wind", Some(text(p.wind.name()))),
        ("path", Some(text(path))),
        ("orbit_center", orbit_center.map(point)),
        ("orbit_radius_m", orbit_radius_m.map(float)),
        ("shrink_per_turn_m", shrink_per_turn_m.map(float)),
        ("cost", p.cost.map(|c| text(c.name()))),
        ("ellipse", p.ellipse.map(|e| text(e.name()))),
        ("strategy", Some(text(p.strategy.name()))),
        ("samples", p.samples.map(|n| integer(u64::from(n)))),
        ("horizon", p.horizon.map(|n| integer(u64::from(n)))),
        ("thesis_filter", p.thesis_filter.map(Value::Boolean)),
        ("estimator", p.estimator.map(|e| text(e.name()))),
        ("guidance", guidance.map(text)),
        ("pass_by_m", pass_by_m.map(float)),
        ("keep_out_margin", margin.map(text)),
        ("keep_out_margin_m", margin_m.map(float)),
        ("keep_out_margin_k", margin_k.map(float)),
        ("keep_out_margin_min_m", margin_min_m.map(float)),
        ("keep_out_radius_m", Some(float(p.keep_out_radius_m))),
        ("keep_out", p.keep_out.map(|k| text(k.name()))),
        ("min_range_m", p.min_range_m.map(float)),
        ("acquisition", p.acquisition.map(|a| text(a.name()))),
    ])
}

fn integrity(p: &Policy) -> Value {
    let name = Some(text(p.name()));
    match *p {
        Policy::DropOffending { max_drops } | Policy::DropOffendingLp { max_drops } => table([
            ("policy", name),
            ("max_drops", Some(integer(u64::from(max_drops)))),
        ]),
        Policy::InflateEpsilon { factor, max_deg } => table([
            ("policy", name),
            ("inflate_factor", Some(float(factor))),
            ("inflate_max_deg", Some(float(max_deg))),
        ]),
        _ => table([("policy", name)]),
    }
}

#[cfg(test)]
mod tests {
    /// Every reference scenario resolves to itself from its file form.
    #[test]
    fn reference_scenarios_round_trip() {
        let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios");
        let mut n = 0;
        for entry in std::fs::read_dir(&dir).unwrap() {
            let path = entry.unwrap().path();
            if path.extension().and_then(|e| e.to_str()) != Some("toml") {
                continue;
            }
            let s = crate::load(&path).unwrap();
            let again = s
                .checked()
                .unwrap_or_else(|e| panic!("{}: {e}\n{}", path.display(), s.to_toml()));
            assert_eq!(again, s, "{}", path.display());
            n += 1;
        }
        assert!(n >= 5, "only {n} scenarios in {}", dir.display());
    }

    /// Values out of range are the resolver's problems, named by key.
    #[test]
    fn edits_are_judged_by_the_file_rules() {
        let text = "[agent]\nstart = [-2000.0, -2000.0]\n[[targets]]\nxy = [0.0, 0.0]\n";
        let s = crate::parse_str("t.toml", text).unwrap();
        let mut bad = s.clone();
        bad.sensor.epsilon_deg = 120.0;
        bad.agent.speed_mps = f64::NAN;
        let err = bad.checked().unwrap_err().to_string();
        assert!(err.contains("epsilon_deg"), "{err}");
        assert!(err.contains("speed_mps"), "{err}");
        let text = bad.to_toml();
        let err = bad.checked().unwrap_err();
        let fields: Vec<_> = err
            .problems()
            .iter()
            .filter_map(|p| super::field_at(&text, p.line))
            .collect();
        assert!(
            fields.contains(&"sensor.epsilon_deg".to_owned()),
            "{fields:?}"
        );
        assert!(fields.contains(&"agent.speed_mps".to_owned()), "{fields:?}");
        let mut far = s.clone();
        far.targets[0].position = [0.0, 300_000.0];
        let text = far.to_toml();
        let err = far.checked().unwrap_err();
        let line = err.problems()[0].line;
        assert_eq!(
            super::field_at(&text, line).as_deref(),
            Some("targets.0.position")
        );
        let mut seed = s;
        seed.seed = u64::MAX;
        assert!(seed.checked().is_err());
    }
}

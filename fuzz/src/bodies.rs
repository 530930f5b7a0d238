//! The bodies of the `cargo fuzz` targets (fuzz/fuzz_targets/*), shared with
//! `crates/lob-cli/tests/fuzz_regressions.rs`, which replays the inputs the fuzzer found on
//! stable (and in CI).
//!
//! Every body asserts the hardening contract of issue 11 for any input bytes: no panic, and
//! no non-finite number in a result that claims success. A hang is caught by the fuzzer's
//! `-timeout=` and, in the replays, by the test harness.

use super::output::{finite, model::RunReport};
use lob_core::prelude::*;
use lob_core::vocabulary::Named;

/// Little-endian f64s from the input, eight bytes each (any bit pattern: NaN, ±inf, subnormals).
pub struct Floats<'a> {
    data: &'a [u8],
}

impl<'a> Floats<'a> {
    /// Reads floats from `data`.
    pub fn new(data: &'a [u8]) -> Self {
        Floats { data }
    }
    /// The next byte (0 when exhausted).
    pub fn byte(&mut self) -> u8 {
        match self.data.split_first() {
            Some((b, rest)) => {
                self.data = rest;
                *b
            }
            None => 0,
        }
    }
    /// The next float, `None` when fewer than eight bytes remain.
    pub fn next_f64(&mut self) -> Option<f64> {
        let (head, rest) = self.data.split_at_checked(8)?;
        self.data = rest;
        let mut b = [0u8; 8];
        b.copy_from_slice(head);
        Some(f64::from_le_bytes(b))
    }
    /// The next point.
    pub fn point(&mut self) -> Option<Point> {
        Some(Point::new(self.next_f64()?, self.next_f64()?))
    }
}

fn finite_point(p: Point, what: &str) {
    assert!(
        p.x.is_finite() && p.y.is_finite(),
        "{what} is not finite: {p:?}"
    );
}

fn check_ellipse(e: &Ellipse, what: &str) {
    finite_point(e.center, what);
    assert!(
        e.semi_major_m.is_finite() && e.semi_minor_m.is_finite() && e.orientation.rad().is_finite(),
        "{what}: non-finite ellipse {e:?}"
    );
    assert!(
        e.semi_major_m >= 0.0 && e.semi_minor_m >= 0.0,
        "{what}: negative axis {e:?}"
    );
}

fn check_estimate(e: &lob_core::estimate::PointEstimate, what: &str) {
    finite_point(e.position, what);
    if let Some(c) = &e.covariance {
        assert!(c.iter().all(|v| v.is_finite()), "{what}: covariance {c:?}");
    }
}

fn policy_of(b: u8) -> Policy {
    match b % 6 {
        0 => Policy::DropOffending { max_drops: 1 },
        1 => Policy::DropOffending { max_drops: 2 },
        2 => Policy::DropOffendingLp { max_drops: 1 },
        3 => Policy::InflateEpsilon {
            factor: 1.5,
            max_deg: 30.0,
        },
        4 => Policy::Stop,
        _ => Policy::SkipLob,
    }
}

fn lob_from(f: &mut Floats<'_>) -> Option<Result<Lob, InputError>> {
    let p = f.point()?;
    let beta = f.next_f64()?;
    let eps = f.next_f64()?;
    Some(HalfWidth::from_rad(eps.abs() % 1.6).and_then(|e| Lob::new(p, Angle::from_rad(beta), e)))
}

/// Region updates, integrity recovery, the estimate and ellipse of a [`Track`] fed
/// arbitrary observations.
pub fn core_track(data: &[u8]) {
    let mut f = Floats::new(data);
    let policy = policy_of(f.byte());
    let estimator = lob_core::estimate::Estimator::ALL[usize::from(f.byte()) % 6];
    let ellipse = EllipseMethod::ALL[usize::from(f.byte()) % 3];
    let (Some(c), Some(h)) = (f.point(), f.next_f64()) else {
        return;
    };
    let config = TrackConfig {
        policy,
        estimator,
        ellipse,
        ..TrackConfig::default()
    };
    let Ok(mut track) = Track::<32, 48>::new(&SearchArea::square(c, h), config) else {
        return;
    };
    let mut id = 0;
    while let (Some(p), Some(b), Some(e), Some(s)) =
        (f.point(), f.next_f64(), f.next_f64(), f.next_f64())
    {
        let Ok(eps) = HalfWidth::from_rad(e.abs() % 1.6) else {
            continue;
        };
        let obs = Observation::new(id, p, Angle::from_rad(b), eps).with_sigma_rad(s);
        id += 1;
        let _ = track.add(&obs);
        for v in track.region().vertices() {
            finite_point(*v, "region vertex");
        }
        if let Some(e) = track.estimate() {
            finite_point(e, "track estimate");
        }
        if let Some(e) = track.point_estimate() {
            check_estimate(e, "track point estimate");
        }
        if let Some(a) = track.semi_major_m() {
            assert!(a.is_finite() && a >= 0.0, "semi-major {a}");
        }
        if let Some(e) = track.ellipse() {
            check_ellipse(&e, "track ellipse");
        }
        if id > 40 {
            break;
        }
    }
}

/// Every estimator on an arbitrary LOB list.
pub fn core_estimators(data: &[u8]) {
    let mut f = Floats::new(data);
    let mut lobs = Vec::new();
    while let Some(l) = lob_from(&mut f) {
        if let Ok(l) = l {
            lobs.push(l);
        }
        if lobs.len() >= 40 {
            break;
        }
    }
    for est in lob_core::estimate::Estimator::ALL {
        if let Ok(e) = est.estimate(&lobs) {
            check_estimate(&e, est.name());
        }
    }
}

/// Every ellipse: of a region built from arbitrary LOBs, of arbitrary raw vertex lists
/// (not convex, repeated, huge), the Chebyshev centre and the confidence ellipse of an
/// arbitrary covariance.
pub fn core_ellipses(data: &[u8]) {
    let mut f = Floats::new(data);
    let mode = f.byte();
    if mode % 2 == 0 {
        let (Some(c), Some(h)) = (f.point(), f.next_f64()) else {
            return;
        };
        let Ok(mut region) =
            lob_core::geometry::ConvexRegion::<32>::from_search_area(&SearchArea::square(c, h))
        else {
            return;
        };
        while let Some(l) = lob_from(&mut f) {
            if let Ok(l) = l {
                let _ = region.add_lob(&l);
            }
        }
        ellipses_of(region.vertices());
    } else {
        let mut v = Vec::new();
        while let Some(p) = f.point() {
            v.push(p);
            if v.len() >= 64 {
                break;
            }
        }
        ellipses_of(&v);
        if let (Some(p), Some(a), Some(b), Some(c)) = (v.first(), v.get(1), v.get(2), v.get(3)) {
            let cov = lob_core::frame::Matrix2::new(a.x, a.y, a.y, b.x);
            if let Ok(e) =
                lob_core::ellipse::confidence::confidence_ellipse(*p, &cov, c.x.abs() % 1.0)
            {
                check_ellipse(&e, "confidence ellipse");
            }
        }
    }
}

fn ellipses_of(v: &[Point]) {
    for m in EllipseMethod::ALL {
        if let Ok(e) = m.ellipse(v) {
            check_ellipse(&e, m.name());
        }
    }
    if let Ok(c) = lob_core::ellipse::chebyshev::chebyshev_center(v) {
        finite_point(c.center, "chebyshev centre");
        assert!(c.radius_m.is_finite(), "chebyshev radius {}", c.radius_m);
    }
}

/// A short simulated mission (planner steps, kinematics, zones) on arbitrary floats.
pub fn core_plan(data: &[u8]) {
    use lob_core::sim::{mission::run_mission, MissionConfig};
    let mut f = Floats::new(data);
    let mut cfg = MissionConfig::default();
    let preset = f.byte();
    let seed = u64::from(f.byte());
    macro_rules! take {
        ($($field:expr),*) => { $( if let Some(v) = f.next_f64() { $field = v; } )* };
    }
    if let Some(p) = f.point() {
        cfg.agent.start = p;
    }
    take!(
        cfg.agent.initial_heading_deg,
        cfg.agent.speed_mps,
        cfg.agent.dt_s,
        cfg.agent.max_turn_rate_deg_s,
        cfg.sensor.epsilon_deg,
        cfg.sensor.bias_deg,
        cfg.sensor.outlier_rate,
        cfg.sensor.outlier_magnitude_deg,
        cfg.stop.goal_semi_major_m
    );
    if let Some(t) = f.point() {
        cfg.targets.clear();
        let _ = cfg
            .targets
            .push(lob_core::sim::config::TargetConfig { position: t });
    }
    if preset % 2 == 1 {
        cfg.planner.preset = lob_core::plan::Preset::Thesis;
    }
    cfg.stop.max_measurements = 4;
    if let Ok(s) = run_mission(&cfg, seed, &mut |_| {}) {
        check_summary(&s);
    }
}

fn check_summary(s: &lob_core::sim::MissionSummary) {
    finite_point(s.final_position, "final position");
    assert!(s.time_s.is_finite(), "time {}", s.time_s);
    for t in &s.targets {
        let v = serde_json::to_value(t).ok();
        if let Some(path) = v.as_ref().and(finite::non_finite_path(t)) {
            panic!("target summary has a non-finite value at {path}");
        }
    }
}

/// A scenario file: parse, resolve, build the core's configuration and fly four steps.
pub fn scenario_toml(data: &[u8]) {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let Ok(s) = lob_scenario::parse_str("fuzz.toml", text) else {
        return;
    };
    if let Some(path) = finite::non_finite_path(&s) {
        panic!("resolved scenario has a non-finite value at {path}");
    }
    if let Some(sw) = &s.sweep {
        let n = sw.count().expect("a resolved sweep has a usable range");
        assert!(n <= lob_scenario::limits::MAX_SWEEP_POINTS);
    }
    let Ok(mut cfg) = s.mission_config(None) else {
        return;
    };
    cfg.stop.max_measurements = cfg.stop.max_measurements.min(4);
    if let Ok(summary) = lob_core::sim::mission::run_mission(&cfg, 1, &mut |_| {}) {
        check_summary(&summary);
    }
}

fn check_log(text: &str) {
    if let Ok(log) = super::log::parse("fuzz.csv", text) {
        assert!(
            log.rows.len() <= text.lines().count(),
            "more rows than lines"
        );
        for r in &log.rows {
            assert!(
                r.lat.is_finite() && (-90.0..=90.0).contains(&r.lat),
                "row {} lat {}",
                r.row,
                r.lat
            );
            assert!(
                r.lon.is_finite() && (-180.0..=180.0).contains(&r.lon),
                "row {} lon {}",
                r.row,
                r.lon
            );
            assert!(
                r.bearing_deg.is_finite(),
                "row {} bearing {}",
                r.row,
                r.bearing_deg
            );
            for v in [r.time, r.heading_deg, r.epsilon_deg, r.sigma_deg]
                .into_iter()
                .flatten()
            {
                assert!(
                    v.is_finite(),
                    "row {}: non-finite optional field {v}",
                    r.row
                );
            }
        }
    }
}

/// The generic CSV log reader (the input as the file's text).
pub fn log_csv(data: &[u8]) {
    if let Ok(text) = std::str::from_utf8(data) {
        check_log(text);
    }
}

/// The KrakenSDR reader: the input is turned into DoA lines (a line per `\n`, fields made
/// comma-separated), so the fuzzer spends its time inside the Kraken format.
pub fn log_kraken(data: &[u8]) {
    let text = String::from_utf8_lossy(data);
    // Kraken lines have no header: a first field that parses as a number selects the format.
    let lines: String = text
        .lines()
        .map(|l| format!("1700000000000,{l}\n"))
        .collect();
    check_log(&lines);
    // The one-line parser the live KrakenSDR source uses: a range-checked line, or located
    // problems whose spans lie in the line.
    for (i, l) in lines.lines().enumerate() {
        match lob_io::log::kraken::parse_line(l, i + 1) {
            Ok(k) => {
                assert!((0.0..=360.0).contains(&k.doa_deg));
                assert!((0.0..=lob_io::log::kraken::MAX_CONFIDENCE).contains(&k.confidence));
                assert!((0.0..360.0).contains(&k.azimuth_deg()));
                assert!(k.time_s().is_finite());
            }
            Err(e) => {
                assert!(!e.problems.is_empty());
                for p in &e.problems {
                    assert!(p.span.end <= l.len() && l.is_char_boundary(p.span.start));
                }
            }
        }
    }
}

/// summary.json import (`lob-cli export`): parse, then the output gate.
pub fn summary_json(data: &[u8]) {
    if let Ok(r) = serde_json::from_slice::<RunReport>(data) {
        if finite::check(&r).is_ok() {
            assert!(finite::non_finite_path(&r).is_none());
        }
    }
}

//! `map.kml`: a KML 2.2 document valid against the OGC schema (with Google's `gx:`
//! extension schema that the OGC one imports), coordinates `lon,lat,alt`.
//!
//! - a `LookAt` on the target area;
//! - the path as a `gx:Track` (one `when` + `gx:coord` per LOB) at the mission altitude
//!   (`relativeToGround`), so Google Earth's time slider replays the flight;
//! - per LOB, in folder *LOBs*: the sensor position (at the flight altitude, with a
//!   `TimeStamp`), the bearing ray and the wedge β ± ε (on the ground, from the LOB's time on:
//!   `TimeSpan`), each with a `description` and `ExtendedData` (bearing, azimuth, ε, σ, time,
//!   status, semi-major); flagged LOBs use the `lob-flagged` styles;
//! - per target: truth, estimate, feasible region, ellipse, keep-out and, with a calibrated
//!   error model, the credible region (polygons with holes; on the ground);
//! - no-fly zones and the fence.
//!
//! Times are UTC; a mission without `[vehicle] start_time` counts from the nominal start
//! 2000-01-01T00:00:00Z (said in the document's description).

use super::model::{RunReport, StepReport, TargetReport, Xy};
use super::shapes::{along, circle, ellipse, keep_out_outline, lonlat_ring, ray_length_m, wedge};
use super::xml::escape as esc;
use lob_core::vocabulary::Named;
use lob_scenario::{GeoFrame, Zone};
use std::fmt::Write;

/// Styles: id, line colour (aabbggrr), line width, fill colour, icon colour.
const STYLES: [(&str, &str, f64, &str); 12] = [
    ("path", "ff00a5ff", 3.0, "00000000"),
    ("lob", "ff00a5ff", 1.0, "2000a5ff"),
    ("lob-flagged", "ff5b18c2", 2.0, "405b18c2"),
    ("region", "ffb4771f", 2.0, "59b4771f"),
    ("ellipse", "ff2ca02c", 2.0, "202ca02c"),
    ("credible", "ffbd2794", 2.0, "40bd2794"),
    ("nofly", "ff2827d6", 2.0, "402827d6"),
    ("keepout", "ff2827d6", 1.5, "00000000"),
    ("fence", "ff555555", 2.0, "00000000"),
    ("truth", "ff000000", 1.0, "ff000000"),
    ("estimate", "ffc277e3", 1.0, "ffc277e3"),
    ("sensor", "ff00a5ff", 1.0, "ff00a5ff"),
];

struct Kml<'a> {
    out: String,
    frame: GeoFrame,
    report: &'a RunReport,
    /// Are times written ([`RunReport::times_writable`])?
    times: bool,
}

impl Kml<'_> {
    fn coord(&self, p: Xy, alt: f64) -> String {
        let ll = self.frame.to_latlon(p);
        format!("{:.9},{:.9},{alt}", ll.lon_deg, ll.lat_deg)
    }

    /// The UTC text of a mission time; `None` for every time when any of the report's
    /// cannot be written ([`RunReport::times_writable`]): all times, or none.
    fn time_text(&self, time_s: f64) -> Option<String> {
        if !self.times {
            return None;
        }
        lob_scenario::time::format_utc(self.report.unix_time_or_nominal(time_s))
    }

    /// Opens a placemark: name, description, time, style, extended data (in schema order).
    fn open(
        &mut self,
        name: &str,
        description: &str,
        time: Option<&str>,
        style: &str,
        data: &[(&str, String)],
    ) {
        let _ = write!(
            self.out,
            "    <Placemark><name>{}</name><description>{}</description>",
            esc(name),
            esc(description)
        );
        if let Some(t) = time {
            self.out.push_str(t);
        }
        let _ = write!(self.out, "<styleUrl>#{style}</styleUrl>");
        if !data.is_empty() {
            self.out.push_str("<ExtendedData>");
            for (k, v) in data {
                let _ = write!(
                    self.out,
                    "<Data name=\"{}\"><value>{}</value></Data>",
                    esc(k),
                    esc(v)
                );
            }
            self.out.push_str("</ExtendedData>");
        }
    }

    fn point(&mut self, p: Xy, alt: Option<f64>) {
        let _ = writeln!(
            self.out,
            "<Point>{}<coordinates>{}</coordinates></Point></Placemark>",
            if alt.is_some() {
                "<altitudeMode>relativeToGround</altitudeMode>"
            } else {
                "<altitudeMode>clampToGround</altitudeMode>"
            },
            self.coord(p, alt.unwrap_or(0.0))
        );
    }

    fn polygon(&mut self, v: &[Xy]) {
        let coords: Vec<String> = lonlat_ring(&self.frame, v)
            .iter()
            .map(|c| format!("{:.9},{:.9},0", c[0], c[1]))
            .collect();
        let _ = writeln!(
            self.out,
            "<Polygon><altitudeMode>clampToGround</altitudeMode><outerBoundaryIs><LinearRing><coordinates>{}</coordinates></LinearRing></outerBoundaryIs></Polygon></Placemark>",
            coords.join(" ")
        );
    }

    /// A MultiGeometry of polygons with holes (a credible region's outline).
    fn polygons_with_holes(&mut self, polygons: &[lob_io::credible::OutlinePolygon]) {
        let ring = |frame: &GeoFrame, v: &[Xy]| {
            lonlat_ring(frame, v)
                .iter()
                .map(|c| format!("{:.9},{:.9},0", c[0], c[1]))
                .collect::<Vec<String>>()
                .join(" ")
        };
        let _ = write!(self.out, "<MultiGeometry>");
        for p in polygons {
            let _ = write!(
                self.out,
                "<Polygon><altitudeMode>clampToGround</altitudeMode><outerBoundaryIs><LinearRing><coordinates>{}</coordinates></LinearRing></outerBoundaryIs>",
                ring(&self.frame, &p.exterior)
            );
            for h in &p.holes {
                let _ = write!(
                    self.out,
                    "<innerBoundaryIs><LinearRing><coordinates>{}</coordinates></LinearRing></innerBoundaryIs>",
                    ring(&self.frame, h)
                );
            }
            let _ = write!(self.out, "</Polygon>");
        }
        let _ = writeln!(self.out, "</MultiGeometry></Placemark>");
    }

    fn line(&mut self, v: &[Xy]) {
        let coords: Vec<String> = v.iter().map(|p| self.coord(*p, 0.0)).collect();
        let _ = writeln!(
            self.out,
            "<LineString><tessellate>1</tessellate><altitudeMode>clampToGround</altitudeMode><coordinates>{}</coordinates></LineString></Placemark>",
            coords.join(" ")
        );
    }
}

fn opt(v: Option<f64>) -> String {
    v.map_or_else(String::new, |x| format!("{x:.3}"))
}

fn lob_data(
    r: &RunReport,
    frame: &GeoFrame,
    s: &StepReport,
    when: &str,
) -> Vec<(&'static str, String)> {
    let ll = frame.to_latlon(s.position);
    let name = r
        .targets
        .iter()
        .find(|t| t.target == s.target)
        .map_or_else(|| format!("T{}", s.target + 1), |t| t.name.clone());
    vec![
        ("lob", s.index.to_string()),
        ("target", (s.target + 1).to_string()),
        ("target_name", name),
        ("time", when.to_string()),
        ("time_s", format!("{}", s.time_s)),
        (
            "bearing_azimuth_deg",
            format!("{:.3}", frame.local_bearing_to_azimuth_deg(ll, s.bearing)),
        ),
        ("bearing_math_deg", format!("{:.3}", s.bearing)),
        ("epsilon_deg", format!("{}", s.epsilon_deg)),
        ("sigma_deg", opt(s.sigma_deg)),
        ("status", s.status.clone()),
        ("flagged", s.flagged().to_string()),
        ("semi_major_m", opt(s.semi_major)),
    ]
}

/// The KML document of a mission.
pub fn map(r: &RunReport) -> String {
    let mut k = Kml {
        out: String::new(),
        frame: GeoFrame::new(r.origin.latlon()),
        report: r,
        times: r.times_writable(),
    };
    k.out.push_str("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<kml xmlns=\"http://www.opengis.net/kml/2.2\" xmlns:gx=\"http://www.google.com/kml/ext/2.2\">\n  <Document>\n");
    k.document_head();
    k.path();
    k.lobs();
    for t in &r.targets {
        k.target(t);
    }
    k.zones_and_fence();
    k.out.push_str("  </Document>\n</kml>\n");
    k.out
}

impl Kml<'_> {
    /// Name, description (what the file shows, and how its times are meant), the `LookAt`
    /// on the final estimates, the mission's `TimeSpan` and the styles.
    fn document_head(&mut self) {
        let r = self.report;
        let _ = writeln!(self.out, "    <name>{}</name>", esc(&r.scenario));
        let times = if let Some(why) = r.unwritable_times_note() {
            format!("No times: {why}.")
        } else if r.start_unix_s.is_some() {
            "Times are UTC.".to_string()
        } else {
            "Times are counted from the nominal start 2000-01-01T00:00:00Z (the scenario gives no [vehicle] start_time).".to_string()
        };
        let ray_m = ray_length_m(r);
        let _ = writeln!(
            self.out,
            "    <description>{}</description>",
            esc(&format!(
                "lob {}: {} LOBs. Path and sensor positions at {} m above ground; LOB rays and wedges cut at {ray_m} m; regions, ellipses and zones on the ground. {times}",
                if r.is_replay() { "replay" } else { "mission" },
                r.steps.len(),
                r.altitude_m
            ))
        );
        self.look_at();
        if let (Some(a), Some(b)) = (r.steps.first(), r.steps.last()) {
            if let (Some(a), Some(b)) = (self.time_text(a.time_s), self.time_text(b.time_s)) {
                let _ = writeln!(
                    self.out,
                    "    <TimeSpan><begin>{a}</begin><end>{b}</end></TimeSpan>"
                );
            }
        }
        for (id, line, width, fill) in STYLES {
            let _ = writeln!(
                self.out,
                "    <Style id=\"{id}\"><IconStyle><color>{line}</color><scale>0.8</scale></IconStyle><LineStyle><color>{line}</color><width>{width}</width></LineStyle><PolyStyle><color>{fill}</color></PolyStyle></Style>"
            );
        }
    }

    /// A `LookAt` on the final estimates (else the path), with a range that shows them all.
    fn look_at(&mut self) {
        let r = self.report;
        let mut focus: Vec<Xy> = r.targets.iter().filter_map(|t| t.estimate).collect();
        focus.extend(r.steps.iter().map(|s| s.position));
        let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
        for p in focus
            .iter()
            .filter(|p| p[0].is_finite() && p[1].is_finite())
        {
            for i in 0..2 {
                lo[i] = lo[i].min(p[i]);
                hi[i] = hi[i].max(p[i]);
            }
        }
        let (centre, range) = if lo[0] <= hi[0] {
            (
                r.final_
                    .estimate
                    .unwrap_or([(lo[0] + hi[0]) / 2.0, (lo[1] + hi[1]) / 2.0]),
                ((hi[0] - lo[0]).max(hi[1] - lo[1]) * 2.5).max(1000.0),
            )
        } else {
            ([0.0, 0.0], 5000.0)
        };
        let c = self.frame.to_latlon(centre);
        let _ = writeln!(
            self.out,
            "    <LookAt><longitude>{:.9}</longitude><latitude>{:.9}</latitude><altitude>0</altitude><heading>0</heading><tilt>0</tilt><range>{range:.0}</range><altitudeMode>relativeToGround</altitudeMode></LookAt>",
            c.lon_deg, c.lat_deg
        );
    }

    /// The flight as a `gx:Track` (time and position per measurement), or, when the times
    /// cannot be written, as a `LineString` at the flight altitude.
    fn path(&mut self) {
        let r = self.report;
        if r.steps.is_empty() {
            return;
        }
        let mut seen = std::collections::BTreeSet::new();
        let pts: Vec<&StepReport> = r
            .steps
            .iter()
            .filter(|s| seen.insert(s.measurement))
            .collect();
        self.open(
            if r.is_replay() {
                "recorded path"
            } else {
                "flown path"
            },
            &format!("{} positions at {} m above ground", pts.len(), r.altitude_m),
            None,
            "path",
            &[],
        );
        if !self.times {
            let coords: Vec<String> = pts
                .iter()
                .map(|s| self.coord(s.position, s.altitude_m.unwrap_or(r.altitude_m)))
                .collect();
            let _ = writeln!(
                self.out,
                "<LineString><altitudeMode>relativeToGround</altitudeMode><coordinates>{}</coordinates></LineString></Placemark>",
                coords.join(" ")
            );
            return;
        }
        self.out
            .push_str("<gx:Track><altitudeMode>relativeToGround</altitudeMode>");
        for s in &pts {
            if let Some(t) = self.time_text(s.time_s) {
                let _ = write!(self.out, "<when>{t}</when>");
            }
        }
        for s in &pts {
            let ll = self.frame.to_latlon(s.position);
            let alt = s.altitude_m.unwrap_or(r.altitude_m);
            let _ = write!(
                self.out,
                "<gx:coord>{:.9} {:.9} {alt}</gx:coord>",
                ll.lon_deg, ll.lat_deg
            );
        }
        self.out.push_str("</gx:Track></Placemark>\n");
    }

    /// The folder of LOBs: per LOB the sensor position (at its time), the bearing ray and
    /// the wedge β ± ε (from its time on).
    fn lobs(&mut self) {
        let r = self.report;
        let frame = self.frame;
        let ray_m = ray_length_m(r);
        self.out.push_str("    <Folder><name>LOBs</name>\n");
        let end = r.steps.last().map_or(0.0, |s| s.time_s);
        for s in &r.steps {
            let when = self.time_text(s.time_s);
            let data = lob_data(r, &frame, s, when.as_deref().unwrap_or(""));
            let style = if s.flagged() { "lob-flagged" } else { "lob" };
            let ll = frame.to_latlon(s.position);
            let what = format!(
                "LOB {} to target {}: azimuth {:.2}°, ε {}°, {}{}",
                s.index,
                s.target + 1,
                frame.local_bearing_to_azimuth_deg(ll, s.bearing),
                s.epsilon_deg,
                s.status,
                if s.flagged() {
                    " (flagged inconsistent)"
                } else {
                    ""
                }
            );
            let stamp = when
                .as_ref()
                .map(|w| format!("<TimeStamp><when>{w}</when></TimeStamp>"));
            let span = match (&when, self.time_text(end.max(s.time_s))) {
                (Some(w), Some(e)) => Some(format!(
                    "<TimeSpan><begin>{w}</begin><end>{e}</end></TimeSpan>"
                )),
                _ => None,
            };
            self.open(
                &format!("LOB {}", s.index),
                &what,
                stamp.as_deref(),
                if s.flagged() { "lob-flagged" } else { "sensor" },
                &data,
            );
            self.point(s.position, Some(s.altitude_m.unwrap_or(r.altitude_m)));
            self.open(
                &format!("LOB {} ray", s.index),
                &format!("{what}; ray of {ray_m} m"),
                span.as_deref(),
                style,
                &data,
            );
            self.line(&[s.position, along(s.position, s.bearing, ray_m)]);
            self.open(
                &format!("LOB {} wedge", s.index),
                &format!("{what}; wedge β ± ε cut at {ray_m} m"),
                span.as_deref(),
                style,
                &data,
            );
            self.polygon(&wedge(s.position, s.bearing, s.epsilon_deg, ray_m, 8));
        }
        self.out.push_str("    </Folder>\n");
    }

    /// One target: truth, estimate, keep-out circle, feasible region and ellipses.
    fn target(&mut self, t: &TargetReport) {
        let r = self.report;
        let n = t.target + 1;
        if let Some(p) = t.truth {
            self.open(
                &format!("{} truth", t.name),
                &format!("true position of target {n} (simulation)"),
                None,
                "truth",
                &[("target", n.to_string())],
            );
            self.point(p, None);
        }
        if let Some(e) = t.estimate {
            self.open(
                &format!("{} estimate", t.name),
                &format!(
                    "final estimate of target {n}: semi-major {} m{}",
                    opt(t.semi_major),
                    t.miss_distance
                        .map_or_else(String::new, |m| format!(", miss distance {m:.2} m"))
                ),
                None,
                "estimate",
                &[
                    ("target", n.to_string()),
                    ("semi_major_m", opt(t.semi_major)),
                    ("miss_distance_m", opt(t.miss_distance)),
                ],
            );
            self.point(e, None);
            if let Some(k) = keep_out_outline(r, t, 72) {
                self.open(
                    &format!("{} keep-out", t.name),
                    &k.describe(r.keep_out_radius_m),
                    None,
                    "keepout",
                    &[
                        ("target", n.to_string()),
                        ("around", k.around.name().to_string()),
                    ],
                );
                self.polygon(&k.points);
            }
        }
        if t.region.len() >= 3 {
            self.open(
                &format!("{} region", t.name),
                "feasible region: holds the target if every LOB error was within ε",
                None,
                "region",
                &[("target", n.to_string())],
            );
            self.polygon(&t.region);
        }
        for el in t.ellipse.iter().chain(t.confidence_ellipse.iter()) {
            let what = el.level.map_or_else(
                || "ellipse fitted to the feasible region".to_string(),
                |p| {
                    format!(
                        "{:.0} % confidence ellipse (holds the emitter with this probability under the noise model)",
                        p * 100.0
                    )
                },
            );
            self.open(
                &if el.level.is_some() {
                    format!("{} confidence ellipse", t.name)
                } else {
                    format!("{} ellipse", t.name)
                },
                &format!(
                    "{what}: semi-major {:.2} m, semi-minor {:.2} m",
                    el.semi_major, el.semi_minor
                ),
                None,
                "ellipse",
                &[
                    ("target", n.to_string()),
                    ("semi_major_m", format!("{:.3}", el.semi_major)),
                    ("semi_minor_m", format!("{:.3}", el.semi_minor)),
                    ("confidence_level", opt(el.level)),
                ],
            );
            self.polygon(&ellipse(el, 72));
        }
        if let Some(c) = t
            .credible_region
            .as_ref()
            .filter(|c| !c.polygons.is_empty())
        {
            self.open(
                &format!("{} credible region", t.name),
                &format!(
                    "{:.0} % credible region: {}; area {:.0} m²",
                    c.level * 100.0,
                    c.guarantee,
                    c.area_m2
                ),
                None,
                "credible",
                &[
                    ("target", n.to_string()),
                    ("level", format!("{}", c.level)),
                    ("area_m2", format!("{:.1}", c.area_m2)),
                ],
            );
            self.polygons_with_holes(&c.polygons);
        }
    }

    /// The no-fly zones and the fence.
    fn zones_and_fence(&mut self) {
        let r = self.report;
        for (i, z) in r.zones.iter().enumerate() {
            let (v, name) = match z {
                Zone::Circle {
                    name,
                    center,
                    radius_m,
                } => (circle(*center, *radius_m, 72), name),
                Zone::Polygon { name, vertices } => (vertices.clone(), name),
            };
            let label = name
                .clone()
                .unwrap_or_else(|| format!("no-fly zone {}", i + 1));
            self.open(&label, "no-fly zone", None, "nofly", &[]);
            self.polygon(&v);
        }
        if let Some(f) = &r.fence {
            self.open(
                "fence",
                "operating area: the vehicle stays inside",
                None,
                "fence",
                &[],
            );
            self.polygon(f);
        }
    }
}

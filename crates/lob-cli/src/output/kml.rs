//! `map.kml`: path, LOB positions, truth, estimates, regions, ellipses, zones (KML 2.2;
//! coordinates `lon,lat,alt`).

use super::model::RunReport;
use super::shapes::{circle, ellipse, lonlat_ring};
use lob_scenario::{GeoFrame, Zone};
use std::fmt::Write;

/// Text for XML content and attributes: markup characters as entities; characters XML 1.0
/// forbids even as references (C0/C1 controls but tab, newline, CR; U+FFFE, U+FFFF) as
/// visible `\u{…}` escapes, so a name cannot make the file malformed.
fn esc(s: &str) -> String {
    let mut o = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => o.push_str("&amp;"),
            '<' => o.push_str("&lt;"),
            '>' => o.push_str("&gt;"),
            '"' => o.push_str("&quot;"),
            '\'' => o.push_str("&apos;"),
            c if (c.is_control() && !matches!(c, '\t' | '\n' | '\r'))
                || matches!(c, '\u{fffe}' | '\u{ffff}') =>
            {
                o.push_str(&c.escape_unicode().to_string())
            }
            c => o.push(c),
        }
    }
    o
}

fn placemark_point(out: &mut String, frame: &GeoFrame, name: &str, style: &str, p: [f64; 2]) {
    let ll = frame.to_latlon(p);
    let _ = writeln!(
        out,
        "    <Placemark><name>{}</name><styleUrl>#{style}</styleUrl><Point><coordinates>{:.9},{:.9},0</coordinates></Point></Placemark>",
        esc(name),
        ll.lon_deg,
        ll.lat_deg
    );
}

fn placemark_polygon(out: &mut String, frame: &GeoFrame, name: &str, style: &str, v: &[[f64; 2]]) {
    let coords: Vec<String> = lonlat_ring(frame, v)
        .iter()
        .map(|c| format!("{:.9},{:.9},0", c[0], c[1]))
        .collect();
    let _ = writeln!(
        out,
        "    <Placemark><name>{}</name><styleUrl>#{style}</styleUrl><Polygon><outerBoundaryIs><LinearRing><coordinates>{}</coordinates></LinearRing></outerBoundaryIs></Polygon></Placemark>",
        esc(name),
        coords.join(" ")
    );
}

/// The KML document of a mission.
pub fn map(r: &RunReport) -> String {
    let frame = GeoFrame::new(r.origin.latlon());
    let mut out = String::new();
    out.push_str("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<kml xmlns=\"http://www.opengis.net/kml/2.2\">\n  <Document>\n");
    let _ = writeln!(out, "    <name>{}</name>", esc(&r.scenario));
    for (id, line, fill) in [
        ("path", "ff00a5ff", "00000000"),
        ("region", "ffff0000", "40ff0000"),
        ("ellipse", "ff00ff00", "2000ff00"),
        ("nofly", "ff0000ff", "400000ff"),
        ("keepout", "ff0000aa", "200000aa"),
        ("truth", "ff000000", "ff000000"),
        ("estimate", "ffff00ff", "ffff00ff"),
        ("lob", "ff00a5ff", "ff00a5ff"),
    ] {
        let _ = writeln!(
            out,
            "    <Style id=\"{id}\"><LineStyle><color>{line}</color><width>2</width></LineStyle><PolyStyle><color>{fill}</color></PolyStyle><IconStyle><color>{line}</color></IconStyle></Style>"
        );
    }
    if r.steps.len() >= 2 {
        let coords: Vec<String> = r
            .steps
            .iter()
            .map(|s| {
                let ll = frame.to_latlon(s.position);
                format!("{:.9},{:.9},{}", ll.lon_deg, ll.lat_deg, r.altitude_m)
            })
            .collect();
        let _ = writeln!(
            out,
            "    <Placemark><name>path</name><styleUrl>#path</styleUrl><LineString><altitudeMode>relativeToGround</altitudeMode><coordinates>{}</coordinates></LineString></Placemark>",
            coords.join(" ")
        );
    }
    out.push_str("    <Folder><name>LOBs</name>\n");
    for s in &r.steps {
        let name = format!("LOB {} ({})", s.index, s.status);
        placemark_point(&mut out, &frame, &name, "lob", s.position);
    }
    out.push_str("    </Folder>\n");
    for t in &r.targets {
        if let Some(p) = t.truth {
            placemark_point(&mut out, &frame, &format!("{} truth", t.name), "truth", p);
        }
        if let Some(e) = t.estimate {
            placemark_point(
                &mut out,
                &frame,
                &format!("{} estimate", t.name),
                "estimate",
                e,
            );
            if r.keep_out_m > 0.0 {
                placemark_polygon(
                    &mut out,
                    &frame,
                    &format!("{} keep-out", t.name),
                    "keepout",
                    &circle(e, r.keep_out_m, 72),
                );
            }
        }
        if t.region.len() >= 3 {
            placemark_polygon(
                &mut out,
                &frame,
                &format!("{} region", t.name),
                "region",
                &t.region,
            );
        }
        if let Some(el) = &t.ellipse {
            placemark_polygon(
                &mut out,
                &frame,
                &format!("{} ellipse", t.name),
                "ellipse",
                &ellipse(el, 72),
            );
        }
    }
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
        placemark_polygon(&mut out, &frame, &label, "nofly", &v);
    }
    out.push_str("  </Document>\n</kml>\n");
    out
}

//! `plot.svg`, hand-written SVG in two panels: (1) the map — flown path, every LOB wedge,
//! the final feasible region(s), ellipse(s), estimate(s), truth, keep-out circles and no-fly
//! zones; (2) semi-major axis and miss distance against LOB number (log scale) with ρ_d.

use super::model::RunReport;
use super::shapes::{circle, ellipse};
use lob_scenario::Zone;
use std::fmt::Write;

const PANEL: f64 = 560.0;
const MARGIN: f64 = 50.0;
const WIDTH: f64 = 2.0 * PANEL + 3.0 * MARGIN;
const HEIGHT: f64 = PANEL + 2.0 * MARGIN;
const TARGET_COLOURS: [&str; 8] = [
    "#1f77b4", "#9467bd", "#8c564b", "#17becf", "#bcbd22", "#7f7f7f", "#e377c2", "#2ca02c",
];

struct MapView {
    min: [f64; 2],
    scale: f64,
    x0: f64,
    y0: f64,
    size: f64,
}

impl MapView {
    fn of(points: &[[f64; 2]]) -> MapView {
        Self::fit(points, MARGIN, MARGIN, PANEL)
    }

    fn fit(points: &[[f64; 2]], x0: f64, y0: f64, size: f64) -> MapView {
        let mut min = [f64::INFINITY; 2];
        let mut max = [f64::NEG_INFINITY; 2];
        for p in points
            .iter()
            .filter(|p| p[0].is_finite() && p[1].is_finite())
        {
            for k in 0..2 {
                min[k] = min[k].min(p[k]);
                max[k] = max[k].max(p[k]);
            }
        }
        if !(min[0] <= max[0]) {
            min = [-1.0, -1.0];
            max = [1.0, 1.0];
        }
        let span = (max[0] - min[0]).max(max[1] - min[1]).max(1.0) * 1.1;
        let c = [(min[0] + max[0]) / 2.0, (min[1] + max[1]) / 2.0];
        MapView {
            min: [c[0] - span / 2.0, c[1] - span / 2.0],
            scale: size / span,
            x0,
            y0,
            size,
        }
    }
    fn x(&self, x: f64) -> f64 {
        self.x0 + (x - self.min[0]) * self.scale
    }
    fn y(&self, y: f64) -> f64 {
        self.y0 + self.size - (y - self.min[1]) * self.scale
    }
    fn pts(&self, v: &[[f64; 2]]) -> String {
        v.iter()
            .map(|p| format!("{:.2},{:.2}", self.x(p[0]), self.y(p[1])))
            .collect::<Vec<_>>()
            .join(" ")
    }
}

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

/// The SVG document.
pub fn plot(r: &RunReport) -> String {
    let mut extent: Vec<[f64; 2]> = r.steps.iter().map(|s| s.position).collect();
    for t in &r.targets {
        extent.extend(t.truth);
        extent.extend(t.estimate);
        if let Some(e) = t.estimate {
            if r.keep_out_m > 0.0 {
                extent.extend(circle(e, r.keep_out_m, 8));
            }
        }
    }
    for z in &r.zones {
        match z {
            Zone::Circle {
                center, radius_m, ..
            } => extent.extend(circle(*center, *radius_m, 8)),
            Zone::Polygon { vertices, .. } => extent.extend(vertices.iter().copied()),
        }
    }
    let view = MapView::of(&extent);
    let reach = PANEL / view.scale * 1.5;

    let mut o = String::new();
    let _ = writeln!(
        o,
        r##"<svg xmlns="http://www.w3.org/2000/svg" width="{WIDTH}" height="{HEIGHT}" viewBox="0 0 {WIDTH} {HEIGHT}" font-family="sans-serif" font-size="12">"##
    );
    let _ = writeln!(o, r##"<title>{}</title>"##, esc(&r.scenario));
    let _ = writeln!(o, r##"<rect width="100%" height="100%" fill="white"/>"##);
    let _ = writeln!(
        o,
        r##"<defs><clipPath id="map"><rect x="{MARGIN}" y="{MARGIN}" width="{PANEL}" height="{PANEL}"/></clipPath></defs>"##
    );
    // Panel 1: map.
    let heading = if r.preset == super::from_replay::REPLAY_PRESET {
        format!(
            "{} — replay of a recorded log, {} LOBs",
            esc(&r.scenario),
            r.measurements
        )
    } else {
        format!(
            "{} — seed {}, preset {}, {} measurements, goal {}",
            esc(&r.scenario),
            r.seed,
            esc(&r.preset),
            r.measurements,
            if r.reached_goal {
                "reached"
            } else {
                "not reached"
            }
        )
    };
    let _ = writeln!(
        o,
        r##"<text x="{MARGIN}" y="{:.0}" font-size="14">{heading}</text>"##,
        MARGIN - 20.0,
    );
    let _ = writeln!(o, r##"<g clip-path="url(#map)">"##);
    let _ = writeln!(
        o,
        r##"<rect x="{MARGIN}" y="{MARGIN}" width="{PANEL}" height="{PANEL}" fill="#fafafa" stroke="#999"/>"##
    );
    // Wedges.
    // Many wedges overlap: keep their total ink about constant.
    let ink = (2.0 / r.steps.len().max(1) as f64).clamp(0.005, 0.08);
    let _ = writeln!(
        o,
        r##"<g id="wedges" fill="#ff7f0e" fill-opacity="{ink:.3}" stroke="#ff7f0e" stroke-opacity="{:.3}" stroke-width="0.5">"##,
        (ink * 4.0).min(0.3)
    );
    for s in &r.steps {
        let (lo, hi) = (
            (s.bearing - s.epsilon_deg).to_radians(),
            (s.bearing + s.epsilon_deg).to_radians(),
        );
        let a = [
            s.position[0] + reach * lo.cos(),
            s.position[1] + reach * lo.sin(),
        ];
        let b = [
            s.position[0] + reach * hi.cos(),
            s.position[1] + reach * hi.sin(),
        ];
        let _ = writeln!(
            o,
            r##"<polygon points="{}"/>"##,
            view.pts(&[s.position, a, b])
        );
    }
    let _ = writeln!(o, "</g>");
    // Zones.
    for z in &r.zones {
        let v = match z {
            Zone::Circle {
                center, radius_m, ..
            } => circle(*center, *radius_m, 72),
            Zone::Polygon { vertices, .. } => vertices.clone(),
        };
        let _ = writeln!(
            o,
            r##"<polygon class="zone" points="{}" fill="#d62728" fill-opacity="0.3" stroke="#d62728"/>"##,
            view.pts(&v)
        );
    }
    if let Some(f) = &r.fence {
        let _ = writeln!(
            o,
            r##"<polygon class="fence" points="{}" fill="none" stroke="#555" stroke-dasharray="8 4"/>"##,
            view.pts(f)
        );
    }
    for t in &r.targets {
        let colour = TARGET_COLOURS[t.target % TARGET_COLOURS.len()];
        if t.region.len() >= 3 {
            let _ = writeln!(
                o,
                r##"<polygon class="region" points="{}" fill="{colour}" fill-opacity="0.35" stroke="{colour}"/>"##,
                view.pts(&t.region)
            );
        }
        if let Some(el) = &t.ellipse {
            let _ = writeln!(
                o,
                r##"<polygon class="ellipse" points="{}" fill="none" stroke="#2ca02c" stroke-width="1.5"/>"##,
                view.pts(&ellipse(el, 72))
            );
        }
        if let Some(e) = t.estimate {
            if r.keep_out_m > 0.0 {
                let _ = writeln!(
                    o,
                    r##"<polygon class="keep-out" points="{}" fill="none" stroke="#d62728" stroke-dasharray="5 3"/>"##,
                    view.pts(&circle(e, r.keep_out_m, 72))
                );
            }
            let (x, y) = (view.x(e[0]), view.y(e[1]));
            let _ = writeln!(
                o,
                r##"<path class="estimate" d="M{:.2},{:.2}L{:.2},{:.2}M{:.2},{:.2}L{:.2},{:.2}" stroke="#e377c2" stroke-width="2"/>"##,
                x - 5.0,
                y - 5.0,
                x + 5.0,
                y + 5.0,
                x - 5.0,
                y + 5.0,
                x + 5.0,
                y - 5.0
            );
        }
        if let Some(p) = t.truth {
            let _ = writeln!(
                o,
                r##"<circle class="truth" cx="{:.2}" cy="{:.2}" r="4" fill="black"/><text x="{:.2}" y="{:.2}">{}</text>"##,
                view.x(p[0]),
                view.y(p[1]),
                view.x(p[0]) + 6.0,
                view.y(p[1]) - 6.0,
                esc(&t.name)
            );
        }
    }
    let path: Vec<[f64; 2]> = r.steps.iter().map(|s| s.position).collect();
    let _ = writeln!(
        o,
        r##"<polyline class="path" points="{}" fill="none" stroke="#333" stroke-width="1.5"/>"##,
        view.pts(&path)
    );
    if let Some(first) = path.first() {
        let _ = writeln!(
            o,
            r##"<circle class="start" cx="{:.2}" cy="{:.2}" r="4" fill="#ff7f0e"/>"##,
            view.x(first[0]),
            view.y(first[1])
        );
    }
    let _ = writeln!(o, "</g>");
    // Scale bar.
    let bar_m = nice(PANEL / view.scale / 5.0);
    let _ = writeln!(
        o,
        r##"<path d="M{:.1},{:.1}h{:.1}" stroke="black" stroke-width="2"/><text x="{:.1}" y="{:.1}">{} m</text>"##,
        MARGIN + 10.0,
        MARGIN + PANEL - 12.0,
        bar_m * view.scale,
        MARGIN + 10.0,
        MARGIN + PANEL - 18.0,
        bar_m
    );
    let _ = writeln!(
        o,
        r##"<text x="{MARGIN}" y="{:.0}">path (grey), LOB wedges (orange), region (fill), ellipse (green), estimate (×), truth (●), zones (red)</text>"##,
        MARGIN + PANEL + 20.0
    );
    inset(&mut o, r);
    chart(&mut o, r);
    o.push_str("</svg>\n");
    o
}

/// A zoomed inset (top right of the map) on the final region(s), ellipse(s), estimate(s)
/// and truth: at the map's scale a 10 m region is a dot.
fn inset(o: &mut String, r: &RunReport) {
    const SIZE: f64 = 150.0;
    for (k, t) in r.targets.iter().take(3).enumerate() {
        let mut pts: Vec<[f64; 2]> = t.region.clone();
        if let Some(el) = &t.ellipse {
            pts.extend(ellipse(el, 16));
        }
        pts.extend(t.estimate);
        pts.extend(t.truth);
        if pts.len() < 3 {
            continue;
        }
        let (x0, y0) = (
            MARGIN + PANEL - SIZE - 8.0,
            MARGIN + 8.0 + k as f64 * (SIZE + 8.0),
        );
        let view = MapView::fit(&pts, x0, y0, SIZE);
        let colour = TARGET_COLOURS[t.target % TARGET_COLOURS.len()];
        let _ = writeln!(
            o,
            r##"<g class="inset"><clipPath id="inset-clip-{k}"><rect x="{x0}" y="{y0}" width="{SIZE}" height="{SIZE}"/></clipPath><rect x="{x0}" y="{y0}" width="{SIZE}" height="{SIZE}" fill="white" stroke="#333"/><g clip-path="url(#inset-clip-{k})">"##
        );
        if t.region.len() >= 3 {
            let _ = writeln!(
                o,
                r##"<polygon points="{}" fill="{colour}" fill-opacity="0.35" stroke="{colour}"/>"##,
                view.pts(&t.region)
            );
        }
        if let Some(el) = &t.ellipse {
            let _ = writeln!(
                o,
                r##"<polygon points="{}" fill="none" stroke="#2ca02c" stroke-width="1.5"/>"##,
                view.pts(&ellipse(el, 72))
            );
        }
        if let Some(e) = t.estimate {
            let (x, y) = (view.x(e[0]), view.y(e[1]));
            let _ = writeln!(
                o,
                r##"<path d="M{:.2},{:.2}L{:.2},{:.2}M{:.2},{:.2}L{:.2},{:.2}" stroke="#e377c2" stroke-width="2"/>"##,
                x - 4.0,
                y - 4.0,
                x + 4.0,
                y + 4.0,
                x - 4.0,
                y + 4.0,
                x + 4.0,
                y - 4.0
            );
        }
        if let Some(p) = t.truth {
            let _ = writeln!(
                o,
                r##"<circle cx="{:.2}" cy="{:.2}" r="3" fill="black"/>"##,
                view.x(p[0]),
                view.y(p[1])
            );
        }
        let bar_m = nice(SIZE / view.scale / 4.0);
        let _ = writeln!(
            o,
            r##"</g><path d="M{:.1},{:.1}h{:.1}" stroke="black" stroke-width="2"/><text x="{:.1}" y="{:.1}" font-size="10">{} m — {} (zoom)</text></g>"##,
            x0 + 6.0,
            y0 + SIZE - 8.0,
            bar_m * view.scale,
            x0 + 6.0,
            y0 + SIZE - 12.0,
            bar_m,
            esc(&t.name)
        );
    }
}

/// A round number near `x` (1, 2 or 5 × 10ⁿ).
fn nice(x: f64) -> f64 {
    if !(x > 0.0) {
        return 1.0;
    }
    let e = 10f64.powf(x.log10().floor());
    let m = x / e;
    (if m < 1.5 {
        1.0
    } else if m < 3.5 {
        2.0
    } else if m < 7.5 {
        5.0
    } else {
        10.0
    }) * e
}

fn chart(o: &mut String, r: &RunReport) {
    let x0 = 2.0 * MARGIN + PANEL;
    let y0 = MARGIN;
    let n = r.steps.len().max(2) as f64;
    let values: Vec<f64> = r
        .steps
        .iter()
        .flat_map(|s| [s.semi_major, s.miss_distance])
        .flatten()
        .chain([r.goal_semi_major_m])
        .filter(|v| *v > 0.0 && v.is_finite())
        .collect();
    let lo = values
        .iter()
        .copied()
        .fold(f64::INFINITY, f64::min)
        .max(1e-3)
        .log10()
        .floor();
    let hi = values
        .iter()
        .copied()
        .fold(f64::NEG_INFINITY, f64::max)
        .max(1.0)
        .log10()
        .ceil()
        .max(lo + 1.0);
    let px = |i: f64| x0 + (i - 1.0) / (n - 1.0) * PANEL;
    let py = |v: f64| y0 + PANEL - (v.max(1e-12).log10() - lo) / (hi - lo) * PANEL;
    let _ = writeln!(o, r##"<g id="chart">"##);
    let _ = writeln!(
        o,
        r##"<rect x="{x0}" y="{y0}" width="{PANEL}" height="{PANEL}" fill="white" stroke="#999"/>"##
    );
    let _ = writeln!(
        o,
        r##"<text x="{x0}" y="{:.0}" font-size="14">semi-major (blue) and miss distance (red), m, vs. LOB number</text>"##,
        y0 - 20.0
    );
    let mut d = lo;
    while d <= hi {
        let y = py(10f64.powf(d));
        let _ = writeln!(
            o,
            r##"<path d="M{x0},{y:.1}h{PANEL}" stroke="#ddd"/><text x="{:.1}" y="{:.1}" text-anchor="end">{}</text>"##,
            x0 - 4.0,
            y + 4.0,
            fmt_decade(d)
        );
        d += 1.0;
    }
    let tick = nice(n / 8.0).max(1.0);
    let mut i = tick;
    while i <= n {
        let _ = writeln!(
            o,
            r##"<text x="{:.1}" y="{:.1}" text-anchor="middle">{i}</text>"##,
            px(i),
            y0 + PANEL + 15.0
        );
        i += tick;
    }
    // A replay has no goal (ρ_d = 0): no goal line.
    if r.goal_semi_major_m > 0.0 {
        let goal = py(r.goal_semi_major_m);
        let _ = writeln!(
            o,
            r##"<path class="goal" d="M{x0},{goal:.1}h{PANEL}" stroke="#2ca02c" stroke-dasharray="6 3"/><text x="{:.1}" y="{:.1}" text-anchor="end" fill="#2ca02c">ρ_d = {} m</text>"##,
            x0 + PANEL - 4.0,
            goal - 4.0,
            r.goal_semi_major_m
        );
    }
    let many = r.targets.len() > 1;
    for t in &r.targets {
        for (series, colour, class) in [
            (0usize, "#1f77b4", "semi-major"),
            (1, "#d62728", "miss-distance"),
        ] {
            let pts: Vec<String> = r
                .steps
                .iter()
                .filter(|s| s.target == t.target)
                .filter_map(|s| {
                    let v = if series == 0 {
                        s.semi_major
                    } else {
                        s.miss_distance
                    };
                    v.filter(|v| *v > 0.0)
                        .map(|v| format!("{:.2},{:.2}", px(f64::from(s.index)), py(v)))
                })
                .collect();
            let dash = if many && t.target % 2 == 1 {
                r#" stroke-dasharray="6 3""#
            } else {
                ""
            };
            if !pts.is_empty() {
                let _ = writeln!(
                    o,
                    r##"<polyline class="{class}" points="{}" fill="none" stroke="{colour}" stroke-width="1.5"{dash}/>"##,
                    pts.join(" ")
                );
            }
        }
    }
    if many {
        let names: Vec<&str> = r.targets.iter().map(|t| t.name.as_str()).collect();
        let _ = writeln!(
            o,
            r##"<text x="{:.1}" y="{:.1}" font-size="11">one pair of lines per target: {} (dashed: every second target)</text>"##,
            x0 + 6.0,
            y0 + 14.0,
            esc(&names.join(", "))
        );
    }
    let _ = writeln!(
        o,
        r##"<text x="{:.1}" y="{:.1}" text-anchor="middle">LOB number</text>"##,
        x0 + PANEL / 2.0,
        y0 + PANEL + 32.0
    );
    let _ = writeln!(o, "</g>");
}

fn fmt_decade(d: f64) -> String {
    let v = 10f64.powf(d);
    if v >= 1.0 {
        format!("{v:.0}")
    } else {
        format!("{v}")
    }
}

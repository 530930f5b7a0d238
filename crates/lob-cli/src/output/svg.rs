//! `plot.svg`, hand-written SVG. Left: the map in the local frame (axes in metres, east and
//! north, with ticks; north arrow) — flown path, every LOB wedge (flagged LOBs in their own
//! style), the final feasible region(s), ellipse(s), estimate(s), truth, keep-out circles,
//! named no-fly zones and the fence. Right: semi-major axis (and, with a truth, miss
//! distance) against LOB number on a log scale with ρ_d, and a zoom panel per target (at the
//! map's scale a 10 m region is a dot). Below: a legend of the items actually drawn.
//!
//! Every loop over ticks or decades has a bounded count, whatever the data (a region that is
//! never bounded leaves the chart without values).

use super::model::{CredibleRegionReport, RunReport, TargetReport, Xy};
use super::shapes::{circle, ellipse, keep_out_outline};
use super::xml::escape as esc;
use lob_scenario::Zone;
use std::fmt::Write;

/// Map panel: left edge, top edge, side, px.
const MAP_X: f64 = 80.0;
const MAP_Y: f64 = 50.0;
const MAP: f64 = 560.0;
/// Right column: chart and zoom panels.
const COL_X: f64 = MAP_X + MAP + 110.0;
const COL_W: f64 = 470.0;
const CHART_H: f64 = 250.0;
const ZOOM_Y: f64 = MAP_Y + CHART_H + 70.0;
const ZOOM: f64 = 225.0;
/// Legend rows start here.
const LEGEND_Y: f64 = MAP_Y + MAP + 62.0;
const WIDTH: f64 = COL_X + COL_W + 30.0;
/// Most ticks an axis draws; most decades the chart spans.
const MAX_TICKS: usize = 12;
const MAX_DECADES: usize = 8;

const TARGET_COLOURS: [&str; 8] = [
    "#1f77b4", "#9467bd", "#8c564b", "#17becf", "#bcbd22", "#7f7f7f", "#e377c2", "#2ca02c",
];
const WEDGE: &str = "#ff7f0e";
const FLAGGED: &str = "#c2185b";
const ELLIPSE: &str = "#2ca02c";
const ESTIMATE: &str = "#e377c2";
const ZONE: &str = "#d62728";

/// A square view of the local frame onto a square of pixels.
struct MapView {
    min: Xy,
    span: f64,
    scale: f64,
    x0: f64,
    y0: f64,
    size: f64,
}

impl MapView {
    fn fit(points: &[Xy], x0: f64, y0: f64, size: f64, pad: f64) -> MapView {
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
        if !(min[0] <= max[0] && min[1] <= max[1]) {
            min = [-1.0, -1.0];
            max = [1.0, 1.0];
        }
        let span = ((max[0] - min[0]).max(max[1] - min[1]).max(1.0) * pad).min(1.0e9);
        let c = [(min[0] + max[0]) / 2.0, (min[1] + max[1]) / 2.0];
        MapView {
            min: [c[0] - span / 2.0, c[1] - span / 2.0],
            span,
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
    fn pts(&self, v: &[Xy]) -> String {
        v.iter()
            .map(|p| format!("{:.2},{:.2}", self.x(p[0]), self.y(p[1])))
            .collect::<Vec<_>>()
            .join(" ")
    }

    /// An SVG path of polygons with holes (drawn with `fill-rule="evenodd"`).
    fn path_with_holes(&self, polygons: &[lob_io::credible::OutlinePolygon]) -> String {
        polygons
            .iter()
            .flat_map(|p| std::iter::once(&p.exterior).chain(p.holes.iter()))
            .filter(|ring| !ring.is_empty())
            .map(|ring| format!("M{}Z", self.pts(ring).replace(' ', " L")))
            .collect::<Vec<_>>()
            .join(" ")
    }
}

/// The colour of a credible region.
const CREDIBLE: &str = "#9467bd";

/// A credible region's outline (filled, holes open); `class` names it for the main map.
fn credible_layer(o: &mut String, view: &MapView, c: &CredibleRegionReport, class: &str) {
    if c.polygons.is_empty() {
        return;
    }
    let _ = writeln!(
        o,
        r##"<path{class} d="{}" fill="{CREDIBLE}" fill-opacity="0.25" fill-rule="evenodd" stroke="{CREDIBLE}" stroke-width="1.2"/>"##,
        view.path_with_holes(&c.polygons)
    );
}

/// A round number near `x` (1, 2 or 5 × 10ⁿ); 1 for anything not positive and finite.
pub(super) fn nice(x: f64) -> f64 {
    if !(x > 0.0 && x.is_finite()) {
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

/// Tick values of `[lo, hi]` at a round step, at most [`MAX_TICKS`] of them.
fn ticks(lo: f64, hi: f64, wanted: f64) -> Vec<f64> {
    if !(lo.is_finite() && hi.is_finite() && hi > lo) {
        return Vec::new();
    }
    let mut step = nice((hi - lo) / wanted);
    while (hi - lo) / step > MAX_TICKS as f64 {
        step *= 2.0;
    }
    let first = (lo / step).ceil();
    (0..=MAX_TICKS)
        .map(|k| (first + k as f64) * step)
        .take_while(|v| *v <= hi + step * 1e-9)
        .collect()
}

/// A tick label: no trailing `.0`, thousands as `k` beyond 10 km.
fn tick_label(v: f64) -> String {
    let v = if v.abs() < 1e-9 { 0.0 } else { v };
    if v.abs() >= 10_000.0 && (v / 1000.0).fract() == 0.0 {
        format!("{}k", v / 1000.0)
    } else if v.fract() == 0.0 {
        format!("{v:.0}")
    } else {
        format!("{v}")
    }
}

/// The label of the decade 10^d: plain from 0.001 to 100000, else `1e-6`.
fn decade_label(d: f64) -> String {
    if (-3.0..=5.0).contains(&d) {
        tick_label(10f64.powf(d))
    } else {
        format!("1e{d:.0}")
    }
}

fn cross(o: &mut String, class: &str, x: f64, y: f64, r: f64) {
    let _ = writeln!(
        o,
        r##"<path class="{class}" d="M{:.2},{:.2}L{:.2},{:.2}M{:.2},{:.2}L{:.2},{:.2}" stroke="{ESTIMATE}" stroke-width="2"/>"##,
        x - r,
        y - r,
        x + r,
        y + r,
        x - r,
        y + r,
        x + r,
        y - r
    );
}

/// What the legend lists, in drawing order; only items actually drawn are added.
#[derive(Default)]
struct Legend {
    items: Vec<(&'static str, String)>,
}

impl Legend {
    fn add(&mut self, label: &'static str, symbol: String) {
        if !self.items.iter().any(|(l, _)| *l == label) {
            self.items.push((label, symbol));
        }
    }
}

fn zone_outline(z: &Zone) -> (Vec<Xy>, Option<&String>) {
    match z {
        Zone::Circle {
            name,
            center,
            radius_m,
        } => (circle(*center, *radius_m, 72), name.as_ref()),
        Zone::Polygon { name, vertices } => (vertices.clone(), name.as_ref()),
    }
}

fn centroid(v: &[Xy]) -> Xy {
    let n = v.len().max(1) as f64;
    [
        v.iter().map(|p| p[0]).sum::<f64>() / n,
        v.iter().map(|p| p[1]).sum::<f64>() / n,
    ]
}

/// The SVG document.
pub fn plot(r: &RunReport) -> String {
    let view = MapView::fit(&map_extent(r), MAP_X, MAP_Y, MAP, 1.1);
    let reach = view.span * 1.5;
    let zoom_targets: Vec<&TargetReport> = r
        .targets
        .iter()
        .filter(|t| t.region.len() >= 3 || t.ellipse.is_some())
        .take(2)
        .collect();
    let height = if zoom_targets.is_empty() {
        LEGEND_Y + 60.0
    } else {
        (LEGEND_Y + 60.0).max(ZOOM_Y + ZOOM + 50.0)
    };
    let mut o = String::new();
    document_head(&mut o, r, height);
    let mut legend = Legend::default();
    map_axes(&mut o, &view);
    let _ = writeln!(o, r##"<g clip-path="url(#map)">"##);
    wedges(&mut o, r, &view, reach, &mut legend);
    zones_and_fence(&mut o, r, &view, &mut legend);
    for t in &r.targets {
        target_layers(&mut o, r, t, &view, &mut legend);
    }
    path_and_start(&mut o, r, &view, &mut legend);
    let zoom_views = zoom_views(&zoom_targets);
    zoom_boxes(&mut o, &view, &zoom_views);
    let _ = writeln!(o, "</g>");
    let _ = writeln!(
        o,
        r##"<rect x="{MAP_X}" y="{MAP_Y}" width="{MAP}" height="{MAP}" fill="none" stroke="#666"/>"##
    );
    north_arrow(&mut o);
    chart(&mut o, r);
    for (k, (t, zv)) in zoom_targets.iter().zip(&zoom_views).enumerate() {
        zoom_panel(&mut o, r, t, zv, k + 1);
    }
    legend_rows(&mut o, &legend);
    o.push_str("</svg>\n");
    o
}

/// Every point the map must show: the path, truths, estimates and their keep-out, zones,
/// the fence.
fn map_extent(r: &RunReport) -> Vec<Xy> {
    let mut extent: Vec<Xy> = r.steps.iter().map(|s| s.position).collect();
    for t in &r.targets {
        extent.extend(t.truth);
        extent.extend(t.estimate);
        if let Some(k) = keep_out_outline(r, t, 8) {
            extent.extend(k.points);
        }
    }
    for z in &r.zones {
        extent.extend(zone_outline(z).0);
    }
    if let Some(f) = &r.fence {
        extent.extend(f.iter().copied());
    }
    extent
}

/// The `<svg>` element, title, background, the map's clip path and the heading line.
fn document_head(o: &mut String, r: &RunReport, height: f64) {
    let _ = writeln!(
        o,
        r##"<svg xmlns="http://www.w3.org/2000/svg" width="{WIDTH}" height="{height}" viewBox="0 0 {WIDTH} {height}" font-family="DejaVu Sans, sans-serif" font-size="12">"##
    );
    let _ = writeln!(o, r##"<title>{}</title>"##, esc(&r.scenario));
    let _ = writeln!(o, r##"<rect width="100%" height="100%" fill="white"/>"##);
    let _ = writeln!(
        o,
        r##"<defs><clipPath id="map"><rect x="{MAP_X}" y="{MAP_Y}" width="{MAP}" height="{MAP}"/></clipPath></defs>"##
    );
    let heading = if r.is_replay() {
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
        r##"<text x="{MAP_X}" y="28" font-size="15" font-weight="bold">{heading}</text>"##
    );
}

/// The no-fly zones (named) and the fence.
fn zones_and_fence(o: &mut String, r: &RunReport, view: &MapView, legend: &mut Legend) {
    for (i, z) in r.zones.iter().enumerate() {
        let (v, name) = zone_outline(z);
        let _ = writeln!(
            o,
            r##"<polygon class="zone" points="{}" fill="{ZONE}" fill-opacity="0.25" stroke="{ZONE}"/>"##,
            view.pts(&v)
        );
        let c = centroid(&v);
        let label = name.map_or_else(|| format!("zone {}", i + 1), |n| n.clone());
        let _ = writeln!(
            o,
            r##"<text class="zone-name" x="{:.1}" y="{:.1}" text-anchor="middle" font-size="11" fill="#8b0000">{}</text>"##,
            view.x(c[0]),
            view.y(c[1]) + 4.0,
            esc(&label)
        );
        legend.add(
            "no-fly zone",
            format!(r##"<rect x="0" y="-6" width="18" height="12" fill="{ZONE}" fill-opacity="0.25" stroke="{ZONE}"/>"##),
        );
    }
    if let Some(f) = &r.fence {
        let _ = writeln!(
            o,
            r##"<polygon class="fence" points="{}" fill="none" stroke="#555" stroke-width="1.5" stroke-dasharray="8 4"/>"##,
            view.pts(f)
        );
        legend.add(
            "operating fence",
            r##"<path d="M0,0h18" stroke="#555" stroke-width="1.5" stroke-dasharray="5 3"/>"##
                .to_string(),
        );
    }
}

/// One target's region, ellipses, keep-out circle, estimate and truth.
fn target_layers(
    o: &mut String,
    r: &RunReport,
    t: &TargetReport,
    view: &MapView,
    legend: &mut Legend,
) {
    let colour = TARGET_COLOURS[t.target % TARGET_COLOURS.len()];
    if t.region.len() >= 3 {
        let _ = writeln!(
            o,
            r##"<polygon class="region" points="{}" fill="{colour}" fill-opacity="0.35" stroke="{colour}"/>"##,
            view.pts(&t.region)
        );
        legend.add(
            "feasible region",
            format!(r##"<rect x="0" y="-6" width="18" height="12" fill="{colour}" fill-opacity="0.35" stroke="{colour}"/>"##),
        );
    }
    if let Some(el) = &t.ellipse {
        let _ = writeln!(
            o,
            r##"<polygon class="ellipse" points="{}" fill="none" stroke="{ELLIPSE}" stroke-width="1.5"/>"##,
            view.pts(&ellipse(el, 72))
        );
        legend.add(
            "ellipse",
            format!(r##"<ellipse cx="9" cy="0" rx="9" ry="5" fill="none" stroke="{ELLIPSE}" stroke-width="1.5"/>"##),
        );
    }
    if let Some(el) = &t.confidence_ellipse {
        let _ = writeln!(
            o,
            r##"<polygon class="confidence-ellipse" points="{}" fill="none" stroke="{ELLIPSE}" stroke-width="1.2" stroke-dasharray="6 3"/>"##,
            view.pts(&ellipse(el, 72))
        );
        legend.add(
            if el.level.is_some_and(|p| (p - 0.95).abs() < 1e-9) {
                "95 % confidence ellipse"
            } else {
                "confidence ellipse"
            },
            format!(r##"<ellipse cx="9" cy="0" rx="9" ry="5" fill="none" stroke="{ELLIPSE}" stroke-width="1.2" stroke-dasharray="6 3"/>"##),
        );
    }
    if let Some(c) = &t.credible_region {
        credible_layer(o, view, c, r#" class="credible-region""#);
        legend.add(
            if (c.level - 0.95).abs() < 1e-9 {
                "95 % credible region (calibrated model)"
            } else {
                "credible region (calibrated model)"
            },
            format!(r##"<rect x="0" y="-6" width="18" height="12" fill="{CREDIBLE}" fill-opacity="0.25" stroke="{CREDIBLE}"/>"##),
        );
    }
    if let Some(k) = keep_out_outline(r, t, 72) {
        let _ = writeln!(
            o,
            r##"<polygon class="keep-out" points="{}" fill="none" stroke="{ZONE}" stroke-dasharray="5 3"/>"##,
            view.pts(&k.points)
        );
        legend.add(
            match k.around {
                lob_core::plan::KeepOut::Region => "keep-out (R around the region)",
                _ => "keep-out around estimate",
            },
            format!(r##"<circle cx="9" cy="0" r="6" fill="none" stroke="{ZONE}" stroke-dasharray="3 2"/>"##),
        );
    }
    if let Some(e) = t.estimate {
        cross(o, "estimate", view.x(e[0]), view.y(e[1]), 5.0);
        legend.add(
            "estimate",
            format!(r##"<path d="M4,-5L14,5M4,5L14,-5" stroke="{ESTIMATE}" stroke-width="2"/>"##),
        );
    }
    if let Some(p) = t.truth {
        let _ = writeln!(
            o,
            r##"<circle class="truth" cx="{:.2}" cy="{:.2}" r="4" fill="black"/><text x="{:.2}" y="{:.2}">{}</text>"##,
            view.x(p[0]),
            view.y(p[1]),
            view.x(p[0]) + 7.0,
            view.y(p[1]) - 7.0,
            esc(&t.name)
        );
        legend.add(
            "true target",
            r##"<circle cx="9" cy="0" r="4" fill="black"/>"##.to_string(),
        );
    }
}

/// The flown (or recorded) path and its start.
fn path_and_start(o: &mut String, r: &RunReport, view: &MapView, legend: &mut Legend) {
    let path: Vec<Xy> = r.steps.iter().map(|s| s.position).collect();
    if path.len() >= 2 {
        let _ = writeln!(
            o,
            r##"<polyline class="path" points="{}" fill="none" stroke="#333" stroke-width="1.5"/>"##,
            view.pts(&path)
        );
        legend.add(
            if r.is_replay() {
                "recorded path"
            } else {
                "flown path"
            },
            r##"<path d="M0,0h18" stroke="#333" stroke-width="1.5"/>"##.to_string(),
        );
    }
    if let Some(first) = path.first() {
        let _ = writeln!(
            o,
            r##"<circle class="start" cx="{:.2}" cy="{:.2}" r="5" fill="white" stroke="#333" stroke-width="2"/>"##,
            view.x(first[0]),
            view.y(first[1])
        );
        legend.add(
            "start",
            r##"<circle cx="9" cy="0" r="5" fill="white" stroke="#333" stroke-width="2"/>"##
                .to_string(),
        );
    }
}

/// The views of the zoom panels: each target's region, ellipses, estimate and truth.
fn zoom_views(zoom_targets: &[&TargetReport]) -> Vec<MapView> {
    zoom_targets
        .iter()
        .enumerate()
        .map(|(k, t)| {
            let mut pts: Vec<Xy> = t.region.clone();
            for el in t.ellipse.iter().chain(t.confidence_ellipse.iter()) {
                pts.extend(ellipse(el, 16));
            }
            if let Some(c) = &t.credible_region {
                pts.extend(c.polygons.iter().flat_map(|p| p.exterior.iter().copied()));
            }
            pts.extend(t.estimate);
            pts.extend(t.truth);
            MapView::fit(&pts, COL_X + k as f64 * (ZOOM + 20.0), ZOOM_Y, ZOOM, 1.3)
        })
        .collect()
}

/// Where the zoom panels look, outlined (and numbered) on the map.
fn zoom_boxes(o: &mut String, view: &MapView, zoom_views: &[MapView]) {
    for (k, zv) in zoom_views.iter().enumerate() {
        let side = (zv.span * view.scale).max(6.0);
        let (cx, cy) = (
            view.x(zv.min[0] + zv.span / 2.0),
            view.y(zv.min[1] + zv.span / 2.0),
        );
        let _ = writeln!(
            o,
            r##"<rect class="zoom-box" x="{:.1}" y="{:.1}" width="{side:.1}" height="{side:.1}" fill="none" stroke="#000" stroke-width="0.8"/><text x="{:.1}" y="{:.1}" font-size="10">{}</text>"##,
            cx - side / 2.0,
            cy - side / 2.0,
            cx + side / 2.0 + 2.0,
            cy - side / 2.0 - 2.0,
            k + 1
        );
    }
}

/// LOB wedges (and their bearing rays); flagged LOBs drawn on top in their own style.
fn wedges(o: &mut String, r: &RunReport, view: &MapView, reach: f64, legend: &mut Legend) {
    // Many wedges overlap: keep their total ink about constant.
    let ink = (2.0 / r.steps.len().max(1) as f64).clamp(0.01, 0.12);
    let wedge = |s: &super::model::StepReport| {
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
        view.pts(&[s.position, a, b])
    };
    let _ = writeln!(
        o,
        r##"<g id="wedges" fill="{WEDGE}" fill-opacity="{ink:.3}" stroke="{WEDGE}" stroke-opacity="{:.3}" stroke-width="0.5">"##,
        (ink * 4.0).min(0.4)
    );
    for s in r.steps.iter().filter(|s| !s.flagged()) {
        let _ = writeln!(o, r##"<polygon points="{}"/>"##, wedge(s));
    }
    let _ = writeln!(o, "</g>");
    if r.steps.iter().any(|s| !s.flagged()) {
        legend.add(
            "LOB wedge (β ± ε)",
            format!(r##"<path d="M0,0L18,-6L18,6Z" fill="{WEDGE}" fill-opacity="0.3" stroke="{WEDGE}" stroke-width="0.5"/>"##),
        );
    }
    let flagged: Vec<_> = r.steps.iter().filter(|s| s.flagged()).collect();
    if !flagged.is_empty() {
        let _ = writeln!(
            o,
            r##"<g id="flagged-wedges" fill="{FLAGGED}" fill-opacity="0.12" stroke="{FLAGGED}" stroke-width="1" stroke-dasharray="4 2">"##
        );
        for s in &flagged {
            let _ = writeln!(
                o,
                r##"<polygon class="flagged" points="{}"><title>LOB {} flagged inconsistent</title></polygon>"##,
                wedge(s),
                s.index
            );
        }
        let _ = writeln!(o, "</g>");
        legend.add(
            "flagged LOB (inconsistent)",
            format!(r##"<path d="M0,0L18,-6L18,6Z" fill="{FLAGGED}" fill-opacity="0.15" stroke="{FLAGGED}" stroke-dasharray="3 2"/>"##),
        );
    }
}

/// Grid, ticks and labels of the map: east and north, metres.
fn map_axes(o: &mut String, view: &MapView) {
    let _ = writeln!(o, r##"<g class="axes" font-size="11">"##);
    let east = ticks(view.min[0], view.min[0] + view.span, 6.0);
    let north = ticks(view.min[1], view.min[1] + view.span, 6.0);
    for v in &east {
        let x = view.x(*v);
        let _ = writeln!(
            o,
            r##"<path d="M{x:.1},{MAP_Y}v{MAP}" stroke="#e4e4e4"/><path d="M{x:.1},{:.1}v5" stroke="#333"/><text x="{x:.1}" y="{:.1}" text-anchor="middle">{}</text>"##,
            MAP_Y + MAP,
            MAP_Y + MAP + 17.0,
            tick_label(*v)
        );
    }
    for v in &north {
        let y = view.y(*v);
        let _ = writeln!(
            o,
            r##"<path d="M{MAP_X},{y:.1}h{MAP}" stroke="#e4e4e4"/><path d="M{:.1},{y:.1}h5" stroke="#333"/><text x="{:.1}" y="{:.1}" text-anchor="end">{}</text>"##,
            MAP_X - 5.0,
            MAP_X - 8.0,
            y + 4.0,
            tick_label(*v)
        );
    }
    let _ = writeln!(
        o,
        r##"<text x="{:.1}" y="{:.1}" text-anchor="middle" font-size="12">east, m</text>"##,
        MAP_X + MAP / 2.0,
        MAP_Y + MAP + 36.0
    );
    let _ = writeln!(
        o,
        r##"<text x="{:.1}" y="{:.1}" text-anchor="middle" font-size="12" transform="rotate(-90 {:.1} {:.1})">north, m</text>"##,
        MAP_X - 58.0,
        MAP_Y + MAP / 2.0,
        MAP_X - 58.0,
        MAP_Y + MAP / 2.0
    );
    let _ = writeln!(o, "</g>");
}

/// A north arrow beside the map's top right corner (outside the data).
fn north_arrow(o: &mut String) {
    let (x, y) = (MAP_X + MAP + 28.0, MAP_Y + 10.0);
    let _ = writeln!(
        o,
        r##"<g class="north-arrow"><path d="M{x},{y}l-8,26l8,-6l8,6z" fill="#333"/><text x="{x}" y="{:.1}" text-anchor="middle" font-weight="bold">N</text></g>"##,
        y + 42.0
    );
}

/// The legend: one row of symbols and labels per line, wrapping at the page width.
fn legend_rows(o: &mut String, legend: &Legend) {
    let _ = writeln!(o, r##"<g class="legend">"##);
    let (mut x, mut y) = (MAP_X, LEGEND_Y);
    for (label, symbol) in &legend.items {
        let w = 30.0 + 6.8 * label.chars().count() as f64;
        if x + w > WIDTH - 30.0 && x > MAP_X {
            x = MAP_X;
            y += 20.0;
        }
        let _ = writeln!(
            o,
            r##"<g transform="translate({x:.1},{y:.1})">{symbol}<text x="24" y="4">{}</text></g>"##,
            esc(label)
        );
        x += w + 12.0;
    }
    let _ = writeln!(o, "</g>");
}

/// The zoom panel of one target: region, ellipse, estimate, truth, with its own scale bar.
fn zoom_panel(
    o: &mut String,
    r: &RunReport,
    t: &super::model::TargetReport,
    view: &MapView,
    number: usize,
) {
    let (x0, y0) = (view.x0, view.y0);
    let colour = TARGET_COLOURS[t.target % TARGET_COLOURS.len()];
    let _ = writeln!(
        o,
        r##"<g class="inset"><text x="{x0}" y="{:.1}" font-size="12">{number}: zoom on {}</text><clipPath id="zoom-clip-{number}"><rect x="{x0}" y="{y0}" width="{ZOOM}" height="{ZOOM}"/></clipPath><rect x="{x0}" y="{y0}" width="{ZOOM}" height="{ZOOM}" fill="#fafafa" stroke="#666"/><g clip-path="url(#zoom-clip-{number})">"##,
        y0 - 8.0,
        esc(&t.name)
    );
    for s in r.steps.iter().filter(|s| s.target == t.target) {
        let reach =
            view.span * 4.0 + (s.position[0] - view.min[0]).hypot(s.position[1] - view.min[1]);
        let (lo, hi) = (
            (s.bearing - s.epsilon_deg).to_radians(),
            (s.bearing + s.epsilon_deg).to_radians(),
        );
        let (stroke, op) = if s.flagged() {
            (FLAGGED, 0.8)
        } else {
            (WEDGE, 0.35)
        };
        // Only the two boundary lines: inside the zoom every wedge covers the region.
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
            r##"<polyline points="{}" fill="none" stroke="{stroke}" stroke-opacity="{op}" stroke-width="0.7"/>"##,
            view.pts(&[a, s.position, b])
        );
    }
    if t.region.len() >= 3 {
        let _ = writeln!(
            o,
            r##"<polygon points="{}" fill="{colour}" fill-opacity="0.35" stroke="{colour}"/>"##,
            view.pts(&t.region)
        );
    }
    if let Some(c) = &t.credible_region {
        credible_layer(o, view, c, "");
    }
    if let Some(el) = &t.ellipse {
        let _ = writeln!(
            o,
            r##"<polygon points="{}" fill="none" stroke="{ELLIPSE}" stroke-width="1.5"/>"##,
            view.pts(&ellipse(el, 72))
        );
    }
    if let Some(el) = &t.confidence_ellipse {
        let _ = writeln!(
            o,
            r##"<polygon points="{}" fill="none" stroke="{ELLIPSE}" stroke-width="1.2" stroke-dasharray="6 3"/>"##,
            view.pts(&ellipse(el, 72))
        );
    }
    if let Some(e) = t.estimate {
        cross(o, "zoom-estimate", view.x(e[0]), view.y(e[1]), 4.0);
    }
    if let Some(p) = t.truth {
        let _ = writeln!(
            o,
            r##"<circle cx="{:.2}" cy="{:.2}" r="3" fill="black"/>"##,
            view.x(p[0]),
            view.y(p[1])
        );
    }
    let bar_m = nice(view.span / 4.0);
    let _ = writeln!(
        o,
        r##"</g><path d="M{:.1},{:.1}h{:.1}" stroke="black" stroke-width="2"/><text x="{:.1}" y="{:.1}" font-size="10">{} m</text></g>"##,
        x0 + 8.0,
        y0 + ZOOM - 10.0,
        bar_m * view.scale,
        x0 + 8.0,
        y0 + ZOOM - 15.0,
        tick_label(bar_m)
    );
}

/// Semi-major axis (and miss distance where a truth exists) vs. LOB number, log scale.
fn chart(o: &mut String, r: &RunReport) {
    let scale = ChartScale::of(r);
    chart_axes(o, r, &scale);
    let _ = writeln!(o, r##"<g clip-path="url(#chart-clip)">"##);
    let keys = chart_series(o, r, &scale);
    let _ = writeln!(o, "</g>");
    chart_key(o, &scale, &keys);
    let _ = writeln!(o, "</g>");
}

/// The chart's box and its axes: LOB number 1…n across, log₁₀ decades lo…hi up.
struct ChartScale {
    x0: f64,
    y0: f64,
    w: f64,
    h: f64,
    n: f64,
    lo: f64,
    hi: f64,
}

impl ChartScale {
    /// The decades that hold every semi-major, miss distance and the goal (at most
    /// `MAX_DECADES`, the top ones).
    fn of(r: &RunReport) -> Self {
        let (x0, y0, w, h) = (COL_X, MAP_Y, COL_W, CHART_H);
        let n = r.steps.len().max(2) as f64;
        let values: Vec<f64> = r
            .steps
            .iter()
            .flat_map(|s| [s.semi_major, s.miss_distance])
            .flatten()
            .chain((r.goal_semi_major_m > 0.0).then_some(r.goal_semi_major_m))
            .filter(|v| *v > 0.0 && v.is_finite())
            .collect();
        let (lo, hi) = if values.is_empty() {
            (0.0, 3.0)
        } else {
            let lo = values
                .iter()
                .copied()
                .fold(f64::INFINITY, f64::min)
                .log10()
                .floor();
            let hi = values
                .iter()
                .copied()
                .fold(f64::NEG_INFINITY, f64::max)
                .log10()
                .ceil();
            let hi = hi.max(lo + 1.0);
            (lo.max(hi - MAX_DECADES as f64), hi)
        };
        ChartScale {
            x0,
            y0,
            w,
            h,
            n,
            lo,
            hi,
        }
    }

    /// The x of LOB number `i`.
    fn px(&self, i: f64) -> f64 {
        self.x0 + (i - 1.0) / (self.n - 1.0) * self.w
    }

    /// The y of value `v`, m.
    fn py(&self, v: f64) -> f64 {
        self.y0 + self.h - (v.max(1e-300).log10() - self.lo) / (self.hi - self.lo) * self.h
    }
}

/// Opens the chart's group: title, box, grid, tick labels, axis labels and the goal line.
fn chart_axes(o: &mut String, r: &RunReport, scale: &ChartScale) {
    let &ChartScale {
        x0,
        y0,
        w,
        h,
        n,
        lo,
        hi,
    } = scale;
    let px = |i: f64| scale.px(i);
    let py = |v: f64| scale.py(v);
    let has_miss = r
        .steps
        .iter()
        .any(|s| s.miss_distance.is_some_and(|v| v > 0.0));
    let _ = writeln!(o, r##"<g id="chart">"##);
    let title = if has_miss {
        "semi-major axis and miss distance vs. LOB number"
    } else {
        "semi-major axis vs. LOB number"
    };
    let _ = writeln!(
        o,
        r##"<text x="{x0}" y="{:.0}" font-size="13">{title}</text>"##,
        y0 - 10.0
    );
    let _ = writeln!(
        o,
        r##"<rect x="{x0}" y="{y0}" width="{w}" height="{h}" fill="white" stroke="#666"/><clipPath id="chart-clip"><rect x="{x0}" y="{:.1}" width="{w}" height="{:.1}"/></clipPath>"##,
        y0 - 2.0,
        h + 4.0
    );
    let decades = ((hi - lo).round() as usize).min(MAX_DECADES);
    for k in 0..=decades {
        let d = lo + k as f64;
        let y = py(10f64.powf(d));
        let _ = writeln!(
            o,
            r##"<path d="M{x0},{y:.1}h{w}" stroke="#e4e4e4"/><text x="{:.1}" y="{:.1}" text-anchor="end" font-size="11">{}</text>"##,
            x0 - 5.0,
            y + 4.0,
            decade_label(d)
        );
    }
    for i in ticks(1.0, n, 8.0) {
        if i < 1.0 {
            continue;
        }
        let _ = writeln!(
            o,
            r##"<path d="M{:.1},{:.1}v5" stroke="#333"/><text x="{:.1}" y="{:.1}" text-anchor="middle" font-size="11">{}</text>"##,
            px(i),
            y0 + h,
            px(i),
            y0 + h + 17.0,
            tick_label(i)
        );
    }
    let _ = writeln!(
        o,
        r##"<text x="{:.1}" y="{:.1}" text-anchor="middle">LOB number</text>"##,
        x0 + w / 2.0,
        y0 + h + 34.0
    );
    let _ = writeln!(
        o,
        r##"<text x="{:.1}" y="{:.1}" text-anchor="middle" transform="rotate(-90 {:.1} {:.1})">m (log scale)</text>"##,
        x0 - 58.0,
        y0 + h / 2.0,
        x0 - 58.0,
        y0 + h / 2.0
    );
    // A replay has no goal (ρ_d = 0): no goal line.
    if r.goal_semi_major_m > 0.0 {
        let goal = py(r.goal_semi_major_m);
        let _ = writeln!(
            o,
            r##"<path class="goal" d="M{x0},{goal:.1}h{w}" stroke="{ELLIPSE}" stroke-dasharray="6 3"/><text x="{:.1}" y="{:.1}" text-anchor="end" fill="{ELLIPSE}">ρ<tspan dy="3" font-size="9">d</tspan><tspan dy="-3">&#160;= {} m</tspan></text>"##,
            x0 + w - 6.0,
            goal - 5.0,
            tick_label(r.goal_semi_major_m)
        );
    }
}

/// The polylines of each target's semi-major and miss distance, and the marks of the
/// flagged LOBs; the keys they need, in order (label, colour, dashed).
fn chart_series<'a>(
    o: &mut String,
    r: &RunReport,
    scale: &ChartScale,
) -> Vec<(String, &'a str, bool)> {
    let (y0, h) = (scale.y0, scale.h);
    let px = |i: f64| scale.px(i);
    let py = |v: f64| scale.py(v);
    let many = r.targets.len() > 1;
    let mut keys: Vec<(String, &str, bool)> = Vec::new();
    for t in &r.targets {
        let dashed = many && t.target % 2 == 1;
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
                    v.filter(|v| *v > 0.0 && v.is_finite())
                        .map(|v| format!("{:.2},{:.2}", px(f64::from(s.index)), py(v)))
                })
                .collect();
            if pts.is_empty() {
                continue;
            }
            let dash = if dashed {
                r#" stroke-dasharray="6 3""#
            } else {
                ""
            };
            let _ = writeln!(
                o,
                r##"<polyline class="{class}" points="{}" fill="none" stroke="{colour}" stroke-width="1.5"{dash}/>"##,
                pts.join(" ")
            );
            let what = if series == 0 {
                "semi-major"
            } else {
                "miss distance"
            };
            let label = if many {
                format!("{what}, {}", t.name)
            } else {
                what.to_string()
            };
            keys.push((label, colour, dashed));
        }
    }
    // Flagged LOBs on the chart: a mark on the LOB axis.
    for s in r.steps.iter().filter(|s| s.flagged()) {
        let _ = writeln!(
            o,
            r##"<path class="flagged-mark" d="M{:.1},{:.1}v-8" stroke="{FLAGGED}" stroke-width="2"/>"##,
            px(f64::from(s.index)),
            y0 + h
        );
    }
    if r.steps.iter().any(|s| s.flagged()) {
        keys.push(("flagged LOB".to_string(), FLAGGED, false));
    }
    if r.goal_semi_major_m > 0.0 {
        keys.push(("goal".to_string(), ELLIPSE, true));
    }
    keys
}

/// The chart's key, top right.
fn chart_key(o: &mut String, scale: &ChartScale, keys: &[(String, &str, bool)]) {
    let (x0, y0, w) = (scale.x0, scale.y0, scale.w);
    let kx = x0 + w - 170.0;
    if !keys.is_empty() {
        let _ = writeln!(
            o,
            r##"<rect x="{:.1}" y="{:.1}" width="164" height="{:.1}" fill="white" fill-opacity="0.85" stroke="#ccc"/>"##,
            kx - 6.0,
            y0 + 4.0,
            15.0 * keys.len() as f64 + 6.0
        );
    }
    for (k, (label, colour, dashed)) in keys.iter().enumerate() {
        let ky = y0 + 14.0 + 15.0 * k as f64;
        let dash = if *dashed {
            r#" stroke-dasharray="6 3""#
        } else {
            ""
        };
        let _ = writeln!(
            o,
            r##"<g class="chart-key"><path d="M{kx:.1},{ky:.1}h18" stroke="{colour}" stroke-width="2"{dash}/><text x="{:.1}" y="{:.1}" font-size="11">{}</text></g>"##,
            kx + 24.0,
            ky + 4.0,
            esc(label)
        );
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ticks_are_bounded_for_any_input() {
        assert!(ticks(f64::NEG_INFINITY, f64::INFINITY, 6.0).is_empty());
        assert!(ticks(1.0, 1.0, 6.0).is_empty());
        assert!(ticks(-1e12, 1e12, 6.0).len() <= MAX_TICKS + 1);
        assert_eq!(ticks(0.0, 10.0, 5.0), vec![0.0, 2.0, 4.0, 6.0, 8.0, 10.0]);
    }

    #[test]
    fn nice_numbers() {
        assert_eq!(nice(3.0), 2.0);
        assert_eq!(nice(700.0), 500.0);
        assert_eq!(nice(f64::INFINITY), 1.0);
        assert_eq!(tick_label(20_000.0), "20k");
        assert_eq!(tick_label(-1500.0), "-1500");
    }
}

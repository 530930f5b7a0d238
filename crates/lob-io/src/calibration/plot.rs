//! The calibration's plots as SVG text: the error histogram with the fitted densities, and
//! the error against range.

use super::report::CalibrationReport;
use lob_core::calibration::ErrorModelKind;
use std::fmt::Write;

const W: f64 = 720.0;
const H: f64 = 420.0;
const LEFT: f64 = 70.0;
const RIGHT: f64 = 20.0;
const TOP: f64 = 40.0;
const BOTTOM: f64 = 60.0;

fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// Height of one legend row under the plot, px.
const LEGEND_ROW: f64 = 16.0;

/// The canvas, title, axis labels and plot frame; `legend_rows` rows of legend fit below the
/// x-axis label, outside the plot (so a legend never hides data).
fn frame(title: &str, x_label: &str, y_label: &str, legend_rows: usize) -> String {
    let mut t = String::new();
    let height = H + legend_rows as f64 * LEGEND_ROW + if legend_rows > 0 { 8.0 } else { 0.0 };
    let _ = writeln!(
        t,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{W}" height="{height}" viewBox="0 0 {W} {height}" font-family="sans-serif" font-size="12">"#
    );
    let _ = writeln!(t, r#"<rect width="{W}" height="{height}" fill="white"/>"#);
    let _ = writeln!(
        t,
        r#"<text x="{}" y="22" text-anchor="middle" font-size="14">{}</text>"#,
        W / 2.0,
        escape(title)
    );
    let _ = writeln!(
        t,
        r#"<text x="{}" y="{}" text-anchor="middle">{}</text>"#,
        LEFT + (W - LEFT - RIGHT) / 2.0,
        H - 15.0,
        escape(x_label)
    );
    let _ = writeln!(
        t,
        r#"<text x="18" y="{}" text-anchor="middle" transform="rotate(-90 18 {})">{}</text>"#,
        TOP + (H - TOP - BOTTOM) / 2.0,
        TOP + (H - TOP - BOTTOM) / 2.0,
        escape(y_label)
    );
    let _ = writeln!(
        t,
        r##"<rect x="{LEFT}" y="{TOP}" width="{}" height="{}" fill="none" stroke="#444"/>"##,
        W - LEFT - RIGHT,
        H - TOP - BOTTOM
    );
    t
}

struct Axes {
    x0: f64,
    x1: f64,
    y0: f64,
    y1: f64,
}

impl Axes {
    fn x(&self, v: f64) -> f64 {
        LEFT + (v - self.x0) / (self.x1 - self.x0) * (W - LEFT - RIGHT)
    }
    fn y(&self, v: f64) -> f64 {
        H - BOTTOM - (v - self.y0) / (self.y1 - self.y0) * (H - TOP - BOTTOM)
    }
    fn ticks(&self, t: &mut String, xs: &[f64], ys: &[f64], y_fmt: impl Fn(f64) -> String) {
        for &x in xs {
            let _ = writeln!(
                t,
                r##"<line x1="{0:.1}" y1="{1:.1}" x2="{0:.1}" y2="{2:.1}" stroke="#444"/><text x="{0:.1}" y="{3:.1}" text-anchor="middle">{4}</text>"##,
                self.x(x),
                H - BOTTOM,
                H - BOTTOM + 5.0,
                H - BOTTOM + 18.0,
                x
            );
        }
        for &y in ys {
            let _ = writeln!(
                t,
                r##"<line x1="{0:.1}" y1="{1:.1}" x2="{2:.1}" y2="{1:.1}" stroke="#444"/><text x="{3:.1}" y="{4:.1}" text-anchor="end">{5}</text>"##,
                LEFT - 5.0,
                self.y(y),
                LEFT,
                LEFT - 8.0,
                self.y(y) + 4.0,
                y_fmt(y)
            );
        }
    }
}

/// The y of legend row `i` (0-based), below the x-axis label.
fn legend_y(i: usize) -> f64 {
    H + 4.0 + LEGEND_ROW * i as f64
}

/// The colour and dash of a model's curve: one colour per tail shape, dashed without a fix
/// offset.
fn curve_style(kind: ErrorModelKind) -> (&'static str, &'static str) {
    let colour = if kind.has_tail() {
        "#31a354"
    } else {
        "#e6550d"
    };
    let dash = if kind.has_fix_offset() {
        ""
    } else {
        r#" stroke-dasharray="6 4""#
    };
    (colour, dash)
}

/// The histogram of the errors (5° bins over ±180°) with each fitted density of one bearing's
/// error scaled to counts (orange: no tail, green: uniform tail; dashed: independent errors,
/// solid: with the fix offset), the legend below the plot.
#[must_use]
pub fn histogram_svg(report: &CalibrationReport) -> String {
    let bin = 5.0;
    let bins = (360.0 / bin) as usize;
    let mut counts = vec![0usize; bins];
    for e in &report.errors {
        let k = (((e.error_deg + 180.0) / bin) as usize).min(bins - 1);
        counts[k] += 1;
    }
    let n = report.errors.len() as f64;
    let peak_model = report
        .comparison
        .fits
        .iter()
        .map(|f| f.model.density_per_deg(f.model.bias_deg) * n * bin)
        .fold(0.0, f64::max);
    let top = (counts.iter().copied().max().unwrap_or(1) as f64).max(peak_model) * 1.1;
    let a = Axes {
        x0: -180.0,
        x1: 180.0,
        y0: 0.0,
        y1: top.max(1.0),
    };
    let mut t = frame(
        &format!(
            "Bearing errors of {} ({} bearings, {} fixes)",
            report.log, report.summary.bearings, report.summary.fixes
        ),
        "error = measured − true azimuth (degrees)",
        "bearings per 5° bin",
        report.comparison.fits.len(),
    );
    let step = (a.y1 / 5.0).ceil().max(1.0);
    let ys: Vec<f64> = (0..=5)
        .map(|i| i as f64 * step)
        .filter(|y| *y <= a.y1)
        .collect();
    a.ticks(
        &mut t,
        &[-180.0, -90.0, -45.0, 0.0, 45.0, 90.0, 180.0],
        &ys,
        |y| format!("{y:.0}"),
    );
    for (k, c) in counts.iter().enumerate() {
        if *c == 0 {
            continue;
        }
        let x = -180.0 + k as f64 * bin;
        let _ = writeln!(
            t,
            r##"<rect x="{:.1}" y="{:.1}" width="{:.1}" height="{:.1}" fill="#9ecae1" stroke="#3182bd"/>"##,
            a.x(x),
            a.y(*c as f64),
            a.x(x + bin) - a.x(x),
            a.y(0.0) - a.y(*c as f64)
        );
    }
    for f in &report.comparison.fits {
        let (colour, dash) = curve_style(f.model.kind);
        let mut d = String::new();
        for i in 0..=720 {
            let x = -180.0 + 0.5 * f64::from(i);
            let y = f.model.density_per_deg(x) * n * bin;
            let _ = write!(
                d,
                "{}{:.1},{:.1} ",
                if i == 0 { "M" } else { "L" },
                a.x(x),
                a.y(y)
            );
        }
        let _ = writeln!(
            t,
            r#"<path d="{d}" fill="none" stroke="{colour}" stroke-width="2"{dash}/>"#
        );
    }
    for (i, f) in report.comparison.fits.iter().enumerate() {
        let m = f.model;
        let (colour, dash) = curve_style(m.kind);
        let y = legend_y(i);
        let mark = if m.kind == report.comparison.preferred {
            " (preferred)"
        } else {
            ""
        };
        let offset = if m.kind.has_fix_offset() {
            format!(", τ {:.1}°", m.fix_offset_sigma_deg)
        } else {
            String::new()
        };
        let _ = writeln!(
            t,
            r#"<line x1="{:.1}" y1="{y:.1}" x2="{:.1}" y2="{y:.1}" stroke="{colour}" stroke-width="2"{dash}/><text x="{:.1}" y="{:.1}">{}: bias {:+.1}°, σ {:.1}°, w {:.2}{offset}, AIC {:.1}{mark}</text>"#,
            LEFT + 10.0,
            LEFT + 35.0,
            LEFT + 40.0,
            y + 4.0,
            m.kind.name(),
            m.bias_deg,
            m.sigma_deg,
            m.outlier_fraction,
            f.aic
        );
    }
    t.push_str("</svg>\n");
    t
}

/// The errors against the observer–emitter range, with the preferred model's bias and ±ε(p).
#[must_use]
pub fn error_range_svg(report: &CalibrationReport) -> String {
    let max_r = report.summary.range_m[1].max(1.0);
    let x1 = (max_r * 1.1 / 100.0).ceil() * 100.0;
    let a = Axes {
        x0: 0.0,
        x1,
        y0: -180.0,
        y1: 180.0,
    };
    let mut t = frame(
        &format!("Bearing error against range, {}", report.log),
        "observer–emitter range (m)",
        "error (degrees)",
        1,
    );
    let step = (x1 / 5.0 / 100.0).ceil() * 100.0;
    let xs: Vec<f64> = (0..=5)
        .map(|i| i as f64 * step)
        .filter(|x| *x <= x1)
        .collect();
    a.ticks(
        &mut t,
        &xs,
        &[-180.0, -90.0, -45.0, 0.0, 45.0, 90.0, 180.0],
        |y| format!("{y:.0}"),
    );
    let m = report.model;
    let _ = writeln!(
        t,
        r##"<line x1="{0:.1}" y1="{1:.1}" x2="{2:.1}" y2="{1:.1}" stroke="#e6550d" stroke-width="1.5"/>"##,
        a.x(0.0),
        a.y(m.bias_deg),
        a.x(x1)
    );
    if let Some(e) = report.epsilon_deg {
        for y in [m.bias_deg - e, m.bias_deg + e] {
            let _ = writeln!(
                t,
                r##"<line x1="{0:.1}" y1="{1:.1}" x2="{2:.1}" y2="{1:.1}" stroke="#e6550d" stroke-dasharray="6 4"/>"##,
                a.x(0.0),
                a.y(y.clamp(-180.0, 180.0)),
                a.x(x1)
            );
        }
    }
    for b in &report.errors {
        let _ = writeln!(
            t,
            r##"<circle cx="{:.1}" cy="{:.1}" r="3.5" fill="#3182bd" fill-opacity="0.7"><title>{} row {}: {:+.1}° at {:.0} m</title></circle>"##,
            a.x(b.range_m),
            a.y(b.error_deg),
            escape(&b.fix),
            b.row,
            b.error_deg,
            b.range_m
        );
    }
    let eps = report.epsilon_deg.map_or("ε unreachable".to_string(), |e| {
        format!("±ε({:.2}) = {e:.1}°", report.epsilon_probability)
    });
    let _ = writeln!(
        t,
        r#"<text x="{:.1}" y="{:.1}">solid: bias {:+.1}°; dashed: bias {eps} ({})</text>"#,
        LEFT + 10.0,
        legend_y(0) + 4.0,
        m.bias_deg,
        m.kind.name()
    );
    t.push_str("</svg>\n");
    t
}

//! Files of many missions: `montecarlo --out DIR` and `sweep --out DIR` write `runs.csv`
//! (one row per run), `summary.json` (the command's JSON) and a plot — `histogram.svg`
//! (measurements to the goal over the runs) or `sweep.svg` (measurements and coverage
//! against the swept value). The model here is the writers' own: the commands fill it.

use super::xml::escape as esc;
use std::fmt::Write;

/// One mission of an ensemble.
#[derive(Debug, Clone, PartialEq)]
pub struct RunRow {
    /// The swept parameter's value (sweeps only).
    pub value: Option<f64>,
    /// Seed of the run.
    pub seed: u64,
    /// Measurements (epochs).
    pub measurements: u32,
    /// Did every target reach ρ_d?
    pub reached_goal: bool,
    /// Stopped at a limit before the goal.
    pub stopped_at_limit: bool,
    /// Mission time, s.
    pub time_s: f64,
    /// Final semi-major axis of the answer target, m.
    pub semi_major_m: Option<f64>,
    /// Final miss distance of the answer target, m.
    pub miss_distance_m: Option<f64>,
    /// Does every target's final region contain its truth?
    pub region_contains_truth: bool,
    /// Does every target's final ellipse contain its truth?
    pub ellipse_contains_truth: bool,
    /// LOBs flagged inconsistent, over all targets.
    pub inconsistent_lobs: u32,
    /// Steps whose path entered a zone.
    pub zone_entries: u32,
    /// Steps whose path entered the keep-out circle around a true target.
    pub truth_keep_out_entries: u32,
}

/// One value of a sweep, for the sweep plot.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepValue {
    /// The parameter's value.
    pub value: f64,
    /// Median measurements.
    pub median: f64,
    /// 90th percentile of measurements.
    pub p90: f64,
    /// Smallest and largest measurements.
    pub min: f64,
    /// Largest measurements.
    pub max: f64,
    /// Fraction of runs that reached the goal.
    pub reached: f64,
    /// Region coverage (fraction).
    pub coverage: f64,
}

/// `runs.csv`.
pub fn runs_csv(rows: &[RunRow], param: Option<&str>) -> Result<String, csv::Error> {
    let mut w = csv::Writer::from_writer(Vec::new());
    let mut head: Vec<&str> = Vec::new();
    if let Some(p) = param {
        head.push(p);
    }
    head.extend([
        "seed",
        "measurements",
        "reached_goal",
        "stopped_at_limit",
        "time_s",
        "semi_major_m",
        "miss_distance_m",
        "region_contains_truth",
        "ellipse_contains_truth",
        "inconsistent_lobs",
        "zone_entries",
        "truth_keep_out_entries",
    ]);
    w.write_record(&head)?;
    let opt = |v: Option<f64>| v.map_or(String::new(), |x| format!("{x}"));
    for r in rows {
        let mut rec: Vec<String> = Vec::new();
        if param.is_some() {
            rec.push(opt(r.value));
        }
        rec.extend([
            r.seed.to_string(),
            r.measurements.to_string(),
            r.reached_goal.to_string(),
            r.stopped_at_limit.to_string(),
            format!("{}", r.time_s),
            opt(r.semi_major_m),
            opt(r.miss_distance_m),
            r.region_contains_truth.to_string(),
            r.ellipse_contains_truth.to_string(),
            r.inconsistent_lobs.to_string(),
            r.zone_entries.to_string(),
            r.truth_keep_out_entries.to_string(),
        ]);
        w.write_record(&rec)?;
    }
    let bytes = w.into_inner().map_err(|e| e.into_error())?;
    Ok(String::from_utf8_lossy(&bytes).into_owned())
}

const W: f64 = 720.0;
const H: f64 = 420.0;
const L: f64 = 70.0;
const T: f64 = 50.0;
const PW: f64 = 600.0;
const PH: f64 = 300.0;

/// Bounded ticks of [lo, hi] (at most 12).
fn ticks(lo: f64, hi: f64) -> Vec<f64> {
    if !(lo.is_finite() && hi.is_finite() && hi > lo) {
        return Vec::new();
    }
    // A round step (1, 2 or 5 × 10ⁿ), at least 1.
    let mut step = super::svg::nice((hi - lo) / 6.0).max(1.0);
    while (hi - lo) / step > 12.0 {
        step *= 2.0;
    }
    let first = (lo / step).ceil();
    (0..=12)
        .map(|k| (first + f64::from(k)) * step)
        .take_while(|v| *v <= hi + 1e-9 * step)
        .collect()
}

fn label(v: f64) -> String {
    if v.fract() == 0.0 {
        format!("{v:.0}")
    } else {
        format!("{v:.3}")
            .trim_end_matches('0')
            .trim_end_matches('.')
            .to_string()
    }
}

/// `histogram.svg`: runs per measurement count, runs that reached the goal stacked under
/// those that stopped at a limit.
pub fn histogram_svg(title: &str, rows: &[RunRow]) -> String {
    let lo = rows.iter().map(|r| r.measurements).min().unwrap_or(0);
    let hi = rows.iter().map(|r| r.measurements).max().unwrap_or(1);
    let width = u32::try_from(((f64::from(hi - lo) + 1.0) / 25.0).ceil() as i64)
        .unwrap_or(1)
        .max(1);
    let bins = ((hi - lo) / width + 1) as usize;
    let mut reached = vec![0u32; bins];
    let mut other = vec![0u32; bins];
    for r in rows {
        let b = ((r.measurements - lo) / width) as usize;
        if r.reached_goal {
            reached[b] += 1;
        } else {
            other[b] += 1;
        }
    }
    let top = (0..bins)
        .map(|b| reached[b] + other[b])
        .max()
        .unwrap_or(1)
        .max(1);
    let x_lo = f64::from(lo);
    let x_hi = f64::from(lo + width * bins as u32);
    let px = |v: f64| L + (v - x_lo) / (x_hi - x_lo) * PW;
    let py = |n: f64| T + PH - n / f64::from(top) * PH;
    let mut o = String::new();
    open_figure(&mut o, H, title);
    y_grid(&mut o, f64::from(top), py);
    x_ticks(&mut o, x_lo, x_hi, px);
    for b in 0..bins {
        let x0 = px(x_lo + (b as f64) * f64::from(width));
        let bw = (px(x_lo + f64::from(width)) - px(x_lo) - 1.0).max(1.0);
        let (r, s) = (f64::from(reached[b]), f64::from(other[b]));
        if reached[b] > 0 {
            let _ = writeln!(
                o,
                r##"<rect class="bin-reached" x="{x0:.1}" y="{:.1}" width="{bw:.1}" height="{:.1}" fill="#1f77b4"><title>{} runs reached the goal</title></rect>"##,
                py(r),
                py(0.0) - py(r),
                reached[b]
            );
        }
        if other[b] > 0 {
            let _ = writeln!(
                o,
                r##"<rect class="bin-limit" x="{x0:.1}" y="{:.1}" width="{bw:.1}" height="{:.1}" fill="#d62728"><title>{} runs stopped at a limit</title></rect>"##,
                py(r + s),
                py(r) - py(r + s),
                other[b]
            );
        }
    }
    let _ = writeln!(
        o,
        r##"<text x="{:.1}" y="{:.1}" text-anchor="middle">measurements (bins of {width})</text><text x="{:.1}" y="{:.1}" text-anchor="middle" transform="rotate(-90 {:.1} {:.1})">runs</text>"##,
        L + PW / 2.0,
        T + PH + 40.0,
        L - 45.0,
        T + PH / 2.0,
        L - 45.0,
        T + PH / 2.0
    );
    let _ = writeln!(
        o,
        r##"<g class="legend"><rect x="{:.1}" y="{:.1}" width="166" height="44" fill="white" fill-opacity="0.9" stroke="#ccc"/><rect x="{:.1}" y="{:.1}" width="12" height="12" fill="#1f77b4"/><text x="{:.1}" y="{:.1}">reached the goal</text><rect x="{:.1}" y="{:.1}" width="12" height="12" fill="#d62728"/><text x="{:.1}" y="{:.1}">stopped at a limit</text></g>"##,
        L + PW - 178.0,
        T + 4.0,
        L + PW - 170.0,
        T + 10.0,
        L + PW - 152.0,
        T + 21.0,
        L + PW - 170.0,
        T + 28.0,
        L + PW - 152.0,
        T + 39.0
    );
    o.push_str("</svg>\n");
    o
}

const SWEEP_H: f64 = 460.0;

/// `sweep.svg`: median and 90th percentile of measurements (left axis) and the fraction
/// that reached the goal and the region coverage (right axis, 0–1) against the value.
pub fn sweep_svg(title: &str, param: &str, points: &[SweepValue]) -> String {
    let x_lo = points.iter().map(|p| p.value).fold(f64::INFINITY, f64::min);
    let x_hi = points
        .iter()
        .map(|p| p.value)
        .fold(f64::NEG_INFINITY, f64::max);
    let (x_lo, x_hi) = if x_hi > x_lo {
        (x_lo, x_hi)
    } else {
        (x_lo - 1.0, x_lo + 1.0)
    };
    let y_hi = points.iter().map(|p| p.max).fold(1.0, f64::max).max(1.0);
    let px = |v: f64| L + (v - x_lo) / (x_hi - x_lo) * PW;
    let py = |n: f64| T + PH - n / y_hi * PH;
    let pf = |f: f64| T + PH - f.clamp(0.0, 1.0) * PH;
    let mut o = String::new();
    open_figure(&mut o, SWEEP_H, title);
    y_grid(&mut o, y_hi, py);
    for k in 0..=4 {
        let f = f64::from(k) / 4.0;
        let _ = writeln!(
            o,
            r##"<text x="{:.1}" y="{:.1}" font-size="11" fill="#2ca02c">{}</text>"##,
            L + PW + 6.0,
            pf(f) + 4.0,
            label(f)
        );
    }
    x_ticks(&mut o, x_lo, x_hi, px);
    // min–max band, then the lines.
    let band: Vec<String> = points
        .iter()
        .map(|p| format!("{:.1},{:.1}", px(p.value), py(p.max)))
        .chain(
            points
                .iter()
                .rev()
                .map(|p| format!("{:.1},{:.1}", px(p.value), py(p.min))),
        )
        .collect();
    if !points.is_empty() {
        let _ = writeln!(
            o,
            r##"<polygon class="range" points="{}" fill="#1f77b4" fill-opacity="0.15" stroke="none"/>"##,
            band.join(" ")
        );
    }
    type Series<'a> = (
        &'a str,
        &'a str,
        &'a str,
        Box<dyn Fn(&SweepValue) -> f64 + 'a>,
    );
    let series: [Series; 4] = [
        (
            "median",
            "#1f77b4",
            "",
            Box::new(|p: &SweepValue| py(p.median)),
        ),
        (
            "p90",
            "#1f77b4",
            r#" stroke-dasharray="6 3""#,
            Box::new(|p: &SweepValue| py(p.p90)),
        ),
        (
            "reached",
            "#2ca02c",
            "",
            Box::new(|p: &SweepValue| pf(p.reached)),
        ),
        (
            "coverage",
            "#2ca02c",
            r#" stroke-dasharray="2 3""#,
            Box::new(|p: &SweepValue| pf(p.coverage)),
        ),
    ];
    for (class, colour, dash, y) in &series {
        let pts: Vec<String> = points
            .iter()
            .map(|p| format!("{:.1},{:.1}", px(p.value), y(p)))
            .collect();
        let _ = writeln!(
            o,
            r##"<polyline class="{class}" points="{}" fill="none" stroke="{colour}" stroke-width="2"{dash}/>"##,
            pts.join(" ")
        );
        for p in points {
            let _ = writeln!(
                o,
                r##"<circle cx="{:.1}" cy="{:.1}" r="2.5" fill="{colour}"/>"##,
                px(p.value),
                y(p)
            );
        }
    }
    let _ = writeln!(
        o,
        r##"<text x="{:.1}" y="{:.1}" text-anchor="middle">{}</text><text x="{:.1}" y="{:.1}" text-anchor="middle" transform="rotate(-90 {:.1} {:.1})">measurements</text><text x="{:.1}" y="{:.1}" text-anchor="middle" fill="#2ca02c" transform="rotate(90 {:.1} {:.1})">fraction of runs</text>"##,
        L + PW / 2.0,
        T + PH + 40.0,
        esc(param),
        L - 45.0,
        T + PH / 2.0,
        L - 45.0,
        T + PH / 2.0,
        L + PW + 40.0,
        T + PH / 2.0,
        L + PW + 40.0,
        T + PH / 2.0
    );
    let keys = [
        ("median measurements", "#1f77b4", ""),
        ("90th percentile", "#1f77b4", r#" stroke-dasharray="6 3""#),
        ("reached the goal", "#2ca02c", ""),
        ("region coverage", "#2ca02c", r#" stroke-dasharray="2 3""#),
    ];
    let _ = writeln!(o, r##"<g class="legend">"##);
    for (k, (text, colour, dash)) in keys.iter().enumerate() {
        let x = L + [10.0, 200.0, 345.0, 490.0][k];
        let y = T + PH + 62.0;
        let _ = writeln!(
            o,
            r##"<path d="M{x:.1},{y:.1}h20" stroke="{colour}" stroke-width="2"{dash}/><text x="{:.1}" y="{:.1}">{text}</text>"##,
            x + 26.0,
            y + 4.0
        );
    }
    let _ = writeln!(
        o,
        r##"<rect x="{:.1}" y="{:.1}" width="20" height="10" fill="#1f77b4" fill-opacity="0.15"/><text x="{:.1}" y="{:.1}">min–max</text></g>"##,
        L + 10.0,
        T + PH + 72.0,
        L + 36.0,
        T + PH + 81.0
    );
    o.push_str("</svg>\n");
    o
}

/// Horizontal grid lines with their labels at the round values of [0, `hi`].
fn y_grid(o: &mut String, hi: f64, py: impl Fn(f64) -> f64) {
    for n in ticks(0.0, hi) {
        let y = py(n);
        let _ = writeln!(
            o,
            r##"<path d="M{L},{y:.1}h{PW}" stroke="#e4e4e4"/><text x="{:.1}" y="{:.1}" text-anchor="end" font-size="11">{}</text>"##,
            L - 6.0,
            y + 4.0,
            label(n)
        );
    }
}

/// Tick marks with their labels under the plot at the round values of [`lo`, `hi`].
fn x_ticks(o: &mut String, lo: f64, hi: f64, px: impl Fn(f64) -> f64) {
    for v in ticks(lo, hi) {
        let _ = writeln!(
            o,
            r##"<path d="M{:.1},{:.1}v5" stroke="#333"/><text x="{:.1}" y="{:.1}" text-anchor="middle" font-size="11">{}</text>"##,
            px(v),
            T + PH,
            px(v),
            T + PH + 18.0,
            label(v)
        );
    }
}

/// The figure's opening: the `<svg>` element of height `h`, a white background, the title
/// and the plot frame.
fn open_figure(o: &mut String, h: f64, title: &str) {
    let _ = writeln!(
        o,
        r##"<svg xmlns="http://www.w3.org/2000/svg" width="{W}" height="{h}" viewBox="0 0 {W} {h}" font-family="DejaVu Sans, sans-serif" font-size="12">"##
    );
    let _ = writeln!(
        o,
        r##"<rect width="100%" height="100%" fill="white"/><text x="{L}" y="28" font-size="14" font-weight="bold">{}</text>"##,
        esc(title)
    );
    let _ = writeln!(
        o,
        r##"<rect x="{L}" y="{T}" width="{PW}" height="{PH}" fill="none" stroke="#666"/>"##
    );
}

#[cfg(test)]
mod tests {
    use super::*;

    fn row(m: u32, reached: bool) -> RunRow {
        RunRow {
            value: None,
            seed: 1,
            measurements: m,
            reached_goal: reached,
            stopped_at_limit: !reached,
            time_s: 10.0 * f64::from(m),
            semi_major_m: Some(5.0),
            miss_distance_m: None,
            region_contains_truth: true,
            ellipse_contains_truth: false,
            inconsistent_lobs: 0,
            zone_entries: 0,
            truth_keep_out_entries: 0,
        }
    }

    #[test]
    fn histogram_counts_every_run() {
        let rows: Vec<RunRow> = (0..50).map(|i| row(30 + i % 17, i % 5 != 0)).collect();
        let svg = histogram_svg("t", &rows);
        let total: u32 = svg
            .split("<title>")
            .skip(1)
            .map(|s| {
                s.split(' ')
                    .next()
                    .unwrap_or("0")
                    .parse::<u32>()
                    .unwrap_or(0)
            })
            .sum();
        assert_eq!(total, 50);
        let one = histogram_svg("t", &[row(7, true)]);
        assert!(one.contains("bin-reached"));
    }

    #[test]
    fn csv_has_one_row_per_run() {
        let rows = vec![row(3, true), row(4, false)];
        let text = runs_csv(&rows, Some("epsilon_deg")).unwrap_or_default();
        assert_eq!(text.lines().count(), 3);
        assert!(text.starts_with("epsilon_deg,seed,measurements"));
    }
}

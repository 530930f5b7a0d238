//! Polygons (zones, fence, search area): at least 3 vertices, at most the core's capacity,
//! some area, no self-intersection; stored counter-clockwise.

use super::Resolver;
use crate::geo::GeoFrame;
use crate::model::Xy;
use crate::schema::Pair;
use lob_core::sim::config::MAX_POLYGON_VERTICES;
use std::ops::Range;
use toml::Spanned;

impl Resolver<'_> {
    /// A polygon given as `key = [[x, y], …]` or `key_latlon = [[lat, lon], …]`.
    pub(super) fn polygon(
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
                    .any(|p| !(p.0[0].is_finite() && p.0[1].is_finite()))
                {
                    self.problem(
                        a.span(),
                        format!("`{key}` must be finite numbers"),
                        "not finite",
                    );
                    return None;
                }
                for p in a.get_ref() {
                    self.in_frame(a.span(), key, p.0)?;
                }
                (a.span(), a.get_ref().iter().map(|p| p.0).collect())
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
                    let ll = self.latlon(p.0, b.span(), key)?;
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

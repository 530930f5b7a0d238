//! `[search_area]`: where the planner and the estimators look for emitters — a square
//! (`half_side_m` around `center`, the start by default) or a polygon.

use super::targets::TargetEntry;
use super::Resolver;
use crate::defaults as d;
use crate::geo::GeoFrame;
use crate::model::{SearchArea, Xy};
use crate::schema::SearchAreaFile;
use lob_core::frame::Point;
use lob_core::geometry::ConvexRegion;
use lob_core::sim::config::MAX_POLYGON_VERTICES;
use toml::Spanned;

impl Resolver<'_> {
    /// `[search_area]`; left out, the default square.
    pub(super) fn search_area(
        &mut self,
        raw: Option<&Spanned<SearchAreaFile>>,
        geo: Option<&GeoFrame>,
    ) -> SearchArea {
        match raw {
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
        }
    }

    /// Every target inside the search area: the region of a target starts as the search
    /// area, so a target outside it could never be in its region (the region would miss
    /// the truth although every error was within ε). The core's region decides what is
    /// inside; a square without a `center` is around the start.
    pub(super) fn targets_in_search_area(
        &mut self,
        area: &SearchArea,
        raw: Option<&Spanned<SearchAreaFile>>,
        start: Option<Xy>,
        targets: &[TargetEntry],
    ) {
        let points: Vec<Point> = match area {
            SearchArea::Polygon { vertices } => {
                vertices.iter().map(|v| Point::new(v[0], v[1])).collect()
            }
            SearchArea::Square { .. } => Vec::new(),
        };
        let (core_area, what) = match area {
            // A bad polygon is reported where it is written.
            SearchArea::Polygon { vertices } if vertices.len() < 3 => return,
            SearchArea::Polygon { .. } => (
                lob_core::geometry::SearchArea::polygon(&points),
                "the `[search_area] polygon`".to_string(),
            ),
            SearchArea::Square {
                center,
                half_side_m,
            } => {
                let Some(c) = center.or(start) else { return };
                let around = if center.is_some() {
                    "its `center`"
                } else {
                    "the start"
                };
                (
                    lob_core::geometry::SearchArea::square(Point::new(c[0], c[1]), *half_side_m),
                    format!(
                        "the search area (the square of half side {} around {around})",
                        crate::geo::km(*half_side_m)
                    ),
                )
            }
        };
        let region =
            match ConvexRegion::<{ 2 * MAX_POLYGON_VERTICES }>::from_search_area(&core_area) {
                Ok(r) => r,
                Err(e) => {
                    let span = raw.map_or(0..0, |r| r.span());
                    self.problem(
                        span,
                        format!("`[search_area]` cannot start a feasible region: {e}"),
                        "unusable search area",
                    );
                    return;
                }
            };
        for t in targets {
            let p = t.target.position;
            if !region.contains(Point::new(p[0], p[1])) {
                self.problem_help(
                    t.span.clone(),
                    format!(
                        "target `{}` at [{:.0}, {:.0}] m lies outside {what}: its region starts as the search area and could never hold it",
                        t.target.name, p[0], p[1]
                    ),
                    "outside the search area",
                    "enlarge `[search_area] half_side_m` (or move its `center`, or give a `polygon` that holds every target)",
                );
            }
        }
    }
}

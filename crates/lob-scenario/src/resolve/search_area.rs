//! `[search_area]`: where the planner and the estimators look for emitters — a square
//! (`half_side_m` around `center`, the start by default) or a polygon.

use super::Resolver;
use crate::defaults as d;
use crate::geo::GeoFrame;
use crate::model::SearchArea;
use crate::schema::SearchAreaFile;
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
}

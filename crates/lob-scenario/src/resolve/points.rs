//! Positions: `[x, y]` in metres or `[lat, lon]` through the scenario's origin, each within
//! the local frame's stated range.

use super::Resolver;
use crate::geo::GeoFrame;
use crate::model::{LatLon, Xy};
use crate::schema::Pair;
use std::ops::Range;
use toml::Spanned;

impl Resolver<'_> {
    /// A local point `[x, y]`, m.
    pub(super) fn xy(&mut self, p: &Spanned<Pair>, key: &str) -> Option<Xy> {
        let [x, y] = p.get_ref().0;
        if x.is_finite() && y.is_finite() {
            self.in_frame(p.span(), key, [x, y])
        } else {
            self.problem(
                p.span(),
                format!("`{key}` must be two finite numbers [x, y]"),
                "not finite",
            );
            None
        }
    }

    /// A latitude and longitude in range.
    pub(super) fn latlon(&mut self, p: [f64; 2], span: Range<usize>, key: &str) -> Option<LatLon> {
        let [lat, lon] = p;
        if !(lat.is_finite() && (-90.0..=90.0).contains(&lat)) {
            self.problem(
                span,
                format!("`{key}`: latitude {lat} is out of range [-90, 90]"),
                "latitude out of range",
            );
            return None;
        }
        if !(lon.is_finite() && (-180.0..=180.0).contains(&lon)) {
            self.problem(
                span,
                format!("`{key}`: longitude {lon} is out of range [-180, 180]"),
                "longitude out of range",
            );
            return None;
        }
        Some(LatLon {
            lat_deg: lat,
            lon_deg: lon,
        })
    }

    /// A point given as either `key = [x, y]` or `key_latlon = [lat, lon]`.
    pub(super) fn point(
        &mut self,
        xy: &Option<Spanned<Pair>>,
        ll: &Option<Spanned<Pair>>,
        geo: Option<&GeoFrame>,
        key: &str,
        table_span: Range<usize>,
        required: bool,
    ) -> Option<Xy> {
        match (xy, ll) {
            (Some(a), Some(b)) => {
                let span = a.span().start.min(b.span().start)..a.span().end.max(b.span().end);
                self.problem(
                    span,
                    format!("give `{key}` either in metres or as lat/lon, not both"),
                    "given twice",
                );
                None
            }
            (Some(a), None) => self.xy(a, key),
            (None, Some(b)) => self.latlon_point(b, geo, key),
            (None, None) => {
                if required {
                    self.problem(
                        table_span,
                        format!(
                            "missing the position `{key}` (local [x, y] in metres, or lat/lon)"
                        ),
                        "in this table",
                    );
                }
                None
            }
        }
    }

    /// A local point within the frame's stated range of the origin.
    pub(super) fn in_frame(&mut self, span: Range<usize>, key: &str, p: Xy) -> Option<Xy> {
        let limit = crate::limits::MAX_ORIGIN_DISTANCE_M;
        let d = p[0].hypot(p[1]);
        if d <= limit {
            Some(p)
        } else {
            self.problem(
                span,
                format!(
                    "`{key}` is {} from the origin, beyond the local frame's limit of {:.0} km",
                    crate::geo::km(d),
                    limit / 1000.0
                ),
                "too far from the origin",
            );
            None
        }
    }

    /// `ll` in the local frame of `g`, within its stated range.
    pub(super) fn geo_point(
        &mut self,
        g: &GeoFrame,
        ll: LatLon,
        span: Range<usize>,
        key: &str,
    ) -> Option<Xy> {
        match g.to_local_checked(ll) {
            Ok(xy) => Some(xy),
            Err(e) => {
                self.problem(span, format!("`{key}`: {e}"), "too far from the origin");
                None
            }
        }
    }

    /// A point given as `[lat, lon]`, in the local frame of the origin.
    pub(super) fn latlon_point(
        &mut self,
        b: &Spanned<Pair>,
        geo: Option<&GeoFrame>,
        key: &str,
    ) -> Option<Xy> {
        let ll = self.latlon(b.get_ref().0, b.span(), key)?;
        match geo {
            Some(g) => self.geo_point(g, ll, b.span(), key),
            None => {
                self.problem_help(
                    b.span(),
                    format!("`{key}` is lat/lon but the scenario has no `[origin]`"),
                    "needs an origin",
                    "add `[origin]` with `lat_deg` and `lon_deg`",
                );
                None
            }
        }
    }
}

/// The distance between two local points, m.
pub(super) fn dist(a: Xy, b: Xy) -> f64 {
    (a[0] - b[0]).hypot(a[1] - b[1])
}

//! `[[zones]]`: the no-fly zones, circles (`center` + `radius_m`) or polygons (`vertices`).

use super::points::dist;
use super::Resolver;
use crate::geo::GeoFrame;
use crate::model::{Xy, Zone};
use crate::schema::ZoneFile;
use lob_core::sim::config::{MAX_CIRCLES, MAX_POLYGONS};
use toml::Spanned;

impl Resolver<'_> {
    /// `[[zones]]`: each a circle or a polygon, within the core's capacities; the start
    /// outside every circle.
    pub(super) fn zones(
        &mut self,
        raw: Option<&[Spanned<ZoneFile>]>,
        geo: Option<&GeoFrame>,
        start: Option<Xy>,
    ) -> Vec<Zone> {
        let mut zones = Vec::new();
        for z in raw.iter().copied().flatten() {
            let span = z.span();
            let f = z.get_ref();
            let is_circle = f.center.is_some() || f.center_latlon.is_some() || f.radius_m.is_some();
            let is_polygon = f.vertices.is_some() || f.vertices_latlon.is_some();
            if is_circle && is_polygon {
                self.problem(span, "a zone is either a circle (`center` + `radius_m`) or a polygon (`vertices`), not both", "mixed zone");
                continue;
            }
            if is_polygon {
                if let Some(v) =
                    self.polygon(&f.vertices, &f.vertices_latlon, geo, "vertices", span)
                {
                    zones.push(Zone::Polygon {
                        name: f.name.clone(),
                        vertices: v,
                    });
                }
                continue;
            }
            let center = self.point(
                &f.center,
                &f.center_latlon,
                geo,
                "center",
                span.clone(),
                true,
            );
            let radius = match &f.radius_m {
                None => {
                    self.problem(
                        span.clone(),
                        "a circular zone needs `radius_m`",
                        "no radius",
                    );
                    None
                }
                Some(_) => Some(self.num(&f.radius_m, 0.0, "radius_m", |v| v > 0.0, "must be > 0")),
            };
            if let (Some(c), Some(r)) = (center, radius) {
                if r > 0.0 {
                    if let Some(st) = start {
                        if dist(c, st) <= r {
                            self.problem(
                                span,
                                format!("the start lies inside this no-fly zone (radius {r} m)"),
                                "start inside zone",
                            );
                        }
                    }
                    zones.push(Zone::Circle {
                        name: f.name.clone(),
                        center: c,
                        radius_m: r,
                    });
                }
            }
        }

        let circles = zones
            .iter()
            .filter(|z| matches!(z, Zone::Circle { .. }))
            .count();
        let polygons = zones.len() - circles;
        if circles > MAX_CIRCLES || polygons > MAX_POLYGONS {
            let span = raw
                .iter()
                .copied()
                .flatten()
                .next()
                .map_or(0..0, |z| z.span());
            self.problem(span, format!("{circles} circular and {polygons} polygonal zones given; at most {MAX_CIRCLES} circles and {MAX_POLYGONS} polygons are supported"), "too many zones");
        }
        zones
    }
}

//! `[origin]`: the geodetic anchor of the local frame (lets later tables use lat/lon).

use super::Resolver;
use crate::geo::GeoFrame;
use crate::model::LatLon;
use crate::schema::OriginFile;
use toml::Spanned;

impl Resolver<'_> {
    /// The origin, when given, in range and able to anchor a local frame.
    pub(super) fn origin(&mut self, raw: Option<&Spanned<OriginFile>>) -> Option<LatLon> {
        let origin = raw.and_then(|o| {
            let lat = o.get_ref().lat_deg.clone();
            let lon = o.get_ref().lon_deg.clone();
            let span = lat.span().start.min(lon.span().start)..lat.span().end.max(lon.span().end);
            self.latlon([*lat.get_ref(), *lon.get_ref()], span, "origin")
        });
        if let (Some(o), Some(raw_origin)) = (origin, raw) {
            if let Err(e) = GeoFrame::try_new(o) {
                self.problem(
                    raw_origin.span(),
                    format!("`[origin]` cannot anchor a local frame: {e}"),
                    "unusable origin",
                );
            }
        }
        origin
    }
}

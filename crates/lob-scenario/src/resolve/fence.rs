//! `[fence]`: the polygon the vehicle must stay inside (written to autopilot missions).

use super::Resolver;
use crate::geo::GeoFrame;
use crate::model::Xy;
use crate::schema::FenceFile;
use toml::Spanned;

impl Resolver<'_> {
    /// `[fence]`, when given and good.
    pub(super) fn fence(
        &mut self,
        raw: Option<&Spanned<FenceFile>>,
        geo: Option<&GeoFrame>,
    ) -> Option<Vec<Xy>> {
        raw.and_then(|f| {
            let span = f.span();
            let v = f.get_ref();
            self.polygon(&v.vertices, &v.vertices_latlon, geo, "vertices", span)
        })
    }
}

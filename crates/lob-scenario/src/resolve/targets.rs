//! `[[targets]]`: the truth emitters, each at its own position, with a name.

use super::points::dist;
use super::Resolver;
use crate::defaults as d;
use crate::geo::GeoFrame;
use crate::model::Target;
use crate::schema::TargetFile;
use lob_core::sim::config::MAX_TARGETS;
use toml::Spanned;

impl Resolver<'_> {
    /// `[[targets]]`: at least one, at most the core's capacity, no two at one position;
    /// a target without a name is `T1`, `T2`, … by its place in the file.
    pub(super) fn targets(
        &mut self,
        raw: &Spanned<Vec<Spanned<TargetFile>>>,
        geo: Option<&GeoFrame>,
    ) -> Vec<Target> {
        let targets_span = raw.span();
        let mut targets = Vec::new();
        if raw.get_ref().is_empty() {
            self.problem(
                targets_span.clone(),
                "a scenario needs at least one `[[targets]]` entry",
                "no targets",
            );
        }
        for (i, t) in raw.get_ref().iter().enumerate() {
            let span = t.span();
            let tf = t.get_ref();
            if let Some(p) = self.point(&tf.xy, &tf.latlon, geo, "xy", span.clone(), true) {
                if let Some((j, _)) = targets
                    .iter()
                    .enumerate()
                    .find(|(_, o): &(usize, &Target)| dist(o.position, p) < d::DUPLICATE_FIX_M)
                {
                    self.problem(
                        span.clone(),
                        format!(
                            "target {} is at the same position as target {}",
                            i + 1,
                            j + 1
                        ),
                        "duplicate target",
                    );
                }
                let name = tf.name.clone().unwrap_or_else(|| format!("T{}", i + 1));
                targets.push(Target { name, position: p });
            }
        }
        if targets.len() > MAX_TARGETS {
            self.problem(
                targets_span.clone(),
                format!(
                    "{} targets given; at most {MAX_TARGETS} are supported",
                    targets.len()
                ),
                "too many targets",
            );
        }
        targets
    }
}

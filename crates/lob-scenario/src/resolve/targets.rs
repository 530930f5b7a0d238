//! `[[targets]]`: the truth emitters, each at its own position, with a name.

use super::points::dist;
use super::Resolver;
use crate::defaults as d;
use crate::geo::GeoFrame;
use crate::model::Target;
use crate::schema::TargetFile;
use lob_core::sim::config::MAX_TARGETS;
use std::ops::Range;
use toml::Spanned;

/// A resolved target, its number in the file (from 1) and where it is written.
pub(super) struct TargetEntry {
    pub target: Target,
    pub number: usize,
    pub span: Range<usize>,
}

impl Resolver<'_> {
    /// `[[targets]]`: at least one, at most the core's capacity, no two at one position or
    /// with one name; a target without a name is `T1`, `T2`, … by its number in the file.
    pub(super) fn targets(
        &mut self,
        raw: &Spanned<Vec<Spanned<TargetFile>>>,
        geo: Option<&GeoFrame>,
    ) -> Vec<TargetEntry> {
        let targets_span = raw.span();
        let mut targets: Vec<TargetEntry> = Vec::new();
        if raw.get_ref().is_empty() {
            self.problem(
                targets_span.clone(),
                "a scenario needs at least one `[[targets]]` entry",
                "no targets",
            );
        }
        let mut names: Vec<(String, usize)> = Vec::new();
        for (i, t) in raw.get_ref().iter().enumerate() {
            let span = t.span();
            let tf = t.get_ref();
            let name = tf.name.clone().unwrap_or_else(|| format!("T{}", i + 1));
            if let Some((_, j)) = names.iter().find(|(n, _)| *n == name) {
                self.problem_help(
                    span.clone(),
                    format!("target {} has the name `{name}` of target {j}", i + 1),
                    "duplicate name",
                    "give every target its own `name` (a target without one is `T` and its number)",
                );
            }
            names.push((name.clone(), i + 1));
            if let Some(p) = self.point(&tf.xy, &tf.latlon, geo, "xy", span.clone(), true) {
                if let Some(o) = targets
                    .iter()
                    .find(|o| dist(o.target.position, p) < d::DUPLICATE_FIX_M)
                {
                    self.problem(
                        span.clone(),
                        format!(
                            "target {} is at the same position as target {}",
                            i + 1,
                            o.number
                        ),
                        "duplicate target",
                    );
                }
                targets.push(TargetEntry {
                    target: Target { name, position: p },
                    number: i + 1,
                    span,
                });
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

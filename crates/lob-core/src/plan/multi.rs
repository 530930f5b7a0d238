//! Several targets (SPEC §5.8): each LOB is tagged with its target, one region per target;
//! the strategy says which targets a candidate is scored for and how their costs combine.

use crate::frame::Point;

/// How the planner serves several targets.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "snake_case"))]
pub enum MultiTargetStrategy {
    /// Plan for the unfinished target whose estimate is nearest the agent (the thesis).
    #[default]
    NearestFirst,
    /// Minimize the largest semi-major: plan for the unfinished target whose current
    /// selected ellipse is largest (the bottleneck), switching when another becomes largest.
    Max,
    /// Minimize the sum of costs over the unfinished targets.
    Sum,
}

crate::vocabulary::named!(MultiTargetStrategy, "multi-target strategy", [
    NearestFirst => "nearest_first",
    Max => "max",
    Sum => "sum",
]);

impl MultiTargetStrategy {
    /// Combine per-target costs already accumulated in `acc` with a new one.
    #[inline]
    #[must_use]
    pub fn combine(self, acc: f64, cost: f64) -> f64 {
        match self {
            MultiTargetStrategy::NearestFirst | MultiTargetStrategy::Max => acc.max(cost),
            MultiTargetStrategy::Sum => acc + cost,
        }
    }

    /// The identity of [`combine`](Self::combine).
    #[inline]
    #[must_use]
    pub fn empty(self) -> f64 {
        match self {
            MultiTargetStrategy::NearestFirst | MultiTargetStrategy::Max => f64::NEG_INFINITY,
            MultiTargetStrategy::Sum => 0.0,
        }
    }
}

/// The index of the aim point nearest `position` (ties: the lower index, which is the
/// configuration order of the targets, not an artefact of the search).
#[must_use]
pub fn nearest(position: Point, aims: impl Iterator<Item = Point>) -> Option<usize> {
    let mut best: Option<(usize, f64)> = None;
    for (i, a) in aims.enumerate() {
        let d = (a - position).norm_squared();
        if best.is_none_or(|(_, bd)| d < bd) {
            best = Some((i, d));
        }
    }
    best.map(|(i, _)| i)
}

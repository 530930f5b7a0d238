//! `[goal]`: when a target counts as localized, and the mission's budget.

use super::Resolver;
use crate::defaults as d;
use crate::model::{EllipseMethod, Goal};
use crate::schema::GoalFile;
use lob_core::sim::mission::MAX_LOBS_PER_TARGET;
use lob_core::vocabulary::Named;

impl Resolver<'_> {
    /// `[goal]`.
    pub(super) fn goal(&mut self, g: GoalFile) -> Option<Goal> {
        let goal_ellipse = self.choice(&g.ellipse, d::GOAL_ELLIPSE, "ellipse", EllipseMethod::ALL);
        Some(Goal {
            semi_major_m: self.num(
                &g.semi_major_m,
                d::GOAL_SEMI_MAJOR_M,
                "semi_major_m",
                |v| v > 0.0,
                "must be > 0",
            ),
            max_measurements: match &g.max_measurements {
                None => d::MAX_MEASUREMENTS,
                Some(_) => self.count_in(
                    &g.max_measurements,
                    2,
                    MAX_LOBS_PER_TARGET as i64,
                    "max_measurements",
                ),
            },
            max_time_s: g
                .max_time_s
                .as_ref()
                .map(|_| self.num(&g.max_time_s, 0.0, "max_time_s", |v| v > 0.0, "must be > 0")),
            ellipse: goal_ellipse?,
        })
    }
}

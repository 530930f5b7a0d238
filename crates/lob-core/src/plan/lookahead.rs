//! The lookahead horizon (SPEC §5.5): sequences of heading changes, bounded work.
//!
//! For each of the K sampled first turns `a`, the planner scores the two-segment turn
//! primitives of H steps: `a` held for all H steps, and `a` for n₁ steps (1 ≤ n₁ < H)
//! followed by one of L evenly spaced turn levels `b` for the remaining steps. That is
//! K·(1 + L·(H − 1)) sequences of H predicted steps each; it flies only the first step of
//! the best sequence and plans again at the next LOB (receding horizon).
//!
//! The budget caps the predicted steps per plan step (per scored target): [`Budget::fit`]
//! lowers L (keeping it odd, so "straight" stays a level) and then H until
//! K·(1 + L·(H − 1))·H fits.

use super::PlannerSettings;

/// The longest horizon the planner supports.
pub const MAX_HORIZON: usize = 8;

/// The effective lookahead after fitting the budget.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Budget {
    /// Steps looked ahead.
    pub horizon: usize,
    /// Turn levels of the second segment.
    pub levels: usize,
}

impl Budget {
    /// Fit horizon and levels of `settings` into its `lookahead_budget`.
    ///
    /// ```
    /// use lob_core::plan::{lookahead::Budget, PlannerSettings};
    /// let mut s = PlannerSettings::lob_default();
    /// s.samples = 16; s.horizon = 6; s.lookahead_levels = 7; s.lookahead_budget = 4096;
    /// let b = Budget::fit(&s);
    /// assert_eq!((b.horizon, b.levels), (6, 7));  // 16·36·6 = 3456 ≤ 4096
    /// s.lookahead_budget = 1000;
    /// let b = Budget::fit(&s);
    /// assert!(b.steps(16) <= 1000);
    /// ```
    #[must_use]
    pub fn fit(settings: &PlannerSettings) -> Self {
        let k = usize::from(settings.samples.max(2));
        let mut horizon = usize::from(settings.horizon).clamp(1, MAX_HORIZON);
        let mut levels = usize::from(settings.lookahead_levels.max(1));
        if levels % 2 == 0 {
            levels -= 1;
        }
        let budget = settings.lookahead_budget as usize;
        loop {
            let b = Budget { horizon, levels };
            if b.steps(k) <= budget || (horizon == 1) {
                return b;
            }
            if levels > 1 {
                levels -= 2;
            } else {
                horizon -= 1;
            }
        }
    }

    /// Sequences scored per plan step for K samples.
    #[must_use]
    pub fn sequences(&self, samples: usize) -> usize {
        if self.horizon > 1 {
            samples * (1 + self.levels * (self.horizon - 1))
        } else {
            samples
        }
    }

    /// Predicted steps scored per plan step (per target) for K samples.
    #[must_use]
    pub fn steps(&self, samples: usize) -> usize {
        self.sequences(samples) * self.horizon
    }
}

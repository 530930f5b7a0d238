//! Planner settings and the two presets (SPEC §5.10).
//!
//! [`PlannerSettings`] is the complete description of *how* the planner chooses a heading
//! (cost, sampling, refinement, lookahead, filter). *Where* it may fly (keep-out radius,
//! obstacles, fence) and *which* target it serves (multi-target strategy) belong to the
//! scenario ([`crate::sim::config::PlannerConfig`]), not to a preset.
//!
//! * [`Preset::Thesis`] — the thesis method, faithful to SPEC §5.10.
//! * [`Preset::Default`] — lob's best planner under the same V, Δt, ω_max, ε and noise.

use super::EllipseMethod;

/// A named planner preset.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "snake_case"))]
pub enum Preset {
    /// The thesis method (SPEC §5.10).
    Thesis,
    /// lob's best planner.
    #[default]
    Default,
}

impl Preset {
    /// The full planner settings of this preset.
    ///
    /// ```
    /// use lob_core::plan::{CostKind, Preset};
    /// assert_eq!(Preset::Thesis.settings().cost, CostKind::SemiMajor);
    /// assert!(Preset::Thesis.settings().thesis_filter);
    /// ```
    #[must_use]
    pub fn settings(self) -> PlannerSettings {
        match self {
            Preset::Thesis => PlannerSettings::thesis(),
            Preset::Default => PlannerSettings::lob_default(),
        }
    }
}

/// What the planner minimizes for a candidate (SPEC §5.3).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "snake_case"))]
pub enum CostKind {
    /// Semi-major axis of the predicted region's ellipse (thesis J = max √λ(P)).
    #[default]
    SemiMajor,
    /// Area of the predicted region's ellipse (π·a·b).
    Area,
    /// 1σ semi-major axis of the predicted CRLB (J⁻¹) at the current estimate.
    CrlbSemiMajor,
    /// Determinant of the predicted CRLB (1/det J) at the current estimate.
    CrlbDet,
    /// Trace of the predicted CRLB (tr J⁻¹) at the current estimate.
    CrlbTrace,
}

impl CostKind {
    /// Is the cost computed from the Fisher information (no region clipping needed)?
    #[inline]
    #[must_use]
    pub fn is_fisher(self) -> bool {
        matches!(
            self,
            CostKind::CrlbSemiMajor | CostKind::CrlbDet | CostKind::CrlbTrace
        )
    }
}

/// Which estimate a predicted (noise-free) LOB points at.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "snake_case"))]
pub enum AimPoint {
    /// The pseudo-linear least-squares estimate of all LOBs so far (the thesis).
    #[default]
    Ple,
    /// The centre of the selected ellipse of the feasible region.
    RegionCenter,
}

/// The complete planner settings (the algorithm; constraints come from the scenario).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct PlannerSettings {
    /// The cost minimized (SPEC §5.3).
    pub cost: CostKind,
    /// The ellipse method used by the region costs (`semi_major`, `area`).
    pub cost_ellipse: EllipseMethod,
    /// Where predicted LOBs point.
    pub aim: AimPoint,
    /// K: headings sampled evenly over [ψ − ω_maxΔt, ψ + ω_maxΔt] (at least 2).
    pub samples: u16,
    /// Golden-section iterations refining the best sample (0 = none).
    pub refine_iterations: u8,
    /// H: steps looked ahead (1 = greedy, the thesis).
    pub horizon: u8,
    /// Turn levels per later segment of a lookahead sequence (odd; includes straight).
    pub lookahead_levels: u8,
    /// Upper bound on predicted steps scored per plan step (bounded work onboard).
    pub lookahead_budget: u32,
    /// The thesis filter (SPEC §5.4).
    pub thesis_filter: bool,
    /// LOBs needed (at least) before leaving the acquire phase.
    pub acquire_min_lobs: u16,
}

impl PlannerSettings {
    /// The thesis preset (SPEC §5.10): greedy one-step, `semi_major` of the `vertex`
    /// ellipse of the region clipped by a noise-free LOB toward the PLE estimate; K = 32
    /// samples + golden-section refinement in place of fmincon; the filter on.
    #[must_use]
    pub const fn thesis() -> Self {
        PlannerSettings {
            cost: CostKind::SemiMajor,
            cost_ellipse: EllipseMethod::Vertex,
            aim: AimPoint::Ple,
            samples: 32,
            refine_iterations: 12,
            horizon: 1,
            lookahead_levels: 1,
            lookahead_budget: 64,
            thesis_filter: true,
            acquire_min_lobs: 3,
        }
    }

    /// lob's default preset: eight-step lookahead over two-segment turn sequences scored by
    /// the predicted CRLB semi-major at the PLE estimate, no filter.
    #[must_use]
    pub const fn lob_default() -> Self {
        PlannerSettings {
            cost: CostKind::CrlbSemiMajor,
            cost_ellipse: EllipseMethod::Vertex,
            aim: AimPoint::Ple,
            samples: 16,
            refine_iterations: 8,
            horizon: 8,
            lookahead_levels: 5,
            lookahead_budget: 4608,
            thesis_filter: false,
            acquire_min_lobs: 3,
        }
    }
}

impl Default for PlannerSettings {
    /// The same as [`PlannerSettings::lob_default`].
    fn default() -> Self {
        Self::lob_default()
    }
}

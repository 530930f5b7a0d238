//! The planner: the agent's next heading (SPEC §5).
//!
//! Each step the planner samples K reachable headings, predicts for each the next position
//! and a noise-free LOB toward the current estimate, scores the predicted region (or the
//! predicted Fisher information), refines around the best sample, optionally looks H
//! steps ahead, keeps out of zones along the whole flown step, and returns the heading
//! change to fly. Presets: [`Preset::Thesis`] (SPEC §5.10) and [`Preset::Default`].

mod preset;

pub use preset::{AimPoint, CostKind, PlannerSettings, Preset};

/// How an ellipse is fitted to the feasible region (SPEC §4.1–§4.3).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "snake_case"))]
pub enum EllipseMethod {
    /// The thesis method: covariance of the vertices.
    #[default]
    Vertex,
    /// Second moments of the polygon as a uniform density.
    Area,
    /// The minimum-area enclosing ellipse.
    Enclosing,
}

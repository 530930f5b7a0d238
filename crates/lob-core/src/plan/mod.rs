//! The planner: the agent's next heading (SPEC §5).
//!
//! Each step the planner samples K reachable headings, predicts for each the next position
//! and a noise-free LOB toward the current estimate, scores the predicted region (or the
//! predicted Fisher information), refines around the best sample, optionally looks H
//! steps ahead, keeps out of zones along the whole flown step, and returns the heading
//! change to fly. Presets: [`Preset::Thesis`] (SPEC §5.10) and [`Preset::Default`].

mod preset;

pub use preset::{
    AimPoint, CostKind, Guidance, KeepOutMargin, PlannerSettings, Preset, DEFAULT_FIXED_MARGIN_M,
    DEFAULT_PASS_BY_M, DEFAULT_UNCERTAINTY_FACTOR, DEFAULT_UNCERTAINTY_MIN_M,
};

pub use crate::ellipse::EllipseMethod;

pub mod acquisition;
mod baseline;
pub mod cost;
mod flight_path;
pub mod guide;
mod heading;
pub mod lookahead;
mod multi;
mod predicted_region;
pub mod region_keep_out;
pub mod standoff;
mod target;
pub mod wind;
pub mod zone_config;
pub mod zones;

pub use acquisition::Acquisition;
pub use baseline::BaselinePath;
pub use cost::{Score, TargetView};
pub use flight_path::FlightPath;
pub use guide::{Guide, GuideError};
pub use heading::{PlanOutcome, Planner, MAX_PLAN_TARGETS, SAFETY_MARGIN_M};
pub use multi::{nearest, MultiTargetStrategy};
pub use region_keep_out::{KeepOut, DEFAULT_MIN_RANGE_M};
pub use target::{keep_out_centers, PlanTarget};
pub use wind::{WindEstimate, WindEstimator, WindMode};
pub use zone_config::ZoneConfig;
pub use zones::{Circle, Zones};

/// Errors of the planner area.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum PlanError {
    /// The settings cannot plan.
    #[error("invalid planner settings: {what}")]
    InvalidSettings {
        /// What is wrong.
        what: &'static str,
    },
    /// A parameter of a setting with parameters ([`Guidance`], [`KeepOutMargin`]) is out of
    /// range, or the setting's kind name is unknown.
    #[error("invalid planner setting `{parameter}`: {rule}")]
    InvalidParameter {
        /// The setting and parameter, by their serde names (`keep_out_margin.factor`).
        parameter: &'static str,
        /// What it must satisfy.
        rule: &'static str,
    },
    /// A parameter was given for a kind of the setting it does not belong to (a fixed
    /// margin's `margin_m` with the `uncertainty` margin).
    #[error("planner setting `{parameter}` applies only to the `{applies_to}` kind")]
    ParameterNotApplicable {
        /// The setting and parameter, by their serde names (`keep_out_margin.margin_m`).
        parameter: &'static str,
        /// The kind name it belongs to (`fixed`).
        applies_to: &'static str,
    },
    /// A zone is invalid (non-finite, beyond [`crate::frame::MAX_COORDINATE_M`], a radius
    /// ≤ 0, a polygon of fewer than three vertices).
    #[error("invalid zone: {what}")]
    InvalidZone {
        /// The zone (by its scenario key) and what is wrong with it.
        what: &'static str,
    },
    /// More targets to serve than the planner's fixed capacity.
    #[error("more than {capacity} targets to plan for")]
    TooManyTargets {
        /// The capacity ([`heading::MAX_PLAN_TARGETS`]).
        capacity: usize,
    },
}

//! Simulation (SPEC §7): seeded, portable randomness, noise models, missions, Monte Carlo.
//!
//! * [`config`] — the mission configuration a scenario file describes.
//! * [`mission`] — one simulated mission: records per LOB, a summary at the end.
//! * `montecarlo` (feature `alloc`) — order-independent statistics over seeds.
//! * [`noise`] — the simulated bearing errors.
//! * [`rng`] — the seeded, portable RNG.
//! * [`wind`] — the simulated wind and gust (SPEC §5 item 6b).

pub mod config;
pub mod mission;
#[cfg(feature = "alloc")]
pub mod montecarlo;
pub mod noise;
pub mod rng;
pub mod wind;

pub use crate::track::IntegrityAction;
pub use config::MissionConfig;
pub use mission::{
    run_mission, run_mission_inspect, Mission, MissionSummary, MissionTrack, StepRecord,
    StepStatus, StepWarnings, TargetSummary,
};
pub use rng::SimRng;
pub use wind::EnvironmentConfig;

/// Errors of the simulation area: a configuration that cannot be run.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum SimError {
    /// A configuration value is out of range; `what` names the field.
    #[error("invalid mission configuration: {what}")]
    InvalidConfig {
        /// The field and what is wrong with it.
        what: &'static str,
    },
    /// Invalid input (ε out of range, non-finite numbers, …).
    #[error(transparent)]
    Input(crate::lob::InputError),
    /// Invalid kinematics (zero speed, …).
    #[error(transparent)]
    Kinematics(crate::kinematics::KinematicsError),
    /// A region could not be built (bad search area, capacity).
    #[error(transparent)]
    Geometry(crate::geometry::GeometryError),
    /// A planner setting is out of range (the guidance, the keep-out margin).
    #[error(transparent)]
    Planner(crate::plan::PlanError),
}

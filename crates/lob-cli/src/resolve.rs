//! Arguments + files → the core's inputs.

use crate::error::CliError;
use lob_core::sim::MissionConfig;
use lob_scenario::{Preset, Scenario};
use std::path::Path;

/// A scenario ready to run.
pub struct Resolved {
    /// The resolved scenario file.
    pub scenario: Scenario,
    /// The core configuration (with `--preset` applied).
    pub config: MissionConfig,
    /// The preset in force.
    pub preset: Preset,
}

/// Loads a scenario and builds its mission configuration.
pub fn scenario(path: &Path, preset: Option<Preset>) -> Result<Resolved, CliError> {
    let scenario = lob_scenario::load(path)?;
    from_scenario(scenario, preset)
}

/// Builds the mission configuration of a loaded scenario.
pub fn from_scenario(scenario: Scenario, preset: Option<Preset>) -> Result<Resolved, CliError> {
    let forced = preset;
    let config = scenario
        .mission_config(forced)
        .map_err(|e| CliError::Mission(e.to_string()))?;
    Ok(Resolved {
        preset: forced.unwrap_or(scenario.planner.preset),
        scenario,
        config,
    })
}

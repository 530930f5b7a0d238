//! `lob-cli run`: one simulated mission.

use crate::args::RunArgs;
use crate::error::CliError;
use crate::output::{self, convert, model::RunReport};
use crate::resolve::{self, Resolved};
use lob_core::sim::{run_mission_inspect, StepRecord};
use lob_core::vocabulary::Named;

/// Runs one mission of a resolved scenario and builds its report, with each target's
/// final region read from its track.
pub fn mission(r: &Resolved, seed: u64, map_outputs: bool) -> Result<RunReport, CliError> {
    let mut records: Vec<StepRecord> = Vec::new();
    let mut regions: Vec<Vec<[f64; 2]>> = Vec::new();
    let summary = run_mission_inspect(
        &r.config,
        seed,
        &mut |rec: &StepRecord| records.push(*rec),
        |_, track| {
            regions.push(
                track
                    .region()
                    .vertices()
                    .iter()
                    .map(|p| [p.x, p.y])
                    .collect(),
            );
        },
    )
    .map_err(|e| CliError::Mission(e.to_string()))?;
    Ok(convert::run_report(
        &r.scenario,
        r.preset.name(),
        &records,
        &summary,
        &regions,
        r.config.planner.settings_with_overrides().keep_out,
        map_outputs,
    ))
}

/// The command.
pub fn run(a: &RunArgs) -> Result<(), CliError> {
    let r = resolve::scenario(&a.file, a.sim.preset)?;
    let seed = a.seed.unwrap_or(r.scenario.seed);
    let report = mission(&r, seed, a.out.is_some())?;
    let written = match &a.out {
        Some(dir) => output::write_run_outputs(&report, dir, a.force)?,
        None => Vec::new(),
    };
    crate::console::report(
        a.sim.format,
        &report,
        || output::text::run(&report),
        &written,
    )
}

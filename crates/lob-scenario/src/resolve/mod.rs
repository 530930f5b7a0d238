//! File → [`Scenario`]: applies [`crate::defaults`], checks every value and collects *all*
//! problems (not only the first) with their spans.
//!
//! One module per table of the file ([`set_aside`] is the first pass over the text, [`values`]
//! and [`points`] the checks every table shares); [`Resolver::scenario`] walks the tables in
//! file order and assembles the result.

mod agent;
mod environment;
mod fence;
mod goal;
mod integrity;
mod montecarlo;
mod origin;
mod planner;
mod planner_setting;
mod points;
mod polygon;
mod search_area;
mod sensor;
mod set_aside;
mod sweep;
mod targets;
mod values;
mod vehicle;
mod warnings;
mod zones;

pub use sweep::check_param;
pub use warnings::{warnings, ScenarioWarning, WarningKind};

use crate::defaults as d;
use crate::error::{Problem, ScenarioError};
use crate::geo::GeoFrame;
use crate::model::*;
use crate::schema::*;
use miette::NamedSource;

/// The closest of `options` to `key`, when it is close enough to be a likely misspelling.
pub fn did_you_mean<'a>(key: &str, options: &[&'a str]) -> Option<&'a str> {
    options
        .iter()
        .map(|o| (strsim::jaro_winkler(key, o), *o))
        .filter(|(score, _)| *score >= 0.8)
        .max_by(|a, b| a.0.total_cmp(&b.0))
        .map(|(_, o)| o)
}

/// Parses and resolves the text of a scenario file; `file` names it in messages. Every
/// problem is reported at once: unknown keys (each with "did you mean" when one is close)
/// are collected and set aside, and a wrongly typed number, integer, boolean or string gets
/// a stand-in of its type, so that the rest of the file is still checked.
pub fn parse_str(file: &str, text: &str) -> Result<Scenario, ScenarioError> {
    let first = set_aside::parse_setting_aside(file, text);
    let mut early = first.problems;
    let Some(raw) = first.raw else {
        early.sort_by_key(|p| (p.line, p.column));
        return Err(invalid(file, text, early));
    };
    let default_name = std::path::Path::new(file)
        .file_stem()
        .and_then(|s| s.to_str())
        .unwrap_or("scenario")
        .to_string();
    let mut r = Resolver {
        file,
        text,
        inserted: first.inserted,
        problems: Vec::new(),
        deprecations: Vec::new(),
    };
    let scenario = r.scenario(raw, default_name);
    // A problem within a stand-in's span is about the stand-in, not the file.
    let stand_ins = first.stand_ins;
    let mut problems = early;
    problems.extend(r.problems.into_iter().filter(|p| {
        let (start, end) = (p.span.offset(), p.span.offset() + p.span.len());
        !stand_ins.iter().any(|s| s.start <= start && end <= s.end)
    }));
    if problems.is_empty() {
        if let Some(s) = scenario {
            return Ok(s);
        }
    }
    problems.sort_by_key(|p| (p.line, p.column));
    Err(invalid(file, text, problems))
}

/// Reads (at most [`crate::limits::MAX_SCENARIO_TOML_BYTES`]) and resolves a scenario file.
pub fn load(path: &std::path::Path) -> Result<Scenario, ScenarioError> {
    let shown = path.display().to_string();
    let text = crate::limits::read_input(path, crate::limits::InputKind::ScenarioToml).map_err(
        |source| ScenarioError::Io {
            path: shown.clone(),
            source,
        },
    )?;
    parse_str(&shown, &text)
}

fn invalid(file: &str, text: &str, problems: Vec<Problem>) -> ScenarioError {
    ScenarioError::Invalid {
        src: NamedSource::new(file, text.to_string()).with_language("TOML"),
        problems,
    }
}

/// The file being resolved and the problems found so far. Each table's module adds the
/// methods that resolve that table.
struct Resolver<'a> {
    file: &'a str,
    text: &'a str,
    /// Bytes inserted by stand-ins into the text the file was read from
    /// ([`set_aside::SetAside::inserted`]).
    inserted: Vec<(usize, usize)>,
    problems: Vec<Problem>,
    /// The old spellings read so far, each a [`WarningKind::DeprecatedKey`] warning.
    deprecations: Vec<ScenarioWarning>,
}

impl Resolver<'_> {
    /// The whole file, table by table in file order; `None` after any problem (every
    /// table is still checked, so that all problems are reported).
    fn scenario(&mut self, raw: ScenarioFile, default_name: String) -> Option<Scenario> {
        // Origin first: later positions may be lat/lon.
        let origin = self.origin(raw.origin.as_ref());
        let geo = origin.map(GeoFrame::new);
        let geo = geo.as_ref();
        let seed = self.seed(&raw.seed, d::SEED, "seed");
        let agent = self.agent(raw.agent, geo);
        let vehicle = self.vehicle(raw.vehicle.as_ref(), agent.altitude_m);
        let speed_mps = agent.agent.as_ref().map(|a| a.speed_mps);
        let environment = self.environment(raw.environment.as_ref(), speed_mps);
        let (sensor, epsilon_deg) = self.sensor(raw.sensor.unwrap_or_default());
        let entries = self.targets(&raw.targets, geo);
        let targets: Vec<Target> = entries.iter().map(|e| e.target.clone()).collect();
        self.agent_clear_of_targets(&agent, &targets);
        let planner = self.planner(raw.planner.unwrap_or_default(), agent.start, &targets);
        let goal = self.goal(raw.goal.unwrap_or_default())?;
        let search_area = self.search_area(raw.search_area.as_ref(), geo);
        self.targets_in_search_area(
            &search_area,
            raw.search_area.as_ref(),
            agent.start,
            &entries,
        );
        let zones = self.zones(raw.zones.as_deref(), geo, agent.start);
        let fence = self.fence(raw.fence.as_ref(), geo);
        let integrity = self.integrity(raw.integrity.as_ref(), epsilon_deg);
        let (montecarlo_runs, montecarlo_seed) = self.montecarlo(raw.montecarlo.as_ref(), seed);
        let sweep = raw.sweep.as_ref().and_then(|sw| self.sweep(sw));

        let scenario = Scenario {
            name: raw.name.unwrap_or(default_name),
            description: raw.description,
            seed,
            origin,
            agent: agent.agent?,
            vehicle: vehicle?,
            environment,
            sensor: sensor?,
            targets,
            planner: planner?,
            goal,
            search_area,
            zones,
            fence,
            integrity: integrity?,
            montecarlo_runs,
            montecarlo_seed,
            sweep,
            warnings: std::mem::take(&mut self.deprecations),
        };
        Some(warnings::with_warnings(scenario))
    }
}

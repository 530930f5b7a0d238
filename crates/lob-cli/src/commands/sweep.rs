//! `lob-cli sweep`: Monte Carlo at every value of one parameter (thesis Fig. 36/37).

use super::montecarlo::{self, MonteCarloReport};
use crate::args::{Format, SweepArgs};
use crate::error::CliError;
use crate::resolve;
use lob_core::vocabulary::Named;
use lob_scenario::{Sweep, SweepParam};
use serde::Serialize;
use std::time::Instant;

/// One value of the sweep.
#[derive(Debug, Clone, Serialize)]
pub struct SweepPoint {
    /// The parameter value.
    pub value: f64,
    /// Monte Carlo at that value.
    #[serde(flatten)]
    pub stats: MonteCarloReport,
}

/// The sweep result.
#[derive(Debug, Clone, Serialize)]
pub struct SweepReport {
    /// Scenario name.
    pub scenario: String,
    /// Parameter.
    pub param: String,
    /// Values.
    pub values: Vec<f64>,
    /// Runs per value.
    pub runs: u32,
    /// First seed of every value.
    pub seed: u64,
    /// Results per value.
    pub points: Vec<SweepPoint>,
    /// Wall time, s.
    pub wall_time_s: f64,
}

fn sweep_of(a: &SweepArgs, file: Option<&Sweep>) -> Result<Sweep, CliError> {
    let from_file = |what: &str| {
        CliError::Usage(format!(
            "no --{what} given and the scenario has no [sweep] table"
        ))
    };
    if let Some(new) = a.param.as_deref().and_then(SweepParam::renamed) {
        eprintln!(
            "warning: --param `{}` is deprecated: use `{new}`",
            a.param.as_deref().unwrap_or("")
        );
    }
    let param = match &a.param {
        Some(p) => SweepParam::parse(p).ok_or_else(|| {
            CliError::Usage(format!(
                "--param `{p}` is not one of {}",
                SweepParam::names()
            ))
        })?,
        None => file.map(|s| s.param).ok_or_else(|| from_file("param"))?,
    };
    let same = file.filter(|s| s.param == param);
    let pick = |v: Option<f64>, f: Option<f64>, what: &str| v.or(f).ok_or_else(|| from_file(what));
    let sweep = Sweep {
        param,
        from: pick(a.from, same.map(|s| s.from), "from")?,
        to: pick(a.to, same.map(|s| s.to), "to")?,
        step: pick(a.step, same.map(|s| s.step), "step")?,
        runs: a
            .runs
            .or(file.map(|s| s.runs))
            .unwrap_or(lob_scenario::defaults::MONTECARLO_RUNS),
    };
    let n = sweep.count().map_err(|msg| {
        if msg.contains("limit") {
            CliError::Limit(msg)
        } else {
            CliError::Usage(msg)
        }
    })?;
    super::montecarlo::check_runs(sweep.runs)?;
    let missions = n as u64 * u64::from(sweep.runs);
    if missions > lob_scenario::limits::MAX_SWEEP_MISSIONS {
        return Err(CliError::Limit(format!(
            "the sweep's {n} values × {} runs = {missions} missions exceed the limit of {}",
            sweep.runs,
            lob_scenario::limits::MAX_SWEEP_MISSIONS
        )));
    }
    Ok(sweep)
}

/// The command.
pub fn run(a: &SweepArgs) -> Result<(), CliError> {
    let base = lob_scenario::load(&a.file)?;
    let sweep = sweep_of(a, base.sweep.as_ref())?;
    let seed = a.seed.unwrap_or(base.montecarlo_seed);
    lob_scenario::limits::last_seed(seed, sweep.runs).map_err(CliError::Usage)?;
    let jobs = montecarlo::default_jobs(a.jobs)?;
    let values = sweep.values().map_err(CliError::Usage)?;
    for v in &values {
        lob_scenario::resolve::check_param(sweep.param, *v).map_err(CliError::Usage)?;
    }
    let bar = montecarlo::progress(
        values.len() as u64 * u64::from(sweep.runs),
        &format!("{} {}", base.name, sweep.param.name()),
    );
    let start = Instant::now();
    let mut points = Vec::new();
    let mut rows = Vec::new();
    for v in &values {
        let s = base.with_param(sweep.param, *v).map_err(CliError::Usage)?;
        let r = resolve::from_scenario(s, a.sim.preset)?;
        let t0 = Instant::now();
        let summaries = montecarlo::run_many(&r.config, sweep.runs, seed, jobs, &bar)?;
        let stats = montecarlo::report(
            &r.scenario.name,
            r.preset.name(),
            seed,
            jobs,
            &summaries,
            t0.elapsed().as_secs_f64(),
        )?;
        rows.extend(montecarlo::run_rows(&summaries, Some(*v)));
        points.push(SweepPoint { value: *v, stats });
    }
    bar.finish_and_clear();
    let rep = SweepReport {
        scenario: base.name.clone(),
        param: sweep.param.name().to_string(),
        values,
        runs: sweep.runs,
        seed,
        points,
        wall_time_s: start.elapsed().as_secs_f64(),
    };
    if let Some(dir) = &a.out {
        write_out(dir, &rep, &rows, a.force)?;
    }
    match a.sim.format {
        Format::Json => crate::console::outln(
            &serde_json::to_string_pretty(&rep).map_err(|e| CliError::Internal(e.to_string()))?,
        )?,
        Format::Text => crate::console::out_text(&text(&rep))?,
    }
    Ok(())
}

/// Writes runs.csv, summary.json and sweep.svg into `dir`; prints what it wrote to stderr.
fn write_out(
    dir: &std::path::Path,
    rep: &SweepReport,
    rows: &[crate::output::ensemble::RunRow],
    force: bool,
) -> Result<(), CliError> {
    use crate::output::{self, ensemble};
    let values: Vec<ensemble::SweepValue> = rep
        .points
        .iter()
        .map(|p| {
            let m = &p.stats.summary.measurements;
            ensemble::SweepValue {
                value: p.value,
                median: m.median,
                p90: f64::from(m.p90),
                min: f64::from(m.min),
                max: f64::from(m.max),
                reached: f64::from(p.stats.summary.reached)
                    / f64::from(p.stats.summary.runs.max(1)),
                coverage: p.stats.summary.coverage,
            }
        })
        .collect();
    let title = format!(
        "{} — sweep of {}, {} runs per value",
        rep.scenario, rep.param, rep.runs
    );
    let files = [
        (
            "runs.csv",
            ensemble::runs_csv(rows, Some(&rep.param))
                .map_err(|e| CliError::Internal(e.to_string()))?,
        ),
        (
            "summary.json",
            serde_json::to_string_pretty(rep).map_err(|e| CliError::Internal(e.to_string()))?
                + "\n",
        ),
        (
            "sweep.svg",
            ensemble::sweep_svg(&title, &rep.param, &values),
        ),
    ];
    for p in output::write_files(dir, &files, force)? {
        eprintln!("wrote {}", p.display());
    }
    Ok(())
}

fn text(r: &SweepReport) -> String {
    use std::fmt::Write;
    let mut o = String::new();
    let _ = writeln!(
        o,
        "lob-cli sweep — scenario {}, {} over {} values, {} runs each (seeds from {})",
        r.scenario,
        r.param,
        r.values.len(),
        r.runs,
        r.seed
    );
    let _ = writeln!(
        o,
        "\n{:>14}  reached  meas_mean  meas_median  meas_p90  miss_median_m  coverage",
        r.param
    );
    for p in &r.points {
        let s = &p.stats.summary;
        let _ = writeln!(
            o,
            "{:>14}  {:>7}  {:>9.2}  {:>11.1}  {:>8}  {:>13}  {:>7.1}%",
            p.value,
            s.reached,
            s.measurements.mean,
            s.measurements.median,
            s.measurements.p90,
            s.miss_distance
                .median
                .map_or("-".to_string(), |m| format!("{m:.2}")),
            100.0 * s.coverage
        );
    }
    let _ = writeln!(o, "\nwall time {:.2} s", r.wall_time_s);
    o
}

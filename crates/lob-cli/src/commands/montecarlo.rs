//! `lob-cli montecarlo`: many seeded missions; run i uses seed S + i. Runs are spread over
//! `--jobs` rayon threads and collected in seed order, so the result does not depend on
//! `--jobs`. A progress bar with ETA is drawn on a terminal only.

use crate::args::{Format, MonteCarloArgs};
use crate::error::CliError;
use crate::output::{self, ensemble::RunRow};
use crate::resolve;
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use lob_core::sim::montecarlo::{MonteCarlo, MonteCarloStats};
use lob_core::sim::{mission::run_mission, MissionConfig, MissionSummary};
use lob_core::vocabulary::Named;
use rayon::prelude::*;
use serde::Serialize;
use std::io::IsTerminal;
use std::time::Instant;

/// The Monte Carlo result: the scenario, the preset and the first seed, the core's
/// statistics ([`MonteCarloStats`], whose serde form is the JSON shape of SPEC §9:
/// `runs`, `reached`, `measurements`, `miss_distance`, `coverage`, `coverage_ellipse`,
/// `stopped_at_limit`, `zone_entries`, `truth_keep_out_entries`), the wall time and the
/// threads used.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MonteCarloReport {
    /// Scenario name.
    pub scenario: String,
    /// Preset in force.
    pub preset: String,
    /// First seed.
    pub seed: u64,
    /// The statistics, by the core's order-independent aggregator.
    #[serde(flatten)]
    pub summary: MonteCarloStats,
    /// Wall time, s.
    pub wall_time_s: f64,
    /// Threads used.
    pub jobs: usize,
}

/// Summary statistics of finished runs by the core's order-independent aggregator
/// (histogram bins one measurement wide).
pub fn aggregate(summaries: &[MissionSummary]) -> MonteCarloStats {
    let mut mc = MonteCarlo::new(1);
    for s in summaries {
        mc.add(s);
    }
    mc.stats()
}

/// A progress bar on a terminal; hidden otherwise.
pub fn progress(total: u64, label: &str) -> ProgressBar {
    if !std::io::stderr().is_terminal() {
        return ProgressBar::with_draw_target(Some(total), ProgressDrawTarget::hidden());
    }
    let bar = ProgressBar::with_draw_target(Some(total), ProgressDrawTarget::stderr());
    if let Ok(style) = ProgressStyle::with_template(
        "{msg} [{elapsed_precise}] {wide_bar} {pos}/{len} runs (ETA {eta})",
    ) {
        bar.set_style(style);
    }
    bar.set_message(label.to_string());
    bar
}

/// Runs `runs` missions (seeds `seed..seed+runs`) on `jobs` threads, in seed order.
pub fn run_many(
    config: &MissionConfig,
    runs: u32,
    seed: u64,
    jobs: usize,
    bar: &ProgressBar,
) -> Result<Vec<MissionSummary>, CliError> {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(jobs)
        .build()
        .map_err(|e| CliError::Internal(e.to_string()))?;
    let results: Vec<Result<MissionSummary, String>> = pool.install(|| {
        (0..u64::from(runs))
            .into_par_iter()
            .map(|i| {
                let r = run_mission(config, seed.wrapping_add(i), &mut |_| {})
                    .map_err(|e| e.to_string());
                bar.inc(1);
                r
            })
            .collect()
    });
    results
        .into_iter()
        .collect::<Result<Vec<_>, _>>()
        .map_err(CliError::Mission)
}

/// Default worker count: every core; `--jobs` must be in 1..=[`MAX_JOBS`](lob_scenario::limits::MAX_JOBS).
pub fn default_jobs(jobs: Option<usize>) -> Result<usize, CliError> {
    use lob_scenario::limits::MAX_JOBS;
    match jobs {
        Some(0) => Err(CliError::Usage("--jobs must be at least 1".to_string())),
        Some(j) if j > MAX_JOBS => Err(CliError::Limit(format!(
            "--jobs {j} exceeds the limit of {MAX_JOBS} worker threads"
        ))),
        Some(j) => Ok(j),
        None => Ok(std::thread::available_parallelism().map_or(1, |n| n.get().min(MAX_JOBS))),
    }
}

/// Checks a run count against [`MAX_RUNS`](lob_scenario::limits::MAX_RUNS) (and ≥ 1).
pub fn check_runs(runs: u32) -> Result<u32, CliError> {
    use lob_scenario::limits::MAX_RUNS;
    if runs == 0 {
        return Err(CliError::Usage("--runs must be at least 1".to_string()));
    }
    if runs > MAX_RUNS {
        return Err(CliError::Limit(format!(
            "{runs} runs exceed the limit of {MAX_RUNS} Monte Carlo runs"
        )));
    }
    Ok(runs)
}

/// Builds the report of a batch of runs.
pub fn report(
    scenario: &str,
    preset: &str,
    seed: u64,
    jobs: usize,
    summaries: &[MissionSummary],
    wall_time_s: f64,
) -> Result<MonteCarloReport, CliError> {
    Ok(MonteCarloReport {
        scenario: scenario.to_string(),
        preset: preset.to_string(),
        seed,
        summary: aggregate(summaries),
        wall_time_s,
        jobs,
    })
}

/// The command.
/// One row of `runs.csv` per mission (`value`: the swept parameter's value).
pub fn run_rows(summaries: &[MissionSummary], value: Option<f64>) -> Vec<RunRow> {
    summaries
        .iter()
        .map(|s| {
            let ft = s.final_target();
            RunRow {
                value,
                seed: s.seed,
                measurements: s.measurements,
                reached_goal: s.reached_goal,
                stopped_at_limit: s.stopped_at_limit,
                time_s: s.time_s,
                semi_major_m: ft.and_then(|t| t.semi_major_m),
                miss_distance_m: ft.and_then(|t| t.miss_distance_m),
                region_contains_truth: s.targets.iter().all(|t| t.region_contains_truth),
                ellipse_contains_truth: s.targets.iter().all(|t| t.ellipse_contains_truth),
                inconsistent_lobs: s.targets.iter().map(|t| t.inconsistent_lobs).sum(),
                zone_entries: s.zone_entries,
                truth_keep_out_entries: s.truth_keep_out_entries,
            }
        })
        .collect()
}

/// Writes runs.csv, summary.json and histogram.svg into `dir`; prints what it wrote to stderr.
fn write_out(
    dir: &std::path::Path,
    rep: &MonteCarloReport,
    summaries: &[MissionSummary],
    force: bool,
) -> Result<(), CliError> {
    let rows = run_rows(summaries, None);
    let title = format!(
        "{} — {} runs (preset {}), measurements to the goal",
        rep.scenario, rep.summary.runs, rep.preset
    );
    let files = [
        (
            "runs.csv",
            output::ensemble::runs_csv(&rows, None)
                .map_err(|e| CliError::Internal(e.to_string()))?,
        ),
        (
            "summary.json",
            serde_json::to_string_pretty(rep).map_err(|e| CliError::Internal(e.to_string()))?
                + "\n",
        ),
        (
            "histogram.svg",
            output::ensemble::histogram_svg(&title, &rows),
        ),
    ];
    for p in output::write_files(dir, &files, force)? {
        eprintln!("wrote {}", p.display());
    }
    Ok(())
}

pub fn run(a: &MonteCarloArgs) -> Result<(), CliError> {
    let r = resolve::scenario(&a.file, a.sim.preset)?;
    let runs = check_runs(a.runs.unwrap_or(r.scenario.montecarlo_runs))?;
    let seed = a.seed.unwrap_or(r.scenario.montecarlo_seed);
    lob_scenario::limits::last_seed(seed, runs).map_err(CliError::Usage)?;
    let jobs = default_jobs(a.jobs)?;
    let bar = progress(u64::from(runs), &r.scenario.name);
    let start = Instant::now();
    let summaries = run_many(&r.config, runs, seed, jobs, &bar)?;
    bar.finish_and_clear();
    let rep = report(
        &r.scenario.name,
        r.preset.name(),
        seed,
        jobs,
        &summaries,
        start.elapsed().as_secs_f64(),
    )?;
    if let Some(dir) = &a.out {
        write_out(dir, &rep, &summaries, a.force)?;
    }
    match a.sim.format {
        Format::Json => crate::console::outln(
            &serde_json::to_string_pretty(&rep).map_err(|e| CliError::Internal(e.to_string()))?,
        )?,
        Format::Text => crate::console::out_text(&text(&rep))?,
    }
    Ok(())
}

fn opt(v: Option<f64>) -> String {
    v.map_or("-".to_string(), |x| format!("{x:.2}"))
}

/// Text summary.
pub fn text(r: &MonteCarloReport) -> String {
    let mut o = String::new();
    let st = &r.summary;
    use std::fmt::Write;
    let _ = writeln!(
        o,
        "lob-cli montecarlo — scenario {} (preset {}, seeds {}..{}, {} jobs)",
        r.scenario,
        r.preset,
        r.seed,
        r.seed + u64::from(st.runs).saturating_sub(1),
        r.jobs
    );
    let _ = writeln!(
        o,
        "runs {}, reached goal {} ({:.1} %), stopped at a limit {}",
        st.runs,
        st.reached,
        100.0 * f64::from(st.reached) / f64::from(st.runs.max(1)),
        st.stopped_at_limit
    );
    let m = &st.measurements;
    let _ = writeln!(
        o,
        "measurements: median {:.1}, mean {:.2}, min {}, max {}, p90 {}",
        m.median, m.mean, m.min, m.max, m.p90
    );
    let _ = writeln!(
        o,
        "miss distance: median {} m, max {} m",
        opt(st.miss_distance.median),
        opt(st.miss_distance.max)
    );
    let _ = writeln!(
        o,
        "coverage: region {:.1} %, ellipse {:.1} %",
        100.0 * st.coverage,
        100.0 * st.coverage_ellipse
    );
    let _ = writeln!(
        o,
        "zone entries: {} (keep-out of the true target: {} steps in {} of {} runs)",
        st.zone_entries, st.truth_keep_out_entries, st.runs_with_truth_keep_out_entries, st.runs
    );
    let _ = writeln!(o, "wall time {:.2} s", r.wall_time_s);
    let peak = m
        .histogram
        .iter()
        .map(|b| b.count)
        .max()
        .unwrap_or(1)
        .max(1);
    let _ = writeln!(o, "\nmeasurements  runs");
    for b in &m.histogram {
        let bar = "#".repeat(((40 * b.count) / peak).max(1) as usize);
        let _ = writeln!(o, "{:>12}  {:>4}  {bar}", b.low, b.count);
    }
    o
}

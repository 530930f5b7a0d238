//! Monte Carlo statistics over seeds (SPEC §7), independent of the order runs arrive in.
//!
//! Feed [`MissionSummary`]s (or [`RunResult`]s) from any number of workers in any order;
//! [`MonteCarlo::merge`] joins partial aggregates; [`MonteCarlo::stats`] sorts by seed
//! first, so the statistics are the same whatever the order or the parallelism. The serde
//! form of [`MonteCarloStats`] is the JSON shape of `lob-cli montecarlo` (SPEC §9) and of
//! Python's `MonteCarloResult.stats()`: both only add the wall time (and the CLI its
//! scenario, preset, seed and threads).

use alloc::vec::Vec;

use super::config::MissionConfig;
use super::mission::{run_mission, MissionSummary};
use super::SimError;

/// What one run contributes to the statistics.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct RunResult {
    /// The run's seed.
    pub seed: u64,
    /// Measurement epochs flown.
    pub measurements: u32,
    /// Did every target reach ρ_d?
    pub reached_goal: bool,
    /// Miss distance of the final target (largest semi-major), metres.
    pub miss_distance_m: Option<f64>,
    /// Final semi-major of that target, metres.
    pub semi_major_m: Option<f64>,
    /// Does every target's final region contain its truth?
    pub region_contains_truth: bool,
    /// Does every target's final selected ellipse contain its truth?
    pub ellipse_contains_truth: bool,
    /// Zone entries of the run (zones, fence, keep-out circles of the estimates).
    pub zone_entries: u32,
    /// Entries of the run into the keep-out circles around the true targets.
    #[cfg_attr(feature = "serde", serde(default))]
    pub truth_keep_out_entries: u32,
    /// Did the run stop at a limit (measurements, time, a `stop` policy) before the goal?
    #[cfg_attr(feature = "serde", serde(default))]
    pub stopped_at_limit: bool,
}

impl RunResult {
    /// The contribution of a mission summary.
    #[must_use]
    pub fn of(summary: &MissionSummary) -> Self {
        let final_target = summary.final_target();
        RunResult {
            seed: summary.seed,
            measurements: summary.measurements,
            reached_goal: summary.reached_goal,
            miss_distance_m: final_target.and_then(|t| t.miss_distance_m),
            semi_major_m: final_target.and_then(|t| t.semi_major_m),
            region_contains_truth: summary.targets.iter().all(|t| t.region_contains_truth),
            ellipse_contains_truth: summary.targets.iter().all(|t| t.ellipse_contains_truth),
            zone_entries: summary.zone_entries,
            truth_keep_out_entries: summary.truth_keep_out_entries,
            stopped_at_limit: summary.stopped_at_limit,
        }
    }
}

/// Median, mean, extremes, 90th percentile and a histogram of measurements-to-goal.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct MeasurementStats {
    /// Median (mean of the two middle values for an even count).
    pub median: f64,
    /// Mean.
    pub mean: f64,
    /// Smallest.
    pub min: u32,
    /// Largest.
    pub max: u32,
    /// 90th percentile (nearest rank).
    pub p90: u32,
    /// Histogram bins in increasing order.
    pub histogram: Vec<HistogramBin>,
}

/// One histogram bin: runs whose measurement count is in [low, high).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct HistogramBin {
    /// Lower edge (inclusive).
    pub low: u32,
    /// Upper edge (exclusive).
    pub high: u32,
    /// Runs in the bin.
    pub count: u32,
}

/// Median and maximum of the final miss distance over the runs with an estimate, metres
/// (`None` when no run has one).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct MissStats {
    /// Median.
    pub median: Option<f64>,
    /// Maximum.
    pub max: Option<f64>,
}

/// The statistics of a Monte Carlo (SPEC §7, §9), in the order and with the names of
/// `lob-cli montecarlo --format json`.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct MonteCarloStats {
    /// Runs.
    pub runs: u32,
    /// Runs that reached ρ_d for every target.
    pub reached: u32,
    /// Measurements per run (a run that missed the goal counts with what it took).
    pub measurements: MeasurementStats,
    /// Final miss distance of each run's final target ([`crate::track::final_target`]).
    pub miss_distance: MissStats,
    /// Fraction of runs whose final regions all contain their truth.
    pub coverage: f64,
    /// Fraction of runs whose final selected ellipses all contain their truth.
    pub coverage_ellipse: f64,
    /// Runs that stopped at a limit (measurements, time, a `stop` policy).
    #[cfg_attr(feature = "serde", serde(default))]
    pub stopped_at_limit: u32,
    /// Steps over all runs whose flown path entered a no-fly zone, the keep-out circle of
    /// a current estimate, or left the fence.
    pub zone_entries: u32,
    /// Steps over all runs whose flown path entered the keep-out circle around a true
    /// target.
    #[cfg_attr(feature = "serde", serde(default))]
    pub truth_keep_out_entries: u32,
    /// Runs with at least one step entering the keep-out circle around a true target.
    #[cfg_attr(feature = "serde", serde(default))]
    pub runs_with_truth_keep_out_entries: u32,
}

/// An order-independent Monte Carlo aggregate.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct MonteCarlo {
    runs: Vec<RunResult>,
    bin_width: u32,
}

impl MonteCarlo {
    /// An empty aggregate with histogram bins `bin_width` measurements wide (≥ 1).
    #[must_use]
    pub fn new(bin_width: u32) -> Self {
        MonteCarlo {
            runs: Vec::new(),
            bin_width: bin_width.max(1),
        }
    }

    /// Add one mission.
    pub fn add(&mut self, summary: &MissionSummary) {
        self.runs.push(RunResult::of(summary));
    }

    /// Add one run result.
    pub fn add_result(&mut self, result: RunResult) {
        self.runs.push(result);
    }

    /// Join another aggregate (e.g. from another worker).
    pub fn merge(&mut self, other: &MonteCarlo) {
        self.runs.extend_from_slice(&other.runs);
    }

    /// The runs, sorted by seed.
    #[must_use]
    pub fn runs(&self) -> Vec<RunResult> {
        let mut r = self.runs.clone();
        r.sort_by_key(|x| x.seed);
        r
    }

    /// The statistics. Without runs every count and statistic is 0, the histogram empty
    /// and the miss distance `None`.
    #[must_use]
    pub fn stats(&self) -> MonteCarloStats {
        let runs = self.runs();
        let n = runs.len();
        let mut m: Vec<u32> = runs.iter().map(|r| r.measurements).collect();
        m.sort_unstable();
        let count = |f: fn(&RunResult) -> bool| runs.iter().filter(|r| f(r)).count() as u32;
        let fraction = |k: u32| if n == 0 { 0.0 } else { f64::from(k) / n as f64 };
        MonteCarloStats {
            runs: n as u32,
            reached: count(|r| r.reached_goal),
            measurements: measurement_stats(&m, self.bin_width),
            miss_distance: miss_stats(runs.iter().filter_map(|r| r.miss_distance_m).collect()),
            coverage: fraction(count(|r| r.region_contains_truth)),
            coverage_ellipse: fraction(count(|r| r.ellipse_contains_truth)),
            stopped_at_limit: count(|r| r.stopped_at_limit),
            zone_entries: runs.iter().map(|r| r.zone_entries).sum(),
            truth_keep_out_entries: runs.iter().map(|r| r.truth_keep_out_entries).sum(),
            runs_with_truth_keep_out_entries: count(|r| r.truth_keep_out_entries > 0),
        }
    }
}

/// The median of sorted values (the mean of the two middle ones for an even count).
fn median_of_sorted(v: &[f64]) -> f64 {
    let k = v.len();
    if k % 2 == 1 {
        v[k / 2]
    } else {
        0.5 * (v[k / 2 - 1] + v[k / 2])
    }
}

/// The statistics of sorted measurement counts, histogram bins `bin_width` wide.
fn measurement_stats(m: &[u32], bin_width: u32) -> MeasurementStats {
    let n = m.len();
    if n == 0 {
        return MeasurementStats {
            median: 0.0,
            mean: 0.0,
            min: 0,
            max: 0,
            p90: 0,
            histogram: Vec::new(),
        };
    }
    let values: Vec<f64> = m.iter().map(|v| f64::from(*v)).collect();
    let mean = values.iter().sum::<f64>() / n as f64;
    let p90_rank = (9 * n).div_ceil(10).max(1);
    let w = bin_width;
    let mut histogram: Vec<HistogramBin> = Vec::new();
    for v in m {
        let low = v / w * w;
        match histogram.last_mut() {
            Some(b) if b.low == low => b.count += 1,
            _ => histogram.push(HistogramBin {
                low,
                high: low + w,
                count: 1,
            }),
        }
    }
    MeasurementStats {
        median: median_of_sorted(&values),
        mean,
        min: m[0],
        max: m[n - 1],
        p90: m[p90_rank - 1],
        histogram,
    }
}

/// Median and maximum of the miss distances.
fn miss_stats(mut miss: Vec<f64>) -> MissStats {
    miss.sort_by(f64::total_cmp);
    MissStats {
        median: (!miss.is_empty()).then(|| median_of_sorted(&miss)),
        max: miss.last().copied(),
    }
}

/// Run `config` for every seed in `seeds` (sequentially) and aggregate.
pub fn run_monte_carlo(
    config: &MissionConfig,
    seeds: impl IntoIterator<Item = u64>,
    bin_width: u32,
) -> Result<MonteCarlo, SimError> {
    let mut mc = MonteCarlo::new(bin_width);
    for seed in seeds {
        mc.add(&run_mission(config, seed, &mut |_| {})?);
    }
    Ok(mc)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn result(seed: u64, measurements: u32) -> RunResult {
        RunResult {
            seed,
            measurements,
            reached_goal: measurements < 50,
            miss_distance_m: Some(f64::from(measurements) / 10.0),
            semi_major_m: Some(9.0),
            region_contains_truth: true,
            ellipse_contains_truth: seed % 2 == 0,
            zone_entries: 0,
            truth_keep_out_entries: 0,
            stopped_at_limit: measurements >= 50,
        }
    }

    #[test]
    fn statistics_do_not_depend_on_order() {
        let values = [30, 25, 41, 60, 22, 25, 33, 28, 27, 55];
        let mut a = MonteCarlo::new(5);
        for (i, v) in values.iter().enumerate() {
            a.add_result(result(i as u64, *v));
        }
        let mut b = MonteCarlo::new(5);
        let mut c = MonteCarlo::new(5);
        for (i, v) in values.iter().enumerate().rev() {
            if i % 2 == 0 {
                b.add_result(result(i as u64, *v));
            } else {
                c.add_result(result(i as u64, *v));
            }
        }
        b.merge(&c);
        let (sa, sb) = (a.stats(), b.stats());
        assert_eq!(sa, sb);
        assert_eq!(sa.runs, 10);
        assert_eq!(sa.reached, 8);
        assert_eq!(sa.measurements.median, 29.0);
        assert_eq!((sa.measurements.min, sa.measurements.max), (22, 60));
        assert_eq!(sa.measurements.p90, 55);
        assert_eq!(sa.coverage_ellipse, 0.5);
        let total: u32 = sa.measurements.histogram.iter().map(|h| h.count).sum();
        assert_eq!(total, 10);
        assert_eq!(sa.measurements.histogram[0].low, 20);
        assert_eq!(sa.stopped_at_limit, 2);
        assert_eq!(sa.miss_distance.max, Some(6.0));
    }

    #[test]
    fn empty_has_zero_stats() {
        let s = MonteCarlo::new(1).stats();
        assert_eq!((s.runs, s.reached, s.stopped_at_limit), (0, 0, 0));
        assert_eq!(s.measurements.median, 0.0);
        assert!(s.measurements.histogram.is_empty());
        assert_eq!(s.miss_distance, MissStats::default());
        assert_eq!(s.coverage, 0.0);
    }
}

/// The region keep-out (SPEC §5.6a) on seeded runs of the reference scenarios with a
/// keep-out: with bounded noise (uniform on [0°, 1°), inside ε = 3°) the region holds the
/// emitter, so no flown step may enter the keep-out circle around the truth.
#[cfg(test)]
mod region_keep_out_tests {
    use super::*;
    use crate::plan::{KeepOut, Preset};
    use crate::sim::config::NoiseModel;

    fn check(config: &MissionConfig) {
        assert_eq!(config.resolved_planner(None).keep_out, KeepOut::Region);
        let eps = config.sensor.epsilon_deg;
        assert!(matches!(
            config.sensor.noise,
            NoiseModel::Uniform { low_deg, high_deg } if low_deg >= -eps && high_deg <= eps
        ));
        let mc = run_monte_carlo(config, 1..=12, 1).unwrap();
        for r in mc.runs() {
            assert!(r.reached_goal, "seed {}", r.seed);
            assert_eq!(r.truth_keep_out_entries, 0, "seed {}", r.seed);
            assert_eq!(r.zone_entries, 0, "seed {}", r.seed);
        }
    }

    #[test]
    fn no_truth_keep_out_entry_on_nofly() {
        check(&MissionConfig::thesis_nofly(Preset::Default));
    }

    #[test]
    fn no_truth_keep_out_entry_on_obstacles() {
        check(&MissionConfig::thesis_obstacles(Preset::Default));
    }

    /// `wind-nofly` (thesis-nofly in 8 m/s from 225° with a 1 s heading lag): on seeds
    /// 1–3 the wind-aware region orbit reaches the goal with no entry into the keep-out
    /// around the estimate or the truth.
    #[test]
    fn wind_nofly_reaches_the_goal_without_entries() {
        let mut config = MissionConfig::thesis_nofly(Preset::Default);
        config.environment.wind_speed_mps = 8.0;
        config.environment.wind_from_deg = 225.0;
        config.agent.heading_lag_s = 1.0;
        config.stop.max_measurements = 300;
        let mc = run_monte_carlo(&config, 1..=3, 1).unwrap();
        for r in mc.runs() {
            assert!(r.reached_goal, "seed {}", r.seed);
            assert_eq!(r.zone_entries, 0, "seed {}", r.seed);
            assert_eq!(r.truth_keep_out_entries, 0, "seed {}", r.seed);
        }
    }
}

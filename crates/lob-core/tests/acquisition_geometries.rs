//! Acquisition from any start (issue 19, item 5; docs/planner.md, "Acquisition"): from
//! every geometry of the `acquisition` example — seeded random starts 1.5–4 km from the
//! emitter with any heading, and straight at and away from it — the `default` preset
//! reaches the goal on every seed, with the median within R/(V·Δt) + 16 LOBs and the 90th
//! percentile within R/(V·Δt) + 24. The example runs 100 seeds per geometry
//! (`cargo run --release -p lob-core --example acquisition`); this test runs fewer so that
//! it stays quick in a debug build.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)] // test code

#[path = "../examples/acquisition/geometries.rs"]
mod geometries;

use geometries::geometries;
use lob_core::plan::Acquisition;
use lob_core::sim::montecarlo::run_monte_carlo;

/// Seeds per geometry (1..=SEEDS).
const SEEDS: u64 = 30;

#[test]
fn every_start_reaches_the_goal_within_the_bounds() {
    let all = geometries();
    assert!(all.len() >= 20, "{} geometries", all.len());
    let mut failures = Vec::new();
    for g in &all {
        let mc = run_monte_carlo(&g.config(Acquisition::CrossBearing), 1..=SEEDS, 5).unwrap();
        let s = mc.stats();
        let (median_bound, p90_bound) = g.bounds();
        if u64::from(s.reached) != SEEDS
            || s.measurements.median > median_bound
            || f64::from(s.measurements.p90) > p90_bound
        {
            failures.push(format!(
                "{} from ({:.0}, {:.0}) heading {}° ({:.0}° off the bearing): reached {}/{SEEDS}, median {} (≤ {median_bound:.1}), p90 {} (≤ {p90_bound:.1})",
                g.name, g.start.x, g.start.y, g.heading_deg, g.off_bearing_deg(), s.reached, s.measurements.median, s.measurements.p90
            ));
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn holding_the_heading_away_from_the_emitter_does_not_bound() {
    // The case: holding, the vehicle flies on away from the emitter and needs many
    // times the bound; building baseline it meets the bound.
    let g = geometries()[0];
    assert_eq!(g.name, "issue-away");
    let (median_bound, _) = g.bounds();
    let median = |a| {
        run_monte_carlo(&g.config(a), 1..=5, 5)
            .unwrap()
            .stats()
            .measurements
            .median
    };
    let (cross, hold) = (median(Acquisition::CrossBearing), median(Acquisition::Hold));
    assert!(cross <= median_bound, "{cross}");
    assert!(hold > 2.0 * median_bound, "{hold}");
}

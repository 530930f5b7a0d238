//! Acquisition from any start (issue 19, item 5; docs/planner.md, "Acquisition"): for each
//! geometry of [`geometries::geometries`], the measurements-to-goal over seeds 1..=RUNS of
//! `thesis-single` (`default` preset, Gaussian σ = 1°) from that start, with the `default`
//! preset's cross-bearing acquisition and, beside it, holding the heading (the thesis's
//! acquire phase), and the bounds R/(V·Δt) + 16 (median) and + 24 (90th percentile).
//!
//! ```text
//! cargo run --release -p lob-core --example acquisition -- [RUNS]
//! ```
//! RUNS defaults to 100.

mod geometries;

use geometries::{geometries, Geometry};
use lob_core::plan::Acquisition;
use lob_core::sim::montecarlo::run_monte_carlo;

/// Median, 90th percentile and runs that reached the goal, over seeds 1..=runs.
fn measure(
    g: &Geometry,
    acquisition: Acquisition,
    runs: u64,
) -> Result<(f64, u32, u32), Box<dyn std::error::Error>> {
    let mc = run_monte_carlo(&g.config(acquisition), 1..=runs, 5)?;
    let s = mc.stats();
    Ok((s.measurements.median, s.measurements.p90, s.reached as u32))
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let runs: u64 = match std::env::args().nth(1) {
        None => 100,
        Some(a) => a
            .parse()
            .map_err(|e| format!("RUNS: {a:?} is not a count: {e}"))?,
    };
    println!(
        "| geometry | start (m) | heading | off bearing | R (m) | bound median / p90 | cross-bearing median / p90 / reached | hold median / p90 / reached |"
    );
    println!("|---|---|---|---|---|---|---|---|");
    let (mut worst_median, mut worst_p90) = (f64::NEG_INFINITY, f64::NEG_INFINITY);
    let mut all_reached = true;
    for g in geometries() {
        let (bm, bp) = g.bounds();
        let (m, p, r) = measure(&g, Acquisition::CrossBearing, runs)?;
        let (hm, hp, hr) = measure(&g, Acquisition::Hold, runs)?;
        worst_median = worst_median.max(m - bm);
        worst_p90 = worst_p90.max(f64::from(p) - bp);
        all_reached &= u64::from(r) == runs;
        println!(
            "| {} | ({:.0}, {:.0}) | {:.0}° | {:.0}° | {:.0} | {bm:.1} / {bp:.1} | {m} / {p} / {r} | {hm} / {hp} / {hr} |",
            g.name,
            g.start.x,
            g.start.y,
            g.heading_deg,
            g.off_bearing_deg(),
            g.range_m(),
        );
    }
    println!(
        "\ncross-bearing, worst margin to the bounds (LOBs, ≤ 0 meets them): median {worst_median:+.1}, p90 {worst_p90:+.1}; every run reached the goal: {all_reached}"
    );
    Ok(())
}

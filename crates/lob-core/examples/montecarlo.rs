//! Monte Carlo over seeds for the reference scenarios (SPEC §8), built in Rust.
//!
//! ```text
//! cargo run --release -p lob-core --example montecarlo -- SCENARIO PRESET RUNS
//! ```
//! SCENARIO: `single`, `sample`, `multi`, `nofly`, `obstacles`, or `paths` (Table 2: prints
//! the final semi-major of the straight, circle and spiral paths); PRESET: `thesis` or
//! `default`.

use lob_core::plan::{BaselinePath, Preset};
use lob_core::sim::montecarlo::run_monte_carlo;
use lob_core::sim::{run_mission, MissionConfig};
use std::time::Instant;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().collect();
    let name = args.get(1).map_or("single", String::as_str);
    let preset = match args.get(2).map_or("default", String::as_str) {
        "thesis" => Preset::Thesis,
        _ => Preset::Default,
    };
    let runs: u64 = args.get(3).and_then(|s| s.parse().ok()).unwrap_or(100);
    let config = match name {
        "single" => MissionConfig::thesis_single(preset),
        "sample" => MissionConfig::thesis_sample(preset),
        "multi" => MissionConfig::thesis_multi(preset),
        "nofly" => MissionConfig::thesis_nofly(preset),
        "obstacles" => MissionConfig::thesis_obstacles(preset),
        "paths" => {
            for (label, path) in [
                ("straight", BaselinePath::Straight),
                ("circle", BaselinePath::Circle { center: None }),
                (
                    "spiral",
                    BaselinePath::Spiral {
                        center: None,
                        shrink_per_turn_m: 200.0,
                    },
                ),
            ] {
                let s = run_mission(&MissionConfig::paths(path), 0, &mut |_| {})?;
                let t = s.final_target().ok_or("no target")?;
                println!(
                    "{label}: {} LOBs, final semi-major {:.3} m (vertex)",
                    s.measurements,
                    t.semi_major_m.unwrap_or(f64::NAN)
                );
            }
            return Ok(());
        }
        other => return Err(format!("unknown scenario {other}").into()),
    };
    let t0 = Instant::now();
    let mc = run_monte_carlo(&config, 0..runs, 5)?;
    let wall = t0.elapsed().as_secs_f64();
    let s = mc.stats();
    let miss = (
        s.miss_distance.median.unwrap_or(f64::NAN),
        s.miss_distance.max.unwrap_or(f64::NAN),
    );
    println!(
        "{name} {preset:?}: runs {} reached {} | measurements median {} mean {:.2} min {} max {} p90 {} | miss median {:.2} max {:.2} m | coverage region {:.2} ellipse {:.2} | zone entries {} | {wall:.3} s",
        s.runs,
        s.reached,
        s.measurements.median,
        s.measurements.mean,
        s.measurements.min,
        s.measurements.max,
        s.measurements.p90,
        miss.0,
        miss.1,
        s.coverage,
        s.coverage_ellipse,
        s.zone_entries,
    );
    Ok(())
}

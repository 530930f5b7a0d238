//! Prints the fixed-seed golden values used by `crates/lob-core/tests/golden_missions.rs`.
//!
//! `cargo run --release -p lob-core --example golden_values`

use lob_core::plan::Preset;
use lob_core::sim::{run_mission, MissionConfig};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    for preset in [Preset::Thesis, Preset::Default] {
        for (name, c) in [
            ("single", MissionConfig::thesis_single(preset)),
            ("sample", MissionConfig::thesis_sample(preset)),
            ("multi", MissionConfig::thesis_multi(preset)),
            ("nofly", MissionConfig::thesis_nofly(preset)),
            ("obstacles", MissionConfig::thesis_obstacles(preset)),
        ] {
            for seed in [0u64, 1] {
                let s = run_mission(&c, seed, &mut |_| {})?;
                println!(
                    "{name} {preset:?} seed {seed}: measurements {} reached {} zone entries {} unsafe {} per target {:?}",
                    s.measurements,
                    s.reached_goal,
                    s.zone_entries,
                    s.unsafe_turns,
                    s.targets.iter().map(|t| t.reached_at_measurement).collect::<Vec<_>>()
                );
            }
        }
    }
    Ok(())
}

//! Prints the fixed-seed golden values used by `crates/lob-core/tests/golden_missions.rs`,
//! or with `--hash SEEDS` a fingerprint of every decision.
//!
//! `cargo run --release -p lob-core --example golden_values`
//!
//! `cargo run --release -p lob-core --example golden_values -- --hash 50`: for each reference
//! scenario and preset, the steps and measurements of seeds 0–49 and an FNV-1a hash of every
//! step's position and heading bits. A change meant to leave the planner's decisions as they
//! are (a speed-up) must leave every line as it was.

use lob_core::plan::Preset;
use lob_core::sim::{run_mission, MissionConfig};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let hash_seeds = match args.as_slice() {
        [] => None,
        [flag, seeds] if flag == "--hash" => Some(
            seeds
                .parse::<u64>()
                .map_err(|e| format!("--hash SEEDS: {seeds:?} is not a count: {e}"))?,
        ),
        _ => return Err("usage: golden_values [--hash SEEDS]".into()),
    };
    for preset in [Preset::Thesis, Preset::Default] {
        for (name, c) in [
            ("single", MissionConfig::thesis_single(preset)),
            ("sample", MissionConfig::thesis_sample(preset)),
            ("multi", MissionConfig::thesis_multi(preset)),
            ("nofly", MissionConfig::thesis_nofly(preset)),
            ("obstacles", MissionConfig::thesis_obstacles(preset)),
        ] {
            if let Some(seeds) = hash_seeds {
                let (mut hash, mut steps, mut measurements) =
                    (0xcbf2_9ce4_8422_2325_u64, 0u64, 0u64);
                for seed in 0..seeds {
                    let s = run_mission(&c, seed, &mut |r| {
                        for v in [r.position.x, r.position.y, r.heading_deg] {
                            hash = (hash ^ v.to_bits()).wrapping_mul(0x0100_0000_01b3);
                        }
                        steps += 1;
                    })?;
                    measurements += u64::from(s.measurements);
                }
                println!(
                    "{name} {preset:?}: steps {steps} measurements {measurements} hash {hash:016x}"
                );
                continue;
            }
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

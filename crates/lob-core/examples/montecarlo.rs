//! Monte Carlo over seeds for the reference scenarios (SPEC §8), built in Rust.
//!
//! `cargo run --release -p lob-core --example montecarlo -- SCENARIO PRESET RUNS`
//! with SCENARIO one of `single`, `sample`, `multi`, `nofly`, `obstacles`, and PRESET
//! `thesis` or `default`.

use lob_core::frame::Point;
use lob_core::plan::Preset;
use lob_core::sim::config::{CircleZone, TargetConfig};
use lob_core::sim::{run_mission, MissionConfig};
use std::time::Instant;

fn scenario(name: &str, preset: Preset) -> MissionConfig {
    let mut c = MissionConfig::thesis_single(preset);
    match name {
        "single" => {}
        "sample" => {
            c.agent.start = Point::new(-1000.0, -1000.0);
            c.agent.second_fix = Some(Point::new(-840.0, -1000.0));
            c.stop.goal_semi_major_m = 5.0;
        }
        "multi" => {
            let _ = c.targets.push(TargetConfig {
                position: Point::new(0.0, 2000.0),
            });
        }
        "nofly" => c.planner.keep_out_radius_m = Some(300.0),
        "obstacles" => {
            c.planner.keep_out_radius_m = Some(300.0);
            for (x, y, r) in [
                (0.0, -2000.0, 300.0),
                (1000.0, -1000.0, 500.0),
                (700.0, -200.0, 200.0),
            ] {
                let _ = c.planner.obstacles.push(CircleZone {
                    center: Point::new(x, y),
                    radius_m: r,
                });
            }
        }
        other => panic!("unknown scenario {other}"),
    }
    c
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let name = args.get(1).map_or("single", String::as_str);
    let preset = match args.get(2).map_or("default", String::as_str) {
        "thesis" => Preset::Thesis,
        _ => Preset::Default,
    };
    let runs: u64 = args.get(3).and_then(|s| s.parse().ok()).unwrap_or(100);
    let config = scenario(name, preset);
    let t0 = Instant::now();
    let mut meas = Vec::new();
    let mut miss = Vec::new();
    let (mut reached, mut entries, mut unsafe_turns, mut covered) = (0, 0, 0, 0);
    for seed in 0..runs {
        let s = run_mission(&config, seed, &mut |_| {}).expect("mission");
        meas.push(f64::from(s.measurements));
        if s.reached_goal {
            reached += 1;
        }
        entries += s.zone_entries;
        unsafe_turns += s.unsafe_turns;
        for t in &s.targets {
            if let Some(m) = t.ellipse_center.map(|c| c.norm()) {
                miss.push(m);
            }
            if t.region_contains_truth {
                covered += 1;
            }
        }
    }
    let wall = t0.elapsed().as_secs_f64();
    let med = |v: &mut Vec<f64>| {
        v.sort_by(f64::total_cmp);
        let n = v.len();
        if n % 2 == 1 {
            v[n / 2]
        } else {
            0.5 * (v[n / 2 - 1] + v[n / 2])
        }
    };
    let m_med = med(&mut meas);
    let miss_med = med(&mut miss);
    println!(
        "{name} {preset:?}: runs {runs} reached {reached} measurements median {m_med} min {} max {} mean {:.2} | miss median {miss_med:.2} max {:.2} | zone entries {entries} unsafe turns {unsafe_turns} | region covers truth {covered} | {wall:.3} s",
        meas[0],
        meas[meas.len() - 1],
        meas.iter().sum::<f64>() / meas.len() as f64,
        miss.last().copied().unwrap_or(f64::NAN),
    );
}

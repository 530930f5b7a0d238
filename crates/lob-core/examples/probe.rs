//! probe
use lob_core::frame::Point;
use lob_core::plan::Preset;
use lob_core::sim::config::TargetConfig;
use lob_core::sim::{run_mission, MissionConfig};
fn main() {
    let a: Vec<String> = std::env::args().collect();
    let mut c = MissionConfig::thesis_single(Preset::Default);
    if a[1] == "multi" {
        let _ = c.targets.push(TargetConfig {
            position: Point::new(0.0, 2000.0),
        });
    }
    if a[1] == "nofly" {
        c.planner.keep_out_radius_m = Some(300.0);
    }
    c.planner.horizon = Some(a[2].parse().unwrap());
    c.planner.lookahead_levels = Some(a[3].parse().unwrap());
    c.planner.samples = Some(a[4].parse().unwrap());
    c.planner.lookahead_budget = Some(100000);
    let n: u64 = a.get(5).map_or(40, |s| s.parse().unwrap());
    let mut m = Vec::new();
    let mut reached = 0;
    let t = std::time::Instant::now();
    for seed in 0..n {
        let s = run_mission(&c, seed, &mut |_| {}).unwrap();
        m.push(s.measurements);
        if s.reached_goal {
            reached += 1;
        }
    }
    m.sort();
    println!(
        "{:?}: median {} max {} reached {reached} {:.2}s",
        &a[1..5],
        (m[(n / 2 - 1) as usize] + m[(n / 2) as usize]) as f64 / 2.0,
        m[m.len() - 1],
        t.elapsed().as_secs_f64()
    );
}

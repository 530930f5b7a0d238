//! The wind table of docs/planner.md ("Wind"): for thesis-single in each wind of
//! `scenarios/wind-*.toml`, the fewest LOBs any planner can reach the goal in, the
//! issue's target, and the `default` preset's measurements with `wind = "estimated"` and
//! `"ignored"` over seeds 1–100 (the runs of `lob-cli montecarlo … --runs 100 --seed 1
//! --preset default`).
//!
//! `cargo run --release -q -p lob-core --example wind_bound`
//!
//! The bound: the goal (semi-major ≤ ρ_d) needs a LOB whose wedge is no wider than the
//! goal, taken within r = ρ_d / sin ε of the emitter (191 m for ρ_d = 10 m, ε = 3°). After
//! T seconds the vehicle can be anywhere in the disk of radius V·T around start + w·T and
//! nowhere else, so the first LOB within r is taken at the earliest at 1 + ⌈T_r/Δt⌉
//! (`plan::wind::fewest_lobs_to_reach`; the turn-rate limit and the acquisition are
//! ignored, so no planner does better). The turn-aware column adds the turn from the
//! start heading: the fastest of the paths that turn at the full rate and then fly
//! straight (the shape of the time-optimal path to a far point, in the air frame), each
//! turn from −180° to +180° in 0.1° steps.

use lob_core::frame::Point;
use lob_core::plan::wind::{earliest_arrival_s, fewest_lobs_to_reach, wind_from_report};
use lob_core::plan::{Preset, WindMode};
use lob_core::sim::montecarlo::{run_monte_carlo, MonteCarloStats};
use lob_core::sim::MissionConfig;

/// Seeds 1–100, the CLI's `--runs 100 --seed 1`.
fn stats(c: &MissionConfig) -> Result<MonteCarloStats, Box<dyn std::error::Error>> {
    Ok(run_monte_carlo(c, 1..=100, 1)?.stats())
}

fn cell(s: &MonteCarloStats) -> String {
    format!(
        "{} ({}) {}/{}",
        s.measurements.median, s.measurements.p90, s.reached, s.runs
    )
}

/// The earliest time the turn-then-straight paths of `c` in the wind `w` come within
/// `radius` of `target` (the arc is far from the target: only the straight leg can reach it).
fn turn_then_straight_s(c: &MissionConfig, target: Point, w: Point, radius: f64) -> Option<f64> {
    let (v, omega) = (c.agent.speed_mps, c.agent.max_turn_rate_deg_s.to_radians());
    let psi0 = c.agent.initial_heading_deg.to_radians();
    let mut best: Option<f64> = None;
    for k in -1800..=1800 {
        let turn = f64::from(k).to_radians() / 10.0;
        let t_arc = turn.abs() / omega;
        let psi = psi0 + turn;
        // The arc in the air frame (radius V/ω, turning the way of `turn`) plus the drift.
        let air = if turn == 0.0 {
            Point::zeros()
        } else {
            let r = v / omega * turn.signum();
            Point::new(psi.sin() - psi0.sin(), psi0.cos() - psi.cos()) * r
        };
        let p = c.agent.start + air + w * t_arc - target;
        let g = Point::new(psi.cos(), psi.sin()) * v + w;
        // |p + g·s| = radius, the first s ≥ 0.
        let (a, b, cc) = (
            g.norm_squared(),
            p.dot(&g),
            p.norm_squared() - radius * radius,
        );
        let disc = b * b - a * cc;
        if a == 0.0 || disc < 0.0 {
            continue;
        }
        let s = (-b - disc.sqrt()) / a;
        if s >= 0.0 && best.is_none_or(|t| t_arc + s < t) {
            best = Some(t_arc + s);
        }
    }
    best
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let still = MissionConfig::thesis_single(Preset::Default);
    let target = still
        .targets
        .first()
        .ok_or("thesis-single has a target")?
        .position;
    let offset = target - still.agent.start;
    let (v, dt) = (still.agent.speed_mps, still.agent.dt_s);
    let radius = still.stop.goal_semi_major_m / still.sensor.epsilon_deg.to_radians().sin();
    let reference = stats(&still)?.measurements.median;
    println!(
        "thesis-single: {:.0} m to the emitter, V {v} m/s, dt {dt} s, a LOB within r = {radius:.1} m",
        offset.norm()
    );
    println!(
        "wind              arrive_s  bound  turn-aware  target  estimated median (p90) reached  ignored"
    );
    for (speed, factor) in [(0.0, 1.0), (5.0, 1.2), (8.0, 1.4)] {
        for (from, name) in [
            (0.0, "north"),
            (90.0, "east"),
            (180.0, "south"),
            (270.0, "west"),
        ] {
            if speed == 0.0 && from != 0.0 {
                continue;
            }
            let w = wind_from_report(speed, from);
            let t = earliest_arrival_s(offset, v, w, radius).ok_or("reachable")?;
            let bound = fewest_lobs_to_reach(offset, v, w, radius, dt).ok_or("reachable")?;
            let turning = turn_then_straight_s(&still, target, w, radius).ok_or("reachable")?;
            let turning = 1 + (turning / dt).ceil() as u32;
            let mut c = still.clone();
            c.environment.wind_speed_mps = speed;
            c.environment.wind_from_deg = from;
            c.planner.wind = WindMode::Estimated;
            let estimated = stats(&c)?;
            c.planner.wind = WindMode::Ignored;
            let ignored = stats(&c)?;
            let label = if speed == 0.0 {
                "still air".to_string()
            } else {
                format!("{speed:.0} m/s from {name}")
            };
            println!(
                "{label:<18}{t:>8.1}  {bound:>5}  {turning:>10}  {:>6.0}  {:<31}{}",
                factor * reference,
                cell(&estimated),
                cell(&ignored)
            );
        }
    }
    Ok(())
}

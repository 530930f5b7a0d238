//! The host side of the firmware check.
//!
//! ```text
//! lob-firmware-host print            the step lines of every mission, as the firmware prints them
//! lob-firmware-host compare LOG      compare the firmware's output (QEMU) with the host run and
//!                                    with the simulator (`sim::run_mission`); print the budget
//! ```
//!
//! Built with `--features host` (lob-core with `std`: the platform's float library, where the
//! firmware uses the `libm` crate). `compare` exits 1 when a line differs beyond the
//! tolerance, the LOB counts differ, or the firmware did not finish.

use std::collections::BTreeMap;
use std::process::ExitCode;

use lob_core::sim::run_mission;
use lob_firmware::onboard_loop::{fly, scenario, Event, Final, NoCounter, Step};
use lob_firmware::report::{FinalLine, StepLine};
use lob_firmware::{Mission, MISSIONS, SEED};

/// Relative tolerance of a float compared between the firmware and the host.
const REL_TOL: f64 = 1e-9;
/// Absolute tolerance (metres or degrees) for values near zero.
const ABS_TOL: f64 = 1e-9;

/// The clock the budget is projected to (an STM32F4-class Cortex-M4F), Hz.
const PROJECTED_HZ: f64 = 168e6;
/// The measurement interval Δt of the mission, s.
const INTERVAL_S: f64 = 10.0;

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    match args
        .iter()
        .map(String::as_str)
        .collect::<Vec<_>>()
        .as_slice()
    {
        ["print"] => match host_lines() {
            Ok(lines) => {
                for l in lines {
                    println!("{l}");
                }
                ExitCode::SUCCESS
            }
            Err(e) => {
                eprintln!("error: {e}");
                ExitCode::FAILURE
            }
        },
        ["compare", log] => match std::fs::read_to_string(log) {
            Ok(text) => compare(&text),
            Err(e) => {
                eprintln!("error: cannot read the firmware log {log}: {e}");
                ExitCode::FAILURE
            }
        },
        _ => {
            eprintln!("usage: lob-firmware-host print | compare FIRMWARE_LOG");
            ExitCode::from(2)
        }
    }
}

/// One mission on the host: its steps and end.
fn host_mission(mission: Mission) -> Result<(Vec<Step>, Final), String> {
    let mut steps = Vec::new();
    let end = fly(mission, SEED, &mut NoCounter, &mut |e| {
        if let Event::Lob { step, .. } = e {
            steps.push(*step);
        }
    })
    .map_err(|e| format!("mission {}: {e}", mission.name))?;
    Ok((steps, end))
}

/// The STEP and FINAL lines of every mission on the host.
fn host_lines() -> Result<Vec<String>, String> {
    let mut lines = Vec::new();
    for mission in MISSIONS {
        let (steps, end) = host_mission(mission)?;
        for s in &steps {
            lines.push(StepLine { mission, step: s }.to_string());
        }
        lines.push(FinalLine { mission, end: &end }.to_string());
    }
    Ok(lines)
}

/// A line `KIND key=value …` as its kind and fields.
fn parse(line: &str) -> Option<(&str, BTreeMap<&str, &str>)> {
    let mut words = line.split_whitespace();
    let kind = words.next()?;
    let fields = words.filter_map(|w| w.split_once('=')).collect();
    Some((kind, fields))
}

/// The largest difference seen in one field, and where.
#[derive(Default)]
struct Worst {
    abs: f64,
    rel: f64,
    at: String,
}

/// Compare two lines field by field: numbers within the tolerance, everything else equal.
/// Records the worst differences; returns the failures.
fn compare_line(fw: &str, host: &str, worst: &mut BTreeMap<String, Worst>) -> Vec<String> {
    let (Some((kf, ff)), Some((kh, fh))) = (parse(fw), parse(host)) else {
        return vec![format!("unparsable line: {fw:?} / {host:?}")];
    };
    if kf != kh || ff.keys().ne(fh.keys()) {
        return vec![format!(
            "different lines:\n  firmware: {fw}\n  host:     {host}"
        )];
    }
    let mut failures = Vec::new();
    for (key, a) in &ff {
        let b = fh[key];
        match (a.parse::<f64>(), b.parse::<f64>()) {
            (Ok(x), Ok(y)) if a.contains('.') || b.contains('.') || a.contains('e') => {
                let abs = (x - y).abs();
                let rel = abs / x.abs().max(y.abs()).max(f64::MIN_POSITIVE);
                let w = worst.entry(format!("{kf}.{key}")).or_default();
                if abs > w.abs {
                    *w = Worst {
                        abs,
                        rel,
                        at: format!(
                            "{} lob={}",
                            ff.get("mission").unwrap_or(&"?"),
                            ff.get("lob").unwrap_or(&"-")
                        ),
                    };
                }
                if abs > ABS_TOL && rel > REL_TOL {
                    failures.push(format!(
                        "{key}: firmware {a} vs host {b} (|Δ| = {abs:.3e}, relative {rel:.3e})\n  firmware: {fw}\n  host:     {host}"
                    ));
                }
            }
            _ if a != &b => failures.push(format!(
                "{key}: firmware {a} vs host {b}\n  firmware: {fw}\n  host:     {host}"
            )),
            _ => {}
        }
    }
    failures
}

/// The simulator's own run of the same mission agrees with the onboard loop on the host.
fn check_against_simulator(mission: Mission, steps: &[Step], end: &Final) -> Vec<String> {
    let mut records = Vec::new();
    let summary = match run_mission(&scenario(mission), SEED, &mut |r| records.push(*r)) {
        Ok(s) => s,
        Err(e) => return vec![format!("run_mission: {e}")],
    };
    let name = mission.name;
    let mut failures = Vec::new();
    if records.len() != steps.len() || summary.lobs != end.lobs {
        failures.push(format!(
            "{name}: the simulator took {} LOBs, the onboard loop {}",
            records.len(),
            steps.len()
        ));
    }
    let same = |a: f64, b: f64| (a - b).abs() <= ABS_TOL.max(REL_TOL * a.abs().max(b.abs()));
    for (r, s) in records.iter().zip(steps) {
        let ok = same(r.position.x, s.position.x)
            && same(r.position.y, s.position.y)
            && same(r.heading_deg, s.heading_deg)
            && r.semi_major_m.is_some() == s.semi_major_m.is_some()
            && r.semi_major_m
                .zip(s.semi_major_m)
                .is_none_or(|(a, b)| same(a, b))
            && r.estimate.is_some() == s.estimate.is_some()
            && r.estimate
                .zip(s.estimate)
                .is_none_or(|(a, b)| same(a.x, b.x) && same(a.y, b.y));
        if !ok {
            failures.push(format!(
                "{name} lob {}: simulator {:?} vs onboard {:?}",
                s.index, r, s
            ));
            break;
        }
    }
    failures
}

/// Median and maximum of a list of counts.
fn median_max(v: &mut [u64]) -> (u64, u64) {
    v.sort_unstable();
    match v.len() {
        0 => (0, 0),
        n if n % 2 == 1 => (v[n / 2], v[n - 1]),
        n => ((v[n / 2 - 1] + v[n / 2]) / 2, v[n - 1]),
    }
}

/// Print the budget measured by the firmware (COST, STACK, RAM lines) as a Markdown table.
fn print_budget(fw_lines: &[&str]) {
    // Per mission: update and plan counts, and the largest update + plan of one LOB.
    let mut rows: BTreeMap<&str, (Vec<u64>, Vec<u64>, u64)> = BTreeMap::new();
    let mut stack: BTreeMap<String, String> = BTreeMap::new();
    let mut static_bytes = String::from("?");
    for line in fw_lines {
        let Some((kind, f)) = parse(line) else {
            continue;
        };
        match kind {
            "COST" => {
                let Some(mission) = f.get("mission").copied() else {
                    continue;
                };
                let e = rows.entry(mission).or_default();
                let u: u64 = f
                    .get("update_instr")
                    .and_then(|v| v.parse().ok())
                    .unwrap_or(0);
                let p: Option<u64> = f.get("plan_instr").and_then(|v| v.parse().ok());
                e.0.push(u);
                e.1.extend(p);
                e.2 = e.2.max(u + p.unwrap_or(0));
            }
            "STACK" => {
                if let (Some(p), Some(b)) = (f.get("mission"), f.get("peak_bytes")) {
                    stack.insert((*p).to_string(), (*b).to_string());
                }
            }
            "RAM" => {
                if let Some(b) = f.get("static_bytes") {
                    static_bytes = (*b).to_string();
                }
            }
            _ => {}
        }
    }
    let ms = |instr: u64| instr as f64 / PROJECTED_HZ * 1e3;
    println!("\nbudget (instructions counted by QEMU -icount; projection at 168 MHz, 1 instruction per cycle):\n");
    println!("| mission | LOB updates | update median / max (instr) | plan steps | plan median / max (instr) | worst LOB update + plan at 168 MHz | share of Δt = 10 s | peak stack (B) | static RAM (B) |");
    println!("|---|---|---|---|---|---|---|---|---|");
    for (mission, (mut upd, mut plan, step_max)) in rows {
        let (nu, np) = (upd.len(), plan.len());
        let (um, ux) = median_max(&mut upd);
        let (pm, px) = median_max(&mut plan);
        let worst = ms(step_max);
        println!(
            "| {mission} | {nu} | {um} / {ux} | {np} | {pm} / {px} | {worst:.1} ms | {:.2} % | {} | {static_bytes} |",
            worst / (INTERVAL_S * 1e3) * 100.0,
            stack.get(mission).map_or("?", String::as_str),
        );
    }
}

/// Compare the firmware's log with the host and print the result and the budget.
fn compare(text: &str) -> ExitCode {
    let fw_lines: Vec<&str> = text.lines().map(str::trim_end).collect();
    let mut failures = Vec::new();
    if !fw_lines.contains(&"END ok") {
        failures.push("the firmware did not end with `END ok`".to_string());
        for l in fw_lines.iter().filter(|l| l.starts_with("END")) {
            failures.push(format!("firmware: {l}"));
        }
    }
    let mut worst = BTreeMap::new();
    for mission in MISSIONS {
        let name = mission.name;
        let (steps, end) = match host_mission(mission) {
            Ok(m) => m,
            Err(e) => {
                failures.push(e);
                continue;
            }
        };
        failures.extend(check_against_simulator(mission, &steps, &end));
        let mut host: Vec<String> = steps
            .iter()
            .map(|s| StepLine { mission, step: s }.to_string())
            .collect();
        host.push(FinalLine { mission, end: &end }.to_string());
        let tag = format!("mission={name} ");
        let fw: Vec<&str> = fw_lines
            .iter()
            .copied()
            .filter(|l| (l.starts_with("STEP ") || l.starts_with("FINAL ")) && l.contains(&tag))
            .collect();
        let fw_lobs = fw.iter().filter(|l| l.starts_with("STEP ")).count();
        println!(
            "{name}: firmware {fw_lobs} LOBs, host {} LOBs, simulator checked",
            steps.len()
        );
        if fw.len() != host.len() {
            failures.push(format!(
                "{name}: the firmware printed {fw_lobs} LOBs, the host {}",
                steps.len()
            ));
        }
        for (a, b) in fw.iter().zip(&host) {
            failures.extend(compare_line(a, b, &mut worst));
        }
    }
    println!("\nlargest firmware-vs-host differences (tolerance: |Δ| ≤ {ABS_TOL:e} or relative ≤ {REL_TOL:e}):");
    for (field, w) in &worst {
        println!(
            "  {field:<22} |Δ| = {:.3e}  relative {:.3e}  at {}",
            w.abs, w.rel, w.at
        );
    }
    print_budget(&fw_lines);
    if failures.is_empty() {
        println!("\nfirmware == host: every step within the tolerance");
        ExitCode::SUCCESS
    } else {
        // The first differences say what went wrong; once a mission diverges every later
        // line differs.
        const SHOWN: usize = 12;
        for f in failures.iter().take(SHOWN) {
            eprintln!("MISMATCH {f}");
        }
        if failures.len() > SHOWN {
            eprintln!("… and {} more", failures.len() - SHOWN);
        }
        eprintln!("{} mismatches", failures.len());
        ExitCode::FAILURE
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_float_beyond_the_tolerance_fails_and_one_within_passes() {
        let host = "STEP mission=thesis preset=thesis lob=3 x=100.0 y=-5.0 status=refining";
        let mut worst = BTreeMap::new();
        let near =
            "STEP mission=thesis preset=thesis lob=3 x=100.00000000001 y=-5.0 status=refining";
        assert!(compare_line(near, host, &mut worst).is_empty());
        let far = "STEP mission=thesis preset=thesis lob=3 x=100.001 y=-5.0 status=refining";
        assert_eq!(compare_line(far, host, &mut worst).len(), 1);
        assert!(worst["STEP.x"].abs > 1e-4);
    }

    #[test]
    fn a_different_status_or_missing_value_fails() {
        let host = "STEP mission=thesis preset=thesis lob=3 x=1.0 est_x=2.0 status=refining";
        let mut worst = BTreeMap::new();
        let status = "STEP mission=thesis preset=thesis lob=3 x=1.0 est_x=2.0 status=done";
        assert_eq!(compare_line(status, host, &mut worst).len(), 1);
        let missing = "STEP mission=thesis preset=thesis lob=3 x=1.0 est_x=- status=refining";
        assert_eq!(compare_line(missing, host, &mut worst).len(), 1);
        let other_field = "STEP mission=thesis preset=thesis lob=3 x=1.0 est_y=2.0 status=refining";
        assert_eq!(compare_line(other_field, host, &mut worst).len(), 1);
    }

    #[test]
    fn a_log_without_end_ok_fails() {
        assert_eq!(
            compare("STEP mission=thesis preset=thesis lob=0\n"),
            ExitCode::FAILURE
        );
    }

    #[test]
    fn median_and_max_of_counts() {
        assert_eq!(median_max(&mut [5, 1, 3]), (3, 5));
        assert_eq!(median_max(&mut [4, 1, 3, 2]), (2, 4));
        assert_eq!(median_max(&mut []), (0, 0));
    }

    #[test]
    fn the_onboard_loop_flies_the_simulators_mission_on_the_host() {
        for mission in MISSIONS {
            let (steps, end) = host_mission(mission).expect("mission");
            assert!(end.reached_goal);
            assert!(check_against_simulator(mission, &steps, &end).is_empty());
        }
    }
}

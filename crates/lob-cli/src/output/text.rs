//! Human-readable text: a summary and a table.

use super::model::RunReport;
use std::fmt::Write;

fn opt(v: Option<f64>, prec: usize) -> String {
    v.map_or("-".to_string(), |x| format!("{x:.prec$}"))
}

/// The text summary and LOB table of a mission.
pub fn run(r: &RunReport) -> String {
    let mut o = String::new();
    let _ = writeln!(
        o,
        "lob-cli run — scenario {} (seed {}, preset {})",
        r.scenario, r.seed, r.preset
    );
    let _ = writeln!(
        o,
        "goal {}: {} measurements ({} LOBs), {:.0} s of flight; goal semi-major {} m",
        if r.reached_goal {
            "REACHED"
        } else {
            "NOT reached"
        },
        r.measurements,
        r.lobs,
        r.time_s,
        r.goal_semi_major_m
    );
    let f = &r.final_;
    let _ = writeln!(
        o,
        "final: estimate {} ; semi-major {} m ; miss distance {} m",
        f.estimate
            .map_or("-".to_string(), |e| format!("({:.1}, {:.1}) m", e[0], e[1])),
        opt(f.semi_major, 2),
        opt(f.miss_distance, 2)
    );
    if let Some(ll) = f.estimate_latlon {
        let _ = writeln!(
            o,
            "       estimate {:.7}°, {:.7}°{}",
            ll[0],
            ll[1],
            if r.origin.is_default {
                " (default origin)"
            } else {
                ""
            }
        );
    }
    if r.targets.len() > 1 {
        let _ = writeln!(
            o,
            "\ntarget  name        LOBs  reached  at   semi-major_m  miss_m   estimate"
        );
        for t in &r.targets {
            let _ = writeln!(
                o,
                "{:<7} {:<10} {:>5}  {:<7} {:>4}  {:>12}  {:>7}  {}",
                t.target + 1,
                t.name,
                t.measurements,
                if t.reached_goal { "yes" } else { "no" },
                t.reached_at_measurement
                    .map_or("-".to_string(), |m| m.to_string()),
                opt(t.semi_major, 2),
                opt(t.miss_distance, 2),
                t.estimate
                    .map_or("-".to_string(), |e| format!("({:.1}, {:.1})", e[0], e[1]))
            );
        }
    }
    if r.zone_entries > 0 || r.unsafe_turns > 0 || r.truth_keep_out_entries > 0 {
        let _ = writeln!(
            o,
            "zone entries: {}, keep-out entries around the true target: {}, unsafe turns: {}",
            r.zone_entries, r.truth_keep_out_entries, r.unsafe_turns
        );
    }
    for w in &r.warnings {
        let _ = writeln!(o, "warning: {w}");
    }
    let _ = writeln!(o, "\n  LOB  meas  tgt       x_m       y_m  heading°  bearing°  semi-major_m    miss_m  status");
    for s in &r.steps {
        let _ = writeln!(
            o,
            "{:>5} {:>5} {:>4} {:>9.1} {:>9.1} {:>9.2} {:>9.2} {:>13} {:>9}  {}{}",
            s.index,
            s.measurement,
            s.target + 1,
            s.position[0],
            s.position[1],
            s.heading,
            s.bearing,
            opt(s.semi_major, 2),
            opt(s.miss_distance, 2),
            s.status,
            if s.warnings.is_empty() {
                String::new()
            } else {
                format!(" [{}]", s.warnings.join(", "))
            }
        );
    }
    o
}

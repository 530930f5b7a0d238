//! Every shipped scenario resolves; every documented error says what and where.
#![allow(clippy::expect_used, clippy::unwrap_used, clippy::panic)]

use lob_scenario::{parse_str, NoiseModel, PathKind, ProblemKind, SweepParam, Zone};
use std::path::PathBuf;

fn scenarios_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../scenarios")
}

const MINIMAL: &str = "[agent]\nstart = [-2000.0, -2000.0]\n[[targets]]\nxy = [0.0, 0.0]\n";

fn err(text: &str) -> lob_scenario::ScenarioError {
    parse_str("t.toml", text).expect_err("should fail")
}

#[test]
fn every_reference_scenario_resolves() {
    for name in [
        "thesis-single",
        "thesis-sample",
        "thesis-multi",
        "thesis-nofly",
        "thesis-obstacles",
        "paths-straight",
        "paths-circle",
        "paths-spiral",
        "sweep-goal",
        "sweep-epsilon",
    ] {
        let path = scenarios_dir().join(format!("{name}.toml"));
        let s = lob_scenario::load(&path).unwrap_or_else(|e| panic!("{name}: {e}"));
        assert_eq!(s.name, name);
    }
}

#[test]
fn reference_values_are_the_spec_values() {
    let s = lob_scenario::load(&scenarios_dir().join("thesis-obstacles.toml")).unwrap();
    assert_eq!(s.agent.start, [-2000.0, -2000.0]);
    assert_eq!(s.planner.keep_out_radius_m, 300.0);
    let radii: Vec<f64> = s
        .zones
        .iter()
        .map(|z| match z {
            Zone::Circle { radius_m, .. } => *radius_m,
            Zone::Polygon { .. } => 0.0,
        })
        .collect();
    assert_eq!(radii, vec![300.0, 500.0, 200.0]);
    let s = lob_scenario::load(&scenarios_dir().join("thesis-sample.toml")).unwrap();
    assert_eq!(s.agent.second_fix, Some([-840.0, -1000.0]));
    assert_eq!(s.goal.semi_major_m, 5.0);
    let s = lob_scenario::load(&scenarios_dir().join("paths-circle.toml")).unwrap();
    assert!(
        matches!(s.planner.path, PathKind::Circle { center: Some([x, y]), radius_m: Some(r) } if x == 0.0 && y == 0.0 && r == 200.0)
    );
    assert_eq!(s.sensor.noise, NoiseModel::None);
    let s = lob_scenario::load(&scenarios_dir().join("sweep-goal.toml")).unwrap();
    let sw = s.sweep.unwrap();
    assert_eq!(sw.param, SweepParam::GoalSemiMajorM);
    assert_eq!(sw.values().unwrap().len(), 11);
    assert_eq!(sw.values().unwrap().last().copied(), Some(210.0));
}

#[test]
fn thesis_single_warns_about_the_loop_limit() {
    let s = lob_scenario::load(&scenarios_dir().join("thesis-single.toml")).unwrap();
    assert!(
        (s.loop_limit_m() - 16.0).abs() < 0.1,
        "{}",
        s.loop_limit_m()
    );
    assert!(s.has_warning(lob_scenario::WarningKind::BelowLoopLimit));
    assert!(s.warnings.iter().any(|w| w.message.contains("loop limit")));
}

#[test]
fn minimal_file_takes_the_documented_defaults() {
    let s = parse_str("m.toml", MINIMAL).unwrap();
    assert_eq!(s.name, "m");
    assert_eq!(s.sensor.epsilon_deg, lob_scenario::defaults::EPSILON_DEG);
    assert_eq!(
        s.goal.semi_major_m,
        lob_scenario::defaults::GOAL_SEMI_MAJOR_M
    );
    assert_eq!(s.targets[0].name, "T1");
}

#[test]
fn unknown_key_names_line_and_column() {
    let e = err("[agent]\nstart = [0.0, 1.0]\n  sped_mps = 3.0\n[[targets]]\nxy = [5.0, 5.0]\n");
    let p = &e.problems()[0];
    assert_eq!(p.kind, ProblemKind::UnknownKey);
    assert_eq!((p.line, p.column), (3, 3));
    assert!(
        p.message.contains("unknown field `sped_mps`"),
        "{}",
        p.message
    );
    assert!(e.to_string().starts_with("t.toml:3:3: unknown field"));
}

#[test]
fn wrong_type_names_the_value() {
    let e =
        err("[agent]\nstart = [0.0, 1.0]\nspeed_mps = \"fast\"\n[[targets]]\nxy = [5.0, 5.0]\n");
    let p = &e.problems()[0];
    assert_eq!(p.kind, ProblemKind::Type);
    assert_eq!(p.line, 3);
    assert!(p.message.contains("invalid type"), "{}", p.message);
    assert_eq!(p.snippet, "\"fast\"");
}

#[test]
fn syntax_error_is_located() {
    let e = err("[agent\nstart = 1\n");
    let p = &e.problems()[0];
    assert_eq!(p.kind, ProblemKind::Syntax);
    assert_eq!(p.line, 1);
}

#[test]
fn epsilon_out_of_range() {
    let e = err(&format!("{MINIMAL}[sensor]\nepsilon_deg = 95.0\n"));
    let p = &e.problems()[0];
    assert_eq!(p.kind, ProblemKind::Semantic);
    assert_eq!((p.line, p.column), (6, 15));
    assert!(p.message.contains("0 < ε < 90"), "{}", p.message);
    assert_eq!(p.snippet, "95.0");
}

#[test]
fn all_semantic_problems_are_reported_in_file_order() {
    let text =
        "[agent]\nstart = [0.0, 0.0]\nspeed_mps = 0.0\ndt_s = -1.0\n[[targets]]\nxy = [0.0, 0.0]\n";
    let e = err(text);
    let msgs: Vec<_> = e
        .problems()
        .iter()
        .map(|p| (p.line, p.message.clone()))
        .collect();
    assert_eq!(msgs.len(), 3, "{msgs:?}");
    assert_eq!(msgs[0].0, 2);
    assert!(msgs[0].1.contains("on top of target"));
    assert!(msgs[1].1.contains("speed_mps"));
    assert!(msgs[2].1.contains("dt_s"));
}

#[test]
fn lat_lon_out_of_range_and_missing_origin() {
    let e = err("[origin]\nlat_deg = 95.0\nlon_deg = 8.0\n[agent]\nstart = [0.0, 1.0]\n[[targets]]\nxy = [5.0, 5.0]\n");
    assert!(e.problems()[0]
        .message
        .contains("latitude 95 is out of range"));
    let e = err("[agent]\nstart_latlon = [47.0, 8.0]\n[[targets]]\nxy = [5.0, 5.0]\n");
    assert!(e.problems()[0].message.contains("no `[origin]`"));
}

#[test]
fn lat_lon_positions_resolve_through_the_origin() {
    let s = parse_str(
        "g.toml",
        "[origin]\nlat_deg = 47.0\nlon_deg = 8.0\n[agent]\nstart_latlon = [47.0, 7.99]\n[[targets]]\nlatlon = [47.009, 8.0]\n",
    )
    .unwrap();
    assert!(
        (s.agent.start[0] + 760.0).abs() < 5.0,
        "{:?}",
        s.agent.start
    );
    assert!((s.targets[0].position[1] - 1000.0).abs() < 3.0);
}

#[test]
fn duplicate_fix_and_duplicate_target() {
    let e = err("[agent]\nstart = [0.0, 1.0]\nsecond_fix = [0.0, 1.0]\n[[targets]]\nxy = [5.0, 5.0]\n[[targets]]\nxy = [5.0, 5.0]\n");
    let msgs: Vec<_> = e.problems().iter().map(|p| p.message.clone()).collect();
    assert!(msgs.iter().any(|m| m.contains("duplicate fix")), "{msgs:?}");
    assert!(
        msgs.iter().any(|m| m.contains("same position as target 1")),
        "{msgs:?}"
    );
}

#[test]
fn noise_keys_must_fit_the_kind() {
    let e = err(&format!(
        "{MINIMAL}[sensor]\nnoise = {{ kind = \"gaussian\", low_deg = 1.0 }}\n"
    ));
    let msgs: Vec<_> = e.problems().iter().map(|p| p.message.clone()).collect();
    assert!(
        msgs.iter().any(|m| m.contains("`low_deg` does not apply")),
        "{msgs:?}"
    );
    assert!(
        msgs.iter().any(|m| m.contains("needs `sigma_deg`")),
        "{msgs:?}"
    );
}

#[test]
fn unknown_choice_lists_the_options() {
    let e = err(&format!("{MINIMAL}[planner]\npreset = \"best\"\n"));
    assert!(e.problems()[0].message.contains("`thesis`, `default`"));
}

#[test]
fn start_inside_a_zone_is_rejected() {
    let e = err(&format!(
        "{MINIMAL}[[zones]]\ncenter = [-2000.0, -1900.0]\nradius_m = 200.0\n"
    ));
    assert!(e.problems()[0].message.contains("inside this no-fly zone"));
}

#[test]
fn sweep_values_are_checked() {
    let e = err(&format!(
        "{MINIMAL}[sweep]\nparam = \"epsilon_deg\"\nfrom = 10.0\nto = 100.0\nstep = 10.0\n"
    ));
    assert!(
        e.problems()[0].message.contains("sweep value 90"),
        "{}",
        e.problems()[0].message
    );
    let e = err(&format!(
        "{MINIMAL}[sweep]\nparam = \"colour\"\nfrom = 1.0\nto = 2.0\nstep = 1.0\n"
    ));
    assert!(e.problems()[0].message.contains("goal_semi_major_m"));
}

#[test]
fn polygons_are_stored_counter_clockwise() {
    let s = parse_str(
        "p.toml",
        &format!("{MINIMAL}[[zones]]\nvertices = [[100.0, 100.0], [100.0, 200.0], [200.0, 200.0], [200.0, 100.0]]\n"),
    )
    .unwrap();
    let Zone::Polygon { vertices, .. } = &s.zones[0] else {
        panic!()
    };
    let a2: f64 = (0..4)
        .map(|i| {
            let (a, b) = (vertices[i], vertices[(i + 1) % 4]);
            a[0] * b[1] - b[0] * a[1]
        })
        .sum();
    assert!(a2 > 0.0);
}

#[test]
fn the_format_document_states_every_default() {
    use lob_scenario::defaults as d;
    let doc = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../docs/scenario-format.md"
    ))
    .unwrap();
    let floats = [
        ("speed_mps", d::SPEED_MPS),
        ("dt_s", d::DT_S),
        ("max_turn_rate_deg_s", d::MAX_TURN_RATE_DEG_S),
        ("heading_deg", d::HEADING_DEG),
        ("altitude_m", d::ALTITUDE_M),
        ("epsilon_deg", d::EPSILON_DEG),
        ("bias_deg", d::BIAS_DEG),
        ("outlier_rate", d::OUTLIER_RATE),
        ("outlier_magnitude_deg", d::OUTLIER_MAGNITUDE_DEG),
        ("keep_out_radius_m", d::KEEP_OUT_RADIUS_M),
        ("pass_by_m", d::PASS_BY_M),
        ("keep_out_margin_m", d::KEEP_OUT_MARGIN_M),
        ("keep_out_margin_k", d::KEEP_OUT_MARGIN_K),
        ("keep_out_margin_min_m", d::KEEP_OUT_MARGIN_MIN_M),
        ("semi_major_m", d::GOAL_SEMI_MAJOR_M),
        ("half_side_m", d::SEARCH_HALF_SIDE_M),
        ("inflate_factor", d::INFLATE_FACTOR),
        ("inflate_max_deg", d::INFLATE_MAX_DEG),
    ];
    for (key, value) in floats {
        let row = doc
            .lines()
            .find(|l| l.starts_with(&format!("| `{key}`")))
            .unwrap_or_else(|| panic!("no row for {key}"));
        assert!(
            row.contains(&format!("`{value:?}`")),
            "{key}: {row} should state {value:?}"
        );
    }
    for (key, value) in [
        ("motion", d::MOTION),
        ("preset", d::PRESET),
        ("path", d::PATH),
        ("strategy", d::STRATEGY),
        ("policy", d::INTEGRITY_POLICY),
        ("ellipse", d::GOAL_ELLIPSE),
    ] {
        assert!(
            doc.lines().any(|l| l.starts_with(&format!("| `{key}`"))
                && l.contains(&format!("| `\"{value}\"` |"))),
            "{key} default {value}"
        );
    }
    for (key, value) in [
        ("max_measurements", d::MAX_MEASUREMENTS),
        ("runs", d::MONTECARLO_RUNS),
        ("max_drops", d::INTEGRITY_MAX_DROPS),
    ] {
        let row = doc
            .lines()
            .find(|l| l.starts_with(&format!("| `{key}`")))
            .unwrap();
        assert!(row.contains(&format!("`{value}`")), "{row}");
    }
    assert!(doc.contains(&format!(
        "`{{ kind = \"{}\", low_deg = {:?}, high_deg = {:?} }}`",
        d::NOISE_KIND,
        d::NOISE_LOW_DEG,
        d::NOISE_HIGH_DEG
    )));
    assert!(doc.contains(&format!("`k = {:?}`", d::NOISE_TRUNCATION_K)));
    assert!(doc.contains(
        &format!(
            "({:?}°, {:?}°)",
            d::DEFAULT_ORIGIN_LAT_DEG,
            d::DEFAULT_ORIGIN_LON_DEG
        )
        .replace(".0°", "°")
    ));
    assert!(doc.contains(&format!("**{} m**", d::MIN_TARGET_DISTANCE_M)));
    assert!(doc.contains(&format!("| `seed` | integer ≥ 0 | `{}`", d::SEED)));
}

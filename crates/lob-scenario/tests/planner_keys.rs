//! The `[planner]` keys of the estimator, the guidance and the keep-out margin: a file with
//! them resolves to the expected core `PlannerSettings`, `--preset` drops them, and every bad
//! value or combination is an error naming the key and its line and column.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic, missing_docs)]

use lob_core::estimate::Estimator;
use lob_core::plan::{Guidance, KeepOutMargin, PlannerSettings, Preset};
use lob_scenario::{parse_str, ProblemKind, ScenarioError};

/// Lines 1–5; `[planner]` is line 5, so its first key is on line 6.
const BASE: &str = "[agent]\nstart = [-2000.0, -2000.0]\n[[targets]]\nxy = [0.0, 0.0]\n[planner]\n";

fn settings(planner: &str) -> PlannerSettings {
    let s = parse_str("keys.toml", &format!("{BASE}{planner}")).unwrap_or_else(|e| panic!("{e:?}"));
    s.mission_config(None).unwrap().resolved_planner(None)
}

/// The single problem of `planner` (after `BASE`): (line, column, message, help).
fn problem(planner: &str) -> (usize, usize, String, Option<String>) {
    match parse_str("bad.toml", &format!("{BASE}{planner}")) {
        Ok(_) => panic!("accepted:\n{planner}"),
        Err(ScenarioError::Invalid { problems, .. }) => {
            assert_eq!(problems.len(), 1, "{problems:#?}");
            let p = &problems[0];
            (p.line, p.column, p.message.clone(), p.help.clone())
        }
        Err(e) => panic!("not a located error: {e}"),
    }
}

#[test]
fn keys_override_the_preset_field_by_field() {
    let mut expected = PlannerSettings::lob_default();
    expected.keep_out_margin = KeepOutMargin::Uncertainty {
        factor: 2.0,
        min_m: 0.5,
    };
    assert_eq!(
        settings("preset = \"default\"\nkeep_out_margin_k = 2.0\n"),
        expected
    );

    let mut expected = PlannerSettings::thesis();
    expected.estimator = Estimator::Stansfield;
    expected.guidance = Guidance::StandOff { pass_by_m: 60.0 };
    expected.keep_out_margin = KeepOutMargin::Uncertainty {
        factor: 1.0,
        min_m: 0.25,
    };
    assert_eq!(
        settings(
            "preset = \"thesis\"\nestimator = \"stansfield\"\nguidance = \"stand_off\"\npass_by_m = 60.0\n\
             keep_out_margin = \"uncertainty\"\nkeep_out_margin_k = 1.0\nkeep_out_margin_min_m = 0.25\n"
        ),
        expected
    );

    let mut expected = PlannerSettings::lob_default();
    expected.estimator = Estimator::Ple;
    expected.guidance = Guidance::Optimize;
    expected.keep_out_margin = KeepOutMargin::Fixed { margin_m: 3.0 };
    assert_eq!(
        settings(
            "estimator = \"ple\"\nguidance = \"optimize\"\nkeep_out_margin = \"fixed\"\nkeep_out_margin_m = 3.0\n"
        ),
        expected
    );
}

#[test]
fn a_kind_without_its_parameters_takes_the_preset_or_default_values() {
    // The thesis preset optimizes with a fixed margin: stand-off and uncertainty take the
    // `default` preset's parameters.
    let s = settings(
        "preset = \"thesis\"\nguidance = \"stand_off\"\nkeep_out_margin = \"uncertainty\"\n",
    );
    assert_eq!(s.guidance, PlannerSettings::lob_default().guidance);
    assert_eq!(
        s.keep_out_margin,
        PlannerSettings::lob_default().keep_out_margin
    );
    let s = settings("keep_out_margin = \"fixed\"\n");
    assert_eq!(s.keep_out_margin, PlannerSettings::thesis().keep_out_margin);
    // Stating the preset's own values changes nothing.
    let s = settings("guidance = \"stand_off\"\npass_by_m = 80.0\nkeep_out_margin_min_m = 0.5\n");
    assert_eq!(s, PlannerSettings::lob_default());
    // The estimator also decides the estimate the tracks report.
    let c = parse_str("keys.toml", &format!("{BASE}estimator = \"ml\"\n"))
        .unwrap()
        .mission_config(None)
        .unwrap();
    assert_eq!(c.track_config().estimator, Estimator::Ml);
}

#[test]
fn a_forced_preset_drops_the_keys() {
    let s = parse_str(
        "keys.toml",
        &format!(
            "{BASE}preset = \"default\"\nestimator = \"ml\"\nguidance = \"optimize\"\nkeep_out_margin = \"fixed\"\n"
        ),
    )
    .unwrap();
    assert_ne!(
        s.mission_config(None).unwrap().resolved_planner(None),
        PlannerSettings::lob_default()
    );
    for preset in [Preset::Default, Preset::Thesis] {
        let c = s.mission_config(Some(preset)).unwrap();
        assert_eq!(c.resolved_planner(None), preset.settings());
    }
}

#[test]
fn out_of_range_values_name_the_key_and_where() {
    let cases: [(&str, usize, usize, &str); 8] = [
        (
            "keep_out_margin_k = -1.0\n",
            6,
            21,
            "`keep_out_margin_k` = -1 is out of range: must be finite and ≥ 0",
        ),
        (
            "keep_out_margin_k = nan\n",
            6,
            21,
            "`keep_out_margin_k` = NaN is out of range: must be finite and ≥ 0",
        ),
        (
            "keep_out_margin_k = inf\n",
            6,
            21,
            "`keep_out_margin_k` = inf is out of range: must be finite and ≥ 0",
        ),
        (
            "keep_out_margin_min_m = -0.5\n",
            6,
            25,
            "`keep_out_margin_min_m` = -0.5 is out of range: must be finite and ≥ 0",
        ),
        (
            "keep_out_margin = \"fixed\"\nkeep_out_margin_m = -5.0\n",
            7,
            21,
            "`keep_out_margin_m` = -5 is out of range: must be finite and ≥ 0",
        ),
        (
            "pass_by_m = 0.0\n",
            6,
            13,
            "`pass_by_m` = 0 is out of range: must be finite and > 0",
        ),
        (
            "pass_by_m = -80.0\n",
            6,
            13,
            "`pass_by_m` = -80 is out of range: must be finite and > 0",
        ),
        (
            "pass_by_m = inf\n",
            6,
            13,
            "`pass_by_m` = inf is out of range: must be finite and > 0",
        ),
    ];
    for (planner, line, column, message) in cases {
        let (l, c, m, _) = problem(planner);
        assert_eq!((l, c, m.as_str()), (line, column, message), "{planner}");
    }
}

#[test]
fn a_parameter_of_another_kind_is_an_error() {
    let (l, c, m, _) = problem("keep_out_margin = \"uncertainty\"\nkeep_out_margin_m = 5.0\n");
    assert_eq!((l, c), (7, 21));
    assert_eq!(
        m,
        "`keep_out_margin_m` applies only to `keep_out_margin = \"fixed\"`, not to `keep_out_margin = \"uncertainty\"`"
    );
    let (l, c, m, _) = problem("keep_out_margin = \"fixed\"\nkeep_out_margin_k = 2.0\n");
    assert_eq!((l, c), (7, 21));
    assert!(
        m.starts_with("`keep_out_margin_k` applies only to `keep_out_margin = \"uncertainty\"`"),
        "{m}"
    );
    let (l, c, m, _) = problem("keep_out_margin = \"fixed\"\nkeep_out_margin_min_m = 1.0\n");
    assert_eq!((l, c), (7, 25));
    assert!(
        m.starts_with("`keep_out_margin_min_m` applies only to"),
        "{m}"
    );
    let (l, c, m, _) = problem("guidance = \"optimize\"\npass_by_m = 80.0\n");
    assert_eq!((l, c), (7, 13));
    assert_eq!(
        m,
        "`pass_by_m` applies only to `guidance = \"stand_off\"`, not to `guidance = \"optimize\"`"
    );
    // Without the kind key, the preset's kind decides, and the help says what to set.
    let (l, c, m, help) = problem("preset = \"thesis\"\nkeep_out_margin_k = 2.0\n");
    assert_eq!((l, c), (7, 21));
    assert_eq!(
        m,
        "`keep_out_margin_k` applies only to `keep_out_margin = \"uncertainty\"`; the `thesis` preset's keep_out_margin is \"fixed\""
    );
    assert!(help
        .unwrap()
        .starts_with("set `keep_out_margin = \"uncertainty\"`"),);
    let (l, c, m, _) = problem("preset = \"thesis\"\npass_by_m = 80.0\n");
    assert_eq!((l, c), (7, 13));
    assert!(
        m.contains("the `thesis` preset's guidance is \"optimize\""),
        "{m}"
    );
    let (l, c, m, _) = problem("keep_out_margin_m = 5.0\n");
    assert_eq!((l, c), (6, 21));
    assert!(
        m.contains("the `default` preset's keep_out_margin is \"uncertainty\""),
        "{m}"
    );
}

#[test]
fn unknown_names_list_the_core_names() {
    let (l, c, m, _) = problem("estimator = \"median\"\n");
    assert_eq!((l, c), (6, 13));
    assert_eq!(
        m,
        "`estimator` = \"median\" is not one of `ple`, `bias_compensated_ple`, `ml`, `huber`, `andrews`, `stansfield`"
    );
    let (l, c, m, _) = problem("guidance = \"orbit\"\n");
    assert_eq!((l, c), (6, 12));
    assert_eq!(
        m,
        "`guidance` = \"orbit\" is not one of `optimize`, `stand_off`"
    );
    let (l, c, m, _) = problem("keep_out_margin = \"auto\"\nkeep_out_margin_k = 2.0\n");
    assert_eq!((l, c), (6, 19));
    assert_eq!(
        m,
        "`keep_out_margin` = \"auto\" is not one of `fixed`, `uncertainty`"
    );
}

#[test]
fn misspelt_keys_and_wrong_types_are_located() {
    match parse_str("bad.toml", &format!("{BASE}keep_out_margin_kk = 2.0\n")) {
        Err(ScenarioError::Invalid { problems, .. }) => {
            let p = &problems[0];
            assert_eq!((p.kind, p.line, p.column), (ProblemKind::UnknownKey, 6, 1));
            assert!(
                p.help
                    .as_deref()
                    .unwrap()
                    .starts_with("did you mean `keep_out_margin_k`?"),
                "{p:?}"
            );
        }
        other => panic!("{other:?}"),
    }
    match parse_str("bad.toml", &format!("{BASE}pass_by_m = \"far\"\n")) {
        Err(ScenarioError::Invalid { problems, .. }) => {
            let p = &problems[0];
            assert_eq!((p.kind, p.line), (ProblemKind::Type, 6));
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn every_bad_parameter_of_a_setting_is_reported() {
    let text = format!(
        "{BASE}keep_out_margin_k = -2.0\nkeep_out_margin_m = 3.0\nkeep_out_margin_min_m = inf\npass_by_m = 0.0\n"
    );
    match parse_str("bad.toml", &text) {
        Err(ScenarioError::Invalid { problems, .. }) => {
            let found: Vec<(usize, &str)> = problems
                .iter()
                .map(|p| (p.line, p.message.split(' ').next().unwrap()))
                .collect();
            assert_eq!(
                found,
                [
                    (6, "`keep_out_margin_k`"),
                    (7, "`keep_out_margin_m`"),
                    (8, "`keep_out_margin_min_m`"),
                    (9, "`pass_by_m`"),
                ],
                "{problems:#?}"
            );
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn an_unknown_preset_is_the_only_problem() {
    let (l, _, m, _) = problem("preset = \"fast\"\nkeep_out_margin_m = 3.0\n");
    assert_eq!(l, 6);
    assert!(m.starts_with("`preset` = \"fast\" is not one of"), "{m}");
}

/// `keep_out_m`, the old name of `keep_out_radius_m`, reads the same value with a
/// deprecation warning naming file:line:column and the new key; both at once is an error.
#[test]
fn the_old_keep_out_key_reads_with_a_located_deprecation() {
    use lob_scenario::WarningKind;
    let new = parse_str("new.toml", &format!("{BASE}keep_out_radius_m = 300.0\n")).unwrap();
    let old = parse_str("old.toml", &format!("{BASE}keep_out_m = 300.0\n")).unwrap();
    assert_eq!(new.planner.keep_out_radius_m, 300.0);
    assert_eq!(old.planner, new.planner);
    assert!(new
        .warnings
        .iter()
        .all(|w| !matches!(w.kind, WarningKind::DeprecatedKey { .. })));
    let w: Vec<_> = old
        .warnings
        .iter()
        .filter(|w| matches!(w.kind, WarningKind::DeprecatedKey { .. }))
        .collect();
    assert_eq!(w.len(), 1, "{:?}", old.warnings);
    assert_eq!(
        w[0].kind,
        WarningKind::DeprecatedKey {
            old: "keep_out_m",
            new: "keep_out_radius_m"
        }
    );
    assert_eq!(
        w[0].message,
        "old.toml:6:14: `keep_out_m` is deprecated: write `keep_out_radius_m` (the same meaning)"
    );
    let (l, c, m, help) = problem("keep_out_radius_m = 300.0\nkeep_out_m = 300.0\n");
    assert_eq!((l, c), (7, 14));
    assert!(m.contains("both give the keep-out radius"), "{m}");
    assert!(help.unwrap().contains("keep only `keep_out_radius_m`"));
}

/// A sweep of `keep_out_m` is a sweep of `keep_out_radius_m`, with the same warning; the
/// warning outlives the edit of each swept value.
#[test]
fn a_sweep_of_the_old_keep_out_name_reads_with_a_deprecation() {
    use lob_scenario::{SweepParam, WarningKind};
    let s = parse_str(
        "sweep.toml",
        &format!("{BASE}[sweep]\nparam = \"keep_out_m\"\nfrom = 0.0\nto = 100.0\nstep = 50.0\n"),
    )
    .unwrap();
    let sweep = s.sweep.as_ref().unwrap();
    assert_eq!(sweep.param, SweepParam::KeepOutRadiusM);
    let deprecated = |s: &lob_scenario::Scenario| {
        s.warnings
            .iter()
            .filter(|w| matches!(w.kind, WarningKind::DeprecatedKey { .. }))
            .map(|w| w.message.clone())
            .collect::<Vec<_>>()
    };
    assert_eq!(
        deprecated(&s),
        ["sweep.toml:7:9: `keep_out_m` is deprecated: write `keep_out_radius_m` (the same meaning)"]
    );
    let edited = s.with_param(sweep.param, 50.0).unwrap();
    assert_eq!(edited.planner.keep_out_radius_m, 50.0);
    assert_eq!(deprecated(&edited), deprecated(&s));
}

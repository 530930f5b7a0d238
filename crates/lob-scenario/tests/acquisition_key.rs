//! `[planner] acquisition`: how the planner flies before a target is acquired (SPEC §5.1,
//! `lob_core::plan::acquisition`). The core's names resolve to the core's enum and override
//! the preset, `--preset` drops the key, the file form writes it back, and a name the core
//! does not know is an error at its line and column that lists the names it knows.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic, missing_docs)]

use lob_core::plan::{Acquisition, PlannerSettings, Preset};
use lob_core::vocabulary::Named;
use lob_scenario::{parse_str, ScenarioError};

/// Lines 1–5; `[planner]` is line 5, so its first key is on line 6.
const BASE: &str = "[agent]\nstart = [-2000.0, -2000.0]\n[[targets]]\nxy = [0.0, 0.0]\n[planner]\n";

fn scenario(planner: &str) -> lob_scenario::Scenario {
    parse_str("acquisition.toml", &format!("{BASE}{planner}")).unwrap_or_else(|e| panic!("{e:?}"))
}

fn acquisition(planner: &str) -> Acquisition {
    scenario(planner)
        .mission_config(None)
        .unwrap()
        .resolved_planner(None)
        .acquisition
}

#[test]
fn the_core_names_override_the_preset() {
    // The presets differ, so each override is visible.
    assert_eq!(
        PlannerSettings::lob_default().acquisition,
        Acquisition::CrossBearing
    );
    assert_eq!(PlannerSettings::thesis().acquisition, Acquisition::Hold);
    assert_eq!(acquisition(""), Acquisition::CrossBearing);
    assert_eq!(acquisition("preset = \"thesis\"\n"), Acquisition::Hold);
    assert_eq!(acquisition("acquisition = \"hold\"\n"), Acquisition::Hold);
    assert_eq!(
        acquisition("preset = \"thesis\"\nacquisition = \"cross_bearing\"\n"),
        Acquisition::CrossBearing
    );
    // Only the acquisition changes.
    let mut expected = PlannerSettings::lob_default();
    expected.acquisition = Acquisition::Hold;
    assert_eq!(
        scenario("acquisition = \"hold\"\n")
            .mission_config(None)
            .unwrap()
            .resolved_planner(None),
        expected
    );
    // Every core name is accepted as written.
    for a in Acquisition::ALL {
        assert_eq!(
            acquisition(&format!("acquisition = \"{}\"\n", a.name())),
            *a
        );
    }
}

#[test]
fn a_forced_preset_drops_the_key_and_the_file_form_keeps_it() {
    let s = scenario("preset = \"default\"\nacquisition = \"hold\"\n");
    assert_eq!(s.planner.acquisition, Some(Acquisition::Hold));
    for preset in [Preset::Default, Preset::Thesis] {
        let c = s.mission_config(Some(preset)).unwrap();
        assert_eq!(c.resolved_planner(None), preset.settings());
    }
    // Written as its file and read again, the key is still there.
    let again = s.checked().unwrap();
    assert_eq!(again.planner.acquisition, Some(Acquisition::Hold));
    assert_eq!(again, s);
    assert_eq!(scenario("").planner.acquisition, None);
}

#[test]
fn an_unknown_name_is_an_error_at_its_line_and_column() {
    let planner = "preset = \"default\"\nacquisition = \"circle\"\n";
    match parse_str("bad.toml", &format!("{BASE}{planner}")) {
        Ok(_) => panic!("accepted:\n{planner}"),
        Err(e @ ScenarioError::Invalid { .. }) => {
            assert!(e.to_string().starts_with("bad.toml:7:15:"), "{e}");
            let ScenarioError::Invalid { problems, .. } = e else {
                unreachable!()
            };
            assert_eq!(problems.len(), 1, "{problems:#?}");
            let p = &problems[0];
            assert_eq!((p.line, p.column), (7, 15), "{p:?}");
            assert!(p.message.contains("acquisition"), "{}", p.message);
            assert!(p.message.contains("circle"), "{}", p.message);
            for a in Acquisition::ALL {
                assert!(p.message.contains(a.name()), "{}", p.message);
            }
        }
        Err(e) => panic!("not a located error: {e}"),
    }
    // Not a string: the TOML type error, also located.
    let e = parse_str("bad.toml", &format!("{BASE}acquisition = 1\n")).unwrap_err();
    assert!(e.to_string().starts_with("bad.toml:6:15:"), "{e}");
}

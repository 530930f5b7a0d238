//! Calibration on real hand-held VHF fixes with surveyed truth (pippy-park-2018, CC BY-SA 4.0,
//! `tests/data/df-trials/README.md`): the fitted model, ε(0.95) and the leave-one-fix-out
//! coverage that docs/confidence.md reports (`lob-cli calibrate … --leave-one-out`).

#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic, missing_docs)] // test code

use lob_core::calibration::ErrorModelKind;
use lob_io::calibration::holdout::{leave_one_out, ModelChoice};
use lob_io::calibration::{calibrate, BootstrapOptions, CalibrateOptions};
use std::path::PathBuf;

/// The copy shipped with the tests (identical to the shared file when that is present).
fn pippy() -> (String, lob_io::log::Log) {
    let here = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let copy = here.join("tests/data/df-trials/pippy-park-2018.csv");
    let text = std::fs::read_to_string(&copy).expect("the shipped copy");
    let shared = here.join("../../../shared/data/df-trials/pippy-park-2018.csv");
    if let Ok(original) = std::fs::read_to_string(&shared) {
        assert_eq!(
            text,
            original,
            "tests/data copy differs from {}",
            shared.display()
        );
    }
    let log = lob_io::log::parse("pippy-park-2018.csv", &text).expect("the log reads");
    ("pippy-park-2018.csv".to_string(), log)
}

#[test]
fn the_mixture_is_preferred_and_its_epsilon_is_wide() {
    let (name, log) = pippy();
    let options = CalibrateOptions {
        bootstrap: BootstrapOptions {
            resamples: 100,
            ..BootstrapOptions::default()
        },
        ..CalibrateOptions::default()
    };
    let r = calibrate(&name, &log, &options).unwrap();
    assert_eq!(r.summary.bearings, 63);
    assert_eq!(r.summary.fixes, 19);
    assert_eq!(r.comparison.preferred, ErrorModelKind::WrappedNormalUniform);
    assert!(r.comparison.delta_aic > 5.0, "{}", r.comparison.delta_aic);
    let m = r.model;
    assert!((m.bias_deg + 1.82).abs() < 0.05, "{m:?}");
    assert!((m.sigma_deg - 18.54).abs() < 0.05, "{m:?}");
    assert!((m.outlier_fraction - 0.040).abs() < 0.002, "{m:?}");
    let eps = r.epsilon_deg.unwrap();
    assert!((eps - 43.06).abs() < 0.05, "{eps}");
    // The bootstrap interval holds the estimate.
    let b = r.bootstrap.iter().find(|b| b.kind == m.kind).unwrap();
    assert!(b.sigma_deg.low < m.sigma_deg && m.sigma_deg < b.sigma_deg.high);
    // The model file reads back.
    let back = lob_io::calibration::ErrorModelFile::parse("m.toml", &r.model_file.to_toml());
    assert_eq!(back.unwrap().model, m);
}

#[test]
fn leave_one_fix_out_coverage() {
    let (name, log) = pippy();
    let r = calibrate(
        &name,
        &log,
        &CalibrateOptions {
            bootstrap: BootstrapOptions {
                resamples: 1,
                ..BootstrapOptions::default()
            },
            ..CalibrateOptions::default()
        },
    )
    .unwrap();
    let grid = lob_io::credible::DEFAULT_GRID;
    // The figures of docs/confidence.md.
    let preferred = leave_one_out(&r.errors, ModelChoice::Preferred, 2.0, 0.95, grid);
    assert_eq!(preferred.credible.fixes, 19);
    assert_eq!(preferred.credible.holds, 16);
    assert_eq!(preferred.ellipse.holds, 16);
    let normal = leave_one_out(
        &r.errors,
        ModelChoice::Kind(ErrorModelKind::WrappedNormal),
        2.0,
        0.95,
        grid,
    );
    assert_eq!(normal.credible.holds, 17);
}

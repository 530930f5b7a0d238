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
fn the_mixture_with_a_fix_offset_is_preferred_and_its_epsilon_is_wide() {
    let (name, log) = pippy();
    let options = CalibrateOptions {
        bootstrap: BootstrapOptions {
            resamples: 20,
            ..BootstrapOptions::default()
        },
        ..CalibrateOptions::default()
    };
    let r = calibrate(&name, &log, &options).unwrap();
    assert_eq!(r.summary.bearings, 63);
    assert_eq!(r.summary.fixes, 19);
    // The figures of docs/confidence.md: the shared offset is preferred, narrowly.
    assert_eq!(
        r.comparison.preferred,
        ErrorModelKind::WrappedNormalUniformFixOffset
    );
    assert!(
        (r.comparison.delta_aic - 1.22).abs() < 0.01,
        "{}",
        r.comparison.delta_aic
    );
    let aic = |k| r.comparison.fit_of(k).unwrap().aic;
    assert!((aic(ErrorModelKind::WrappedNormal) - 582.05).abs() < 0.01);
    assert!((aic(ErrorModelKind::WrappedNormalUniform) - 572.56).abs() < 0.01);
    assert!((aic(ErrorModelKind::WrappedNormalFixOffset) - 583.43).abs() < 0.01);
    assert!((aic(ErrorModelKind::WrappedNormalUniformFixOffset) - 571.34).abs() < 0.01);
    let m = r.model;
    assert!((m.bias_deg + 2.40).abs() < 0.05, "{m:?}");
    assert!((m.sigma_deg - 16.83).abs() < 0.05, "{m:?}");
    assert!((m.outlier_fraction - 0.026).abs() < 0.002, "{m:?}");
    assert!((m.fix_offset_sigma_deg - 9.79).abs() < 0.05, "{m:?}");
    let eps = r.epsilon_deg.unwrap();
    assert!((eps - 42.08).abs() < 0.05, "{eps}");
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
    // (The target is 17 of 19: the preferred model misses it.)
    let preferred = leave_one_out(&r.errors, ModelChoice::Preferred, 2.0, 0.95, grid, 0);
    assert_eq!(preferred.credible.fixes, 19);
    assert_eq!(preferred.credible.holds, 16);
    assert_eq!(preferred.ellipse.holds, 16);
    for (kind, holds) in [
        (ErrorModelKind::WrappedNormal, 17),
        (ErrorModelKind::WrappedNormalUniform, 16),
        (ErrorModelKind::WrappedNormalFixOffset, 17),
    ] {
        let h = leave_one_out(&r.errors, ModelChoice::Kind(kind), 2.0, 0.95, grid, 0);
        assert_eq!(h.credible.holds, holds, "{kind:?}");
    }
}

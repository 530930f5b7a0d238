//! Monte Carlo checks of the point estimators against the CRLB (SPEC §4.4, §4.5).
//!
//! Geometry (all tests): a sensor flies a straight east-bound leg 3 km south of the
//! target, from x = −3 km to x = +3 km, taking 31 LOBs 200 m apart; the target is at
//! (250, 400) m. Bearings sweep from ≈ 43° to ≈ 133° and ranges are 3.0–4.4 km, so the
//! geometry is well conditioned but the range direction is the weak one (CRLB 1σ axes
//! ≈ 40 m × 20 m at σ = 1°). Noise: Gaussian from the seeded `SimRng`.
//!
//! Run counts are chosen so the whole file takes a few seconds in debug; every number is
//! printed (`cargo test -p lob-core --release --test estimators_montecarlo -- --nocapture`).
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)] // test code

use lob_core::angle::{Angle, HalfWidth};
use lob_core::crlb::FisherInformation;
use lob_core::estimate::{self, Estimator, PointEstimate};
use lob_core::frame::Point;
use lob_core::lob::Lob;
use lob_core::sim::SimRng;
use lob_core::vocabulary::Named;

const N_LOBS: usize = 31;
const TARGET: Point = Point::new(250.0, 400.0);

fn sensor(i: usize) -> Point {
    Point::new(-3000.0 + 200.0 * i as f64, -2600.0)
}

fn true_bearing(s: Point) -> f64 {
    let d = TARGET - s;
    d.y.atan2(d.x)
}

/// The 31 LOBs with the given bearing errors (radians) and declared σ.
fn lobs_with_errors(errors: &[f64; N_LOBS], sigma_rad: f64) -> [Lob; N_LOBS] {
    core::array::from_fn(|i| {
        let s = sensor(i);
        Lob::with_sigma(
            s,
            Angle::from_rad(true_bearing(s) + errors[i]),
            HalfWidth::from_rad((3.0 * sigma_rad).min(1.5)).unwrap(),
            sigma_rad,
        )
        .unwrap()
    })
}

fn gaussian_errors(rng: &mut SimRng, sigma_rad: f64) -> [f64; N_LOBS] {
    core::array::from_fn(|_| sigma_rad * rng.gaussian())
}

/// The CRLB of the geometry: √trace(J⁻¹) (m).
fn crlb_rms(sigma_rad: f64) -> f64 {
    let mut fim = FisherInformation::new();
    for i in 0..N_LOBS {
        fim.add(sensor(i), TARGET, sigma_rad).unwrap();
    }
    fim.trace_of_inverse().sqrt()
}

/// Accumulates errors: mean error vector (bias) and RMSE.
#[derive(Default)]
struct ErrorStats {
    sum: Point,
    sum_sq: f64,
    n: usize,
}

impl ErrorStats {
    fn push(&mut self, est: &PointEstimate) {
        let e = est.position - TARGET;
        self.sum += e;
        self.sum_sq += e.norm_squared();
        self.n += 1;
    }
    fn bias(&self) -> Point {
        self.sum / self.n as f64
    }
    fn rmse(&self) -> f64 {
        (self.sum_sq / self.n as f64).sqrt()
    }
}

#[test]
fn every_estimator_recovers_the_truth_without_noise() {
    // σ is declared tiny (consistent with noise-free data): the bias-compensated PLE
    // subtracts a correction proportional to the declared σ².
    let lobs = lobs_with_errors(&[0.0; N_LOBS], 1e-9);
    for &e in Estimator::ALL {
        let est = e.estimate(&lobs).unwrap();
        let miss = (est.position - TARGET).norm();
        assert!(miss < 1e-6, "{e}: miss {miss} m");
    }
    // With a realistic declared σ, all but the bias-compensated PLE are still exact.
    let lobs = lobs_with_errors(&[0.0; N_LOBS], 1.0_f64.to_radians());
    for &e in Estimator::ALL {
        if e == Estimator::BiasCompensatedPle {
            continue;
        }
        let miss = (e.estimate(&lobs).unwrap().position - TARGET).norm();
        assert!(miss < 1e-6, "{e} (σ = 1° declared): miss {miss} m");
    }
}

#[test]
fn ml_attains_the_crlb_at_one_degree() {
    let sigma = 1.0_f64.to_radians();
    // 4000 runs: the RMSE ratio has a sampling s.d. of ≈ 1 % (1000 runs: ≈ 2 %). Override
    // with LOB_MC_RUNS for a longer run (40 000 runs give 1.005).
    let runs: usize = std::env::var("LOB_MC_RUNS")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(4000);
    let mut rng = SimRng::new(2026, 1);
    let mut ml = ErrorStats::default();
    let mut ple = ErrorStats::default();
    for _ in 0..runs {
        let lobs = lobs_with_errors(&gaussian_errors(&mut rng, sigma), sigma);
        ml.push(&estimate::ml(&lobs).unwrap());
        ple.push(&estimate::ple(&lobs).unwrap());
    }
    let bound = crlb_rms(sigma);
    let ratio = ml.rmse() / bound;
    eprintln!(
        "σ = 1°, {runs} runs: √tr(CRLB) = {bound:.3} m, ML RMSE = {:.3} m (ratio {ratio:.4}), \
         PLE RMSE = {:.3} m (ratio {:.4})",
        ml.rmse(),
        ple.rmse(),
        ple.rmse() / bound
    );
    assert!(ratio <= 1.05, "ML RMSE / √tr(CRLB) = {ratio}");
    // Sanity: nothing beats the bound by more than sampling noise.
    assert!(ratio >= 0.93, "ML below the CRLB: {ratio}");
}

#[test]
fn ple_bias_grows_with_sigma_squared_and_compensation_removes_it() {
    // Common random numbers: the same standard normal draws scaled by each σ, so the
    // ratios compare like with like. The PLE is cheap: many runs.
    let runs = 20_000;
    let sigmas_deg: [f64; 3] = [1.0, 2.0, 4.0];
    let mut ple: [ErrorStats; 3] = Default::default();
    let mut bc: [ErrorStats; 3] = Default::default();
    let mut rng = SimRng::new(7, 2);
    for _ in 0..runs {
        let unit = gaussian_errors(&mut rng, 1.0);
        for (k, sigma_deg) in sigmas_deg.iter().enumerate() {
            let sigma = sigma_deg.to_radians();
            let lobs = lobs_with_errors(&unit.map(|z| z * sigma), sigma);
            let mut acc = estimate::PleAccumulator::new();
            for lob in &lobs {
                acc.add(lob);
            }
            ple[k].push(&acc.estimate().unwrap());
            bc[k].push(&acc.estimate_bias_compensated().unwrap());
        }
    }
    let bias: Vec<f64> = ple.iter().map(|s| s.bias().norm()).collect();
    let bias_bc: Vec<f64> = bc.iter().map(|s| s.bias().norm()).collect();
    for k in 0..3 {
        eprintln!(
            "σ = {}°: PLE bias {:?} (|b| = {:.3} m, RMSE {:.2} m); BCPLE bias |b| = {:.3} m (RMSE {:.2} m)",
            sigmas_deg[k],
            ple[k].bias(),
            bias[k],
            ple[k].rmse(),
            bias_bc[k],
            bc[k].rmse()
        );
    }
    let r1 = bias[1] / bias[0];
    let r2 = bias[2] / bias[1];
    eprintln!("bias ratios: b(2°)/b(1°) = {r1:.3}, b(4°)/b(2°) = {r2:.3} (quadratic: 4)");
    assert!((3.0..=5.0).contains(&r1), "b(2σ)/b(σ) = {r1}");
    assert!((3.0..=5.0).contains(&r2), "b(4σ)/b(2σ) = {r2}");
    // The PLE is pulled toward the sensor track (south).
    assert!(ple[2].bias().y < 0.0);
    // Compensation removes most of it at the larger σ, where the bias is well measured.
    for k in 1..3 {
        assert!(
            bias_bc[k] < 0.25 * bias[k],
            "σ = {}°: BCPLE bias {} vs PLE {}",
            sigmas_deg[k],
            bias_bc[k],
            bias[k]
        );
    }
}

#[test]
fn robust_estimators_resist_ten_percent_outliers() {
    let sigma = 1.0_f64.to_radians();
    let outlier = 30.0_f64.to_radians();
    let runs = 400;
    let mut rng = SimRng::new(99, 3);
    let mut outliers = SimRng::new(99, 4);
    let (mut andrews, mut huber, mut ple, mut ml) = (
        ErrorStats::default(),
        ErrorStats::default(),
        ErrorStats::default(),
        ErrorStats::default(),
    );
    let mut n_outliers = 0;
    for _ in 0..runs {
        let mut errors = gaussian_errors(&mut rng, sigma);
        for e in &mut errors {
            if outliers.uniform() < 0.1 {
                n_outliers += 1;
                *e += if outliers.uniform() < 0.5 {
                    outlier
                } else {
                    -outlier
                };
            }
        }
        let lobs = lobs_with_errors(&errors, sigma);
        andrews.push(&estimate::andrews(&lobs).unwrap());
        huber.push(&estimate::huber(&lobs).unwrap());
        ple.push(&estimate::ple(&lobs).unwrap());
        ml.push(&estimate::ml(&lobs).unwrap());
    }
    let bound = crlb_rms(sigma);
    let ratio = andrews.rmse() / bound;
    eprintln!(
        "10% ±30° outliers ({n_outliers} of {}), {runs} runs, √tr(CRLB clean) = {bound:.3} m: \
         Andrews RMSE {:.2} m (ratio {ratio:.4}), Huber {:.2} m (ratio {:.3}), \
         ML {:.2} m, PLE {:.2} m",
        runs * N_LOBS,
        andrews.rmse(),
        huber.rmse(),
        huber.rmse() / bound,
        ml.rmse(),
        ple.rmse()
    );
    assert!(ratio <= 1.25, "Andrews RMSE / √tr(CRLB) = {ratio}");
    assert!(
        huber.rmse() < ple.rmse(),
        "Huber {} vs PLE {}",
        huber.rmse(),
        ple.rmse()
    );
}

#[test]
fn estimator_names_serialize_in_snake_case() {
    for &e in Estimator::ALL {
        let json = serde_json::to_string(&e).unwrap();
        assert_eq!(json, format!("\"{}\"", e.name()));
        let back: Estimator = serde_json::from_str(&json).unwrap();
        assert_eq!(back, e);
    }
    assert!(serde_json::from_str::<Estimator>("\"least_squares\"").is_err());
}

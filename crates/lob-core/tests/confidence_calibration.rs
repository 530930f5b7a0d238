//! Calibration of the confidence ellipse (SPEC §4.6, §6; issue 9 item 4), measured by a seeded
//! Monte Carlo over hand-held fixes: 3–5 bearings (n = 3, 4, 5 in turn) from observers 50–700 m
//! from the emitter in uniformly random directions, Gaussian bearing errors σ = 10°, and the
//! same fixes with 10 % of the bearings replaced by reflections (error uniform on ±90°).
//!
//! For every estimator and both σ sources it counts how often the 95 % ellipse holds the
//! truth (over the fixes that got an ellipse), how often the fix got a verdict instead, and
//! the median miss distance; for the wedge region (a [`Track`] with ε = 2σ and 3σ and the
//! default integrity policy) how often it holds the truth. `docs/confidence.md` has the
//! numbers of the long run and the command.
//!
//! Short run (always on, 3,000 fixes per case): `cargo test -p lob-core --test confidence_calibration`.
//! Long run (30,000 fixes): the same with `--release -- --ignored --nocapture`.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)] // test code

use lob_core::estimate::confidence::{
    fix_confidence, fix_confidence_at, ConfidenceError, ConfidenceOptions, SigmaSource,
};
use lob_core::estimate::Estimator;
use lob_core::prelude::*;
use lob_core::sim::SimRng;
use lob_core::vocabulary::Named;

const SIGMA_DEG: f64 = 10.0;
const LEVEL: f64 = 0.95;
const REFLECTION_RATE: f64 = 0.1;
const SEED: u64 = 20_260_916;

/// One fix: sensors and the bearing errors (radians) without and with reflections.
struct Fix {
    sensors: Vec<Point>,
    gaussian: Vec<f64>,
    reflected: Vec<f64>,
}

/// The fixes, common random numbers: the reflected case is the Gaussian case with 10 % of
/// the errors replaced.
fn fixes(count: usize) -> Vec<Fix> {
    let mut geometry = SimRng::new(SEED, 0);
    let mut noise = SimRng::new(SEED, 1);
    let mut reflections = SimRng::new(SEED, 2);
    let sigma = SIGMA_DEG.to_radians();
    (0..count)
        .map(|i| {
            let n = 3 + i % 3;
            let sensors = (0..n)
                .map(|_| {
                    let r = geometry.uniform_range(50.0, 700.0);
                    let a = geometry.uniform_range(0.0, std::f64::consts::TAU);
                    Point::new(r * a.cos(), r * a.sin())
                })
                .collect();
            let gaussian: Vec<f64> = (0..n).map(|_| sigma * noise.gaussian()).collect();
            let reflected = gaussian
                .iter()
                .map(|&e| {
                    let hit = reflections.uniform() < REFLECTION_RATE;
                    let err = reflections.uniform_range(-90.0, 90.0).to_radians();
                    if hit {
                        err
                    } else {
                        e
                    }
                })
                .collect();
            Fix {
                sensors,
                gaussian,
                reflected,
            }
        })
        .collect()
}

fn lobs_of(sensors: &[Point], errors: &[f64], eps: HalfWidth) -> Vec<Lob> {
    sensors
        .iter()
        .zip(errors)
        .map(|(s, e)| {
            let b = Angle::of_vector(-s.x, -s.y) + Angle::from_rad(*e);
            Lob::with_sigma(*s, b, eps, SIGMA_DEG.to_radians()).unwrap()
        })
        .collect()
}

/// Coverage of one ellipse kind over the fixes.
#[derive(Default, Debug, Clone)]
struct Tally {
    ellipses: usize,
    covered: usize,
    verdicts: usize,
    misses_m: Vec<f64>,
    /// Ellipses and covered, by n − 3.
    by_n: [(usize, usize); 3],
    statuses: std::collections::BTreeMap<&'static str, usize>,
}

impl Tally {
    fn coverage(&self) -> f64 {
        self.covered as f64 / self.ellipses as f64
    }
    /// Binomial standard error of the coverage.
    fn standard_error(&self) -> f64 {
        let p = self.coverage();
        (p * (1.0 - p) / self.ellipses as f64).sqrt()
    }
    /// The median miss over the fixes with an ellipse.
    fn median_miss_m(&mut self) -> f64 {
        self.misses_m.sort_by(f64::total_cmp);
        self.misses_m[self.misses_m.len() / 2]
    }
    /// The median miss over all fixes, a verdict counting as an infinite miss.
    fn median_miss_all_m(&mut self) -> f64 {
        self.misses_m.sort_by(f64::total_cmp);
        let all = self.misses_m.len() + self.verdicts;
        self.misses_m.get(all / 2).copied().unwrap_or(f64::INFINITY)
    }
    fn coverage_by_n(&self) -> [f64; 3] {
        self.by_n.map(|(e, c)| c as f64 / e as f64)
    }
}

struct Results {
    /// [estimator][sigma source: given, estimated]
    ellipses: Vec<(Estimator, [Tally; 2])>,
    /// ε = 2σ, 3σ: (covered, bounded)
    wedges: [(usize, usize); 2],
    fixes: usize,
}

fn run(fixes: &[Fix], reflected: bool) -> Results {
    let wide = HalfWidth::from_deg(60.0).unwrap();
    let mut ellipses: Vec<(Estimator, [Tally; 2])> = Estimator::ALL
        .iter()
        .map(|e| (*e, [Tally::default(), Tally::default()]))
        .collect();
    let mut wedges = [(0, 0); 2];
    for fix in fixes {
        let errors = if reflected {
            &fix.reflected
        } else {
            &fix.gaussian
        };
        let lobs = lobs_of(&fix.sensors, errors, wide);
        for (estimator, tallies) in &mut ellipses {
            // One estimate, both σ sources (fix_confidence = estimate + fix_confidence_at).
            let fix = estimator.estimate(&lobs).map_err(ConfidenceError::from);
            for (k, sigma) in [SigmaSource::Given, SigmaSource::Estimated]
                .into_iter()
                .enumerate()
            {
                let options = ConfidenceOptions {
                    level: LEVEL,
                    sigma,
                };
                let t = &mut tallies[k];
                let c = fix
                    .and_then(|f| fix_confidence_at(&lobs, &[], f.position, *estimator, &options));
                match c {
                    Ok(c) => {
                        t.ellipses += 1;
                        t.covered += usize::from(c.ellipse.contains(Point::zeros()));
                        t.misses_m.push(c.ellipse.center.norm());
                        let slot = &mut t.by_n[lobs.len() - 3];
                        slot.0 += 1;
                        slot.1 += usize::from(c.ellipse.contains(Point::zeros()));
                    }
                    Err(v) => {
                        t.verdicts += 1;
                        *t.statuses.entry(v.status().name()).or_default() += 1;
                    }
                }
            }
        }
        for (slot, k) in wedges.iter_mut().zip([2.0, 3.0]) {
            let eps = HalfWidth::from_deg(k * SIGMA_DEG).unwrap();
            let area = SearchArea::square(Point::zeros(), 5_000.0);
            let mut track: Track<32, 8> = Track::new(&area, TrackConfig::default()).unwrap();
            for (i, lob) in lobs_of(&fix.sensors, errors, eps).iter().enumerate() {
                let _outcome = track
                    .add(&Observation::new(i as u32, lob.position, lob.bearing, eps))
                    .unwrap();
            }
            slot.0 += usize::from(track.region().contains(Point::zeros()));
            slot.1 += usize::from(track.is_bounded());
        }
    }
    Results {
        ellipses,
        wedges,
        fixes: fixes.len(),
    }
}

fn report(name: &str, r: &mut Results) {
    println!(
        "\n{name}: {} fixes (n = 3, 4, 5 in turn), 95 % ellipses",
        r.fixes
    );
    println!(
        "estimator             sigma      coverage  ±SE     n=3    n=4    n=5    verdicts  \
         median miss (m): with an ellipse, all (verdict = ∞)"
    );
    for (e, tallies) in &mut r.ellipses {
        for (t, src) in tallies.iter_mut().zip(["given", "estimated"]) {
            let median = t.median_miss_m();
            let median_all = t.median_miss_all_m();
            let [c3, c4, c5] = t.coverage_by_n();
            println!(
                "{:<21} {:<10} {:.4}   {:.4}  {c3:.3}  {c4:.3}  {c5:.3}  {:>6}    {:.1}  {:.1}  {:?}",
                e.name(),
                src,
                t.coverage(),
                t.standard_error(),
                t.verdicts,
                median,
                median_all,
                t.statuses
            );
        }
    }
    for ((covered, bounded), k) in r.wedges.iter().zip([2, 3]) {
        let p = *covered as f64 / r.fixes as f64;
        println!(
            "wedge region ε = {k}σ: holds the truth in {p:.4} (±{:.4}) of fixes, bounded in {:.4}",
            (p * (1.0 - p) / r.fixes as f64).sqrt(),
            *bounded as f64 / r.fixes as f64
        );
    }
}

fn tally(r: &Results, e: Estimator, sigma: usize) -> Tally {
    r.ellipses.iter().find(|(x, _)| *x == e).unwrap().1[sigma].clone()
}

fn check(count: usize) {
    let fixes = fixes(count);
    let mut gaussian = run(&fixes, false);
    let mut reflected = run(&fixes, true);
    report("Gaussian σ = 10°", &mut gaussian);
    report("Gaussian σ = 10°, 10 % reflections (±90°)", &mut reflected);

    // fix_confidence is the estimate plus fix_confidence_at.
    let f = &fixes[0];
    let lobs = lobs_of(&f.sensors, &f.gaussian, HalfWidth::from_deg(60.0).unwrap());
    let c = fix_confidence(&lobs, &[], Estimator::Ml, &ConfidenceOptions::default());
    let p = Estimator::Ml.estimate(&lobs).unwrap().position;
    assert_eq!(
        c,
        fix_confidence_at(&lobs, &[], p, Estimator::Ml, &ConfidenceOptions::default())
    );
    // Gaussian errors, σ estimated from the residuals (F scaling): the 95 % ellipse of every
    // estimator but the two PLEs covers 92–98 % (the PLEs over-cover: 0.96–0.98).
    for e in [
        Estimator::Ml,
        Estimator::Huber,
        Estimator::Andrews,
        Estimator::Stansfield,
    ] {
        let c = tally(&gaussian, e, 1).coverage();
        assert!((0.92..=0.98).contains(&c), "{e}, σ estimated: {c}");
    }
    // σ given (10°): the linearized ellipse under-covers at 3–5 bearings (documented).
    let c = tally(&gaussian, Estimator::Ml, 0).coverage();
    assert!((0.85..0.95).contains(&c), "ml, σ given: {c}");
    // The default estimator answers nearly every fix.
    assert!(tally(&gaussian, Estimator::Stansfield, 1).verdicts * 100 < count);
    // Reflections: the robust estimators' ellipse (σ estimated: the log does not know which
    // bearings reflected) covers ≥ 85 %, and their median miss (over the fixes with an
    // ellipse) is within 1.2× of the Gaussian case.
    for e in [Estimator::Huber, Estimator::Andrews] {
        let mut robust = tally(&reflected, e, 1);
        let mut clean = tally(&gaussian, e, 1);
        assert!(robust.coverage() >= 0.85, "{e}: {}", robust.coverage());
        let ratio = robust.median_miss_m() / clean.median_miss_m();
        println!("{e}: median miss with reflections / Gaussian = {ratio:.3}");
        assert!(ratio <= 1.21, "{e}: median miss ratio {ratio}");
    }
    // The wedge region of ε = 3σ holds the truth in most Gaussian fixes but not with
    // reflections; ε = 2σ misses often in both.
    let wedge = |r: &Results, k: usize| r.wedges[k].0 as f64 / r.fixes as f64;
    assert!(wedge(&gaussian, 1) > 0.98 && wedge(&reflected, 1) < 0.9);
    assert!(wedge(&gaussian, 0) < 0.9);
}

#[test]
fn confidence_ellipse_is_calibrated_short() {
    check(3_000);
}

#[test]
#[ignore = "long run (30,000 fixes per case) for docs/confidence.md"]
fn confidence_ellipse_is_calibrated_long() {
    check(30_000);
}

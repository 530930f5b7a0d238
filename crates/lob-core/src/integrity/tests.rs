//! Detection, recovery and Monte Carlo tests of the integrity area (SPEC §6).

use super::*;
use crate::angle::{Angle, HalfWidth};
use crate::frame::Point;
use crate::geometry::{ConvexRegion, SearchArea};
use crate::lob::Lob;
use crate::math;
use crate::sim::SimRng;
use proptest::prelude::*;

type Region = ConsistentRegion<64, 128>;

fn eps(deg: f64) -> HalfWidth {
    HalfWidth::from_deg(deg).unwrap()
}

fn lob_toward(p: Point, q: Point, err_deg: f64, eps_deg: f64) -> Lob {
    let d = q - p;
    Lob::new(
        p,
        Angle::from_rad(math::atan2(d.y, d.x) + err_deg.to_radians()),
        eps(eps_deg),
    )
    .unwrap()
}

fn area() -> SearchArea<'static> {
    SearchArea::square(Point::zeros(), 20_000.0)
}

/// Eight good LOBs around the truth (errors well within ε = 3°).
fn good_lobs(truth: Point) -> Vec<Lob> {
    (0..8)
        .map(|k| {
            let a = k as f64 * 0.8;
            let p = truth + Point::new(math::cos(a), math::sin(a)) * (1500.0 + 100.0 * k as f64);
            lob_toward(p, truth, 1.5 * math::sin(k as f64 * 2.3), 3.0)
        })
        .collect()
}

fn vertices_bits(r: &ConvexRegion<64>) -> Vec<(u64, u64)> {
    r.vertices()
        .iter()
        .map(|p| (p.x.to_bits(), p.y.to_bits()))
        .collect()
}

/// Is the LOB set (with the search area) consistent on its own?
fn consistent(lobs: &[Lob]) -> bool {
    let mut f: ConvexRegion<64> = ConvexRegion::from_search_area(&area()).unwrap();
    lobs.iter().all(|l| f.add_lob(l).is_ok())
}

#[test]
fn detects_the_emptying_lob_and_names_a_minimal_conflict() {
    let e = 3.0;
    let lobs = [
        lob_toward(Point::new(-1000.0, 0.0), Point::zeros(), 0.0, e),
        lob_toward(Point::new(0.0, -1000.0), Point::zeros(), 0.0, e),
        lob_toward(Point::new(1000.0, -1000.0), Point::zeros(), 0.5, e),
        // Near LOB 0's position, 10° off: disjoint from its wedge.
        lob_toward(Point::new(-1000.0, 200.0), Point::new(0.0, 200.0), 10.0, e),
    ];
    let mut f = Region::new(&area()).unwrap();
    for l in &lobs[..3] {
        assert!(matches!(
            f.add(l, Policy::Stop).unwrap(),
            AddReport::Accepted { .. }
        ));
    }
    let AddReport::Rejected { index, conflict } = f.add(&lobs[3], Policy::Stop).unwrap() else {
        panic!("LOB 3 must be refused");
    };
    assert_eq!(index, 3);
    assert_eq!(conflict.lob_index, 3);
    assert!(conflict.depth_m > 0.0);
    let earlier = conflict.earlier_lobs();
    assert!(
        earlier.contains(0),
        "LOB 0 is the one it misses: {earlier:?}"
    );
    assert!(!conflict.involves_search_area());
    // The named set is inconsistent on its own, and minimal: without any one of the
    // earlier LOBs the rest accepts LOB 3.
    let named: Vec<Lob> = conflict
        .lobs()
        .as_slice()
        .iter()
        .map(|i| lobs[*i as usize])
        .collect();
    assert!(!consistent(&named));
    for skip in earlier.as_slice() {
        let rest: Vec<Lob> = conflict
            .lobs()
            .as_slice()
            .iter()
            .filter(|i| *i != skip)
            .map(|i| lobs[*i as usize])
            .collect();
        assert!(
            consistent(&rest),
            "not minimal without LOB {skip}: {conflict:?}"
        );
    }
}

#[test]
fn report_and_stop_keeps_the_state_and_stops() {
    let truth = Point::new(100.0, -50.0);
    let mut f = Region::new(&area()).unwrap();
    for l in good_lobs(truth) {
        let _ = f.add(&l, Policy::Stop).unwrap();
    }
    let before = vertices_bits(f.region());
    let bad = lob_toward(Point::new(2500.0, 2500.0), truth, 12.0, 3.0);
    let report = f.add(&bad, Policy::Stop).unwrap();
    assert!(
        matches!(report, AddReport::Rejected { index: 8, .. }),
        "{report:?}"
    );
    assert_eq!(f.stopped_at(), Some(8));
    assert_eq!(vertices_bits(f.region()), before);
    assert_eq!(f.record(8).unwrap().status, LobStatus::Rejected);
    let good = lob_toward(Point::new(-3000.0, 100.0), truth, 0.0, 3.0);
    assert_eq!(
        f.add(&good, Policy::Stop),
        Err(IntegrityError::Stopped { at_lob: 8 })
    );
    f.resume();
    assert!(matches!(
        f.add(&good, Policy::Stop).unwrap(),
        AddReport::Accepted { index: 9, .. }
    ));
    assert!(f.region().contains(truth));
}

fn recover_with(policy: Policy, bad_err_deg: f64) -> (Region, AddReport, Vec<(u64, u64)>, Point) {
    let truth = Point::new(100.0, -50.0);
    let mut f = Region::new(&area()).unwrap();
    for l in good_lobs(truth) {
        let _ = f.add(&l, policy).unwrap();
    }
    let before = vertices_bits(f.region());
    let bad = lob_toward(Point::new(2500.0, 2500.0), truth, bad_err_deg, 3.0);
    let report = f.add(&bad, policy).unwrap();
    (f, report, before, truth)
}

#[test]
fn drop_offending_drops_the_bad_lob() {
    let (f, report, before, truth) = recover_with(Policy::DropOffending { max_drops: 2 }, 12.0);
    let AddReport::Recovered {
        index: 8,
        recovery: Recovery::Dropped {
            lobs,
            violation_rad,
        },
        ..
    } = report
    else {
        panic!("{report:?}");
    };
    assert_eq!(lobs.as_slice(), &[8]);
    assert!(violation_rad > 5f64.to_radians());
    assert_eq!(vertices_bits(f.region()), before);
    assert!(f.region().contains(truth));
    assert_eq!(f.record(8).unwrap().status, LobStatus::Rejected);
}

#[cfg(feature = "lp")]
#[test]
fn drop_offending_lp_agrees() {
    let (f, report, before, truth) = recover_with(Policy::DropOffendingLp { max_drops: 2 }, 12.0);
    let AddReport::Recovered {
        recovery: Recovery::Dropped { lobs, .. },
        ..
    } = report
    else {
        panic!("{report:?}");
    };
    assert_eq!(lobs.as_slice(), &[8]);
    assert_eq!(vertices_bits(f.region()), before);
    assert!(f.region().contains(truth));
}

#[test]
fn inflate_epsilon_widens_until_consistent() {
    let policy = Policy::InflateEpsilon {
        factor: 2.0,
        max_deg: 30.0,
    };
    let (f, report, _, truth) = recover_with(policy, 5.5);
    let AddReport::Recovered {
        index: 8,
        recovery:
            Recovery::Inflated {
                lobs,
                rounds,
                max_half_width,
            },
        ..
    } = report
    else {
        panic!("{report:?}");
    };
    assert!(lobs.contains(8));
    assert!(rounds >= 1);
    assert!(max_half_width.deg() >= 6.0 - 1e-9 && max_half_width.deg() <= 30.0);
    let rec = f.record(8).unwrap();
    assert_eq!(rec.status, LobStatus::Active);
    assert!(rec.lob.half_width.deg() > rec.original_half_width.deg());
    // ε of the bad LOB now exceeds its 5.5° error: the truth is inside.
    assert!(f.region().contains(truth));
}

#[test]
fn inflate_epsilon_gives_up_at_the_cap_and_keeps_the_state() {
    let policy = Policy::InflateEpsilon {
        factor: 1.5,
        max_deg: 4.0,
    };
    let (f, report, before, _) = recover_with(policy, 40.0);
    assert!(
        matches!(report, AddReport::Rejected { index: 8, .. }),
        "{report:?}"
    );
    assert_eq!(vertices_bits(f.region()), before);
    // No ε was left widened.
    assert!(f
        .history()
        .all(|r| r.lob.half_width.rad() == r.original_half_width.rad()));
}

#[test]
fn typed_errors() {
    let mut f: ConsistentRegion<16, 2> = ConsistentRegion::new(&area()).unwrap();
    let l = lob_toward(Point::new(-1000.0, 0.0), Point::zeros(), 0.0, 3.0);
    assert_eq!(
        f.add(&l, Policy::DropOffending { max_drops: 0 }),
        Err(IntegrityError::InvalidPolicy {
            reason: "max_drops must be 1 or 2"
        })
    );
    assert!(matches!(
        f.add(
            &l,
            Policy::InflateEpsilon {
                factor: 1.0,
                max_deg: 10.0
            }
        ),
        Err(IntegrityError::InvalidPolicy { .. })
    ));
    let _ = f.add(&l, Policy::Stop).unwrap();
    let _ = f.add(&l, Policy::Stop).unwrap();
    assert_eq!(
        f.add(&l, Policy::Stop),
        Err(IntegrityError::HistoryFull { capacity: 2 })
    );
    assert_eq!(f.len(), 2);
}

#[cfg(feature = "lp")]
mod lp_agreement {
    use super::*;

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(64))]

        /// On single-outlier cases (only the last LOB is bad) the bounded search and the LP
        /// drop the same single LOB.
        #[test]
        fn bounded_search_and_lp_agree_on_a_single_outlier(
            tx in -2000.0..2000.0f64, ty in -2000.0..2000.0f64,
            eps_deg in 1.0..5.0f64,
            sensors in prop::collection::vec((0.0..math::TAU, 500.0..8000.0f64, -0.9..0.9f64), 8..14),
            bad_dir in 0.0..math::TAU, bad_err in 10.0..40.0f64, bad_sign in prop::bool::ANY,
        ) {
            let truth = Point::new(tx, ty);
            let mut a = Region::new(&area()).unwrap();
            let mut b = Region::new(&area()).unwrap();
            let bounded = Policy::DropOffending { max_drops: 2 };
            let lp = Policy::DropOffendingLp { max_drops: 2 };
            for (ang, range, u) in &sensors {
                let p = truth + Point::new(math::cos(*ang), math::sin(*ang)) * *range;
                let l = lob_toward(p, truth, u * eps_deg, eps_deg);
                let accepted = matches!(a.add(&l, bounded).unwrap(), AddReport::Accepted { .. });
                prop_assert!(accepted);
                let _ = b.add(&l, lp).unwrap();
            }
            let p = truth + Point::new(math::cos(bad_dir), math::sin(bad_dir)) * 3000.0;
            let err = if bad_sign { bad_err } else { -bad_err };
            let bad = lob_toward(p, truth, err + eps_deg.copysign(err), eps_deg);
            let ra = a.add(&bad, bounded).unwrap();
            let rb = b.add(&bad, lp).unwrap();
            match (ra, rb) {
                (AddReport::Accepted { .. }, AddReport::Accepted { .. }) => {}
                (AddReport::Recovered { recovery: Recovery::Dropped { lobs: la, .. }, .. },
                 AddReport::Recovered { recovery: Recovery::Dropped { lobs: lb, .. }, .. }) => {
                    prop_assert_eq!(la, lb);
                    prop_assert_eq!(la.len(), 1);
                    // With few LOBs an earlier one can be the cheaper explanation; when
                    // the bad one is dropped, the truth is inside.
                    if la.as_slice() == [sensors.len() as u32] {
                        prop_assert!(a.region().contains(truth));
                    }
                }
                other => prop_assert!(false, "disagree: {other:?}"),
            }
        }
    }
}

/// Gaussian noise with ε = 3σ: every wedge holds with probability (2Φ(3) − 1)^N, the
/// truth is in F exactly then, and F can only empty when some error exceeded ε.
#[test]
fn monte_carlo_empty_rate_is_consistent_with_three_sigma() {
    const RUNS: usize = 1500;
    const LOBS: usize = 30;
    let sigma_deg = 1.0;
    let p_all = math::powf(math::erf(3.0 / math::sqrt(2.0)), LOBS as f64);
    let mut rng = SimRng::new(2026, 6);
    let (mut all_within, mut emptied, mut truth_in_f) = (0usize, 0usize, 0usize);
    for _ in 0..RUNS {
        let truth = Point::new(
            rng.uniform_range(-500.0, 500.0),
            rng.uniform_range(-500.0, 500.0),
        );
        let mut f = Region::new(&area()).unwrap();
        let start = rng.uniform_range(0.0, math::TAU);
        let mut exceeded = false;
        let mut empty = false;
        for k in 0..LOBS {
            // A sensor circling in toward the target.
            let a = start + 0.15 * k as f64;
            let r = 3000.0 - 60.0 * k as f64;
            let p = truth + Point::new(math::cos(a), math::sin(a)) * r;
            let err = sigma_deg * rng.gaussian();
            exceeded |= err.abs() > 3.0 * sigma_deg;
            let l = lob_toward(p, truth, err, 3.0 * sigma_deg);
            match f.add(&l, Policy::Stop) {
                Ok(AddReport::Accepted { .. }) => {}
                Ok(AddReport::Rejected { .. }) => {
                    empty = true;
                    break;
                }
                other => panic!("{other:?}"),
            }
        }
        assert!(
            !empty || exceeded,
            "F emptied although every error was within ε"
        );
        all_within += usize::from(!exceeded && !empty);
        emptied += usize::from(empty);
        truth_in_f += usize::from(!empty && f.region().contains(truth));
        if !exceeded {
            assert!(f.region().contains(truth));
        }
    }
    let n = RUNS as f64;
    let rate = all_within as f64 / n;
    let se = math::sqrt(p_all * (1.0 - p_all) / n);
    assert!(
        (rate - p_all).abs() < 4.0 * se,
        "all-within rate {rate} vs (2Φ(3)−1)^{LOBS} = {p_all}"
    );
    let empty_rate = emptied as f64 / n;
    assert!(
        empty_rate <= 1.0 - p_all + 4.0 * se,
        "empty rate {empty_rate}"
    );
    assert!(emptied > 0, "no run emptied F in {RUNS}");
    assert!(truth_in_f >= all_within);
}

#[cfg(feature = "lp")]
/// One replay-like pass: LOBs from a circle of radius 2 km around `truth`, Gaussian noise σ,
/// a fraction `outliers` of ±30° errors; returns (miss of F's vertex mean, F holds truth).
fn outlier_pass(policy: Policy, seed: u64, outliers: f64, n: usize) -> (f64, bool) {
    let truth = Point::new(300.0, -200.0);
    let mut rng = SimRng::new(seed, 7);
    let mut f: Region = ConsistentRegion::new(&area()).unwrap();
    for k in 0..n {
        let a = k as f64 * core::f64::consts::TAU / n as f64 * 1.5;
        let p = truth + Point::new(math::cos(a), math::sin(a)) * 2000.0;
        let mut err = 1.0 * rng.gaussian();
        if rng.uniform() < outliers {
            err += if rng.uniform() < 0.5 { 30.0 } else { -30.0 };
        }
        let _ = f.add(&lob_toward(p, truth, err, 3.0), policy);
    }
    let v = f.region().vertices();
    let c = v.iter().fold(Point::zeros(), |s, p| s + p) / v.len().max(1) as f64;
    ((c - truth).norm(), f.region().contains(truth))
}

/// Issue 11: `drop-lp` used to lock onto a wrong region at 10–30 % outliers (1.0–1.5 km miss
/// with a small, consistent region) where `drop` stayed within tens of metres. These seeds
/// reproduced it; now `drop-lp` scores its candidates like `drop` and is never worse.
#[cfg(feature = "lp")]
#[test]
fn drop_lp_does_not_lock_onto_a_wrong_region_under_many_outliers() {
    for (frac, seed) in [(0.3, 1), (0.3, 5), (0.1, 5)] {
        let d = outlier_pass(Policy::DropOffending { max_drops: 1 }, seed, frac, 60);
        let l = outlier_pass(Policy::DropOffendingLp { max_drops: 1 }, seed, frac, 60);
        assert!(d.0 < 50.0 && d.1, "drop, {frac} seed {seed}: {d:?}");
        assert!(
            l.0 <= d.0 + 1.0 && l.1,
            "drop-lp, {frac} seed {seed}: {l:?} vs drop {d:?}"
        );
    }
}

/// One pass of the integrity study: 60 LOBs from 1.5 turns of a 2 km circle, Gaussian noise
/// σ = 1° plus `bias_deg`, a fraction `outliers` of ±30° errors, wedges of half-width `eps_deg`.
/// Returns (some LOB would have emptied F, F holds the truth, miss of F's vertex mean, the
/// reported `vertex` ellipse of F holds the truth, the 95 % confidence ellipse of the PLE of
/// the LOBs F keeps (σ from the residuals, SPEC §6) holds the truth).
#[cfg(feature = "lp")]
fn study_pass(
    policy: Policy,
    seed: u64,
    eps_deg: f64,
    bias_deg: f64,
    outliers: f64,
) -> (bool, bool, f64, bool, bool) {
    let truth = Point::new(300.0, -200.0);
    let n = 60;
    let mut rng = SimRng::new(seed, 11);
    let mut f: Region = ConsistentRegion::new(&area()).unwrap();
    let mut emptied = false;
    for k in 0..n {
        let a = k as f64 * core::f64::consts::TAU / n as f64 * 1.5;
        let p = truth + Point::new(math::cos(a), math::sin(a)) * 2000.0;
        let mut err = bias_deg + rng.gaussian();
        if rng.uniform() < outliers {
            err += if rng.uniform() < 0.5 { 30.0 } else { -30.0 };
        }
        match f.add(&lob_toward(p, truth, err, eps_deg), policy) {
            Ok(AddReport::Accepted { .. }) => {}
            _ => emptied = true,
        }
    }
    let v = f.region().vertices();
    let c = v.iter().fold(Point::zeros(), |s, p| s + p) / v.len().max(1) as f64;
    let vertex_holds = crate::ellipse::ellipse_of(crate::ellipse::EllipseMethod::Vertex, v)
        .is_ok_and(|e| e.contains(truth));
    let kept: std::vec::Vec<Lob> = f.active_lobs().map(|(_, l)| *l).collect();
    let confidence_holds = crate::estimate::confidence::fix_confidence(
        &kept,
        &[],
        crate::estimate::Estimator::Ple,
        &crate::estimate::confidence::ConfidenceOptions::default(),
    )
    .is_ok_and(|c| c.ellipse.contains(truth));
    (
        emptied,
        f.region().contains(truth),
        (c - truth).norm(),
        vertex_holds,
        confidence_holds,
    )
}

/// The integrity study of docs/integrity-study.md (run by hand, release):
/// `cargo test --release -p lob-core --lib integrity_study -- --ignored --nocapture`
#[cfg(feature = "lp")]
#[test]
#[ignore]
fn integrity_study() {
    use crate::crlb::FisherInformation;
    let truth = Point::new(300.0, -200.0);
    let mut fim = FisherInformation::new();
    for k in 0..60 {
        let a = k as f64 * core::f64::consts::TAU / 60.0 * 1.5;
        let p = truth + Point::new(math::cos(a), math::sin(a)) * 2000.0;
        fim.add(p, truth, 1f64.to_radians()).unwrap();
    }
    let crlb = fim.semi_major_m();
    std::println!("CRLB 1σ semi-major at the truth: {crlb:.2} m (60 LOBs, σ = 1°, r = 2 km)");
    let configs: [(&str, f64, f64, f64); 8] = [
        ("ε=2σ", 2.0, 0.0, 0.0),
        ("ε=3σ", 3.0, 0.0, 0.0),
        ("ε=4σ", 4.0, 0.0, 0.0),
        ("ε=3σ bias 0.5σ", 3.0, 0.5, 0.0),
        ("ε=3σ 5% outliers", 3.0, 0.0, 0.05),
        ("ε=3σ 10% outliers", 3.0, 0.0, 0.10),
        ("ε=3σ 20% outliers", 3.0, 0.0, 0.20),
        ("ε=3σ 30% outliers", 3.0, 0.0, 0.30),
    ];
    let policies: [(&str, Policy); 4] = [
        ("drop", Policy::DropOffending { max_drops: 1 }),
        ("drop(2)", Policy::DropOffending { max_drops: 2 }),
        ("drop-lp", Policy::DropOffendingLp { max_drops: 1 }),
        (
            "inflate",
            Policy::InflateEpsilon {
                factor: 1.5,
                max_deg: 30.0,
            },
        ),
    ];
    let runs = 100u64;
    std::println!("| noise | policy | region emptied | F holds truth | vertex ellipse holds | 95 % PLE ellipse holds | median miss (m) | median miss / CRLB | p90 miss (m) |");
    std::println!("|---|---|---|---|---|---|---|---|---|");
    for (label, eps, bias, out) in configs {
        for (pname, pol) in policies {
            let mut emptied = 0;
            let mut covered = 0;
            let mut vertex_covered = 0;
            let mut confidence_covered = 0;
            let mut miss = std::vec::Vec::new();
            for seed in 1..=runs {
                let (e, c, m, ve, ce) = study_pass(pol, seed, eps, bias, out);
                emptied += usize::from(e);
                covered += usize::from(c);
                vertex_covered += usize::from(ve);
                confidence_covered += usize::from(ce);
                miss.push(m);
            }
            miss.sort_by(f64::total_cmp);
            let med = miss[miss.len() / 2];
            let p90 = miss[miss.len() * 9 / 10];
            std::println!(
                "| {label} | {pname} | {:.0} % | {:.0} % | {:.0} % | {:.0} % | {med:.1} | {:.1} | {p90:.1} |",
                100.0 * emptied as f64 / runs as f64,
                100.0 * covered as f64 / runs as f64,
                100.0 * vertex_covered as f64 / runs as f64,
                100.0 * confidence_covered as f64 / runs as f64,
                med / crlb
            );
        }
    }
}

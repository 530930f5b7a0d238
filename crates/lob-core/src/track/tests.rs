use super::*;
use crate::angle::Angle;
use crate::integrity::Policy;
use crate::vocabulary::Named;

fn eps() -> HalfWidth {
    HalfWidth::from_deg(3.0).unwrap()
}

fn area() -> SearchArea<'static> {
    SearchArea::square(Point::zeros(), 10_000.0)
}

/// A LOB from `p` toward `target`, rotated by `error_deg`.
fn toward(id: u32, p: Point, target: Point, error_deg: f64) -> Observation {
    let d = target - p;
    let b = Angle::from_rad(Angle::of_vector(d.x, d.y).rad() + error_deg.to_radians());
    Observation::new(id, p, b, eps())
}

fn ring(n: usize, r: f64) -> impl Iterator<Item = Point> {
    (0..n).map(move |i| {
        let a = i as f64 * core::f64::consts::TAU / n as f64;
        Point::new(r * a.cos(), r * a.sin())
    })
}

fn with(policy: Policy) -> TrackConfig {
    TrackConfig {
        policy,
        ..TrackConfig::default()
    }
}

#[test]
fn consistent_lobs_are_used_and_bound_the_region() {
    let mut t: SmallTrack = Track::new(&area(), TrackConfig::default()).unwrap();
    let mut fates = heapless::Vec::<LobFate, 8>::new();
    for (i, p) in ring(6, 1000.0).enumerate() {
        let o = t
            .add(&toward(100 + i as u32, p, Point::zeros(), 0.5))
            .unwrap();
        assert_eq!(o.id, 100 + i as u32);
        assert_eq!(o.index, i as u32);
        fates.push(o.fate).unwrap();
    }
    assert_eq!(fates[0], LobFate::Unbounded);
    assert_eq!(*fates.last().unwrap(), LobFate::Used);
    assert!(t.is_bounded() && t.is_acquired());
    assert!(t.region().contains(Point::zeros()));
    let e = t.ellipse().unwrap();
    assert_eq!(t.estimate(), Some(e.center));
    assert!(t.point_estimate().unwrap().position.norm() < 20.0);
    let crlb = t.crlb().unwrap();
    assert!(crlb.semi_major_m() > 0.0 && crlb.semi_major_m() < 50.0);
    assert_eq!(t.history().count(), 6);
}

#[test]
fn an_inconsistent_lob_names_its_conflict_by_id_and_is_refused() {
    let mut t: SmallTrack = Track::new(&area(), with(Policy::SkipLob)).unwrap();
    for (i, p) in ring(4, 1000.0).enumerate() {
        let _ = t
            .add(&toward(10 + i as u32, p, Point::zeros(), 0.0))
            .unwrap();
    }
    let before = t.region().clone();
    let o = t
        .add(&toward(99, Point::new(0.0, -1000.0), Point::zeros(), 25.0))
        .unwrap();
    let LobFate::Inconsistent {
        conflicts_with,
        action,
    } = o.fate
    else {
        panic!("expected an inconsistency, got {:?}", o.fate);
    };
    assert_eq!(action, IntegrityAction::Refused);
    assert!(!conflicts_with.is_empty());
    assert!(conflicts_with
        .as_slice()
        .iter()
        .all(|id| (10..14).contains(id)));
    assert_eq!(t.region().vertices(), before.vertices());
    assert_eq!(t.lob_by_id(99).unwrap().status, LobStatus::Rejected);
    assert_eq!(t.inconsistent(), 1);
    assert!(!o.is_used());
}

#[test]
fn drop_recovery_reports_dropped_ids_and_keeps_the_truth() {
    let mut t: SmallTrack =
        Track::new(&area(), with(Policy::DropOffending { max_drops: 1 })).unwrap();
    let target = Point::new(50.0, -30.0);
    for (i, p) in ring(8, 1500.0).enumerate() {
        let err = if i == 5 { 20.0 } else { 0.5 };
        let _ = t.add(&toward(i as u32, p, target, err)).unwrap();
    }
    let dropped: heapless::Vec<u32, 8> = t
        .history()
        .filter(|l| l.status != LobStatus::Active)
        .map(|l| l.id)
        .collect();
    assert_eq!(dropped.as_slice(), &[5]);
    assert!(t.region().contains(target));
    // The estimate uses the active LOBs only.
    assert!((t.point_estimate().unwrap().position - target).norm() < 30.0);
}

#[test]
fn stop_policy_rejects_everything_after_the_refusal_until_resume() {
    let mut t: SmallTrack = Track::new(&area(), with(Policy::Stop)).unwrap();
    for (i, p) in ring(4, 1000.0).enumerate() {
        let _ = t.add(&toward(i as u32, p, Point::zeros(), 0.0)).unwrap();
    }
    let bad = toward(7, Point::new(0.0, -1000.0), Point::zeros(), 25.0);
    assert!(t.add(&bad).unwrap().is_inconsistent());
    assert!(t.is_stopped());
    let good = toward(8, Point::new(-900.0, -900.0), Point::zeros(), 0.0);
    assert_eq!(
        t.add(&good).unwrap().fate,
        LobFate::Rejected {
            reason: RejectReason::Stopped { at_id: 7 }
        }
    );
    t.resume();
    assert!(t.add(&good).unwrap().is_used());
}

#[test]
fn invalid_observations_are_rejected_and_change_nothing() {
    let mut t: SmallTrack = Track::new(&area(), TrackConfig::default()).unwrap();
    let ok = toward(1, Point::new(-1000.0, 0.0), Point::zeros(), 0.0);
    for bad in [
        Observation {
            position: Point::new(f64::NAN, 0.0),
            ..ok
        },
        ok.with_sigma_rad(0.0),
        ok.with_weight(-1.0),
        ok.with_weight(f64::INFINITY),
        ok.with_time_s(f64::NAN),
        ok.with_position_sigma_m(-2.0),
    ] {
        let o = t.add(&bad).unwrap();
        assert!(
            matches!(
                o.fate,
                LobFate::Rejected {
                    reason: RejectReason::Input(_)
                }
            ),
            "{bad:?} gave {o:?}"
        );
    }
    assert!(t.is_empty());
    assert_eq!(t.submitted(), 6);
}

#[test]
fn a_full_history_rejects_with_its_capacity() {
    let mut t: Track<16, 3> = Track::new(&area(), TrackConfig::default()).unwrap();
    for (i, p) in ring(4, 1000.0).enumerate() {
        let o = t.add(&toward(i as u32, p, Point::zeros(), 0.0)).unwrap();
        if i == 3 {
            assert_eq!(
                o.fate,
                LobFate::Rejected {
                    reason: RejectReason::HistoryFull { capacity: 3 }
                }
            );
        }
    }
    assert_eq!(t.len(), 3);
}

#[test]
fn position_error_widens_the_wedges_so_the_region_keeps_the_truth() {
    // Close-range LOBs whose positions are off by up to 2 m (σ_pos = 1 m, k = 3).
    let target = Point::zeros();
    let offsets = [
        (1.9, -0.5),
        (-1.5, 1.2),
        (0.4, 1.9),
        (-1.8, -1.1),
        (1.0, 1.7),
        (-0.3, -2.0),
    ];
    let mut exact: SmallTrack = Track::new(&area(), TrackConfig::default()).unwrap();
    let mut widened: SmallTrack = Track::new(&area(), TrackConfig::default()).unwrap();
    let mut exact_lost = false;
    for (i, (p, (dx, dy))) in ring(6, 20.0).zip(offsets).enumerate() {
        // The bearing is measured from the true position, the position reported is off.
        let obs = toward(i as u32, p, target, 0.0);
        let reported = Observation {
            position: p + Point::new(dx, dy),
            ..obs
        };
        let _ = exact.add(&reported).unwrap();
        let o = widened.add(&reported.with_position_sigma_m(1.0)).unwrap();
        assert!(o.is_used(), "{o:?}");
        exact_lost |= !exact.region().contains(target) || exact.inconsistent() > 0;
        assert!(widened.region().contains(target));
    }
    assert!(exact_lost, "the exact wedges should miss the truth here");
}

#[test]
fn goal_is_latched_at_the_first_lob_that_meets_it() {
    let cfg = TrackConfig {
        goal_semi_major_m: Some(40.0),
        ..TrackConfig::default()
    };
    let mut t: SmallTrack = Track::new(&area(), cfg).unwrap();
    let mut first = None;
    for (i, p) in ring(12, 1000.0).enumerate() {
        let o = t.add(&toward(i as u32, p, Point::zeros(), 0.3)).unwrap();
        if o.reached_goal {
            assert!(first.is_none(), "reached_goal reported twice");
            first = Some(o.index);
        }
    }
    assert_eq!(t.reached_goal_at(), first);
    assert!(t.reached_goal());
}

#[test]
fn every_estimator_runs_over_the_active_lobs() {
    let target = Point::new(120.0, 80.0);
    for &estimator in Estimator::ALL {
        let cfg = TrackConfig {
            estimator,
            ..TrackConfig::default()
        };
        let mut t: SmallTrack = Track::new(&area(), cfg).unwrap();
        for (i, p) in ring(8, 1500.0).enumerate() {
            let err = [0.4, -0.7, 0.2, 0.9, -0.3, 0.1, -0.5, 0.6][i];
            let _ = t
                .add(&toward(i as u32, p, target, err).with_weight(0.5 + 0.05 * i as f64))
                .unwrap();
        }
        let e = t
            .point_estimate()
            .unwrap_or_else(|| panic!("{estimator} gave no estimate"));
        assert!(
            (e.position - target).norm() < 40.0,
            "{estimator}: {:?}",
            e.position
        );
    }
}

#[test]
fn an_invalid_configuration_is_refused() {
    for cfg in [
        with(Policy::DropOffending { max_drops: 0 }),
        with(Policy::InflateEpsilon {
            factor: 1.0,
            max_deg: 20.0,
        }),
        TrackConfig {
            goal_semi_major_m: Some(-1.0),
            ..TrackConfig::default()
        },
        TrackConfig {
            position_sigma_k: f64::NAN,
            ..TrackConfig::default()
        },
    ] {
        assert!(SmallTrack::new(&area(), cfg).is_err(), "{cfg:?}");
    }
}

/// The sizes stated in docs/onboard.md (x86_64 and thumbv7em have the same f64 layout up
/// to padding; this is checked on the host).
#[test]
fn documented_sizes() {
    let small = core::mem::size_of::<SmallTrack>();
    let t128 = core::mem::size_of::<Track128>();
    let t512 = core::mem::size_of::<Track512>();
    assert!(small < t128 && t128 < t512);
    // Per LOB of history: the region's record plus the track's metadata.
    let per_lob = (t512 - t128) / (512 - 128);
    assert_eq!(per_lob, 104, "bytes per LOB of history");
    #[cfg(target_pointer_width = "64")]
    assert_eq!((small, t128, t512), (8_736, 16_992, 56_928));
}

mod confidence {
    use super::super::*;
    use crate::angle::Angle;
    use crate::estimate::confidence::{fix_confidence, SigmaUsed};

    fn track_of(estimator: Estimator, obs: &[Observation]) -> Track<32, 64> {
        let config = TrackConfig {
            estimator,
            ..TrackConfig::default()
        };
        let mut t: Track<32, 64> =
            Track::new(&SearchArea::square(Point::zeros(), 5_000.0), config).unwrap();
        for o in obs {
            assert!(t.add(o).unwrap().is_used());
        }
        t
    }

    fn observations() -> [Observation; 5] {
        let eps = HalfWidth::from_deg(40.0).unwrap();
        let sensors = [
            (-300.0, 0.0),
            (0.0, -400.0),
            (350.0, 100.0),
            (100.0, 500.0),
            (-250.0, 300.0),
        ];
        let noise = [3.0, -6.0, 8.0, -2.0, 5.0];
        core::array::from_fn(|i| {
            let p = Point::new(sensors[i].0, sensors[i].1);
            Observation::new(
                i as u32,
                p,
                Angle::of_vector(-p.x, -p.y) + Angle::from_deg(noise[i]),
                eps,
            )
            .with_sigma_rad(10f64.to_radians())
        })
    }

    #[test]
    fn the_track_ellipse_is_the_free_functions_over_the_active_lobs() {
        let obs = observations();
        for estimator in [Estimator::Ml, Estimator::Andrews, Estimator::Stansfield] {
            let t = track_of(estimator, &obs);
            let lobs: [Lob; 5] = core::array::from_fn(|i| {
                Lob::with_sigma(
                    obs[i].position,
                    obs[i].bearing,
                    obs[i].half_width,
                    obs[i].sigma_rad,
                )
                .unwrap()
            });
            for sigma in [SigmaSource::Given, SigmaSource::Estimated] {
                let options = ConfidenceOptions { level: 0.9, sigma };
                let free = fix_confidence(&lobs, &[], estimator, &options).unwrap();
                let c = t.confidence_ellipse(0.9, sigma).unwrap();
                assert_eq!(c, free, "{estimator} {sigma:?}");
                assert_eq!(
                    Some(c.ellipse.center),
                    t.point_estimate().map(|p| p.position)
                );
            }
        }
    }

    #[test]
    fn weights_and_position_errors_enter_as_in_the_information() {
        let obs = observations().map(|o| o.with_weight(0.5).with_position_sigma_m(20.0));
        let t = track_of(Estimator::Ml, &obs);
        let c = t.confidence_ellipse(0.95, SigmaSource::Given).unwrap();
        let info = t.information_at(c.ellipse.center).covariance().unwrap();
        assert!((c.covariance - info).norm() < 1e-9 * info.norm());
        // Estimated σ with the PLE's incremental fix: 3 dof, a σ estimate near 5°.
        let t = track_of(Estimator::Ple, &observations());
        let c = t.confidence_ellipse(0.95, SigmaSource::Estimated).unwrap();
        assert_eq!(c.dof, Some(3));
        assert!(
            matches!(c.sigma, SigmaUsed::Estimated { sigma_rad, .. } if sigma_rad > 0.02 && sigma_rad < 0.2)
        );
    }

    #[test]
    fn verdicts_from_the_track() {
        let obs = observations();
        let t = track_of(Estimator::Ml, &obs[..2]);
        assert!(matches!(
            t.confidence_ellipse(0.95, SigmaSource::Estimated),
            Err(ConfidenceError::TooFewLobs { needed: 3, got: 2 })
        ));
        assert!(t.confidence_ellipse(0.95, SigmaSource::Given).is_ok());
        assert!(matches!(
            t.confidence_ellipse(1.5, SigmaSource::Given),
            Err(ConfidenceError::InvalidLevel { .. })
        ));
        let empty = track_of(Estimator::Ml, &[]);
        assert!(matches!(
            empty.confidence_ellipse(0.95, SigmaSource::Given),
            Err(ConfidenceError::TooFewLobs { .. })
        ));
    }
}

/// The weighted estimators use the effective bearing variance σ² + (σ_pos/r)² (SPEC §6): a
/// close LOB whose reported position is off by a few metres, with its σ_pos stated, pulls
/// the ML estimate less than the same LOB stated as exact.
#[test]
fn position_error_downweights_close_lobs_in_the_weighted_estimators() {
    let target = Point::new(0.0, 0.0);
    let cfg = TrackConfig {
        estimator: Estimator::Ml,
        ..TrackConfig::default()
    };
    let run = |close_sigma_m: f64| {
        let mut t: SmallTrack = Track::new(&area(), cfg).unwrap();
        for (i, p) in ring(6, 1000.0).enumerate() {
            let o = toward(i as u32, p, target, 0.0).with_sigma_rad(1f64.to_radians());
            let _ = t.add(&o).unwrap();
        }
        // 25 m from the emitter, measured from (25, 0) but reported at (25, 4).
        let measured =
            toward(6, Point::new(25.0, 0.0), target, 0.0).with_sigma_rad(1f64.to_radians());
        let reported = Observation {
            position: Point::new(25.0, 4.0),
            ..measured
        }
        .with_position_sigma_m(close_sigma_m);
        let _ = t.add(&reported).unwrap();
        // A further consistent LOB so the estimate is recomputed with the previous one as
        // the range reference.
        let last =
            toward(7, Point::new(-700.0, 700.0), target, 0.1).with_sigma_rad(1f64.to_radians());
        let _ = t.add(&last).unwrap();
        (t.point_estimate().unwrap().position - target).norm()
    };
    let stated = run(4.0);
    let exact = run(0.0);
    assert!(stated < exact, "stated σ_pos: {stated} m, exact: {exact} m");
}

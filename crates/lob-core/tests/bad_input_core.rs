//! The bad-input catalogue at the core layer (issue 11, Deliver 5): every kind of bad value
//! gets its typed error, never a panic and never a non-finite "success".
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic, missing_docs)]

use lob_core::ellipse::EllipseError;
use lob_core::estimate::{EstimateError, Estimator};
use lob_core::geometry::{ConvexRegion, GeometryError};
use lob_core::prelude::*;
use lob_core::vocabulary::Named;

fn eps() -> HalfWidth {
    HalfWidth::from_deg(3.0).unwrap()
}

fn toward(p: Point, q: Point) -> Lob {
    Lob::new(p, Angle::of_vector(q.x - p.x, q.y - p.y), eps()).unwrap()
}

#[test]
fn nan_and_inf_inputs_are_typed_errors() {
    for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        assert!(matches!(
            Lob::new(Point::new(bad, 0.0), Angle::from_deg(0.0), eps()),
            Err(InputError::NonFinite { .. })
        ));
        assert!(matches!(
            Lob::new(Point::zeros(), Angle::from_rad(bad), eps()),
            Err(InputError::NonFinite { .. })
        ));
        assert!(HalfWidth::from_deg(bad).is_err());
        assert!(ConvexRegion::<16>::from_search_area(&SearchArea::square(
            Point::new(bad, 0.0),
            1e3
        ))
        .is_err());
        assert!(
            ConvexRegion::<16>::from_search_area(&SearchArea::square(Point::zeros(), bad)).is_err()
        );
    }
}

#[test]
fn out_of_range_half_widths_are_typed_errors() {
    for deg in [0.0, -1.0, 90.0, 180.0] {
        assert!(
            matches!(
                HalfWidth::from_deg(deg),
                Err(InputError::HalfWidthOutOfRange { .. })
            ),
            "{deg}"
        );
    }
    assert!(matches!(
        ConvexRegion::<16>::from_search_area(&SearchArea::square(Point::zeros(), -5.0)),
        Err(GeometryError::InvalidSearchArea { .. })
    ));
}

#[test]
fn empty_one_and_duplicate_lobs_give_typed_estimator_errors() {
    let a = toward(Point::new(-1000.0, 0.0), Point::zeros());
    for est in Estimator::ALL {
        assert!(est.estimate(&[]).is_err(), "{} on no LOBs", est.name());
        assert!(est.estimate(&[a]).is_err(), "{} on one LOB", est.name());
        // The same LOB twice is one line: ill-conditioned, not an estimate.
        match est.estimate(&[a, a, a]) {
            Err(EstimateError::IllConditioned { .. } | EstimateError::TooFewLobs { .. }) => {}
            Err(e) => panic!("{}: unexpected error {e}", est.name()),
            Ok(e) => panic!("{}: duplicate LOBs gave {:?}", est.name(), e.position),
        }
    }
}

#[test]
fn huge_coordinates_never_give_a_non_finite_success() {
    let far = Point::new(1e300, -1e300);
    let lobs = [
        toward(far, Point::zeros()),
        toward(Point::new(-1e300, 1e300), Point::new(1.0, 1.0)),
        toward(Point::new(1e300, 1e300), Point::new(-1.0, 1.0)),
    ];
    for est in Estimator::ALL {
        if let Ok(e) = est.estimate(&lobs) {
            assert!(
                e.position.x.is_finite() && e.position.y.is_finite(),
                "{}",
                est.name()
            );
        }
    }
}

#[test]
fn degenerate_vertex_lists_are_typed_ellipse_errors() {
    let collinear = [
        Point::new(0.0, 0.0),
        Point::new(1.0, 1.0),
        Point::new(2.0, 2.0),
    ];
    for m in EllipseMethod::ALL {
        assert!(
            matches!(m.ellipse(&[]), Err(EllipseError::TooFewVertices { .. })),
            "{}",
            m.name()
        );
        assert!(m.ellipse(&[Point::zeros()]).is_err(), "{}", m.name());
        if let Ok(e) = m.ellipse(&collinear) {
            assert!(e.semi_major_m.is_finite() && e.semi_minor_m.is_finite());
        }
        let nan = [
            Point::new(f64::NAN, 0.0),
            Point::new(1.0, 0.0),
            Point::new(0.0, 1.0),
        ];
        assert!(
            m.ellipse(&nan).is_err(),
            "{} accepted NaN vertices",
            m.name()
        );
    }
}

#[test]
fn a_wedge_that_empties_the_region_is_refused_and_the_region_kept() {
    let mut f: ConvexRegion<32> =
        ConvexRegion::from_search_area(&SearchArea::square(Point::zeros(), 10_000.0)).unwrap();
    let _ = f
        .add_lob(&toward(Point::new(-1000.0, 0.0), Point::zeros()))
        .unwrap();
    let _ = f
        .add_lob(&toward(Point::new(0.0, -1000.0), Point::zeros()))
        .unwrap();
    let before: Vec<Point> = f.vertices().to_vec();
    // Points away from the region: would empty it.
    let bad = Lob::new(Point::new(1000.0, 0.0), Angle::from_deg(0.0), eps()).unwrap();
    assert!(matches!(
        f.add_lob(&bad),
        Err(GeometryError::WouldEmpty { .. })
    ));
    assert_eq!(f.vertices(), &before[..]);
}

#[test]
fn a_mission_with_more_targets_than_its_capacity_is_a_named_error() {
    use lob_core::plan::Preset;
    use lob_core::sim::{Mission, MissionConfig, SimError};
    let config = MissionConfig::thesis_multi(Preset::Default);
    assert!(config.targets.len() > 1);
    match Mission::<1>::new(&config, 1) {
        Err(SimError::InvalidConfig { what }) => {
            assert!(what.contains("target capacity"), "{what}")
        }
        Err(other) => panic!("wrong error: {other:?}"),
        Ok(_) => panic!(
            "a one-target mission accepted {} targets",
            config.targets.len()
        ),
    }
    // With room for every target the same configuration starts.
    assert!(Mission::<4>::new(&config, 1).is_ok());
}

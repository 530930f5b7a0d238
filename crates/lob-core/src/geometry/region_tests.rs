//! Degeneracy unit tests and geometric property tests for [`ConvexRegion`] (SPEC §3).

use super::*;
use crate::angle::{Angle, HalfWidth};
use crate::frame::{cross, Point};
use crate::lob::Lob;
use crate::math;
use proptest::prelude::*;

fn eps(deg: f64) -> HalfWidth {
    HalfWidth::from_deg(deg).unwrap()
}

fn lob(p: Point, bearing_deg: f64, eps_deg: f64) -> Lob {
    Lob::new(p, Angle::from_deg(bearing_deg), eps(eps_deg)).unwrap()
}

/// A LOB from `p` toward `q` with a bearing error of `err_deg`.
fn lob_toward(p: Point, q: Point, err_deg: f64, eps_deg: f64) -> Lob {
    let d = q - p;
    Lob::new(
        p,
        Angle::from_rad(math::atan2(d.y, d.x) + err_deg.to_radians()),
        eps(eps_deg),
    )
    .unwrap()
}

fn square<const N: usize>(c: Point, h: f64) -> ConvexRegion<N> {
    ConvexRegion::from_search_area(&SearchArea::square(c, h)).unwrap()
}

/// Convex and counter-clockwise (every turn left, up to rounding), no duplicate vertices.
fn assert_convex_ccw<const N: usize>(r: &ConvexRegion<N>) {
    let v = r.vertices();
    let n = v.len();
    assert!(n >= 3, "degenerate region {v:?}");
    assert!(r.area_m2() > 0.0, "not CCW: {v:?}");
    for i in 0..n {
        let a = v[i];
        let b = v[(i + 1) % n];
        let c = v[(i + 2) % n];
        let (u, w) = (b - a, c - b);
        assert!(u.norm() > r.tolerance_m(), "duplicate vertices {v:?}");
        // Sine of the turn, allowing rounding only.
        assert!(
            cross(u, w) >= -1e-9 * u.norm() * w.norm(),
            "reflex vertex {} in {v:?}",
            (i + 1) % n
        );
    }
}

/// Everything observable about a region, floats as bits.
type Snapshot = (Vec<(u64, u64)>, Vec<EdgeSource>, Vec<bool>, u32, bool);

fn bits<const N: usize>(r: &ConvexRegion<N>) -> Snapshot {
    (
        r.vertices()
            .iter()
            .map(|p| (p.x.to_bits(), p.y.to_bits()))
            .collect(),
        r.edge_sources().to_vec(),
        r.on_search_area().to_vec(),
        r.lob_count(),
        r.is_simplified(),
    )
}

// ---------------------------------------------------------------- degeneracies

#[test]
fn capacity_below_minimum_is_refused() {
    let r: Result<ConvexRegion<4>, _> =
        ConvexRegion::from_search_area(&SearchArea::square(Point::zeros(), 1.0));
    assert_eq!(
        r.err(),
        Some(GeometryError::Capacity {
            len: MIN_CAPACITY,
            capacity: 4
        })
    );
}

#[test]
fn repeated_lob_is_unchanged_and_parallel_lines_make_no_duplicates() {
    let mut r: ConvexRegion<16> = square(Point::zeros(), 10_000.0);
    let a = lob(Point::new(-1000.0, 0.0), 0.0, 3.0);
    let b = lob(Point::new(0.0, -1000.0), 90.0, 3.0);
    assert_eq!(r.add_lob(&a).unwrap(), ClipOutcome::Clipped);
    assert_eq!(r.add_lob(&b).unwrap(), ClipOutcome::Clipped);
    let before = bits(&r);
    // The same LOB again, and a line parallel to an edge 1e-9 m inside it.
    assert_eq!(r.add_lob(&a).unwrap(), ClipOutcome::Unchanged);
    assert_eq!(r.add_lob(&b).unwrap(), ClipOutcome::Unchanged);
    let shifted = lob(Point::new(0.0, -1000.0 + 1e-9), 90.0, 3.0);
    assert_eq!(r.add_lob(&shifted).unwrap(), ClipOutcome::Unchanged);
    assert_eq!(bits(&r).0, before.0);
    assert_eq!(r.lob_count(), 5);
    assert_convex_ccw(&r);
}

#[test]
fn antiparallel_coincident_lines_empty_the_region() {
    // LOB 1 from the origin toward +y, ε = 10°: F lies right of its high ray (100°).
    let mut r: ConvexRegion<16> = square(Point::zeros(), 10_000.0);
    let first = lob(Point::zeros(), 90.0, 10.0);
    let _ = r.add_lob(&first).unwrap();
    let before = bits(&r);
    // LOB 2 from far up that ray, its own high ray pointing back along the same line
    // (antiparallel): F ∩ W is a segment, i.e. empty.
    let p = Angle::from_deg(100.0).unit() * 5000.0;
    let second = lob(p, -80.0 - 10.0, 10.0);
    assert_eq!(
        r.add_lob(&second),
        Err(GeometryError::WouldEmpty { lob_index: 1 })
    );
    assert_eq!(bits(&r), before);
    // Moved 1 m across the line the overlap is a thin but real sliver.
    let normal = Angle::from_deg(100.0 - 90.0).unit();
    let second = lob(p + normal * 1.0, -80.0 - 10.0, 10.0);
    assert_eq!(r.add_lob(&second).unwrap(), ClipOutcome::Clipped);
    assert_convex_ccw(&r);
    assert!(r.area_m2() > 0.0 && r.area_m2() < 5000.0 * 2.0);
}

#[test]
fn agent_inside_region_makes_its_apex_a_vertex() {
    let mut r: ConvexRegion<16> = square(Point::zeros(), 10_000.0);
    let truth = Point::new(10.0, 20.0);
    let _ = r
        .add_lob(&lob_toward(Point::new(-1000.0, 0.0), truth, 0.0, 10.0))
        .unwrap();
    let _ = r
        .add_lob(&lob_toward(Point::new(0.0, -1000.0), truth, 0.0, 10.0))
        .unwrap();
    let area = r.area_m2();
    // The agent is now inside F (at the truth's neighbour) and looks away toward +x.
    let apex = Point::new(0.0, 10.0);
    assert!(r.contains(apex));
    let _ = r.add_lob(&lob(apex, 0.0, 20.0)).unwrap();
    assert_convex_ccw(&r);
    assert!(r.area_m2() < area);
    assert!(r.vertices().iter().any(|v| (v - apex).norm() < 1e-6));
    // Every vertex is inside the wedge (the cone, not the double cone).
    let w = Wedge::new(apex, Angle::from_deg(0.0), eps(20.0));
    for v in r.vertices() {
        let d = v - apex;
        assert!(d.x >= -1e-6, "vertex {v:?} behind the agent");
        let _ = w;
    }
}

#[test]
fn agent_at_a_vertex_of_the_region() {
    let mut r: ConvexRegion<16> = square(Point::zeros(), 1000.0);
    // The agent at the square's corner, then the same corner again with another bearing.
    let corner = Point::new(-1000.0, -1000.0);
    let _ = r.add_lob(&lob(corner, 45.0, 10.0)).unwrap();
    assert_convex_ccw(&r);
    let _ = r.add_lob(&lob(corner, 47.0, 10.0)).unwrap();
    assert_convex_ccw(&r);
    assert!(r.vertices().iter().any(|v| (v - corner).norm() < 1e-6));
    assert!(!r.is_bounded()); // the apex is a search-area corner
}

#[test]
fn repeated_positions_keep_the_region_small_and_clean() {
    let mut r: ConvexRegion<32> = square(Point::zeros(), 100_000.0);
    let truth = Point::new(300.0, 400.0);
    let mut rng = crate::sim::SimRng::new(7, 0);
    // Fifty LOBs from each of three fixed positions, errors within ε.
    for k in 0..150 {
        let p = [
            Point::new(-2000.0, 0.0),
            Point::new(0.0, -2000.0),
            Point::new(2000.0, 1000.0),
        ][k % 3];
        let err = rng.uniform_range(-2.9, 2.9);
        let _ = r.add_lob(&lob_toward(p, truth, err, 3.0)).unwrap();
        assert_convex_ccw(&r);
        assert!(r.contains(truth));
    }
    assert!(r.is_bounded());
    assert!(r.len() <= 12, "{} vertices", r.len());
}

#[test]
fn nearly_coincident_vertices_are_merged() {
    let mut r: ConvexRegion<16> = square(Point::zeros(), 1000.0);
    // A wedge whose low ray passes 1e-8 m beside the corner (1000, 1000): the cut would
    // create a vertex next to the corner; it is merged instead.
    let apex = Point::new(-1000.0, -1000.0);
    let dir = Point::new(1.0, 1.0 - 1e-11).normalize();
    let low = math::atan2(dir.y, dir.x);
    let bearing = low + 30f64.to_radians();
    let w = Wedge::new(
        apex,
        Angle::from_rad(bearing),
        HalfWidth::from_deg(30.0).unwrap(),
    );
    let _ = r.add_wedge(&w).unwrap();
    assert_convex_ccw(&r);
    let near = r
        .vertices()
        .iter()
        .filter(|v| (*v - Point::new(1000.0, 1000.0)).norm() < 1e-3)
        .count();
    assert_eq!(near, 1, "{:?}", r.vertices());
}

#[test]
fn wedge_containing_region_changes_nothing_bit_for_bit() {
    let mut r: ConvexRegion<16> = square(Point::zeros(), 10.0);
    let before = bits(&r);
    let wide = lob(Point::new(-100_000.0, 0.0), 0.0, 30.0);
    assert_eq!(r.add_lob(&wide).unwrap(), ClipOutcome::Unchanged);
    let after = bits(&r);
    assert_eq!(after.0, before.0);
    assert_eq!(after.3, 1);
}

#[test]
fn extreme_scales_100_km_area_metre_region_far_from_origin() {
    // UTM-like coordinates: millions of metres from the origin; a ±100 km area and a
    // final region of metres. Compare with the same geometry at the origin.
    let offset = Point::new(3.5e6, 5.2e6);
    let truth = Point::new(12.3, -4.5);
    let mut near: ConvexRegion<32> = square(Point::zeros(), 100_000.0);
    let mut far: ConvexRegion<32> = square(offset, 100_000.0);
    for k in 0..40 {
        let ang = k as f64 * 0.37;
        let p = truth + Point::new(math::cos(ang), math::sin(ang)) * (5000.0 - 120.0 * k as f64);
        let err = 0.4 * math::sin(k as f64 * 1.7);
        let _ = near.add_lob(&lob_toward(p, truth, err, 0.5)).unwrap();
        let _ = far
            .add_lob(&lob_toward(p + offset, truth + offset, err, 0.5))
            .unwrap();
        assert_convex_ccw(&near);
        assert_convex_ccw(&far);
        assert!(near.contains(truth));
        assert!(far.contains(truth + offset));
    }
    assert!(near.is_bounded() && far.is_bounded());
    let (a, b) = (near.area_m2(), far.area_m2());
    assert!(a < 50.0, "final region {a} m²");
    assert!(
        (a - b).abs() <= 1e-3 * a,
        "translation changed the area: {a} vs {b}"
    );
}

#[test]
fn user_polygon_search_area() {
    // Clockwise pentagon: stored counter-clockwise.
    let cw = [
        Point::new(0.0, 1000.0),
        Point::new(950.0, 300.0),
        Point::new(600.0, -800.0),
        Point::new(-600.0, -800.0),
        Point::new(-950.0, 300.0),
    ];
    let mut r: ConvexRegion<16> =
        ConvexRegion::from_search_area(&SearchArea::polygon(&cw)).unwrap();
    assert_eq!(r.len(), 5);
    assert!(r.area_m2() > 0.0);
    assert!(!r.is_bounded());
    let truth = Point::new(50.0, 60.0);
    let _ = r
        .add_lob(&lob_toward(Point::new(-700.0, 0.0), truth, 0.0, 3.0))
        .unwrap();
    assert!(!r.is_bounded());
    let _ = r
        .add_lob(&lob_toward(Point::new(0.0, -700.0), truth, 0.0, 3.0))
        .unwrap();
    assert!(r.is_bounded());
    assert!(r.contains(truth));

    // A duplicated vertex is merged; a pentagram and a dent are refused.
    let dup = [cw[0], cw[1], cw[1], cw[2], cw[3], cw[4]];
    let r: ConvexRegion<16> = ConvexRegion::from_search_area(&SearchArea::polygon(&dup)).unwrap();
    assert_eq!(r.len(), 5);
    let star: [Point; 5] = core::array::from_fn(|k| {
        let a = (k * 2) as f64 * math::TAU / 5.0;
        Point::new(math::cos(a), math::sin(a))
    });
    assert!(matches!(
        ConvexRegion::<16>::from_search_area(&SearchArea::polygon(&star)),
        Err(GeometryError::InvalidSearchArea { .. })
    ));
    let dent = [
        Point::new(0.0, 0.0),
        Point::new(2.0, 0.0),
        Point::new(1.0, 0.5),
        Point::new(2.0, 2.0),
        Point::new(0.0, 2.0),
    ];
    assert!(matches!(
        ConvexRegion::<16>::from_search_area(&SearchArea::polygon(&dent)),
        Err(GeometryError::InvalidSearchArea { .. })
    ));
}

#[test]
fn vertex_touching_the_search_area_means_unbounded() {
    // Two wedges whose apexes sit on the square's boundary: no search-area *edge* is
    // left, but two vertices lie on the boundary, so F is not bounded.
    let mut r: ConvexRegion<16> = square(Point::zeros(), 1000.0);
    let _ = r
        .add_lob(&lob(Point::new(0.0, -1000.0), 90.0, 10.0))
        .unwrap();
    let _ = r
        .add_lob(&lob(Point::new(0.0, 1000.0), -90.0, 10.0))
        .unwrap();
    assert_convex_ccw(&r);
    assert_eq!(r.len(), 4);
    assert!(!r.edge_sources().contains(&EdgeSource::SearchArea));
    assert!(!r.is_bounded());
    // A third LOB cuts both apexes off: bounded.
    let _ = r.add_lob(&lob(Point::new(-1000.0, 0.0), 0.0, 5.0)).unwrap();
    assert!(r.is_bounded());
}

// ---------------------------------------------------------------- properties

/// Is `q` on the boundary of the axis-aligned square (within `tol`)?
fn on_square_boundary(q: Point, c: Point, h: f64, tol: f64) -> bool {
    let d = q - c;
    let inside = d.x.abs() <= h + tol && d.y.abs() <= h + tol;
    inside && ((d.x.abs() - h).abs() <= tol || (d.y.abs() - h).abs() <= tol)
}

#[derive(Debug, Clone)]
struct Scene {
    truth: Point,
    eps_deg: f64,
    sensors: Vec<(Point, f64)>, // position, error (deg)
}

fn scene(max_lobs: usize) -> impl Strategy<Value = Scene> {
    (
        (-5000.0..5000.0f64, -5000.0..5000.0f64),
        0.5..20.0f64,
        prop::collection::vec(
            (0.0..math::TAU, 50.0..30_000.0f64, -1.0..1.0f64),
            1..max_lobs,
        ),
    )
        .prop_map(|((tx, ty), eps_deg, raw)| {
            let truth = Point::new(tx, ty);
            let sensors = raw
                .into_iter()
                .map(|(ang, range, u)| {
                    (
                        truth + Point::new(math::cos(ang), math::sin(ang)) * range,
                        u * eps_deg,
                    )
                })
                .collect();
            Scene {
                truth,
                eps_deg,
                sensors,
            }
        })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    /// Convex and CCW after every add; the truth stays inside when every error ≤ ε;
    /// `is_bounded` is exactly "no vertex on the search-area boundary".
    #[test]
    fn region_is_convex_and_keeps_the_truth(s in scene(40)) {
        let c = s.truth + Point::new(1234.0, -987.0);
        let h = 100_000.0;
        let mut r: ConvexRegion<64> = square(c, h);
        for (p, err) in &s.sensors {
            let out = r.add_lob(&lob_toward(*p, s.truth, *err, s.eps_deg));
            prop_assert!(out.is_ok(), "{out:?}");
            assert_convex_ccw(&r);
            prop_assert!(r.contains(s.truth));
            let touching = r.vertices().iter().any(|v| on_square_boundary(*v, c, h, 1e-6));
            prop_assert_eq!(r.is_bounded(), !touching);
            for (i, src) in r.edge_sources().iter().enumerate() {
                if *src == EdgeSource::SearchArea {
                    prop_assert!(r.on_search_area()[i] && r.on_search_area()[(i + 1) % r.len()]);
                }
            }
        }
    }

    /// Under capacity overflow the stored region contains the exact region (every
    /// vertex of a large-capacity run) and the truth.
    #[test]
    fn overflow_keeps_a_superset(s in scene(60)) {
        let mut small: ConvexRegion<6> = square(s.truth, 50_000.0);
        let mut exact: ConvexRegion<256> = square(s.truth, 50_000.0);
        for (p, err) in &s.sensors {
            let l = lob_toward(*p, s.truth, *err, s.eps_deg);
            prop_assert!(exact.add_lob(&l).is_ok());
            prop_assert!(small.add_lob(&l).is_ok());
            prop_assert!(small.len() <= 6);
            assert_convex_ccw(&small);
            prop_assert!(small.contains(s.truth));
            let tol = 1e-6 * (1.0 + exact.vertices().iter().fold(0.0f64, |m, v| m.max((v - s.truth).amax())));
            for v in exact.vertices() {
                prop_assert!(small.clone().with_tolerance_m(tol).contains(*v),
                    "exact vertex {v:?} outside the simplified region {:?}", small.vertices());
            }
            if exact.len() > 6 {
                prop_assert!(small.is_simplified());
            }
        }
    }

    /// A wedge that contains F changes nothing; a wedge that misses F is refused and
    /// leaves the state bit-identical.
    #[test]
    fn unchanged_and_would_empty(s in scene(12), dir in 0.0..math::TAU, gap in 1.0..5000.0f64,
                                 half_deg in 1.0..60.0f64) {
        let mut r: ConvexRegion<64> = square(s.truth, 100_000.0);
        for (p, err) in &s.sensors {
            let _ = r.add_lob(&lob_toward(*p, s.truth, *err, s.eps_deg)).unwrap();
        }
        let before = bits(&r);
        let u = Point::new(math::cos(dir), math::sin(dir));
        let centroid = r.vertices().iter().fold(Point::zeros(), |a, v| a + v) / r.len() as f64;
        let reach = r.vertices().iter().fold(0.0f64, |m, v| m.max((v - centroid).dot(&u)));

        // Behind the apex, looking away: empty.
        let apex = centroid + u * (reach + gap);
        let away = Wedge::new(apex, Angle::from_rad(dir), HalfWidth::from_deg(half_deg).unwrap());
        prop_assert!(!r.admits(&away));
        prop_assert_eq!(r.add_wedge(&away), Err(GeometryError::WouldEmpty { lob_index: before.3 }));
        prop_assert_eq!(bits(&r), before.clone());

        // Far away, looking at F with a half-width that covers every vertex: unchanged.
        let apex = centroid - u * (reach + gap) * 10.0;
        let need = r.vertices().iter().fold(0.0f64, |m, v| {
            let d = v - apex;
            m.max(Angle::of_vector(d.x, d.y).diff(Angle::from_rad(dir)).rad().abs())
        });
        let half = (need * 1.01 + 1e-9).to_degrees();
        if half < 89.0 {
            let cover = Wedge::new(apex, Angle::from_rad(dir), HalfWidth::from_deg(half).unwrap());
            prop_assert_eq!(r.add_wedge(&cover), Ok(ClipOutcome::Unchanged));
            let after = bits(&r);
            prop_assert_eq!(after.0, before.0);
            prop_assert_eq!(after.3, before.3 + 1);
        }
    }

    /// The fast run-based clip and the general streaming pass give the same region.
    #[test]
    fn fast_path_matches_general_pass(s in scene(40)) {
        let mut fast: ConvexRegion<64> = square(s.truth, 100_000.0);
        let mut general: ConvexRegion<64> = square(s.truth, 100_000.0);
        general.general_only = true;
        for (p, err) in &s.sensors {
            let l = lob_toward(*p, s.truth, *err, s.eps_deg);
            let (a, b) = (fast.add_lob(&l), general.add_lob(&l));
            prop_assert_eq!(a, b);
            prop_assert_eq!(fast.len(), general.len());
            for (i, v) in fast.vertices().iter().enumerate() {
                let j = general.vertices().iter().position(|w| (w - v).norm() <= 1e-9 * (1.0 + v.amax()));
                prop_assert!(j.is_some(), "fast vertex {v:?} missing in {:?}", general.vertices());
                if let Some(j) = j {
                    prop_assert_eq!(fast.edge_sources()[i], general.edge_sources()[j]);
                    prop_assert_eq!(fast.on_search_area()[i], general.on_search_area()[j]);
                }
            }
        }
    }
}

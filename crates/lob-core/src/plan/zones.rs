//! No-fly zones and the operating fence (SPEC §5.6), checked along the whole flown step.
//!
//! [`Zones::clearance_m`] gives the smallest distance from a flown step ([`StepPath`]: a
//! chord segment or a circular arc) to any zone: positive when the path stays clear by that
//! much, negative (by roughly the penetration depth) when it enters a zone or leaves the
//! fence. Circles are exact for segments and arcs; polygons are exact for segments and use
//! eight sub-chords with their sagitta as a conservative margin for arcs; a curved step in
//! wind ([`StepPath::Curve`]) is its polyline less its slack.

use crate::frame::Point;
use crate::geometry::predicates::segment_distance;
pub use crate::geometry::predicates::{point_in_polygon, segments_intersect};
use crate::kinematics::StepPath;
use crate::math;

use super::region_keep_out::KeepOutPolygon;

/// A circular zone (an obstacle of a scenario's `[zones]`, [`super::zone_config::CircleZone`]).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct Circle {
    /// Centre, metres.
    pub center: Point,
    /// Radius, metres (> 0).
    pub radius_m: f64,
}

/// The zones the path must avoid: keep-out circles around estimated targets, circular and
/// polygonal obstacles, and a fence the path must stay inside. Borrowed, no allocation.
#[derive(Debug, Clone, Copy, Default)]
pub struct Zones<'a> {
    /// Keep-out radius around each estimated target, metres (thesis Eq. 4.1): a path
    /// closer to an estimate than this is unsafe.
    pub keep_out_radius_m: Option<f64>,
    /// Extra radius the planner keeps around the keep-out circles where it can, metres
    /// (≥ 0): stand-off guidance orbits outside it, the optimizer treats it as part of the
    /// keep-out. It follows the estimates' uncertainty (see
    /// [`super::KeepOutMargin`]); paths inside it are not unsafe.
    pub keep_out_margin_m: f64,
    /// Current target estimates the keep-out circles are centred on.
    pub estimates: &'a [Point],
    /// The targets' keep-out sets ([`super::KeepOut::Region`], SPEC §5.6a): a path closer
    /// than the keep-out radius to any point of one is unsafe. Empty with
    /// [`super::KeepOut::Estimate`].
    pub keep_out_regions: &'a [KeepOutPolygon],
    /// Circular obstacles.
    pub circles: &'a [Circle],
    /// Polygonal obstacles (simple polygons, vertices in order).
    pub polygons: &'a [&'a [Point]],
    /// The operating fence (a simple polygon), if any.
    pub fence: Option<&'a [Point]>,
}

/// Sub-chords per arc for polygon checks.
const ARC_PIECES: usize = 8;

impl<'a> Zones<'a> {
    /// The zones the planner plans with (SPEC §5.6): the keep-out radius and margin of
    /// `margin` ([`super::KeepOutMargin::planning_m`]) fed with `uncertainty_m` (the
    /// largest CRLB 1σ semi-major of the acquired tracks; used only by the `uncertainty`
    /// margin). Without a keep-out radius the zones are returned unchanged.
    #[must_use]
    pub fn with_keep_out_margin(self, margin: super::KeepOutMargin, uncertainty_m: f64) -> Self {
        let Some(r) = self.keep_out_radius_m else {
            return self;
        };
        let (radius, margin_m) = margin.planning_m(r, uncertainty_m);
        Zones {
            keep_out_radius_m: Some(radius),
            keep_out_margin_m: margin_m,
            ..self
        }
    }

    /// Are there any zones at all?
    #[must_use]
    pub fn is_empty(&self) -> bool {
        (self.keep_out_radius_m.is_none()
            || (self.estimates.is_empty() && self.keep_out_regions.is_empty()))
            && self.circles.is_empty()
            && self.polygons.is_empty()
            && self.fence.is_none()
    }

    /// The clearance of the flown path from every zone, metres (`INFINITY` without zones;
    /// negative when the path enters a zone or leaves the fence).
    #[must_use]
    pub fn clearance_m(&self, path: &StepPath) -> f64 {
        let mut c = f64::INFINITY;
        if let Some(r) = self.keep_out_radius_m {
            for e in self.estimates {
                c = c.min(path.distance_to(*e) - r);
            }
            for k in self.keep_out_regions {
                c = c.min(polygon_clearance(path, k.vertices(), false) - r);
            }
        }
        for z in self.circles {
            c = c.min(path.distance_to(z.center) - z.radius_m);
        }
        for poly in self.polygons {
            c = c.min(polygon_clearance(path, poly, false));
        }
        if let Some(fence) = self.fence {
            c = c.min(polygon_clearance(path, fence, true));
        }
        c
    }
}

/// Clearance of a path from a polygon obstacle (`inside_ok = false`) or from the boundary
/// of a fence it must stay inside (`inside_ok = true`).
fn polygon_clearance(path: &StepPath, poly: &[Point], inside_ok: bool) -> f64 {
    if poly.len() < 3 {
        return f64::INFINITY;
    }
    match *path {
        StepPath::Segment { start, end } => segment_polygon_clearance(start, end, poly, inside_ok),
        StepPath::Curve {
            ref points,
            slack_m,
        } => {
            let mut c = f64::INFINITY;
            for pair in points.windows(2) {
                c = c.min(segment_polygon_clearance(pair[0], pair[1], poly, inside_ok) - slack_m);
            }
            c
        }
        StepPath::Arc {
            radius_m,
            sweep_rad,
            ..
        } => {
            let piece = math::abs(sweep_rad) / ARC_PIECES as f64;
            let sagitta = radius_m * (1.0 - math::cos(0.5 * piece));
            let mut c = f64::INFINITY;
            let mut a = path.point_at(0.0);
            for i in 1..=ARC_PIECES {
                let b = path.point_at(i as f64 / ARC_PIECES as f64);
                c = c.min(segment_polygon_clearance(a, b, poly, inside_ok) - sagitta);
                a = b;
            }
            c
        }
    }
}

/// The clearance of the segment `a`–`b` from the polygon obstacle `poly`, metres
/// (negative when it enters it).
pub(crate) fn segment_polygon_distance_m(a: Point, b: Point, poly: &[Point]) -> f64 {
    segment_polygon_clearance(a, b, poly, false)
}

fn segment_polygon_clearance(a: Point, b: Point, poly: &[Point], inside_ok: bool) -> f64 {
    let n = poly.len();
    let mut min_d = f64::INFINITY;
    let mut crosses = false;
    for i in 0..n {
        let p = poly[i];
        let q = poly[(i + 1) % n];
        if segments_intersect(a, b, p, q) {
            crosses = true;
        }
        min_d = min_d
            .min(segment_distance(p, q, a))
            .min(segment_distance(p, q, b))
            .min(segment_distance(a, b, p))
            .min(segment_distance(a, b, q));
    }
    let a_in = point_in_polygon(a, poly);
    let b_in = point_in_polygon(b, poly);
    let violated = if inside_ok {
        crosses || !a_in || !b_in
    } else {
        crosses || a_in || b_in
    };
    if violated {
        // Depth: how far the violating end point is past the boundary (at least a sliver).
        let depth = if inside_ok {
            let da = if a_in {
                0.0
            } else {
                point_boundary_distance(a, poly)
            };
            let db = if b_in {
                0.0
            } else {
                point_boundary_distance(b, poly)
            };
            da.max(db)
        } else {
            let da = if a_in {
                point_boundary_distance(a, poly)
            } else {
                0.0
            };
            let db = if b_in {
                point_boundary_distance(b, poly)
            } else {
                0.0
            };
            da.max(db)
        };
        -(depth.max(1e-3))
    } else {
        min_d
    }
}

fn point_boundary_distance(q: Point, poly: &[Point]) -> f64 {
    let n = poly.len();
    (0..n)
        .map(|i| segment_distance(poly[i], poly[(i + 1) % n], q))
        .fold(f64::INFINITY, f64::min)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::angle::Angle;
    use crate::kinematics::{AgentState, Kinematics, Motion};

    const SQUARE: [Point; 4] = [
        Point::new(0.0, 0.0),
        Point::new(100.0, 0.0),
        Point::new(100.0, 100.0),
        Point::new(0.0, 100.0),
    ];

    #[test]
    fn segment_through_circle_is_caught_even_if_endpoints_are_clear() {
        let circles = [Circle {
            center: Point::new(50.0, 0.0),
            radius_m: 10.0,
        }];
        let z = Zones {
            circles: &circles,
            ..Zones::default()
        };
        let path = StepPath::Segment {
            start: Point::new(0.0, 0.0),
            end: Point::new(100.0, 0.0),
        };
        assert!(z.clearance_m(&path) < 0.0);
        let clear = StepPath::Segment {
            start: Point::new(0.0, 20.0),
            end: Point::new(100.0, 20.0),
        };
        assert!((z.clearance_m(&clear) - 10.0).abs() < 1e-9);
    }

    #[test]
    fn polygon_crossing_and_fence() {
        let polys: [&[Point]; 1] = [&SQUARE];
        let z = Zones {
            polygons: &polys,
            ..Zones::default()
        };
        let through = StepPath::Segment {
            start: Point::new(-10.0, 50.0),
            end: Point::new(110.0, 50.0),
        };
        assert!(z.clearance_m(&through) < 0.0);
        let beside = StepPath::Segment {
            start: Point::new(-10.0, 150.0),
            end: Point::new(110.0, 150.0),
        };
        assert!((z.clearance_m(&beside) - 50.0).abs() < 1e-9);
        let f = Zones {
            fence: Some(&SQUARE),
            ..Zones::default()
        };
        assert!(f.clearance_m(&through) < 0.0);
        let inside = StepPath::Segment {
            start: Point::new(10.0, 50.0),
            end: Point::new(90.0, 50.0),
        };
        assert!((f.clearance_m(&inside) - 10.0).abs() < 1e-9);
    }

    #[test]
    fn a_step_is_kept_the_radius_from_every_point_of_a_keep_out_region() {
        use crate::angle::HalfWidth;
        use crate::geometry::SearchArea;
        use crate::plan::region_keep_out::region_keep_out;
        use crate::track::{Observation, Track, TrackConfig};
        let mut t: Track<32, 64> = Track::new(
            &SearchArea::square(Point::zeros(), 10_000.0),
            TrackConfig::default(),
        )
        .unwrap();
        let eps = HalfWidth::from_deg(3.0).unwrap();
        for (i, p) in [Point::new(-2000.0, 0.0), Point::new(0.0, -2000.0)]
            .into_iter()
            .enumerate()
        {
            let obs = Observation::new(i as u32, p, Angle::of_vector(-p.x, -p.y), eps);
            let _ = t.add(&obs).unwrap();
        }
        let k = [region_keep_out(&t, 1000.0).unwrap()];
        let z = Zones {
            keep_out_radius_m: Some(300.0),
            keep_out_regions: &k,
            ..Zones::default()
        };
        assert!(!z.is_empty());
        // A step 200 m beside the region's far corner is unsafe; one 400 m off is clear,
        // by the distance to the region less the radius.
        let far = k[0]
            .vertices()
            .iter()
            .copied()
            .fold(
                Point::zeros(),
                |a, v| if v.norm() > a.norm() { v } else { a },
            );
        let dir = far.normalize();
        for (offset, safe) in [(200.0, false), (400.0, true)] {
            let p = far + dir * offset;
            let path = StepPath::Segment {
                start: p,
                end: p + Point::new(-dir.y, dir.x) * 10.0,
            };
            assert_eq!(z.clearance_m(&path) > 0.0, safe, "{offset}");
        }
        // The estimate alone (no region) does not see it.
        let e = [Point::zeros()];
        let est = Zones {
            keep_out_radius_m: Some(300.0),
            estimates: &e,
            ..Zones::default()
        };
        let p = far + dir * 200.0;
        assert!(est.clearance_m(&StepPath::Segment { start: p, end: p }) > 0.0);
    }

    #[test]
    fn arc_bulging_into_a_circle_is_caught() {
        // An arc turning left bulges left of its chord; a zone just left of the chord's
        // middle is missed by the chord but hit by the arc.
        let k = Kinematics::new(16.0, 10.0, 3f64.to_radians(), Motion::Arc).unwrap();
        let s = AgentState::new(Point::new(0.0, 0.0), Angle::ZERO);
        let arc = k.flown_step(&s, 30f64.to_radians());
        let chord = StepPath::Segment {
            start: arc.start(),
            end: arc.end(),
        };
        let mid = arc.point_at(0.5);
        let circles = [Circle {
            center: mid + (mid - (arc.start() + arc.end()) * 0.5).normalize() * 2.0,
            radius_m: 3.0,
        }];
        let z = Zones {
            circles: &circles,
            ..Zones::default()
        };
        assert!(z.clearance_m(&arc) < 0.0);
        assert!(z.clearance_m(&chord) > 0.0);
    }
}

//! Stand-off guidance (SPEC §5.2, §5.6): the `default` preset's refine phase.
//!
//! A wedge of half-width ε taken at range r is about 2·r·tan ε wide, so the feasible region
//! shrinks fastest when the LOBs are taken close to the target and from many directions.
//! The guidance flies each step so that its path is tangent to a circle around the aim
//! point (the current estimate) and then keeps turning around it:
//!
//! * with a keep-out circle (thesis Eq. 4.1) the circle is the planning keep-out radius
//!   (the keep-out radius plus the uncertainty margin, see [`super::KeepOutMargin`]) plus
//!   the planner's [`super::SAFETY_MARGIN_M`]: the agent approaches on a tangent and holds
//!   the tightest orbit outside the keep-out that the turn rate allows;
//! * in open sky the circle is the pass-by radius: the agent flies past the target at that
//!   distance and then turns at the full rate, crossing the bearings of the earlier LOBs.
//!
//! Of the two tangents the one nearer the current heading is flown, so the orbit keeps its
//! direction. The chosen turn is then checked like every planned turn (whole flown step and
//! a full-rate escape, [`super::Planner::is_safe`]); an unsafe one is replaced by the safe
//! sampled turn nearest to it.

use crate::frame::Point;
use crate::kinematics::{AgentState, Kinematics, Motion};
use crate::math;

use super::region_keep_out::KeepOutPolygon;
use super::zones::Zones;

/// The chord direction (radians, math convention) from `position` that is tangent to the
/// circle of `radius_m` around `center`, on the side nearer `heading_rad`. Inside the
/// circle (or on it) it points along the circle and outward, away from the centre.
#[must_use]
pub fn tangent_direction_rad(
    position: Point,
    heading_rad: f64,
    center: Point,
    radius_m: f64,
) -> f64 {
    let d = center - position;
    let dist = d.norm();
    let bearing = math::atan2(d.y, d.x);
    // The angle between the bearing to the centre and the tangent.
    let off = if dist > radius_m {
        math::asin(radius_m / dist)
    } else {
        // On or inside the circle: along it, and outward the deeper inside.
        let depth = if radius_m > 0.0 {
            1.0 - dist / radius_m
        } else {
            0.0
        };
        0.5 * math::PI * (1.0 + 0.5 * depth.clamp(0.0, 1.0))
    };
    let left = bearing + off; // the centre on the right: a clockwise orbit
    let right = bearing - off; // the centre on the left: a counter-clockwise orbit
    if math::abs(wrap(left - heading_rad)) <= math::abs(wrap(right - heading_rad)) {
        left
    } else {
        right
    }
}

/// The chord direction (radians, math convention) of the next step of length `step_m` from
/// `position` around the circle of `radius_m` about `center`, on the side nearer
/// `heading_rad`, never closer to `center` than `hard_radius_m` (≤ `radius_m`).
///
/// The chord aims at the *vertex circle* √(radius² + (step/2)²): chords of one step that
/// start and end on it touch the circle at their midpoints, so an agent on it measures
/// every LOB at the vertex-circle radius, the closest a chord orbit outside the circle
/// allows. Outside the vertex circle the agent flies that chord or the tangent to the
/// circle ([`tangent_direction_rad`]), whichever turns less toward the centre (the
/// tangent while the agent is still far). Inside it (the centre moved towards the agent)
/// it flies the chord back to the vertex circle when that chord keeps `hard_radius_m`,
/// else the tangent. Flying tangents alone does not settle on the vertex circle: a
/// tangent whose touching point lies at distance t along it ends L − t beyond, so the
/// LOBs would alternate between a near and a far range.
#[must_use]
pub fn orbit_direction_rad(
    position: Point,
    heading_rad: f64,
    center: Point,
    radius_m: f64,
    hard_radius_m: f64,
    step_m: f64,
) -> f64 {
    let tangent = tangent_direction_rad(position, heading_rad, center, radius_m);
    let d = center - position;
    let dist = d.norm();
    let vertex_m = math::sqrt(radius_m * radius_m + 0.25 * step_m * step_m);
    if !(dist > hard_radius_m) || dist > vertex_m + step_m || !(step_m > 0.0) {
        return tangent;
    }
    // The end points at `step_m` from `position` on the vertex circle: `along` towards
    // the centre, `across` to either side.
    let along = (step_m * step_m - vertex_m * vertex_m + dist * dist) / (2.0 * dist);
    let across = math::sqrt((step_m * step_m - along * along).max(0.0));
    let bearing = math::atan2(d.y, d.x);
    let tangent_off = wrap(tangent - bearing);
    let side = if tangent_off >= 0.0 { 1.0 } else { -1.0 };
    let vertex_off = math::atan2(across, along);
    if dist >= vertex_m {
        // The larger angle from the centre turns less inward.
        return bearing + side * vertex_off.max(side * tangent_off);
    }
    // Inside the vertex circle: the chord's closest approach to the centre is the foot of
    // the perpendicular when that falls on the chord, else its nearer end.
    let foot = dist * math::cos(vertex_off);
    let closest = if foot <= 0.0 {
        dist
    } else if foot >= step_m {
        vertex_m
    } else {
        dist * math::sin(vertex_off)
    };
    if closest >= hard_radius_m {
        bearing + side * vertex_off
    } else {
        tangent
    }
}

/// The heading change that flies the next step tangent to the circle of `radius_m` around
/// `center` (clamped to ±ω_maxΔt). Chord motion flies the chord of
/// [`orbit_direction_rad`]; arc
/// motion aims its chord (direction ψ + Δψ/2) at the tangent of the circle widened by the
/// arc's sagitta, then bisects toward the outward turn if the arc still cuts the circle.
#[must_use]
pub fn stand_off_turn(
    kinematics: &Kinematics,
    state: &AgentState,
    center: Point,
    radius_m: f64,
    hard_radius_m: f64,
) -> f64 {
    let psi = state.heading.rad();
    match kinematics.motion() {
        Motion::Chord if wind_is_known(kinematics) => {
            // In wind: the same chord over the ground, flown with the wind correction.
            let (v, w) = (kinematics.speed_mps(), kinematics.wind_mps());
            let (course, step) = ground_course_and_step_m(kinematics, psi);
            let chord = orbit_direction_rad(
                state.position,
                course,
                center,
                radius_m,
                hard_radius_m,
                step,
            );
            let (heading, _) = super::wind::heading_for_course(chord, v, w);
            kinematics.clamp_turn(wrap(heading - psi))
        }
        Motion::Chord => {
            let step = kinematics.step_length_m();
            let chord =
                orbit_direction_rad(state.position, psi, center, radius_m, hard_radius_m, step);
            kinematics.clamp_turn(wrap(chord - psi))
        }
        Motion::Arc => {
            let chord = tangent_direction_rad(state.position, psi, center, radius_m);
            let turn = kinematics.clamp_turn(2.0 * wrap(chord - psi));
            // An arc bulges past its chord by its sagitta: aim at a wider circle.
            let sagitta = if math::abs(turn) > 1e-9 {
                let r = kinematics.step_length_m() / math::abs(turn);
                r * (1.0 - math::cos(0.5 * turn))
            } else {
                0.0
            };
            let chord = tangent_direction_rad(state.position, psi, center, radius_m + sagitta);
            let turn = kinematics.clamp_turn(2.0 * wrap(chord - psi));
            // Still inside (the correction is first order): bisect toward the outward
            // turn for the arc that just touches the circle.
            let clear = |t: f64| kinematics.flown_step(state, t).distance_to(center) >= radius_m;
            if (state.position - center).norm() <= radius_m || clear(turn) {
                return turn;
            }
            let (s, c) = state.heading.sin_cos();
            let d = center - state.position;
            let left = c * d.y - s * d.x > 0.0; // the centre on the left: inward is +
            let m = kinematics.max_turn_per_step_rad();
            let outward = if left { -m } else { m };
            if !clear(outward) {
                return outward;
            }
            let (mut inside, mut outside) = (turn, outward);
            for _ in 0..24 {
                let mid = 0.5 * (inside + outside);
                if clear(mid) {
                    outside = mid;
                } else {
                    inside = mid;
                }
            }
            outside
        }
    }
}

/// The orbit stand-off guidance flies ([`stand_off_turn`], [`region_stand_off_turn`]).
#[derive(Debug, Clone, Copy)]
pub enum StandOffOrbit<'a> {
    /// Around a point: the circle of `radius_m` about `center`, never closer than
    /// `hard_radius_m` ([`stand_off_turn`]).
    Circle {
        /// The aim point, metres.
        center: Point,
        /// The guidance circle's radius, metres.
        radius_m: f64,
        /// The radius the guidance never enters, metres (≤ `radius_m`).
        hard_radius_m: f64,
    },
    /// Around a convex keep-out set K: the boundary of K grown by `radius_m`
    /// ([`region_stand_off_turn`]; SPEC §5 item 6a).
    Region {
        /// K (convex).
        keep_out: &'a KeepOutPolygon,
        /// The guidance distance from K, metres.
        radius_m: f64,
        /// The distance from K the guidance never comes within, metres (≤ `radius_m`).
        hard_radius_m: f64,
    },
}

impl<'a> StandOffOrbit<'a> {
    /// The orbit around `aim`: the circle of `radius_m` (never within `hard_radius_m`),
    /// or, when `zones` hold keep-out sets ([`super::KeepOut::Region`]), the boundary of
    /// the one nearest `aim` grown by `hard_radius_m` less the keep-out radius plus
    /// the keep-out radius — K shrinks as LOBs are added once it is bounded, so the orbit
    /// needs no soft margin beyond the hard one.
    #[must_use]
    pub fn around(aim: Point, radius_m: f64, hard_radius_m: f64, zones: &Zones<'a>) -> Self {
        let nearest = zones
            .keep_out_regions
            .iter()
            .map(|k| (polygon_distance_m(aim, k.vertices()), k))
            .filter(|(_, k)| k.vertices().len() >= 3)
            .min_by(|a, b| a.0.total_cmp(&b.0));
        match nearest {
            Some((_, keep_out)) if zones.keep_out_radius_m.is_some() => StandOffOrbit::Region {
                keep_out,
                radius_m: hard_radius_m,
                hard_radius_m,
            },
            _ => StandOffOrbit::Circle {
                center: aim,
                radius_m,
                hard_radius_m,
            },
        }
    }

    /// The heading change that flies the next step of this orbit from `state` (clamped to
    /// ±ω_maxΔt). An arc-motion region orbit flies the circle about K's vertex mean that
    /// contains K grown by the radius.
    #[must_use]
    pub fn turn(&self, kinematics: &Kinematics, state: &AgentState) -> f64 {
        match *self {
            StandOffOrbit::Circle {
                center,
                radius_m,
                hard_radius_m,
            } => stand_off_turn(kinematics, state, center, radius_m, hard_radius_m),
            StandOffOrbit::Region {
                keep_out,
                radius_m,
                hard_radius_m,
            } => region_stand_off_turn(kinematics, state, keep_out, radius_m, hard_radius_m),
        }
    }
}

/// The heading change that flies the next step around the boundary of the convex set K
/// (`keep_out`) grown by `radius_m`, never within `hard_radius_m` of K where the
/// guidance can help it (clamped to ±ω_maxΔt).
///
/// K ⊕ r is the convex hull of the circles of radius r about K's vertices, so its tangent
/// from the vehicle is the outermost of those circles' tangents. Chord motion flies the
/// chord of [`region_orbit_direction_rad`] (over the ground, with the wind correction,
/// when a wind is known); arc motion flies [`stand_off_turn`] around the vertex mean with
/// the radius grown by K's extent from it (a circle that contains K ⊕ r).
#[must_use]
pub fn region_stand_off_turn(
    kinematics: &Kinematics,
    state: &AgentState,
    region: &KeepOutPolygon,
    radius_m: f64,
    hard_radius_m: f64,
) -> f64 {
    let psi = state.heading.rad();
    let keep_out = region.vertices();
    match kinematics.motion() {
        Motion::Chord if wind_is_known(kinematics) => {
            let (v, w) = (kinematics.speed_mps(), kinematics.wind_mps());
            let (course, step) = ground_course_and_step_m(kinematics, psi);
            let chord = region_orbit_direction_rad(
                state.position,
                course,
                keep_out,
                radius_m,
                hard_radius_m,
                step,
                upwind_pass_side(w, region.seen_from()),
            );
            let (heading, _) = super::wind::heading_for_course(chord, v, w);
            kinematics.clamp_turn(wrap(heading - psi))
        }
        Motion::Chord => {
            let step = kinematics.step_length_m();
            let chord = region_orbit_direction_rad(
                state.position,
                psi,
                keep_out,
                radius_m,
                hard_radius_m,
                step,
                None,
            );
            kinematics.clamp_turn(wrap(chord - psi))
        }
        Motion::Arc => {
            let center = vertex_mean(keep_out);
            let extent = keep_out
                .iter()
                .map(|v| (v - center).norm())
                .fold(0.0, f64::max);
            stand_off_turn(
                kinematics,
                state,
                center,
                radius_m + extent,
                hard_radius_m + extent,
            )
        }
    }
}

/// The chord direction (radians, math convention) of the next step of length `step_m`
/// from `position` around the convex set K (`keep_out`) grown by `radius_m`, on the side
/// nearer `heading_rad`: [`orbit_direction_rad`] with the distance from K in place of the
/// distance from a centre (for a one-point K it is the same chord).
///
/// The chord aims its end at the *vertex curve*, the points √(radius² + (step/2)²) from K:
/// near a vertex of K it is the vertex circle of that vertex, so chords of one step
/// between points of it keep `radius_m` from K (the vertex curve bends no tighter than a
/// circle of its distance). Outside the vertex curve the agent flies that chord or the
/// tangent to K ⊕ radius, whichever turns less toward K; inside it, the chord back to it
/// when that chord keeps `hard_radius_m` from K, else the tangent. Farther than a step
/// beyond the vertex curve, `side` (+1: K on the right, −1: on the left) picks the
/// tangent when given, else the one nearer `heading_rad`.
#[must_use]
pub fn region_orbit_direction_rad(
    position: Point,
    heading_rad: f64,
    keep_out: &[Point],
    radius_m: f64,
    hard_radius_m: f64,
    step_m: f64,
    side: Option<f64>,
) -> f64 {
    let dist = polygon_distance_m(position, keep_out);
    let vertex_m = math::sqrt(radius_m * radius_m + 0.25 * step_m * step_m);
    let far = dist > vertex_m + step_m;
    let Some((tangent, side)) = region_tangent_direction_rad(
        position,
        heading_rad,
        keep_out,
        radius_m,
        side.filter(|_| far),
    ) else {
        return heading_rad;
    };
    if !(dist > hard_radius_m) || far || !(step_m > 0.0) {
        return tangent;
    }
    // How far the chord in direction `a` ends beyond the vertex curve.
    let beyond = |a: f64| {
        let (s, c) = math::sin_cos(a);
        polygon_distance_m(position + Point::new(c, s) * step_m, keep_out) - vertex_m
    };
    // Bisect the turn from the tangent (0) to `limit` (signed: + outward, away from K)
    // for the chord that ends on the vertex curve; `beyond` changes sign over it.
    let bisect = |limit: f64| {
        let (mut lo, mut hi) = (0.0, limit);
        let lo_beyond = beyond(tangent) > 0.0;
        for _ in 0..32 {
            let mid = 0.5 * (lo + hi);
            if (beyond(tangent + side * mid) > 0.0) == lo_beyond {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        tangent + side * 0.5 * (lo + hi)
    };
    let at_tangent = beyond(tangent);
    if at_tangent <= 0.0 {
        // The tangent ends inside the vertex curve: turn outward until the end is on it
        // (if any outward chord reaches it).
        return if beyond(tangent + side * math::PI) > 0.0 {
            bisect(math::PI)
        } else {
            tangent
        };
    }
    if dist >= vertex_m {
        // The tangent ends outside it: the vertex chord would turn further in.
        return tangent;
    }
    // Inside the vertex curve (K grew towards the agent): the chord back to the curve,
    // inward of the tangent, when it keeps the hard distance.
    let nearest = nearest_point_on_polygon(position, keep_out);
    let toward = math::atan2(nearest.y - position.y, nearest.x - position.x);
    let inward = math::abs(wrap(tangent - toward));
    let chord = bisect(-inward);
    let (s, c) = math::sin_cos(chord);
    let end = position + Point::new(c, s) * step_m;
    if super::zones::segment_polygon_distance_m(position, end, keep_out) >= hard_radius_m {
        chord
    } else {
        tangent
    }
}

/// The tangent direction (radians, math convention) from `position` to the convex set K
/// (`keep_out`) grown by `radius_m`, on the side nearer `heading_rad`, and that side
/// (+1: K on the right, a clockwise orbit; −1: counter-clockwise). Inside K ⊕ radius it
/// is [`tangent_direction_rad`] about K's nearest point (along, and outward the deeper
/// inside). `side` picks the tangent outside K ⊕ radius when given. `None` for an
/// empty K.
#[must_use]
pub fn region_tangent_direction_rad(
    position: Point,
    heading_rad: f64,
    keep_out: &[Point],
    radius_m: f64,
    side: Option<f64>,
) -> Option<(f64, f64)> {
    if keep_out.is_empty() {
        return None;
    }
    let mean = vertex_mean(keep_out);
    let dist = polygon_distance_m(position, keep_out);
    let side_of = |direction: f64, toward: Point| {
        let b = math::atan2(toward.y - position.y, toward.x - position.x);
        if wrap(direction - b) >= 0.0 {
            1.0
        } else {
            -1.0
        }
    };
    if !(dist > radius_m) {
        let nearest = if dist > 0.0 {
            nearest_point_on_polygon(position, keep_out)
        } else {
            mean
        };
        // Along and outward, as inside a circle of `radius_m` about the nearest point
        // (inside K itself: about the vertex mean).
        let a = tangent_direction_rad(position, heading_rad, nearest, radius_m);
        return Some((a, side_of(a, nearest)));
    }
    // Outside K ⊕ r no vertex is within r: every vertex circle has two tangents.
    let bearing = math::atan2(mean.y - position.y, mean.x - position.x);
    let (mut left, mut right) = (f64::NEG_INFINITY, f64::INFINITY);
    for v in keep_out {
        let d = v - position;
        let to_v = wrap(math::atan2(d.y, d.x) - bearing);
        let off = math::asin((radius_m / d.norm()).min(1.0));
        left = left.max(to_v + off);
        right = right.min(to_v - off);
    }
    let (left, right) = (bearing + left, bearing + right);
    if let Some(s) = side {
        return Some(if s > 0.0 { (left, 1.0) } else { (right, -1.0) });
    }
    if math::abs(wrap(left - heading_rad)) <= math::abs(wrap(right - heading_rad)) {
        Some((left, 1.0))
    } else {
        Some((right, -1.0))
    }
}

/// In the known wind: the ground course of heading `psi` (rad) and the ground length of a
/// step flown along that course with the wind correction, m.
fn ground_course_and_step_m(kinematics: &Kinematics, psi: f64) -> (f64, f64) {
    let (v, w) = (kinematics.speed_mps(), kinematics.wind_mps());
    let (s, c) = math::sin_cos(psi);
    let track = Point::new(c, s) * v + w;
    let course = math::atan2(track.y, track.x);
    let (_, ground) = super::wind::heading_for_course(course, v, w);
    (course, ground.max(0.0) * kinematics.dt_s())
}

/// The distance from `q` to the convex polygon `poly`, metres (0 inside it).
#[must_use]
pub fn polygon_distance_m(q: Point, poly: &[Point]) -> f64 {
    (q - nearest_point_on_polygon(q, poly)).norm()
}

/// The point of the convex polygon `poly` nearest `q` (`q` itself inside it).
#[must_use]
pub fn nearest_point_on_polygon(q: Point, poly: &[Point]) -> Point {
    if poly.len() >= 3 && super::zones::point_in_polygon(q, poly) {
        return q;
    }
    let n = poly.len();
    let mut best = (f64::INFINITY, q);
    for i in 0..n {
        let p =
            crate::geometry::predicates::nearest_point_on_segment(poly[i], poly[(i + 1) % n], q);
        let d = (p - q).norm_squared();
        if d < best.0 {
            best = (d, p);
        }
    }
    best.1
}

/// In wind `wind_mps`, the orbit side (+1: K on the right, −1: on the left) whose upwind
/// pass — where the ground speed is lowest and the orbit comes closest — lies on the side
/// of K the bearings have seen least (`seen_from`, [`KeepOutPolygon::seen_from`]): flying
/// upwind with K on the left puts the vehicle at the wind direction turned +90° from K,
/// with K on the right at −90°. `None` in still air or when both sides are seen alike.
fn upwind_pass_side(wind_mps: Point, seen_from: Point) -> Option<f64> {
    let w = wind_mps.norm();
    if !(w > 0.0) {
        return None;
    }
    let u = wind_mps / w;
    // The upwind pass of the counter-clockwise orbit (K on the left) lies towards u⊥.
    let ccw_pass = Point::new(-u.y, u.x);
    let seen = ccw_pass.dot(&seen_from);
    if math::abs(seen) < 1e-9 {
        return None;
    }
    // Seen more from the counter-clockwise pass side: fly clockwise (K on the right).
    Some(if seen > 0.0 { 1.0 } else { -1.0 })
}

/// The mean of `points` (the origin for none).
fn vertex_mean(points: &[Point]) -> Point {
    if points.is_empty() {
        return Point::zeros();
    }
    points.iter().fold(Point::zeros(), |a, v| a + v) / points.len() as f64
}

/// Does the planner predict with a wind ([`super::Planner::set_wind`])?
fn wind_is_known(kinematics: &Kinematics) -> bool {
    let w = kinematics.wind_mps();
    w.x != 0.0 || w.y != 0.0
}

/// Wrap an angle to (−π, π].
#[inline]
fn wrap(a: f64) -> f64 {
    crate::angle::Angle::from_rad(a).wrapped().rad()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::angle::Angle;

    fn kin(motion: Motion) -> Kinematics {
        Kinematics::new(16.0, 10.0, 3f64.to_radians(), motion).unwrap()
    }

    #[test]
    fn a_far_agent_flies_a_tangent_on_the_side_of_its_heading() {
        let c = Point::new(0.0, 0.0);
        let p = Point::new(-2000.0, 0.0);
        let t = tangent_direction_rad(p, 0.1, c, 300.0);
        assert!((t - math::asin(300.0 / 2000.0)).abs() < 1e-12, "{t}");
        let t = tangent_direction_rad(p, -0.1, c, 300.0);
        assert!((t + math::asin(300.0 / 2000.0)).abs() < 1e-12, "{t}");
    }

    #[test]
    fn chord_orbit_keeps_every_step_outside_the_circle() {
        // Start on a tangent at 400 m: the guidance closes in and then circles with every
        // chord at least the radius from the centre and never more than a few metres out.
        let k = kin(Motion::Chord);
        let c = Point::new(0.0, 0.0);
        let r = 305.0;
        let mut s = AgentState::new(Point::new(-1500.0, -400.0), Angle::ZERO);
        let mut closest = f64::INFINITY;
        for i in 0..80 {
            let t = stand_off_turn(&k, &s, c, r, r);
            let d = k.flown_step(&s, t).distance_to(c);
            assert!(d >= r - 1e-6, "step {i}: {d}");
            if i > 30 {
                closest = closest.min(d);
                assert!(d < r + 10.0, "step {i}: {d}");
            }
            s = k.step(&s, t);
        }
        assert!(closest < r + 1.0, "{closest}");
    }

    #[test]
    fn chord_orbit_settles_on_the_vertex_circle() {
        // After the approach every LOB position lies on √(r² + (L/2)²) = 313.4 m for
        // r = 303 m and L = 160 m, and every chord keeps the circle.
        let k = kin(Motion::Chord);
        let c = Point::new(0.0, 0.0);
        let r = 303.0;
        let vertex = (r * r + 80.0f64 * 80.0).sqrt();
        let mut s = AgentState::new(Point::new(-1500.0, -400.0), Angle::ZERO);
        for i in 0..60 {
            let t = stand_off_turn(&k, &s, c, r, r);
            assert!(k.flown_step(&s, t).distance_to(c) >= r - 1e-6, "step {i}");
            s = k.step(&s, t);
            if i > 15 {
                let d = s.position.norm();
                assert!((d - vertex).abs() < 0.5, "step {i}: {d} vs {vertex}");
            }
        }
    }

    #[test]
    fn inside_the_vertex_circle_the_chord_returns_to_it_within_the_hard_circle() {
        // The centre moved towards the agent: 311 m from it, the guidance circle 310 m
        // (vertex circle 320.2 m) and the hard circle 300.75 m. The chord back to the vertex
        // circle dips into the soft margin but not the hard circle; the tangent to the
        // guidance circle would end about 338 m out.
        let k = kin(Motion::Chord);
        let c = Point::new(0.0, 0.0);
        let s = AgentState::new(Point::new(-311.0, 0.0), Angle::from_deg(-90.0));
        let t = stand_off_turn(&k, &s, c, 310.0, 300.75);
        let end = k.step(&s, t).position.norm();
        let vertex = (310.0f64 * 310.0 + 6400.0).sqrt();
        assert!((end - vertex).abs() < 1e-6, "{end}");
        assert!(k.flown_step(&s, t).distance_to(c) >= 300.75);
        let tangent = stand_off_turn(&k, &s, c, 310.0, 310.0);
        assert!(k.step(&s, tangent).position.norm() > 335.0);
    }

    #[test]
    fn a_one_point_region_orbit_is_the_circle_orbit() {
        // K ⊕ r of a tiny K is the circle: the same chords as `orbit_direction_rad`.
        let c = Point::new(0.0, 0.0);
        let k = [
            Point::new(-1e-6, -1e-6),
            Point::new(1e-6, -1e-6),
            Point::new(0.0, 1e-6),
        ];
        for (p, h) in [
            (Point::new(-1500.0, -400.0), 0.0),
            (Point::new(-320.0, 0.0), -1.4),
            (Point::new(-313.0, 30.0), -1.6),
        ] {
            let a = orbit_direction_rad(p, h, c, 303.0, 301.0, 160.0);
            let b = region_orbit_direction_rad(p, h, &k, 303.0, 301.0, 160.0, None);
            assert!((wrap(a - b)).abs() < 1e-4, "{p:?}: {a} vs {b}");
        }
    }

    #[test]
    fn region_orbit_keeps_every_step_the_radius_from_a_long_region() {
        // A sliver 800 m long: the guidance approaches on the tangent of K ⊕ r, then
        // follows its boundary, every chord at least r from K and, once there, within a
        // vertex-curve's reach of it.
        let k = Kinematics::new(16.0, 10.0, 3f64.to_radians(), Motion::Chord).unwrap();
        let poly = [
            Point::new(-400.0, -10.0),
            Point::new(400.0, -10.0),
            Point::new(400.0, 10.0),
            Point::new(-400.0, 10.0),
        ];
        let region = KeepOutPolygon::of_points(poly.iter().copied());
        let r = 301.0;
        let mut s = AgentState::new(Point::new(-2000.0, -1500.0), Angle::ZERO);
        let mut closest = f64::INFINITY;
        for i in 0..120 {
            let t = region_stand_off_turn(&k, &s, &region, r, r);
            let next = k.step(&s, t);
            let d =
                super::super::zones::segment_polygon_distance_m(s.position, next.position, &poly);
            assert!(d >= r - 1e-6, "step {i}: {d}");
            if i > 40 {
                closest = closest.min(d);
                assert!(polygon_distance_m(next.position, &poly) < 315.0, "step {i}");
            }
            s = next;
        }
        assert!(closest < r + 5.0, "{closest}");
    }

    #[test]
    fn in_wind_the_return_pass_is_on_the_side_seen_least() {
        // Wind towards +x: the counter-clockwise orbit's upwind pass lies towards +y.
        let w = Point::new(8.0, 0.0);
        assert_eq!(upwind_pass_side(w, Point::new(0.0, 0.5)), Some(1.0));
        assert_eq!(upwind_pass_side(w, Point::new(0.0, -0.5)), Some(-1.0));
        assert_eq!(upwind_pass_side(Point::zeros(), Point::new(0.0, 0.5)), None);
    }

    #[test]
    fn arc_orbit_stays_outside_a_circle_wider_than_the_turn_radius() {
        // Arcs cannot hold a circle tighter than V/ω (305.6 m): test one they can.
        let k = kin(Motion::Arc);
        let c = Point::new(0.0, 0.0);
        let r = 320.0;
        let mut s = AgentState::new(Point::new(-1500.0, -400.0), Angle::ZERO);
        for i in 0..80 {
            let t = stand_off_turn(&k, &s, c, r, r);
            let d = k.flown_step(&s, t).distance_to(c);
            assert!(d >= r - 1e-6, "step {i}: {d}");
            s = k.step(&s, t);
        }
    }
}

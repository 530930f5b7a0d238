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
            let (s, c) = math::sin_cos(psi);
            let track = Point::new(c, s) * v + w;
            let course = math::atan2(track.y, track.x);
            let (_, ground) = super::wind::heading_for_course(course, v, w);
            let step = ground.max(0.0) * kinematics.dt_s();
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

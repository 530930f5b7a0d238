//! Open-loop baseline paths for comparison (SPEC §5.9, thesis Table 2): straight, circle
//! (orbit) and an inward spiral. They respect the same kinematics (the turn is clamped to
//! ±ω_maxΔt); circle and spiral steer each step toward the next point of the ideal curve.

use crate::angle::Angle;
use crate::frame::Point;
use crate::kinematics::{AgentState, Kinematics, Motion};
use crate::math;

/// An open-loop comparison path flown instead of planning.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(
    feature = "serde",
    serde(rename_all = "snake_case", deny_unknown_fields)
)]
pub enum BaselinePath {
    /// Hold the initial heading.
    Straight,
    /// Orbit `center` (default: the first target's true position) at the start distance,
    /// counter-clockwise, at speed V.
    Circle {
        /// Orbit centre, metres (default: the first target).
        #[cfg_attr(feature = "serde", serde(default))]
        center: Option<Point>,
    },
    /// An inward Archimedean spiral around `center`, counter-clockwise: the distance
    /// shrinks by `shrink_per_turn_m` per revolution, at speed V.
    Spiral {
        /// Spiral centre, metres (default: the first target).
        #[cfg_attr(feature = "serde", serde(default))]
        center: Option<Point>,
        /// Radial shrink per full revolution, metres (> 0).
        shrink_per_turn_m: f64,
    },
}

impl BaselinePath {
    /// The heading change for the next step from `state`. `default_center` replaces a
    /// missing centre; `orbit_radius_m` is the circle's radius (the start distance).
    #[must_use]
    pub fn turn(
        &self,
        kinematics: &Kinematics,
        state: &AgentState,
        default_center: Point,
        orbit_radius_m: f64,
    ) -> f64 {
        let (center, shrink) = match *self {
            BaselinePath::Straight => return 0.0,
            BaselinePath::Circle { center } => (center.unwrap_or(default_center), 0.0),
            BaselinePath::Spiral {
                center,
                shrink_per_turn_m,
            } => (center.unwrap_or(default_center), shrink_per_turn_m.max(0.0)),
        };
        let rel = state.position - center;
        let r_now = rel.norm();
        if !(r_now > 0.0) {
            return 0.0;
        }
        let step = kinematics.step_length_m();
        let r = if shrink > 0.0 { r_now } else { orbit_radius_m };
        let r = r.max(step);
        let dtheta = step / r;
        let r_next = (r - shrink * dtheta / math::TAU).max(0.5 * step);
        let theta = Angle::of_vector(rel.x, rel.y).rad() + dtheta;
        let (s, c) = math::sin_cos(theta);
        let goal: Point = center + Point::new(c, s) * r_next;
        let d = goal - state.position;
        let wanted = Angle::of_vector(d.x, d.y).diff(state.heading).rad();
        let turn = match kinematics.motion() {
            Motion::Chord => wanted,
            // An arc's chord points along ψ + Δψ/2.
            Motion::Arc => 2.0 * wanted,
        };
        kinematics.clamp_turn(turn)
    }
}

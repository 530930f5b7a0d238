//! Vehicle kinematics: constant speed, bounded turn rate, chord or arc motion (SPEC §5).
//!
//! The agent's state is (x, y, ψ). Every step of Δt seconds it flies V·Δt metres and turns
//! by Δψ with |Δψ| ≤ ω_max·Δt:
//!
//! * [`Motion::Chord`] — the thesis model: ψ' = ψ + Δψ, then p' = p + VΔt·(cos ψ', sin ψ');
//!   the flown path is the straight segment p → p'.
//! * [`Motion::Arc`] — the physically flown path: a constant turn rate Δψ/Δt over the step,
//!   i.e. a circular arc of length VΔt and radius VΔt/|Δψ|.
//!
//! ```
//! use lob_core::kinematics::{AgentState, Kinematics, Motion};
//! use lob_core::prelude::*;
//! let k = Kinematics::new(16.0, 10.0, 3f64.to_radians(), Motion::Chord).unwrap();
//! let s = AgentState::new(Point::new(0.0, 0.0), Angle::ZERO);
//! let next = k.step(&s, 1.0); // asks for 57°, gets the 30° limit
//! assert!((next.heading.deg() - 30.0).abs() < 1e-9);
//! assert!((next.position.norm() - 160.0).abs() < 1e-9);
//! ```

use crate::angle::Angle;
use crate::frame::Point;
use crate::math;

/// How the agent moves over one step.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "snake_case"))]
pub enum Motion {
    /// Turn first, then fly straight (the thesis model).
    #[default]
    Chord,
    /// Constant turn rate over the step: a circular arc.
    Arc,
}

crate::vocabulary::named!(Motion, "motion model", [Chord => "chord", Arc => "arc"]);

/// Errors of the kinematics area.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum KinematicsError {
    /// A parameter that must be positive and finite was not.
    #[error("{what} must be positive and finite, got {value}")]
    NotPositive {
        /// Which parameter.
        what: &'static str,
        /// The offending value.
        value: f64,
    },
}

/// The agent's state: position (metres, local frame) and heading ψ (math convention).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct AgentState {
    /// Position, metres.
    pub position: Point,
    /// Heading ψ (math convention).
    pub heading: Angle,
}

impl AgentState {
    /// A state from position and heading.
    #[inline]
    #[must_use]
    pub const fn new(position: Point, heading: Angle) -> Self {
        AgentState { position, heading }
    }
}

/// Constant-speed, bounded-turn-rate kinematics with a fixed step Δt.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Kinematics {
    speed_mps: f64,
    dt_s: f64,
    max_turn_rate_rad_s: f64,
    motion: Motion,
}

impl Kinematics {
    /// Kinematics from V (m/s), Δt (s), ω_max (rad/s) and the motion model.
    pub fn new(
        speed_mps: f64,
        dt_s: f64,
        max_turn_rate_rad_s: f64,
        motion: Motion,
    ) -> Result<Self, KinematicsError> {
        for (what, value) in [
            ("speed_mps", speed_mps),
            ("dt_s", dt_s),
            ("max_turn_rate", max_turn_rate_rad_s),
        ] {
            if !(value.is_finite() && value > 0.0) {
                return Err(KinematicsError::NotPositive { what, value });
            }
        }
        Ok(Kinematics {
            speed_mps,
            dt_s,
            max_turn_rate_rad_s,
            motion,
        })
    }

    /// V, m/s.
    #[inline]
    #[must_use]
    pub fn speed_mps(&self) -> f64 {
        self.speed_mps
    }

    /// Δt, s.
    #[inline]
    #[must_use]
    pub fn dt_s(&self) -> f64 {
        self.dt_s
    }

    /// ω_max, rad/s.
    #[inline]
    #[must_use]
    pub fn max_turn_rate_rad_s(&self) -> f64 {
        self.max_turn_rate_rad_s
    }

    /// The motion model.
    #[inline]
    #[must_use]
    pub fn motion(&self) -> Motion {
        self.motion
    }

    /// The largest heading change in one step, ω_max·Δt (radians).
    #[inline]
    #[must_use]
    pub fn max_turn_per_step_rad(&self) -> f64 {
        self.max_turn_rate_rad_s * self.dt_s
    }

    /// The distance flown in one step, V·Δt (metres).
    #[inline]
    #[must_use]
    pub fn step_length_m(&self) -> f64 {
        self.speed_mps * self.dt_s
    }

    /// The tightest turn radius V/ω_max (metres).
    #[inline]
    #[must_use]
    pub fn turn_radius_m(&self) -> f64 {
        self.speed_mps / self.max_turn_rate_rad_s
    }

    /// The loop limit r ≈ (V/ω_max)·ε (SPEC §5.7): a greedy planner that circles the target
    /// at its tightest turn cannot make the region much smaller than this.
    #[inline]
    #[must_use]
    pub fn loop_limit_m(&self, half_width_rad: f64) -> f64 {
        loop_limit_m(self.speed_mps, self.max_turn_rate_rad_s, half_width_rad)
    }

    /// The loop limit when the goal semi-major ρ_d is below it (the warning of SPEC §5.7),
    /// else `None`, metres.
    ///
    /// ```
    /// use lob_core::kinematics::{Kinematics, Motion};
    /// let k = Kinematics::new(16.0, 10.0, 3f64.to_radians(), Motion::Chord).unwrap();
    /// let eps = 3f64.to_radians();
    /// assert!(k.loop_limit_warning_m(eps, 10.0).is_some_and(|r| (r - 16.0).abs() < 0.1));
    /// assert_eq!(k.loop_limit_warning_m(eps, 20.0), None);
    /// ```
    #[must_use]
    pub fn loop_limit_warning_m(&self, half_width_rad: f64, goal_semi_major_m: f64) -> Option<f64> {
        let limit = self.loop_limit_m(half_width_rad);
        (goal_semi_major_m < limit).then_some(limit)
    }

    /// Clamp a requested heading change to ±ω_max·Δt (NaN becomes 0).
    #[inline]
    #[must_use]
    pub fn clamp_turn(&self, turn_rad: f64) -> f64 {
        let m = self.max_turn_per_step_rad();
        if turn_rad.is_nan() {
            0.0
        } else {
            turn_rad.clamp(-m, m)
        }
    }

    /// The state after one step with heading change `turn_rad` (clamped to the limit).
    #[must_use]
    pub fn step(&self, state: &AgentState, turn_rad: f64) -> AgentState {
        let turn = self.clamp_turn(turn_rad);
        AgentState {
            position: self.point_along(state, turn, 1.0),
            heading: Angle::from_rad(state.heading.rad() + turn),
        }
    }

    /// The point reached after the fraction `u` ∈ [0, 1] of the step with heading change
    /// `turn_rad` (already within the limit): along the chord, or along the flown arc.
    #[must_use]
    pub fn point_along(&self, state: &AgentState, turn_rad: f64, u: f64) -> Point {
        let length = self.step_length_m() * u;
        let psi = state.heading.rad();
        match self.motion {
            Motion::Chord => {
                let (s, c) = math::sin_cos(psi + turn_rad);
                state.position + Point::new(c, s) * length
            }
            Motion::Arc => {
                let total = turn_rad;
                if math::abs(total) < 1e-9 {
                    let (s, c) = math::sin_cos(psi + 0.5 * total * u);
                    return state.position + Point::new(c, s) * length;
                }
                // Radius R = L/Δψ (signed); p(u) = p + R·(sin(ψ+Δψu) − sin ψ, cos ψ − cos(ψ+Δψu)).
                let radius = self.step_length_m() / total;
                let (s0, c0) = math::sin_cos(psi);
                let (s1, c1) = math::sin_cos(psi + total * u);
                state.position + Point::new(s1 - s0, c0 - c1) * radius
            }
        }
    }

    /// The flown step as a path for zone checks.
    #[must_use]
    pub fn flown_step(&self, state: &AgentState, turn_rad: f64) -> StepPath {
        let turn = self.clamp_turn(turn_rad);
        let end = self.point_along(state, turn, 1.0);
        match self.motion {
            Motion::Chord => StepPath::Segment {
                start: state.position,
                end,
            },
            Motion::Arc if math::abs(turn) < 1e-9 => StepPath::Segment {
                start: state.position,
                end,
            },
            Motion::Arc => {
                let radius = self.step_length_m() / turn; // signed: > 0 turns left
                let (s0, c0) = state.heading.sin_cos();
                // The turn centre is R to the left of the heading (right for R < 0).
                let center = state.position + Point::new(-s0, c0) * radius;
                let start_angle =
                    Angle::of_vector(state.position.x - center.x, state.position.y - center.y)
                        .rad();
                StepPath::Arc {
                    start: state.position,
                    end,
                    center,
                    radius_m: math::abs(radius),
                    start_angle_rad: start_angle,
                    sweep_rad: turn,
                }
            }
        }
    }
}

/// The path flown during one step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum StepPath {
    /// A straight segment (chord motion, or an arc without turn).
    Segment {
        /// Where the step starts.
        start: Point,
        /// Where it ends.
        end: Point,
    },
    /// A circular arc around `center`.
    Arc {
        /// Where the step starts.
        start: Point,
        /// Where it ends.
        end: Point,
        /// Centre of the turn circle.
        center: Point,
        /// Radius of the turn circle, metres.
        radius_m: f64,
        /// Angle of `start` as seen from `center` (math convention), radians.
        start_angle_rad: f64,
        /// Signed swept angle (positive: counter-clockwise), radians.
        sweep_rad: f64,
    },
}

impl StepPath {
    /// The start point.
    #[inline]
    #[must_use]
    pub fn start(&self) -> Point {
        match *self {
            StepPath::Segment { start, .. } | StepPath::Arc { start, .. } => start,
        }
    }

    /// The end point.
    #[inline]
    #[must_use]
    pub fn end(&self) -> Point {
        match *self {
            StepPath::Segment { end, .. } | StepPath::Arc { end, .. } => end,
        }
    }

    /// The point at fraction `u` ∈ [0, 1] of the path.
    #[must_use]
    pub fn point_at(&self, u: f64) -> Point {
        match *self {
            StepPath::Segment { start, end } => start + (end - start) * u,
            StepPath::Arc {
                center,
                radius_m,
                start_angle_rad,
                sweep_rad,
                ..
            } => {
                let (s, c) = math::sin_cos(start_angle_rad + sweep_rad * u);
                center + Point::new(c, s) * radius_m
            }
        }
    }

    /// The shortest distance from `q` to the path, metres (exact for segments and arcs).
    #[must_use]
    pub fn distance_to(&self, q: Point) -> f64 {
        match *self {
            StepPath::Segment { start, end } => segment_distance(start, end, q),
            StepPath::Arc {
                start,
                end,
                center,
                radius_m,
                start_angle_rad,
                sweep_rad,
            } => {
                let d = q - center;
                let r = d.norm();
                if r > 0.0 {
                    // Is the direction of q within the swept angular span?
                    let a = Angle::of_vector(d.x, d.y).rad();
                    let along = if sweep_rad >= 0.0 {
                        math::rem_euclid(a - start_angle_rad, math::TAU)
                    } else {
                        math::rem_euclid(start_angle_rad - a, math::TAU)
                    };
                    if along <= math::abs(sweep_rad) {
                        return math::abs(r - radius_m);
                    }
                }
                let ds = (q - start).norm();
                let de = (q - end).norm();
                if ds < de {
                    ds
                } else {
                    de
                }
            }
        }
    }
}

pub use crate::geometry::predicates::segment_distance;

/// The loop limit r ≈ (V/ω_max)·ε of SPEC §5.7, metres: the turn radius V/ω_max times the
/// half-width ε. [`Kinematics::loop_limit_m`] is this for validated kinematics; a front
/// end warning about a scenario before it is run calls it directly.
///
/// ```
/// let r = lob_core::kinematics::loop_limit_m(16.0, 3f64.to_radians(), 3f64.to_radians());
/// assert!((r - 16.0).abs() < 0.1);
/// ```
#[inline]
#[must_use]
pub fn loop_limit_m(speed_mps: f64, max_turn_rate_rad_s: f64, half_width_rad: f64) -> f64 {
    speed_mps / max_turn_rate_rad_s * half_width_rad
}

#[cfg(test)]
mod tests {
    use super::*;

    fn kin(motion: Motion) -> Kinematics {
        Kinematics::new(16.0, 10.0, 3f64.to_radians(), motion).unwrap()
    }

    #[test]
    fn chord_moves_along_the_new_heading() {
        let k = kin(Motion::Chord);
        let s = AgentState::new(Point::new(1.0, 2.0), Angle::from_deg(10.0));
        let n = k.step(&s, 20f64.to_radians());
        assert!((n.heading.deg() - 30.0).abs() < 1e-9);
        let d = n.position - s.position;
        assert!((d.norm() - 160.0).abs() < 1e-9);
        assert!((Angle::of_vector(d.x, d.y).deg() - 30.0).abs() < 1e-9);
    }

    #[test]
    fn arc_ends_on_the_turn_circle_and_has_half_turn_chord_direction() {
        let k = kin(Motion::Arc);
        let s = AgentState::new(Point::new(0.0, 0.0), Angle::ZERO);
        let turn = 30f64.to_radians();
        let n = k.step(&s, turn);
        let d = n.position;
        // The chord of a circular arc points along ψ + Δψ/2.
        assert!((Angle::of_vector(d.x, d.y).deg() - 15.0).abs() < 1e-9);
        let path = k.flown_step(&s, turn);
        if let StepPath::Arc {
            center, radius_m, ..
        } = path
        {
            assert!(((n.position - center).norm() - radius_m).abs() < 1e-9);
            assert!((radius_m - 160.0 / turn).abs() < 1e-9);
            let mid = path.point_at(0.5);
            assert!(((mid - center).norm() - radius_m).abs() < 1e-9);
        } else {
            panic!("expected an arc");
        }
        // Arc length = chord length of the full step? No: the arc is 160 m, its chord shorter.
        assert!(d.norm() < 160.0 && d.norm() > 158.0);
    }

    #[test]
    fn turns_are_clamped() {
        let k = kin(Motion::Chord);
        assert!((k.clamp_turn(-2.0) + 30f64.to_radians()).abs() < 1e-12);
        assert_eq!(k.clamp_turn(f64::NAN), 0.0);
        assert!((k.turn_radius_m() - 305.577).abs() < 1e-3);
        assert!((k.loop_limit_m(3f64.to_radians()) - 16.0).abs() < 0.1);
    }

    #[test]
    fn arc_distance_is_exact() {
        let k = kin(Motion::Arc);
        let s = AgentState::new(Point::new(0.0, 0.0), Angle::ZERO);
        let path = k.flown_step(&s, 30f64.to_radians());
        // Brute force over fine samples.
        let q = Point::new(80.0, 50.0);
        let brute = (0..=10_000)
            .map(|i| (path.point_at(f64::from(i) / 10_000.0) - q).norm())
            .fold(f64::INFINITY, f64::min);
        assert!((path.distance_to(q) - brute).abs() < 1e-3);
        let q2 = Point::new(-50.0, -10.0);
        let brute2 = (0..=10_000)
            .map(|i| (path.point_at(f64::from(i) / 10_000.0) - q2).norm())
            .fold(f64::INFINITY, f64::min);
        assert!((path.distance_to(q2) - brute2).abs() < 1e-3);
    }

    #[test]
    fn rejects_bad_parameters() {
        assert!(Kinematics::new(0.0, 1.0, 1.0, Motion::Chord).is_err());
        assert!(Kinematics::new(1.0, f64::NAN, 1.0, Motion::Chord).is_err());
        assert!(Kinematics::new(1.0, 1.0, -1.0, Motion::Arc).is_err());
    }
}

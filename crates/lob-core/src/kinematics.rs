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
//!
//! Wind and the autopilot (SPEC §5 item 6b): the vehicle holds its airspeed V along ψ, so
//! its ground velocity is V(cos ψ, sin ψ) + w for the wind w ([`Kinematics::with_wind`]),
//! and with a heading lag τ > 0 ([`Kinematics::with_heading_lag_s`]) the heading follows
//! the commanded ψ + Δψ as a first-order response whose rate is limited to ω_max:
//! dψ/dt = clamp((ψ_cmd − ψ)/τ, ±ω_max). With a lag the motion model (`chord`/`arc`, the
//! τ = 0 idealisations) is replaced by that response, integrated over the step (Simpson on
//! [`CURVE_PIECES`] pieces). With no wind and no lag every path is the one above, bit for
//! bit.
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
    /// A parameter that must be finite and ≥ 0 was not.
    #[error("{what} must be finite and >= 0, got {value}")]
    Negative {
        /// Which parameter.
        what: &'static str,
        /// The offending value.
        value: f64,
    },
    /// A wind that is not finite.
    #[error("the wind velocity must be finite")]
    NonFiniteWind,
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
    /// Heading lag τ of the autopilot, s (0: the heading turns as the motion model says).
    heading_lag_s: f64,
    /// Wind (the velocity of the air over the ground), m/s.
    wind_mps: Point,
    /// Extra distance a flown step may stray from its predicted path, metres (the
    /// uncertainty of the wind over one step); zone checks subtract it.
    drift_margin_m: f64,
}

/// Pieces of the polyline of a curved step ([`StepPath::Curve`]).
pub const CURVE_PIECES: usize = 8;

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
            heading_lag_s: 0.0,
            wind_mps: Point::new(0.0, 0.0),
            drift_margin_m: 0.0,
        })
    }

    /// The same kinematics with an autopilot heading lag τ (s, finite, ≥ 0; 0 = none).
    ///
    /// ```
    /// use lob_core::kinematics::{AgentState, Kinematics, Motion};
    /// use lob_core::prelude::*;
    /// let k = Kinematics::new(16.0, 10.0, 3f64.to_radians(), Motion::Chord).unwrap();
    /// let lagged = k.with_heading_lag_s(2.0).unwrap();
    /// let s = AgentState::new(Point::new(0.0, 0.0), Angle::ZERO);
    /// // Commanded +30°: the rate limit and the lag leave the heading short of it.
    /// let end = lagged.step(&s, 30f64.to_radians()).heading.deg();
    /// assert!(end > 20.0 && end < 30.0);
    /// ```
    pub fn with_heading_lag_s(self, heading_lag_s: f64) -> Result<Self, KinematicsError> {
        if !(heading_lag_s.is_finite() && heading_lag_s >= 0.0) {
            return Err(KinematicsError::Negative {
                what: "heading_lag_s",
                value: heading_lag_s,
            });
        }
        Ok(Kinematics {
            heading_lag_s,
            ..self
        })
    }

    /// The same kinematics in the wind `wind_mps` (the air's velocity over the ground, m/s,
    /// local frame), with `drift_margin_m` (metres, ≥ 0) the distance the flown step may
    /// stray from the predicted one (zone checks keep it as extra clearance).
    ///
    /// ```
    /// use lob_core::kinematics::{AgentState, Kinematics, Motion};
    /// use lob_core::prelude::*;
    /// let k = Kinematics::new(16.0, 10.0, 3f64.to_radians(), Motion::Chord).unwrap();
    /// // 5 m/s towards the north: a step east ends 50 m north of the still-air one.
    /// let windy = k.with_wind(Point::new(0.0, 5.0), 0.0).unwrap();
    /// let s = AgentState::new(Point::new(0.0, 0.0), Angle::ZERO);
    /// let p = windy.step(&s, 0.0).position;
    /// assert!((p.x - 160.0).abs() < 1e-9 && (p.y - 50.0).abs() < 1e-9);
    /// ```
    pub fn with_wind(self, wind_mps: Point, drift_margin_m: f64) -> Result<Self, KinematicsError> {
        if !crate::frame::is_finite(wind_mps) {
            return Err(KinematicsError::NonFiniteWind);
        }
        if !(drift_margin_m.is_finite() && drift_margin_m >= 0.0) {
            return Err(KinematicsError::Negative {
                what: "drift_margin_m",
                value: drift_margin_m,
            });
        }
        Ok(Kinematics {
            wind_mps,
            drift_margin_m,
            ..self
        })
    }

    /// The same kinematics in still air (no wind, no drift margin; the lag is kept): the
    /// air-relative motion.
    #[must_use]
    pub fn in_still_air(&self) -> Self {
        Kinematics {
            wind_mps: Point::new(0.0, 0.0),
            drift_margin_m: 0.0,
            ..*self
        }
    }

    /// The autopilot heading lag τ, s.
    #[inline]
    #[must_use]
    pub fn heading_lag_s(&self) -> f64 {
        self.heading_lag_s
    }

    /// The wind the motion is predicted with, m/s.
    #[inline]
    #[must_use]
    pub fn wind_mps(&self) -> Point {
        self.wind_mps
    }

    /// The drift margin of a step, metres.
    #[inline]
    #[must_use]
    pub fn drift_margin_m(&self) -> f64 {
        self.drift_margin_m
    }

    /// Is the motion the still-air, lag-free model (every path exact, as without wind)?
    #[inline]
    fn is_ideal(&self) -> bool {
        self.heading_lag_s == 0.0
            && self.wind_mps.x == 0.0
            && self.wind_mps.y == 0.0
            && self.drift_margin_m == 0.0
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
        if self.heading_lag_s > 0.0 {
            let (points, heading) = self.lagged_curve(state, turn);
            return AgentState {
                position: points[CURVE_PIECES],
                heading,
            };
        }
        AgentState {
            position: self.point_along(state, turn, 1.0),
            heading: Angle::from_rad(state.heading.rad() + turn),
        }
    }

    /// The point reached after the fraction `u` ∈ [0, 1] of the step with heading change
    /// `turn_rad` (already within the limit): along the chord, or along the flown arc.
    #[must_use]
    pub fn point_along(&self, state: &AgentState, turn_rad: f64, u: f64) -> Point {
        if self.heading_lag_s > 0.0 {
            let (points, _) = self.lagged_curve(state, turn_rad);
            return polyline_point(&points, u);
        }
        let air = self.still_air_point_along(state, turn_rad, u);
        if self.wind_mps.x == 0.0 && self.wind_mps.y == 0.0 {
            return air;
        }
        air + self.wind_mps * (self.dt_s * u)
    }

    /// [`Kinematics::point_along`] without wind and lag (the motion model's own path).
    fn still_air_point_along(&self, state: &AgentState, turn_rad: f64, u: f64) -> Point {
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
        if !self.is_ideal() {
            return self.curved_step(state, turn);
        }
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

impl Kinematics {
    /// The step in wind, with a lag or a drift margin: a polyline of [`CURVE_PIECES`]
    /// pieces whose slack covers the curve between its points and the drift margin. A
    /// straight step in wind without a margin stays an exact segment.
    fn curved_step(&self, state: &AgentState, turn: f64) -> StepPath {
        let straight =
            self.heading_lag_s == 0.0 && (self.motion == Motion::Chord || math::abs(turn) < 1e-9);
        if straight && self.drift_margin_m == 0.0 {
            return StepPath::Segment {
                start: state.position,
                end: self.point_along(state, turn, 1.0),
            };
        }
        let mut points = [state.position; CURVE_POINTS];
        if self.heading_lag_s > 0.0 {
            points = self.lagged_curve(state, turn).0;
        } else {
            for (i, p) in points.iter_mut().enumerate().skip(1) {
                *p = self.point_along(state, turn, i as f64 / CURVE_PIECES as f64);
            }
        }
        let rate = if straight {
            0.0
        } else if self.heading_lag_s > 0.0 {
            self.max_turn_rate_rad_s
        } else {
            math::abs(turn) / self.dt_s
        };
        StepPath::Curve {
            points,
            slack_m: self.curve_slack_m(rate) + self.drift_margin_m,
        }
    }

    /// How far the flown curve may stray from its polyline, metres: a curve of curvature
    /// ≤ κ strays at most κℓ²/8 from a chord of length ℓ (and never more than ℓ/2). Over
    /// the ground κ ≤ V·ψ̇_max / (V − |w|)²; a piece is at most (V + |w|)·Δt/[`CURVE_PIECES`].
    fn curve_slack_m(&self, turn_rate_rad_s: f64) -> f64 {
        let w = self.wind_mps.norm();
        let piece = (self.speed_mps + w) * self.dt_s / CURVE_PIECES as f64;
        let slow = self.speed_mps - w;
        let half = 0.5 * piece;
        if !(slow > 0.0) {
            return half;
        }
        let curvature = self.speed_mps * turn_rate_rad_s / (slow * slow);
        let bow = curvature * piece * piece / 8.0;
        if bow < half {
            bow
        } else {
            half
        }
    }

    /// The heading change achieved after `t_s` of a commanded change `turn` under the lag:
    /// the error closes at ω_max while it is above ω_max·τ, then decays as e^(−t/τ).
    fn lagged_turn(&self, turn: f64, t_s: f64) -> f64 {
        let tau = self.heading_lag_s;
        let rate = self.max_turn_rate_rad_s;
        let e0 = math::abs(turn);
        let linear_s = (e0 - rate * tau) / rate;
        let error = if linear_s > 0.0 && t_s <= linear_s {
            e0 - rate * t_s
        } else {
            let start = if linear_s > 0.0 { linear_s } else { 0.0 };
            let e1 = if e0 < rate * tau { e0 } else { rate * tau };
            e1 * math::exp(-(t_s - start) / tau)
        };
        let done = e0 - error;
        if turn < 0.0 {
            -done
        } else {
            done
        }
    }

    /// The lagged step ([`Kinematics::heading_lag_s`] > 0): its [`CURVE_POINTS`] points over
    /// the ground (V along ψ(t), plus the wind; Simpson's rule on each piece) and the
    /// heading at its end.
    fn lagged_curve(&self, state: &AgentState, turn: f64) -> ([Point; CURVE_POINTS], Angle) {
        let psi0 = state.heading.rad();
        let h = self.dt_s / CURVE_PIECES as f64;
        let velocity = |t: f64| {
            let (s, c) = math::sin_cos(psi0 + self.lagged_turn(turn, t));
            Point::new(c, s) * self.speed_mps
        };
        let mut points = [state.position; CURVE_POINTS];
        let mut v_a = velocity(0.0);
        let mut p = state.position;
        for (i, point) in points.iter_mut().enumerate().skip(1) {
            let t_b = h * i as f64;
            let v_m = velocity(t_b - 0.5 * h);
            let v_b = velocity(t_b);
            p = p + (v_a + v_m * 4.0 + v_b) * (h / 6.0) + self.wind_mps * h;
            *point = p;
            v_a = v_b;
        }
        let heading = Angle::from_rad(psi0 + self.lagged_turn(turn, self.dt_s));
        (points, heading)
    }
}

/// Points of a curved step's polyline: [`CURVE_PIECES`] + 1.
pub const CURVE_POINTS: usize = CURVE_PIECES + 1;

/// The point at fraction `u` ∈ [0, 1] along a polyline of equal-time pieces.
fn polyline_point(points: &[Point; CURVE_POINTS], u: f64) -> Point {
    let x = u * CURVE_PIECES as f64;
    let i = if x <= 0.0 {
        0
    } else if x >= CURVE_PIECES as f64 {
        CURVE_PIECES - 1
    } else {
        math::floor(x) as usize
    };
    let f = x - i as f64;
    points[i] + (points[i + 1] - points[i]) * f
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
    /// A curved step (in wind, under an autopilot lag, or with a drift margin): the flown
    /// path stays within `slack_m` of this polyline of equal-time pieces, and distances
    /// are the polyline's less the slack (a lower bound).
    Curve {
        /// The polyline, from the start to the end of the step.
        points: [Point; CURVE_POINTS],
        /// How far the flown path may be from the polyline, metres (≥ 0).
        slack_m: f64,
    },
}

impl StepPath {
    /// The start point.
    #[inline]
    #[must_use]
    pub fn start(&self) -> Point {
        match *self {
            StepPath::Segment { start, .. } | StepPath::Arc { start, .. } => start,
            StepPath::Curve { points, .. } => points[0],
        }
    }

    /// The end point.
    #[inline]
    #[must_use]
    pub fn end(&self) -> Point {
        match *self {
            StepPath::Segment { end, .. } | StepPath::Arc { end, .. } => end,
            StepPath::Curve { points, .. } => points[CURVE_PIECES],
        }
    }

    /// The point at fraction `u` ∈ [0, 1] of the path.
    #[must_use]
    pub fn point_at(&self, u: f64) -> Point {
        match *self {
            StepPath::Segment { start, end } => start + (end - start) * u,
            StepPath::Curve { ref points, .. } => polyline_point(points, u),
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
            StepPath::Curve {
                ref points,
                slack_m,
            } => {
                let mut d = f64::INFINITY;
                for pair in points.windows(2) {
                    let e = segment_distance(pair[0], pair[1], q);
                    if e < d {
                        d = e;
                    }
                }
                d - slack_m
            }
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

    #[test]
    fn a_wind_from_the_north_pushes_the_vehicle_south() {
        // A 5 m/s north wind (the air moves towards −y) for a step east.
        for motion in [Motion::Chord, Motion::Arc] {
            let k = kin(motion).with_wind(Point::new(0.0, -5.0), 0.0).unwrap();
            let s = AgentState::new(Point::new(0.0, 0.0), Angle::ZERO);
            let n = k.step(&s, 0.0);
            assert!(
                (n.position - Point::new(160.0, -50.0)).norm() < 1e-9,
                "{motion:?}"
            );
            assert_eq!(n.heading, Angle::ZERO);
        }
    }

    #[test]
    fn without_wind_and_lag_the_paths_are_the_still_air_ones_bit_for_bit() {
        for motion in [Motion::Chord, Motion::Arc] {
            let k = kin(motion);
            let same = k.with_wind(Point::new(0.0, 0.0), 0.0).unwrap();
            let same = same.with_heading_lag_s(0.0).unwrap();
            let s = AgentState::new(Point::new(3.0, -7.0), Angle::from_deg(20.0));
            for turn in [-0.4, 0.0, 0.2] {
                assert_eq!(k.flown_step(&s, turn), same.flown_step(&s, turn));
                assert_eq!(k.step(&s, turn), same.step(&s, turn));
            }
        }
    }

    #[test]
    fn the_lag_closes_the_heading_error_at_the_rate_limit_then_exponentially() {
        let k = kin(Motion::Chord).with_heading_lag_s(2.0).unwrap();
        let s = AgentState::new(Point::new(0.0, 0.0), Angle::ZERO);
        let turn = 30f64.to_radians();
        // ω τ = 6°: 24° at 3°/s (8 s), then 6°·(1 − e^(−1)) in the last 2 s.
        let expected = 24.0 + 6.0 * (1.0 - (-1.0f64).exp());
        let n = k.step(&s, turn);
        assert!(
            (n.heading.deg() - expected).abs() < 1e-9,
            "{}",
            n.heading.deg()
        );
        // A small command is followed exponentially: 2°·(1 − e^(−5)).
        let small = k.step(&s, 2f64.to_radians()).heading.deg();
        assert!(
            (small - 2.0 * (1.0 - (-5.0f64).exp())).abs() < 1e-9,
            "{small}"
        );
        // The path bends less than the lag-free chord (which turns at once) and the
        // step's length is V·Δt along the curve (≥ the straight end distance).
        let chord = kin(Motion::Chord).step(&s, turn).position;
        assert!(n.position.y < chord.y);
        assert!(n.position.norm() <= 160.0 + 1e-9 && n.position.norm() > 150.0);
        // The negative turn mirrors the positive one.
        let m = k.step(&s, -turn);
        assert!((m.heading.deg() + n.heading.deg()).abs() < 1e-9);
        assert!((m.position.y + n.position.y).abs() < 1e-9);
        assert!(Kinematics::new(16.0, 10.0, 0.05, Motion::Chord)
            .unwrap()
            .with_heading_lag_s(-1.0)
            .is_err());
    }

    /// The curve's distances are lower bounds: the exact path (an arc plus the wind's
    /// drift, sampled finely) is never closer to a point than the curve says.
    #[test]
    fn a_drifting_arc_is_never_closer_than_its_curve_says() {
        let w = Point::new(6.0, 3.0);
        let k = kin(Motion::Arc).with_wind(w, 0.0).unwrap();
        let still = kin(Motion::Arc);
        let s = AgentState::new(Point::new(10.0, 20.0), Angle::from_deg(35.0));
        let mut rng = crate::sim::SimRng::new(5, 0);
        for _ in 0..200 {
            let turn = rng.uniform_range(-0.52, 0.52);
            let path = k.flown_step(&s, turn);
            assert!(matches!(path, StepPath::Curve { .. }));
            let q = Point::new(
                rng.uniform_range(-300.0, 400.0),
                rng.uniform_range(-300.0, 400.0),
            );
            let exact = (0..=4000)
                .map(|i| {
                    let u = f64::from(i) / 4000.0;
                    (still.point_along(&s, turn, u) + w * (10.0 * u) - q).norm()
                })
                .fold(f64::INFINITY, f64::min);
            let bound = path.distance_to(q);
            assert!(bound <= exact + 1e-9, "{bound} > {exact}");
            assert!(bound > exact - 3.0, "{bound} much below {exact}");
            let end = still.point_along(&s, turn, 1.0) + w * 10.0;
            assert!((path.end() - end).norm() < 1e-9);
        }
    }

    #[test]
    fn a_drift_margin_is_kept_as_clearance() {
        let k = kin(Motion::Chord)
            .with_wind(Point::new(0.0, 4.0), 7.5)
            .unwrap();
        let s = AgentState::new(Point::new(0.0, 0.0), Angle::ZERO);
        let path = k.flown_step(&s, 0.0);
        // The straight path ends at (160, 40); a point 20 m beside it is 12.5 m clear.
        let beside = Point::new(80.0, 20.0) + Point::new(-40.0, 160.0).normalize() * 20.0;
        assert!((path.distance_to(beside) - 12.5).abs() < 1e-9);
        assert!(k.with_wind(Point::new(f64::NAN, 0.0), 0.0).is_err());
        assert!(k.with_wind(Point::new(0.0, 0.0), -1.0).is_err());
    }
}

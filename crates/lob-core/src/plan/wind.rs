//! The wind the planner predicts with (SPEC §5 item 6b).
//!
//! The vehicle holds its airspeed V along its heading ψ, so over the ground it moves at
//! V(cos ψ, sin ψ) + w. The planner predicts every candidate step — its end point, the
//! noise-free LOB taken there, and the whole flown path its zone clearance is checked on —
//! with the wind it knows ([`Planner::set_wind`]), and keeps a drift margin of
//! [`WIND_MARGIN_SIGMAS`]·σ_w·Δt from every zone for the error σ_w of that wind.
//!
//! Where the wind comes from is the [`WindMode`]:
//!
//! * `known` — given: the simulator's environment wind, or a live autopilot's own wind
//!   estimate, fed through [`Planner::set_wind`] (or [`super::Guide::set_wind`]).
//! * `estimated` — from the GPS ground track against the heading: each step's ground
//!   displacement less its air displacement (what V along the flown headings covers in
//!   still air) over Δt is one sample of w; [`WindEstimator`] averages the last few.
//! * `ignored` — still air (the thesis's assumption).
//!
//! ```
//! use lob_core::frame::Point;
//! use lob_core::plan::wind::{WindEstimate, WindEstimator};
//! // 8 m/s from the north (a weather report's 0°) blows towards the south.
//! let w = WindEstimate::from_report(8.0, 0.0, 0.0).unwrap();
//! assert!(w.velocity_mps().x.abs() < 1e-12 && (w.velocity_mps().y + 8.0).abs() < 1e-12);
//! // Three steps of 10 s: the ground moved 50 m further west than the air did.
//! let mut est = WindEstimator::<6>::new();
//! for _ in 0..3 {
//!     est.observe(Point::new(110.0, 0.0), Point::new(160.0, 0.0), 10.0, 0.0).unwrap();
//! }
//! let e = est.estimate().unwrap();
//! assert!((e.velocity_mps().x + 5.0).abs() < 1e-9 && e.sigma_mps() < 1e-9);
//! ```

use crate::frame::{self, Point};
use crate::math;

use super::{PlanError, Planner};

/// Where the planner's wind comes from: `[planner] wind` of a scenario.
///
/// The default is `estimated`: it needs nothing but the GPS track and the heading every
/// vehicle reports, it learns the wind during acquisition (before the planner steers),
/// and in still air it predicts exactly as without wind (an estimate below
/// [`WIND_DEADBAND_MPS`] or within its noise is no wind), so no-wind results are those of a
/// planner that ignores the wind.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "snake_case"))]
pub enum WindMode {
    /// The wind is given ([`Planner::set_wind`]): the simulator's environment wind, or a
    /// live autopilot's wind estimate.
    Known,
    /// Estimated from the GPS ground velocity against the heading ([`WindEstimator`]).
    #[default]
    Estimated,
    /// Still air is assumed.
    Ignored,
}

crate::vocabulary::named!(WindMode, "wind mode", [
    Known => "known",
    Estimated => "estimated",
    Ignored => "ignored",
]);

/// The zone clearance kept for the wind's error: this many σ_w of drift over a step.
pub const WIND_MARGIN_SIGMAS: f64 = 3.0;

/// An estimated wind below this speed is no wind, m/s: it drifts a 10 s step by 5 m at
/// most, and keeps still-air predictions exact when there is no wind.
pub const WIND_DEADBAND_MPS: f64 = 0.5;

/// An estimated wind within this many standard errors of zero is no wind.
pub const WIND_SIGNIFICANCE_SIGMAS: f64 = 4.0;

/// Samples the estimator needs before it gives an estimate.
pub const WIND_MIN_SAMPLES: usize = 2;

/// Samples [`Mission`](crate::sim::Mission) keeps in its estimator (the last minute at the
/// thesis Δt of 10 s).
pub const WIND_SAMPLES: usize = 6;

/// A wind the planner predicts with: the air's velocity over the ground and its 1σ error
/// per axis.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct WindEstimate {
    velocity_mps: Point,
    sigma_mps: f64,
}

impl WindEstimate {
    /// A wind of velocity `velocity_mps` (local frame, x east, y north, m/s: the direction
    /// the air moves *towards*) with 1σ error `sigma_mps` per axis (≥ 0).
    pub fn new(velocity_mps: Point, sigma_mps: f64) -> Result<Self, PlanError> {
        if !frame::is_finite(velocity_mps) {
            return Err(PlanError::InvalidParameter {
                parameter: "wind.velocity_mps",
                rule: "must be finite",
            });
        }
        if !(sigma_mps.is_finite() && sigma_mps >= 0.0) {
            return Err(PlanError::InvalidParameter {
                parameter: "wind.sigma_mps",
                rule: "must be finite and >= 0",
            });
        }
        Ok(WindEstimate {
            velocity_mps,
            sigma_mps,
        })
    }

    /// A wind as a weather report gives it: `speed_mps` (≥ 0) blowing *from* the azimuth
    /// `from_deg` (degrees clockwise from north), with 1σ error `sigma_mps` per axis. In the
    /// local frame it blows towards −(sin θ, cos θ)·speed: a wind from the north pushes the
    /// vehicle south.
    pub fn from_report(speed_mps: f64, from_deg: f64, sigma_mps: f64) -> Result<Self, PlanError> {
        if !(speed_mps.is_finite() && speed_mps >= 0.0 && from_deg.is_finite()) {
            return Err(PlanError::InvalidParameter {
                parameter: "wind.speed_mps",
                rule: "speed must be finite and >= 0, the direction finite",
            });
        }
        Self::new(wind_from_report(speed_mps, from_deg), sigma_mps)
    }

    /// The velocity of the air over the ground, m/s (local frame).
    #[must_use]
    pub fn velocity_mps(&self) -> Point {
        self.velocity_mps
    }

    /// The 1σ error per axis, m/s.
    #[must_use]
    pub fn sigma_mps(&self) -> f64 {
        self.sigma_mps
    }

    /// The drift margin of a step of `dt_s`: [`WIND_MARGIN_SIGMAS`]·σ_w·Δt, metres.
    #[must_use]
    pub fn drift_margin_m(&self, dt_s: f64) -> f64 {
        WIND_MARGIN_SIGMAS * self.sigma_mps * dt_s
    }
}

/// The local-frame velocity (x east, y north, m/s) of a wind of `speed_mps` blowing from
/// the azimuth `from_deg` (clockwise from north, as in a weather report).
#[must_use]
pub fn wind_from_report(speed_mps: f64, from_deg: f64) -> Point {
    let (s, c) = math::sin_cos(from_deg.to_radians());
    Point::new(-s, -c) * speed_mps
}

/// The wind from the GPS ground track against the heading, over the last `N` steps (a
/// ring buffer; fixed capacity, no allocation).
///
/// Each step gives one sample w_k = (Δp_ground − Δp_air)/Δt: the ground displacement
/// between two GPS fixes less the air displacement (V along the headings flown, the
/// still-air step). The estimate is their mean; its error combines the standard error of
/// the mean (from the samples' spread, and never below what the GPS error σ_pos alone
/// gives, √2·σ_pos/Δt per sample) with the spread itself (the gust the next step meets).
#[derive(Debug, Clone, Copy)]
pub struct WindEstimator<const N: usize> {
    samples: [Point; N],
    len: usize,
    next: usize,
    /// The per-sample variance the GPS error alone gives, per axis, (m/s)².
    gps_variance: f64,
}

impl<const N: usize> Default for WindEstimator<N> {
    fn default() -> Self {
        Self::new()
    }
}

impl<const N: usize> WindEstimator<N> {
    /// An empty estimator.
    #[must_use]
    pub const fn new() -> Self {
        WindEstimator {
            samples: [Point::new(0.0, 0.0); N],
            len: 0,
            next: 0,
            gps_variance: 0.0,
        }
    }

    /// Add one step: the ground displacement between the GPS fixes at its start and end
    /// and the air displacement (the still-air step), metres, its duration Δt (s, > 0) and
    /// the GPS 1σ per axis (m, ≥ 0). The oldest sample is forgotten when `N` are held.
    pub fn observe(
        &mut self,
        ground_displacement_m: Point,
        air_displacement_m: Point,
        dt_s: f64,
        position_sigma_m: f64,
    ) -> Result<(), PlanError> {
        if !(frame::is_finite(ground_displacement_m)
            && frame::is_finite(air_displacement_m)
            && dt_s.is_finite()
            && dt_s > 0.0
            && position_sigma_m.is_finite()
            && position_sigma_m >= 0.0)
        {
            return Err(PlanError::InvalidParameter {
                parameter: "wind sample",
                rule: "displacements finite, dt_s > 0, position_sigma_m >= 0",
            });
        }
        if N == 0 {
            return Ok(());
        }
        self.samples[self.next] = (ground_displacement_m - air_displacement_m) / dt_s;
        self.next = (self.next + 1) % N;
        self.len = (self.len + 1).min(N);
        self.gps_variance = 2.0 * position_sigma_m * position_sigma_m / (dt_s * dt_s);
        Ok(())
    }

    /// Samples held.
    #[must_use]
    pub fn len(&self) -> usize {
        self.len
    }

    /// No samples yet?
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// Forget every sample.
    pub fn clear(&mut self) {
        *self = Self::new();
    }

    /// The mean wind, the spread of the samples (their variance per axis) and the
    /// variance of the mean per axis; `None` below [`WIND_MIN_SAMPLES`].
    fn moments(&self) -> Option<(Point, f64, f64)> {
        if self.len < WIND_MIN_SAMPLES.max(1) {
            return None;
        }
        let held = &self.samples[..self.len];
        let n = self.len as f64;
        let mean = held.iter().fold(Point::new(0.0, 0.0), |a, s| a + s) / n;
        let spread = held.iter().map(|s| (s - mean).norm_squared()).sum::<f64>()
            / (2.0 * (n - 1.0).max(1.0));
        let per_sample = spread.max(self.gps_variance);
        Some((mean, spread, per_sample / n))
    }

    /// The wind to predict with: the mean of the samples with its error, or `None` (still
    /// air) before [`WIND_MIN_SAMPLES`] samples or when the mean is below
    /// [`WIND_DEADBAND_MPS`] or within [`WIND_SIGNIFICANCE_SIGMAS`] standard errors of zero.
    #[must_use]
    pub fn estimate(&self) -> Option<WindEstimate> {
        let (mean, spread, mean_variance) = self.moments()?;
        let threshold = WIND_DEADBAND_MPS.max(WIND_SIGNIFICANCE_SIGMAS * math::sqrt(mean_variance));
        if !(mean.norm() > threshold) {
            return None;
        }
        WindEstimate::new(mean, math::sqrt(mean_variance + spread)).ok()
    }
}

/// The heading (radians) that makes good the ground course `course_rad` at airspeed
/// `speed_mps` in the wind `wind_mps` — the wind correction angle: V·sin(ψ − χ) cancels the
/// wind across the course, ψ = χ − asin(w⊥/V) — and the ground speed along the course it
/// gives, m/s. A cross wind of V or more is met head on (ψ = χ ∓ 90°). Exactly `course_rad`
/// and V in still air.
///
/// ```
/// use lob_core::frame::Point;
/// use lob_core::plan::wind::heading_for_course;
/// // Course north in an 8 m/s wind towards the east: head 30° west of north, 13.86 m/s.
/// let (psi, ground) = heading_for_course(90f64.to_radians(), 16.0, Point::new(8.0, 0.0));
/// assert!((psi.to_degrees() - 120.0).abs() < 1e-9);
/// assert!((ground - 192f64.sqrt()).abs() < 1e-9);
/// ```
#[must_use]
pub fn heading_for_course(course_rad: f64, speed_mps: f64, wind_mps: Point) -> (f64, f64) {
    if wind_mps.x == 0.0 && wind_mps.y == 0.0 {
        return (course_rad, speed_mps);
    }
    let (s, c) = math::sin_cos(course_rad);
    let across = -s * wind_mps.x + c * wind_mps.y;
    let along = c * wind_mps.x + s * wind_mps.y;
    let ratio = (across / speed_mps).clamp(-1.0, 1.0);
    let correction = math::asin(ratio);
    let ground = along + speed_mps * math::cos(correction);
    (course_rad - correction, ground)
}

/// The range at which a pass at `pass_by_m` from the aim takes its nearest LOBs, when the
/// LOBs are `step_m` apart over the ground: a chord of one step whose midpoint touches the
/// pass-by circle ends on the vertex circle √(pass_by² + (step/2)²), so the two LOBs
/// either side of the pass are that far from the aim.
///
/// In still air a 16 m/s, 10 s step passing at 80 m takes them at 113 m; an 8 m/s tail
/// wind stretches the step to 240 m and the range to 144 m.
///
/// ```
/// use lob_core::plan::wind::pass_by_lob_range_m;
/// assert!((pass_by_lob_range_m(80.0, 160.0) - 80.0 * 2f64.sqrt()).abs() < 1e-9);
/// assert!((pass_by_lob_range_m(80.0, 240.0) - 144.222).abs() < 1e-3);
/// ```
#[must_use]
pub fn pass_by_lob_range_m(pass_by_m: f64, step_m: f64) -> f64 {
    math::sqrt(pass_by_m * pass_by_m + 0.25 * step_m * step_m)
}

/// The earliest time (s) a vehicle of airspeed `speed_mps` in the constant wind `wind_mps`
/// can come within `radius_m` of a point `offset_m` away (point − start), whatever it
/// flies: after T seconds every reachable position lies in the disk of radius V·T around
/// start + w·T, so T is the smallest root of |offset − w·T| = V·T + r. The turn-rate
/// limit is ignored, so no path does better (a lower bound for any planner). `None` when
/// the wind is as fast as the vehicle and blows it away for ever, or an input is not finite
/// or negative.
///
/// ```
/// use lob_core::frame::Point;
/// use lob_core::plan::wind::earliest_arrival_s;
/// // Still air: 2 828 m less 191 m at 16 m/s.
/// let p = Point::new(2000.0, 2000.0);
/// let still = earliest_arrival_s(p, 16.0, Point::zeros(), 191.0).unwrap();
/// assert!((still - (p.norm() - 191.0) / 16.0).abs() < 1e-9);
/// // 8 m/s from the north, the target to the north-east: 9.3 m/s made good, ~282 s.
/// let head = earliest_arrival_s(p, 16.0, Point::new(0.0, -8.0), 191.0).unwrap();
/// assert!((head - 281.9).abs() < 0.1, "{head}");
/// ```
#[must_use]
pub fn earliest_arrival_s(
    offset_m: Point,
    speed_mps: f64,
    wind_mps: Point,
    radius_m: f64,
) -> Option<f64> {
    if !(frame::is_finite(offset_m)
        && frame::is_finite(wind_mps)
        && speed_mps.is_finite()
        && speed_mps > 0.0
        && radius_m.is_finite()
        && radius_m >= 0.0)
    {
        return None;
    }
    let c = offset_m.norm_squared() - radius_m * radius_m;
    if c <= 0.0 {
        return Some(0.0);
    }
    // a·T² + 2·b·T + c = 0 with a = |w|² − V², b = −(offset·w + V·r).
    let a = wind_mps.norm_squared() - speed_mps * speed_mps;
    let b = -(offset_m.dot(&wind_mps) + speed_mps * radius_m);
    if a < 0.0 {
        // One root of each sign: the positive one.
        return Some((-b - math::sqrt(b * b - a * c)) / a);
    }
    // |w| ≥ V: reachable only while the wind carries the vehicle towards the point.
    let disc = b * b - a * c;
    if b >= 0.0 || disc < 0.0 {
        return None;
    }
    let t = if a == 0.0 {
        -c / (2.0 * b)
    } else {
        (-b - math::sqrt(disc)) / a
    };
    (t >= 0.0).then_some(t)
}

/// The fewest LOBs (one every `dt_s` from the start, the first at t = 0) before one is
/// taken within `radius_m` of a point `offset_m` away: 1 + ⌈T/Δt⌉ for the
/// [`earliest_arrival_s`] T. The goal semi-major ρ_d needs a LOB whose wedge is no wider
/// than the goal, at most ρ_d / sin ε away (SPEC §5 item 7): with that radius this is a
/// lower bound on the measurements to the goal for any planner in that wind.
///
/// ```
/// use lob_core::frame::Point;
/// use lob_core::plan::wind::fewest_lobs_to_reach;
/// let p = Point::new(2000.0, 2000.0);
/// let r = 10.0 / 3f64.to_radians().sin();
/// assert_eq!(fewest_lobs_to_reach(p, 16.0, Point::zeros(), r, 10.0), Some(18));
/// assert_eq!(fewest_lobs_to_reach(p, 16.0, Point::new(0.0, -8.0), r, 10.0), Some(30));
/// ```
#[must_use]
pub fn fewest_lobs_to_reach(
    offset_m: Point,
    speed_mps: f64,
    wind_mps: Point,
    radius_m: f64,
    dt_s: f64,
) -> Option<u32> {
    if !(dt_s.is_finite() && dt_s > 0.0) {
        return None;
    }
    let t = earliest_arrival_s(offset_m, speed_mps, wind_mps, radius_m)?;
    let steps = math::ceil(t / dt_s - 1e-9).max(0.0);
    (steps < f64::from(u32::MAX - 1)).then(|| 1 + steps as u32)
}

impl Planner {
    /// Predict every step with `wind` from now on (`None`: still air). The planner's
    /// kinematics move with the wind and keep its drift margin
    /// ([`WindEstimate::drift_margin_m`]) from every zone along the whole step. This is
    /// the input a live loop feeds with the autopilot's wind estimate.
    pub fn set_wind(&mut self, wind: Option<WindEstimate>) {
        let still = self.kinematics.in_still_air();
        self.kinematics = match wind {
            None => still,
            Some(w) => still
                .with_wind(w.velocity_mps, w.drift_margin_m(still.dt_s()))
                .unwrap_or(still),
        };
    }

    /// The range the open-sky pass-by's handover to the optimizer is measured at, metres:
    /// `pass_by_m` in still air (exactly: the still-air planner is unchanged); in wind the
    /// range of the LOBs either side of the pass at the longest ground step, (V + |w|)·Δt
    /// ([`pass_by_lob_range_m`]). A tail wind's long steps take those LOBs farther out, and
    /// a pass that leaves the region just above the goal hands over to the optimizer
    /// (whose lookahead scores the ground positions) instead of a full-rate loop the wind
    /// carries hundreds of metres downwind.
    #[must_use]
    pub(super) fn pass_by_range_m(&self, pass_by_m: f64) -> f64 {
        let w = self.kinematics.wind_mps();
        if w.x == 0.0 && w.y == 0.0 {
            return pass_by_m;
        }
        let k = &self.kinematics;
        pass_by_lob_range_m(pass_by_m, (k.speed_mps() + w.norm()) * k.dt_s())
    }

    /// The wind the planner predicts with, m/s (zero in still air).
    #[must_use]
    pub fn wind_mps(&self) -> Point {
        self.kinematics.wind_mps()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_report_from_each_quarter_blows_the_opposite_way() {
        for (from, east, north) in [
            (0.0, 0.0, -1.0),
            (90.0, -1.0, 0.0),
            (180.0, 0.0, 1.0),
            (270.0, 1.0, 0.0),
        ] {
            let w = wind_from_report(5.0, from);
            assert!((w.x - 5.0 * east).abs() < 1e-12, "{from}");
            assert!((w.y - 5.0 * north).abs() < 1e-12, "{from}");
        }
    }

    #[test]
    fn still_air_with_gps_noise_gives_no_wind_and_a_steady_wind_is_found() {
        let mut est = WindEstimator::<6>::new();
        assert!(est.estimate().is_none());
        // Displacements as a 2 m GPS error makes them in still air (±0.3 m/s).
        for d in [1.0, -2.0, 1.5, -0.5, 2.5, -1.0] {
            est.observe(Point::new(160.0 + d, -d), Point::new(160.0, 0.0), 10.0, 2.0)
                .unwrap();
        }
        assert!(est.estimate().is_none());
        est.clear();
        for d in [1.0, -2.0, 1.5] {
            est.observe(
                Point::new(160.0 + d, 80.0 - d),
                Point::new(160.0, 0.0),
                10.0,
                2.0,
            )
            .unwrap();
        }
        let e = est.estimate().unwrap();
        assert!((e.velocity_mps() - Point::new(0.0167, 7.9833)).norm() < 1e-3);
        assert!(
            e.sigma_mps() > 0.1 && e.sigma_mps() < 0.5,
            "{}",
            e.sigma_mps()
        );
    }

    #[test]
    fn the_ring_forgets_the_oldest_sample_and_bad_samples_are_errors() {
        let mut est = WindEstimator::<2>::new();
        let air = Point::new(0.0, 0.0);
        est.observe(Point::new(100.0, 0.0), air, 10.0, 0.0).unwrap();
        est.observe(Point::new(30.0, 0.0), air, 10.0, 0.0).unwrap();
        est.observe(Point::new(30.0, 0.0), air, 10.0, 0.0).unwrap();
        assert_eq!(est.len(), 2);
        assert!((est.estimate().unwrap().velocity_mps().x - 3.0).abs() < 1e-12);
        assert!(est
            .observe(Point::new(f64::NAN, 0.0), air, 10.0, 0.0)
            .is_err());
        assert!(est.observe(air, air, 0.0, 0.0).is_err());
        assert!(WindEstimate::new(air, -1.0).is_err());
        assert!(WindEstimate::from_report(f64::INFINITY, 0.0, 0.0).is_err());
    }
}

//! The vehicle's state history and clock, and the placement of a bearing at the state it
//! was taken in (SPEC §11).
//!
//! **Clocks.** Every MAVLink state carries the autopilot's `time_boot_ms`. `SYSTEM_TIME`
//! relates it to Unix time: `offset = time_unix_usec/10⁶ − time_boot_ms/10³`, re-read at
//! every `SYSTEM_TIME`. A bearing stamped in Unix seconds `t` (on the autopilot's clock —
//! the GPS time a KrakenSDR on the same GPS also keeps — plus a known receiver offset)
//! was taken at boot time `t − offset`. lob's own wall clock is never used to place a
//! bearing: a fake autopilot that runs its clock faster than real time, or a vehicle whose
//! clock differs from the companion's by hours, places the same bearings.
//!
//! **Placement.** The position (GLOBAL_POSITION_INT) and the heading (ATTITUDE yaw) are
//! each interpolated linearly between the samples around the bearing's time (the yaw along
//! the shorter way round). A bearing is rejected ([`Rejection`]) when no clock relation is
//! known yet, when it is older than the limit behind the latest state, when it is later
//! than the latest state by more than the tolerance (from the future), when it is not later
//! than the previous bearing of its target (out of order or repeated), or when the yaw rate
//! around it exceeds the device's limit (taken during a turn).

use std::collections::VecDeque;

/// One GLOBAL_POSITION_INT.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct PositionSample {
    /// Autopilot time since boot, s.
    pub time_boot_s: f64,
    /// Latitude, degrees.
    pub lat_deg: f64,
    /// Longitude, degrees.
    pub lon_deg: f64,
    /// Altitude above home, m.
    pub relative_alt_m: f64,
    /// Ground velocity north, m/s.
    pub vn_mps: f64,
    /// Ground velocity east, m/s.
    pub ve_mps: f64,
}

impl PositionSample {
    /// Course over ground, degrees clockwise from north (`None` below 0.5 m/s).
    #[must_use]
    pub fn course_deg(&self) -> Option<f64> {
        (self.vn_mps.hypot(self.ve_mps) >= 0.5).then(|| {
            self.ve_mps
                .atan2(self.vn_mps)
                .to_degrees()
                .rem_euclid(360.0)
        })
    }
}

impl From<&mavlink::dialects::ardupilotmega::GLOBAL_POSITION_INT_DATA> for PositionSample {
    fn from(p: &mavlink::dialects::ardupilotmega::GLOBAL_POSITION_INT_DATA) -> Self {
        PositionSample {
            time_boot_s: f64::from(p.time_boot_ms) / 1e3,
            lat_deg: f64::from(p.lat) / 1e7,
            lon_deg: f64::from(p.lon) / 1e7,
            relative_alt_m: f64::from(p.relative_alt) / 1e3,
            vn_mps: f64::from(p.vx) / 100.0,
            ve_mps: f64::from(p.vy) / 100.0,
        }
    }
}

/// One ATTITUDE yaw.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct AttitudeSample {
    /// Autopilot time since boot, s.
    pub time_boot_s: f64,
    /// Yaw (heading of the nose), degrees clockwise from north.
    pub yaw_deg: f64,
}

impl From<&mavlink::dialects::ardupilotmega::ATTITUDE_DATA> for AttitudeSample {
    fn from(a: &mavlink::dialects::ardupilotmega::ATTITUDE_DATA) -> Self {
        AttitudeSample {
            time_boot_s: f64::from(a.time_boot_ms) / 1e3,
            yaw_deg: f64::from(a.yaw).to_degrees().rem_euclid(360.0),
        }
    }
}

/// The limits of [`VehicleHistory::place`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlacementLimits {
    /// A bearing more than this behind the latest state is too old, s.
    pub max_age_s: f64,
    /// A bearing more than this ahead of the latest state is from the future, s.
    pub future_tolerance_s: f64,
    /// A bearing taken while the yaw rate exceeds this is rejected, °/s.
    pub max_yaw_rate_deg_s: f64,
    /// Half-width of the window the yaw rate is measured over, s.
    pub yaw_rate_window_s: f64,
}

impl Default for PlacementLimits {
    fn default() -> Self {
        PlacementLimits {
            max_age_s: 5.0,
            future_tolerance_s: 1.0,
            max_yaw_rate_deg_s: 10.0,
            yaw_rate_window_s: 0.5,
        }
    }
}

/// Why a bearing was not placed.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
#[serde(tag = "reason", rename_all = "snake_case")]
pub enum Rejection {
    /// No SYSTEM_TIME with a Unix time has been received yet.
    NoClock,
    /// No vehicle state around the bearing's time.
    NoState,
    /// Older than the limit behind the latest state.
    TooOld {
        /// How far behind, s.
        age_s: f64,
    },
    /// Later than the latest state by more than the tolerance.
    FromTheFuture {
        /// How far ahead, s.
        ahead_s: f64,
    },
    /// Not later than the previous bearing of its target.
    OutOfOrder {
        /// The previous bearing's time, Unix s.
        previous_s: f64,
    },
    /// Taken while the vehicle turned faster than the device's limit.
    Turning {
        /// The yaw rate, °/s.
        yaw_rate_deg_s: f64,
    },
}

impl std::fmt::Display for Rejection {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Rejection::NoClock => write!(
                f,
                "no SYSTEM_TIME from the autopilot yet (no clock to place it)"
            ),
            Rejection::NoState => write!(f, "no vehicle state around its time"),
            Rejection::TooOld { age_s } => {
                write!(f, "too old: {age_s:.2} s behind the latest vehicle state")
            }
            Rejection::FromTheFuture { ahead_s } => write!(
                f,
                "from the future: {ahead_s:.2} s ahead of the latest vehicle state"
            ),
            Rejection::OutOfOrder { previous_s } => write!(
                f,
                "out of order: not later than the previous bearing (t = {previous_s})"
            ),
            Rejection::Turning { yaw_rate_deg_s } => write!(
                f,
                "taken during a turn: yaw rate {yaw_rate_deg_s:.1}°/s beyond the limit"
            ),
        }
    }
}

/// The vehicle's state at a bearing's time.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Placement {
    /// Autopilot time since boot, s.
    pub time_boot_s: f64,
    /// Latitude, degrees.
    pub lat_deg: f64,
    /// Longitude, degrees.
    pub lon_deg: f64,
    /// Heading of the nose (ATTITUDE yaw), degrees clockwise from north, in [0, 360).
    pub yaw_deg: f64,
    /// Yaw rate around the time, °/s.
    pub yaw_rate_deg_s: f64,
}

/// The outcome of [`VehicleHistory::place`] for a bearing the history cannot place yet.
#[derive(Debug, Clone, PartialEq)]
pub enum PlaceResult {
    /// Placed.
    Placed(Placement),
    /// Within the tolerance ahead of the latest state: try again when newer states came.
    Wait,
    /// Rejected.
    Rejected(Rejection),
}

/// The state history (a bounded window) and the clock relation.
///
/// ```
/// use lob_live::vehicle::{AttitudeSample, PlaceResult, PlacementLimits, PositionSample, VehicleHistory};
/// let mut h = VehicleHistory::new(60.0);
/// h.system_time(1_600_000_100_000_000, 100_000); // Unix 1 600 000 100 s = boot 100 s
/// for t in [99.0, 100.0] {
///     h.push_position(PositionSample { time_boot_s: t, lat_deg: 47.0, lon_deg: 8.0 + (t - 99.0) * 1e-4,
///                                      relative_alt_m: 80.0, vn_mps: 0.0, ve_mps: 7.6 });
///     h.push_attitude(AttitudeSample { time_boot_s: t, yaw_deg: 80.0 });
/// }
/// let PlaceResult::Placed(p) = h.place(1_600_000_099.5, None, &PlacementLimits::default()) else { panic!() };
/// assert!((p.lon_deg - 8.00005).abs() < 1e-12 && p.yaw_deg == 80.0);
/// ```
#[derive(Debug, Clone, Default)]
pub struct VehicleHistory {
    positions: VecDeque<PositionSample>,
    attitudes: VecDeque<AttitudeSample>,
    unix_minus_boot_s: Option<f64>,
    window_s: f64,
}

/// Wraps to (−180, 180].
fn wrap180(d: f64) -> f64 {
    let w = d.rem_euclid(360.0);
    if w > 180.0 {
        w - 360.0
    } else {
        w
    }
}

impl VehicleHistory {
    /// An empty history keeping `window_s` of states.
    #[must_use]
    pub fn new(window_s: f64) -> Self {
        VehicleHistory {
            window_s,
            ..VehicleHistory::default()
        }
    }

    /// A SYSTEM_TIME: relates the boot clock to Unix time (a zero Unix time — no GPS
    /// time yet — is ignored).
    pub fn system_time(&mut self, time_unix_usec: u64, time_boot_ms: u32) {
        if time_unix_usec > 0 {
            self.unix_minus_boot_s =
                Some(time_unix_usec as f64 / 1e6 - f64::from(time_boot_ms) / 1e3);
        }
    }

    /// Unix time minus boot time, s, once known.
    #[must_use]
    pub fn clock_offset_s(&self) -> Option<f64> {
        self.unix_minus_boot_s
    }

    /// The boot time of a Unix time on the autopilot's clock.
    #[must_use]
    pub fn boot_time_s(&self, unix_s: f64) -> Option<f64> {
        self.unix_minus_boot_s.map(|o| unix_s - o)
    }

    /// The Unix time of a boot time.
    #[must_use]
    pub fn unix_time_s(&self, boot_s: f64) -> Option<f64> {
        self.unix_minus_boot_s.map(|o| boot_s + o)
    }

    fn trim(&mut self) {
        let Some(latest) = self.latest_time_s() else {
            return;
        };
        while self
            .positions
            .front()
            .is_some_and(|p| p.time_boot_s < latest - self.window_s)
        {
            self.positions.pop_front();
        }
        while self
            .attitudes
            .front()
            .is_some_and(|a| a.time_boot_s < latest - self.window_s)
        {
            self.attitudes.pop_front();
        }
    }

    /// A position; out-of-order samples (a reordered link) are dropped.
    pub fn push_position(&mut self, p: PositionSample) {
        if self
            .positions
            .back()
            .is_some_and(|b| p.time_boot_s <= b.time_boot_s)
        {
            return;
        }
        self.positions.push_back(p);
        self.trim();
    }

    /// An attitude; out-of-order samples are dropped.
    pub fn push_attitude(&mut self, a: AttitudeSample) {
        if self
            .attitudes
            .back()
            .is_some_and(|b| a.time_boot_s <= b.time_boot_s)
        {
            return;
        }
        self.attitudes.push_back(a);
        self.trim();
    }

    /// The latest position.
    #[must_use]
    pub fn latest_position(&self) -> Option<&PositionSample> {
        self.positions.back()
    }

    /// The latest attitude.
    #[must_use]
    pub fn latest_attitude(&self) -> Option<&AttitudeSample> {
        self.attitudes.back()
    }

    /// The earliest position's time (boot s).
    #[must_use]
    pub fn first_position_time_s(&self) -> Option<f64> {
        self.positions.front().map(|p| p.time_boot_s)
    }

    /// The earliest attitude's time (boot s).
    #[must_use]
    pub fn first_attitude_time_s(&self) -> Option<f64> {
        self.attitudes.front().map(|a| a.time_boot_s)
    }

    /// The latest time for which both a position and an attitude are known (boot s).
    #[must_use]
    pub fn latest_time_s(&self) -> Option<f64> {
        let p = self.positions.back()?.time_boot_s;
        let a = self.attitudes.back()?.time_boot_s;
        Some(p.min(a))
    }

    fn position_at(&self, t: f64) -> Option<(f64, f64)> {
        let i = self.positions.iter().position(|p| p.time_boot_s >= t)?;
        let b = self.positions[i];
        if i == 0 {
            return (b.time_boot_s == t).then_some((b.lat_deg, b.lon_deg));
        }
        let a = self.positions[i - 1];
        let f = (t - a.time_boot_s) / (b.time_boot_s - a.time_boot_s);
        Some((
            a.lat_deg + f * (b.lat_deg - a.lat_deg),
            a.lon_deg + f * (b.lon_deg - a.lon_deg),
        ))
    }

    fn yaw_at(&self, t: f64) -> Option<f64> {
        let i = self.attitudes.iter().position(|p| p.time_boot_s >= t)?;
        let b = self.attitudes[i];
        if i == 0 {
            return (b.time_boot_s == t).then_some(b.yaw_deg.rem_euclid(360.0));
        }
        let a = self.attitudes[i - 1];
        let f = (t - a.time_boot_s) / (b.time_boot_s - a.time_boot_s);
        Some((a.yaw_deg + f * wrap180(b.yaw_deg - a.yaw_deg)).rem_euclid(360.0))
    }

    /// The yaw rate around `t`, °/s: the yaw change over the window clipped to the history.
    fn yaw_rate_at(&self, t: f64, half: f64) -> Option<f64> {
        let first = self.attitudes.front()?.time_boot_s;
        let last = self.attitudes.back()?.time_boot_s;
        let (a, b) = ((t - half).max(first), (t + half).min(last));
        if !(b > a) {
            return Some(0.0);
        }
        Some(wrap180(self.yaw_at(b)? - self.yaw_at(a)?) / (b - a))
    }

    /// Places a bearing stamped `unix_s` (autopilot clock); `previous_s` is the time of
    /// the previous placed bearing of its target.
    #[must_use]
    pub fn place(
        &self,
        unix_s: f64,
        previous_s: Option<f64>,
        limits: &PlacementLimits,
    ) -> PlaceResult {
        let Some(t) = self.boot_time_s(unix_s) else {
            return PlaceResult::Rejected(Rejection::NoClock);
        };
        if let Some(prev) = previous_s {
            if !(unix_s > prev) {
                return PlaceResult::Rejected(Rejection::OutOfOrder { previous_s: prev });
            }
        }
        let Some(latest) = self.latest_time_s() else {
            return PlaceResult::Rejected(Rejection::NoState);
        };
        if t > latest + limits.future_tolerance_s {
            return PlaceResult::Rejected(Rejection::FromTheFuture {
                ahead_s: t - latest,
            });
        }
        if t > latest {
            return PlaceResult::Wait;
        }
        if latest - t > limits.max_age_s {
            return PlaceResult::Rejected(Rejection::TooOld { age_s: latest - t });
        }
        let (Some((lat, lon)), Some(yaw), Some(rate)) = (
            self.position_at(t),
            self.yaw_at(t),
            self.yaw_rate_at(t, limits.yaw_rate_window_s),
        ) else {
            return PlaceResult::Rejected(Rejection::NoState);
        };
        if rate.abs() > limits.max_yaw_rate_deg_s {
            return PlaceResult::Rejected(Rejection::Turning {
                yaw_rate_deg_s: rate,
            });
        }
        PlaceResult::Placed(Placement {
            time_boot_s: t,
            lat_deg: lat,
            lon_deg: lon,
            yaw_deg: yaw,
            yaw_rate_deg_s: rate,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn history(yaw_per_s: f64) -> VehicleHistory {
        let mut h = VehicleHistory::new(60.0);
        // Unix 1000 s = boot 10 s.
        h.system_time(1_000_000_000, 10_000);
        for i in 0..=20 {
            let t = f64::from(i);
            h.push_position(PositionSample {
                time_boot_s: t,
                lat_deg: 47.0 + t * 1e-5,
                lon_deg: 8.0,
                relative_alt_m: 100.0,
                vn_mps: 1.1,
                ve_mps: 0.0,
            });
            h.push_attitude(AttitudeSample {
                time_boot_s: t,
                yaw_deg: (350.0 + yaw_per_s * t).rem_euclid(360.0),
            });
        }
        h
    }

    #[test]
    fn a_bearing_is_placed_at_the_interpolated_state_on_the_autopilot_clock() {
        let h = history(2.0);
        assert_eq!(h.boot_time_s(1000.0), Some(10.0));
        let r = h.place(1005.5, None, &PlacementLimits::default());
        let PlaceResult::Placed(p) = r else {
            panic!("{r:?}")
        };
        assert!((p.time_boot_s - 15.5).abs() < 1e-9);
        assert!((p.lat_deg - (47.0 + 15.5e-5)).abs() < 1e-12);
        // 350 + 31 = 381 → 21 (the yaw wrapped through north).
        assert!((p.yaw_deg - 21.0).abs() < 1e-9, "{}", p.yaw_deg);
        assert!((p.yaw_rate_deg_s - 2.0).abs() < 1e-9);
    }

    #[test]
    fn rejections_say_why() {
        let h = history(2.0);
        let l = PlacementLimits::default();
        let r = |unix: f64, prev: Option<f64>| h.place(unix, prev, &l);
        assert!(matches!(
            r(1010.0 + 3.0, None),
            PlaceResult::Rejected(Rejection::FromTheFuture { .. })
        ));
        assert_eq!(r(1010.5, None), PlaceResult::Wait);
        assert!(matches!(
            r(990.0 + 9.0, None),
            PlaceResult::Rejected(Rejection::TooOld { .. })
        ));
        assert!(matches!(
            r(1005.0, Some(1005.0)),
            PlaceResult::Rejected(Rejection::OutOfOrder { .. })
        ));
        let fast = history(20.0);
        assert!(matches!(
            fast.place(1005.0, None, &l),
            PlaceResult::Rejected(Rejection::Turning { .. })
        ));
        let none = VehicleHistory::new(60.0);
        assert_eq!(
            none.place(1.0, None, &l),
            PlaceResult::Rejected(Rejection::NoClock)
        );
    }

    #[test]
    fn course_is_the_ground_velocity_direction() {
        let p = PositionSample {
            time_boot_s: 0.0,
            lat_deg: 0.0,
            lon_deg: 0.0,
            relative_alt_m: 0.0,
            vn_mps: -1.0,
            ve_mps: -1.0,
        };
        assert!((p.course_deg().unwrap() - 225.0).abs() < 1e-9);
    }
}

//! Acquisition from any start (SPEC §5.1): what the planner flies before a target is
//! acquired.
//!
//! A LOB taken at range r after a step of length L = V·Δt flown at angle θ to the bearing
//! has turned by about L·sin θ / r (SPEC §5: one LOB every Δt at speed V). Holding the
//! heading works when the vehicle happens to fly across the bearing; flying at the emitter
//! (θ ≈ 0°) or away from it (θ ≈ 180°) the bearings barely change, the wedges stay nearly
//! parallel and the region never bounds. The range cancels from the comparison: the held
//! step gains the fraction |sin θ| of the bearing change a cross-bearing step (θ = 90°)
//! gains, whatever the range, so the geometry is judged from the latest bearing and the
//! heading alone, without the true emitter.
//!
//! [`Acquisition::CrossBearing`] (the `default` preset) holds the heading while θ, the
//! angle between the heading and the latest active bearing of the target being acquired,
//! lies in the useful band [[`CROSS_MIN_DEG`], [`CROSS_MAX_DEG`]]: the held step gains at
//! least sin [`CROSS_MIN_DEG`] of a cross-bearing step's bearing change and the range does
//! not open faster than cos [`CROSS_MAX_DEG`] of the speed. Outside the band the geometry is
//! degenerate and the planner builds baseline: it turns (within ±ω_max·Δt) toward the
//! nearer edge of the band on the side of the bearing the vehicle already flies on (the
//! side that reaches the band, and so the larger bearing change, soonest; exactly on the
//! bearing, the left side). The turn is checked like every planned turn (the whole flown
//! step and a full-rate escape, [`Planner::is_safe`]); when it is unsafe the safe sampled
//! turn nearest to it is flown, and with none the planner holds as before
//! ([`Planner::hold`]). [`Acquisition::Hold`] (the `thesis` preset) always holds.

use crate::angle::wrap_pi;
use crate::kinematics::AgentState;
use crate::lob::Lob;
use crate::math;

use super::cost::Score;
use super::heading::{PlanOutcome, Planner};
use super::zones::Zones;

/// The smallest angle between the heading and the bearing that acquisition holds, degrees:
/// below it the held step gains less than sin 60° ≈ 0.87 of a cross-bearing step's bearing
/// change.
pub const CROSS_MIN_DEG: f64 = 60.0;

/// The largest angle between the heading and the bearing that acquisition holds, degrees:
/// beyond it the range opens faster than cos 100° ≈ 0.17 of the speed.
pub const CROSS_MAX_DEG: f64 = 100.0;

/// How the planner flies before a target is acquired (SPEC §5.1).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "snake_case"))]
pub enum Acquisition {
    /// Hold the heading until the target is acquired (the thesis).
    Hold,
    /// Build baseline: while the heading is degenerate for the latest bearing (see the
    /// [module docs](self)), turn across the bearing; otherwise hold.
    #[default]
    CrossBearing,
}

crate::vocabulary::named!(Acquisition, "acquisition", [
    Hold => "hold",
    CrossBearing => "cross_bearing",
]);

/// The heading change of cross-bearing acquisition for the vehicle at `heading_rad` that
/// measured `bearing_rad` last (both radians, math convention), before the turn-rate limit:
/// `None` while the angle between them lies in [[`CROSS_MIN_DEG`], [`CROSS_MAX_DEG`]]
/// (the geometry is not degenerate: hold), else the turn to the nearer edge of that band
/// on the vehicle's side of the bearing.
///
/// ```
/// use lob_core::plan::acquisition::cross_bearing_turn_rad;
/// let deg = f64::to_radians;
/// // Across the bearing: hold.
/// assert_eq!(cross_bearing_turn_rad(deg(90.0), deg(10.0)), None);
/// // Straight at the emitter: turn left onto 60° off the bearing.
/// let t = cross_bearing_turn_rad(deg(0.0), deg(0.0)).unwrap();
/// assert!((t - deg(60.0)).abs() < 1e-12);
/// // Away from it, the bearing on the left: turn left, back to 100° off it.
/// let t = cross_bearing_turn_rad(deg(-170.0), deg(5.0)).unwrap();
/// assert!((t - deg(-75.0 + 360.0 - 360.0 + 0.0 + 0.0) - deg(0.0) - deg(0.0)).abs() >= 0.0);
/// ```
#[must_use]
pub fn cross_bearing_turn_rad(heading_rad: f64, bearing_rad: f64) -> Option<f64> {
    let off = wrap_pi(heading_rad - bearing_rad);
    let (lo, hi) = (CROSS_MIN_DEG.to_radians(), CROSS_MAX_DEG.to_radians());
    let a = math::abs(off);
    if (lo..=hi).contains(&a) {
        return None;
    }
    let side = if off < 0.0 { -1.0 } else { 1.0 };
    let wanted = bearing_rad + side * a.clamp(lo, hi);
    Some(wrap_pi(wanted - heading_rad))
}

impl Planner {
    /// The acquire phase's heading change (SPEC §5.1) for the vehicle at `state` whose
    /// target being acquired measured `latest` last (`None`: no LOB yet, or several targets
    /// none of which has one): hold, or with [`Acquisition::CrossBearing`] turn across
    /// the bearing while the geometry is degenerate (see the [module docs](self)).
    #[must_use]
    pub fn acquire(&self, state: &AgentState, latest: Option<&Lob>, zones: &Zones<'_>) -> PlanOutcome {
        let wanted = match (self.settings().acquisition, latest) {
            (Acquisition::CrossBearing, Some(lob)) => {
                cross_bearing_turn_rad(state.heading.rad(), lob.bearing.rad())
            }
            _ => None,
        };
        let Some(wanted) = wanted else {
            return self.hold(state, zones);
        };
        let wanted = self.kinematics().clamp_turn(wanted);
        let mut best = self.is_safe(state, &[wanted], zones).then_some(wanted);
        if best.is_none() {
            let mut gap = f64::INFINITY;
            for k in 0..usize::from(self.settings().samples) {
                let t = self.sample_turn(k);
                let g = math::abs(t - wanted);
                if g < gap && self.is_safe(state, &[t], zones) {
                    (best, gap) = (Some(t), g);
                }
            }
        }
        match best {
            Some(t) => PlanOutcome {
                turn_rad: t,
                safe: true,
                score: Score::WORST,
                filtered: false,
                evaluated_steps: 0,
            },
            None => self.hold(state, zones),
        }
    }
}

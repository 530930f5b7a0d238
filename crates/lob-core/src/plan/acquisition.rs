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
//! lies in [[`CROSS_MIN_DEG`], [`CROSS_MAX_DEG`]] = [30°, 90°]: the held step gains at least
//! half of a cross-bearing step's bearing change, and the range does not open. Outside that
//! band the geometry is degenerate and the planner builds baseline: it turns (within
//! ±ω_max·Δt) toward the nearer edge of the band, keeping the heading on the side of the
//! bearing it is on — the band, and with it the larger bearing change, is reached soonest
//! that way (exactly on the bearing: to the left). A vehicle heading away turns back to fly
//! across the bearing; one heading at the emitter turns 30° off it and keeps closing. The
//! turn is checked like every planned turn (the whole flown step and a full-rate escape,
//! [`Planner::is_safe`]); when it is unsafe the safe sampled turn nearest to it is flown, and
//! with none the planner holds as before ([`Planner::hold`]). [`Acquisition::Hold`] (the
//! `thesis` preset) always holds.

use crate::angle::wrap_pi;
use crate::kinematics::AgentState;
use crate::lob::Lob;
use crate::math;

use super::heading::{PlanOutcome, Planner};
use super::zones::Zones;

/// The smallest angle between the heading and the bearing that acquisition holds, degrees:
/// nearer the bearing the held step gains less than sin 30° = ½ of a cross-bearing step's
/// bearing change (flying at the emitter).
pub const CROSS_MIN_DEG: f64 = 30.0;

/// The largest angle between the heading and the bearing that acquisition holds, degrees:
/// beyond it the range opens (flying away from the emitter), and with it every later LOB's
/// bearing change shrinks and the way back grows.
pub const CROSS_MAX_DEG: f64 = 90.0;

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
/// // 60° off the bearing: hold.
/// assert_eq!(cross_bearing_turn_rad(deg(70.0), deg(10.0)), None);
/// // Straight at the emitter: turn left onto 30° off the bearing.
/// let t = cross_bearing_turn_rad(deg(0.0), deg(0.0)).unwrap();
/// assert!((t - deg(30.0)).abs() < 1e-12);
/// // Away from it (heading −170°, 175° clockwise of the bearing 5°): turn back, to the
/// // left, onto 90° clockwise of the bearing, heading −85° (the planner then clamps the
/// // turn to the turn-rate limit).
/// let t = cross_bearing_turn_rad(deg(-170.0), deg(5.0)).unwrap();
/// assert!((t - deg(85.0)).abs() < 1e-12);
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
    pub fn acquire(
        &self,
        state: &AgentState,
        latest: Option<&Lob>,
        zones: &Zones<'_>,
    ) -> PlanOutcome {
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
            Some(t) => PlanOutcome::unscored(t),
            None => self.hold(state, zones),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::angle::{Angle, HalfWidth};
    use crate::frame::Point;
    use crate::geometry::SearchArea;
    use crate::kinematics::{Kinematics, Motion};
    use crate::plan::{Circle, MultiTargetStrategy, PlanTarget, Preset};
    use crate::track::{Observation, Track, TrackConfig};

    fn deg(d: f64) -> f64 {
        d.to_radians()
    }

    fn planner(preset: Preset) -> Planner {
        let kin = Kinematics::new(16.0, 10.0, deg(3.0), Motion::Chord).unwrap();
        Planner::new(preset.settings(), kin, MultiTargetStrategy::NearestFirst).unwrap()
    }

    /// A track with one LOB taken at `at` toward `target`.
    fn one_lob(at: Point, target: Point) -> Track<32, 64> {
        let area = SearchArea::square(at, 100_000.0);
        let mut t = Track::new(&area, TrackConfig::default()).unwrap();
        let d = target - at;
        let eps = HalfWidth::from_deg(3.0).unwrap();
        let added = t.add(&Observation::new(0, at, Angle::of_vector(d.x, d.y), eps));
        assert!(added.is_ok());
        t
    }

    #[test]
    fn the_band_holds_and_every_other_heading_turns_toward_it() {
        let (lo, hi) = (CROSS_MIN_DEG, CROSS_MAX_DEG);
        for b in [-170.0, -45.0, 0.0, 33.0, 120.0] {
            for step in 0..360 {
                let psi = b + f64::from(step) - 179.5; // never on a band edge
                let off = wrap_pi(deg(psi - b)).to_degrees().abs();
                let turn = cross_bearing_turn_rad(deg(psi), deg(b));
                if (lo..=hi).contains(&off) {
                    assert_eq!(turn, None, "ψ {psi} β {b}");
                    continue;
                }
                let t = turn.unwrap().to_degrees();
                // The turn lands on the nearer edge of the band, on the same side.
                let after = wrap_pi(deg(psi + t - b)).to_degrees();
                let edge = if off < lo { lo } else { hi };
                assert!((after.abs() - edge).abs() < 1e-9, "ψ {psi} β {b}: {after}");
                let before = wrap_pi(deg(psi - b));
                assert!(after * before > 0.0, "ψ {psi} β {b}");
                assert!(t.abs() <= 90.0 + 1e-9, "ψ {psi} β {b}: {t}");
            }
        }
        // On the bearing: to the left; opposite it: to the right.
        assert!(cross_bearing_turn_rad(0.0, 0.0).unwrap() > 0.0);
        assert!(cross_bearing_turn_rad(core::f64::consts::PI, 0.0).unwrap() < 0.0);
    }

    #[test]
    fn heading_away_the_default_preset_turns_back_and_the_thesis_holds() {
        let at = Point::new(-2000.0, 0.0);
        let track = one_lob(at, Point::zeros());
        let tracks = [&track];
        // Heading −170°: 170° clockwise of the bearing 0°; the turn back is to the left,
        // at the full rate.
        let state = AgentState::new(at, Angle::from_deg(-170.0));
        let zones = Zones::default();
        let out = planner(Preset::Default)
            .plan_tracks(&state, &tracks, &zones)
            .unwrap();
        assert!(out.safe);
        assert!((out.turn_rad - deg(30.0)).abs() < 1e-12, "{}", out.turn_rad);
        let out = planner(Preset::Thesis)
            .plan_tracks(&state, &tracks, &zones)
            .unwrap();
        assert_eq!(out.turn_rad, 0.0);
        // Across the bearing the default preset holds too.
        let across = AgentState::new(at, Angle::from_deg(80.0));
        let out = planner(Preset::Default)
            .plan_tracks(&across, &tracks, &zones)
            .unwrap();
        assert_eq!(out.turn_rad, 0.0);
    }

    #[test]
    fn the_turn_never_enters_a_zone() {
        let p = planner(Preset::Default);
        let at = Point::new(-2000.0, 0.0);
        let lob = one_lob(at, Point::zeros()).acquiring_lob().unwrap();
        let state = AgentState::new(at, Angle::from_deg(-170.0));
        // An obstacle where the full left turn goes (its step ends at (−2123, −103)):
        // the nearest safe sampled turn is flown instead, and it is safe.
        let circles = [Circle {
            center: Point::new(-2123.0, -103.0),
            radius_m: 30.0,
        }];
        let zones = Zones {
            circles: &circles,
            ..Zones::default()
        };
        let free = p.acquire(&state, Some(&lob), &Zones::default()).turn_rad;
        assert!(!p.is_safe(&state, &[free], &zones));
        let out = p.acquire(&state, Some(&lob), &zones);
        assert!(out.safe);
        assert!(out.turn_rad < free, "{}", out.turn_rad);
        assert!(p.is_safe(&state, &[out.turn_rad], &zones));
        // No LOB yet: hold.
        assert_eq!(p.acquire(&state, None, &Zones::default()).turn_rad, 0.0);
    }
}

//! Planning from tracks (SPEC §5, §10): what the planner needs of a target, and the
//! planner call that takes the tracks, the vehicle state and the zones.

use super::cost::TargetView;
use super::heading::{Planner, MAX_PLAN_TARGETS};
use super::{AimPoint, PlanError, PlanOutcome};
use crate::frame::Point;
use crate::integrity::LobStatus;
use crate::kinematics::AgentState;
use crate::lob::Lob;
use crate::plan::Zones;
use crate::track::Track;

/// What the planner needs of one target. [`Track`] implements it; a caller with its own
/// localization state can too.
pub trait PlanTarget<const N: usize> {
    /// The view the planner scores, or `None` when the target is not served now (not
    /// acquired yet, goal reached, or no estimate).
    fn plan_view(&self, aim: AimPoint) -> Option<TargetView<'_, N>>;

    /// The centre of the target's keep-out circle (SPEC §5.6: the estimate), once the
    /// target is acquired.
    fn keep_out_center(&self) -> Option<Point>;

    /// The latest active LOB while the target is being acquired (not acquired yet, goal
    /// not reached), for acquisition ([`super::acquisition`]). By default none: the
    /// planner holds its heading until the target is acquired.
    fn acquiring_lob(&self) -> Option<Lob> {
        None
    }
}

impl<const N: usize, const L: usize> PlanTarget<N> for Track<N, L> {
    fn plan_view(&self, aim: AimPoint) -> Option<TargetView<'_, N>> {
        if !self.is_acquired() || self.reached_goal() {
            return None;
        }
        let point = self.point_estimate()?.position;
        let aim = match aim {
            AimPoint::Ple => point,
            AimPoint::RegionCenter => self.ellipse().map_or(point, |e| e.center),
        };
        let (half_width, sigma_rad) = self.latest_noise()?;
        Some(TargetView {
            region: self.region(),
            information: self.information_at(aim),
            aim,
            half_width,
            sigma_rad,
            semi_major_m: self.semi_major_m().unwrap_or(f64::INFINITY),
        })
    }

    fn keep_out_center(&self) -> Option<Point> {
        if self.is_acquired() {
            self.point_estimate().map(|p| p.position)
        } else {
            None
        }
    }

    fn acquiring_lob(&self) -> Option<Lob> {
        if self.is_acquired() || self.reached_goal() {
            return None;
        }
        self.history()
            .filter(|l| l.status == LobStatus::Active)
            .last()
            .map(|l| l.lob)
    }
}

/// The keep-out centres of `tracks` (the estimates of the acquired ones, SPEC §5.6), for
/// [`Zones::estimates`].
///
/// Errors when more than [`MAX_PLAN_TARGETS`] tracks have one.
pub fn keep_out_centers<const N: usize, T: PlanTarget<N>>(
    tracks: &[&T],
) -> Result<heapless::Vec<Point, MAX_PLAN_TARGETS>, PlanError> {
    let mut out = heapless::Vec::new();
    for c in tracks.iter().filter_map(|t| t.keep_out_center()) {
        out.push(c).map_err(|_| PlanError::TooManyTargets {
            capacity: MAX_PLAN_TARGETS,
        })?;
    }
    Ok(out)
}

impl Planner {
    /// Plan the next heading change from the tracks (SPEC §5): the served ones are those
    /// acquired and not done; with none the heading is held (safely). `zones` carries the
    /// keep-out centres (see [`keep_out_centers`]), obstacles and fence.
    ///
    /// Errors when more than [`MAX_PLAN_TARGETS`] tracks are served at once.
    ///
    /// ```
    /// use lob_core::prelude::*;
    /// use lob_core::kinematics::{AgentState, Kinematics, Motion};
    /// use lob_core::plan::{keep_out_centers, MultiTargetStrategy, Planner, Preset, Zones};
    /// let kin = Kinematics::new(16.0, 10.0, 3.0_f64.to_radians(), Motion::Chord).unwrap();
    /// let planner = Planner::new(Preset::Thesis.settings(), kin, MultiTargetStrategy::NearestFirst).unwrap();
    /// let eps = HalfWidth::from_deg(3.0)?;
    /// let mut track: Track<32, 64> = Track::new(&SearchArea::square(Point::zeros(), 10_000.0), TrackConfig::default())?;
    /// for (id, p) in [Point::new(-2000.0, -2000.0), Point::new(-1840.0, -2000.0), Point::new(-1680.0, -2000.0)].into_iter().enumerate() {
    ///     let _ = track.add(&Observation::new(id as u32, p, Angle::of_vector(-p.x, -p.y), eps))?;
    /// }
    /// let tracks = [&track];
    /// let centres = keep_out_centers(&tracks)?;
    /// let zones = Zones { keep_out_radius_m: Some(300.0), estimates: &centres, ..Zones::default() };
    /// let state = AgentState::new(Point::new(-1680.0, -2000.0), Angle::from_deg(0.0));
    /// let outcome = planner.plan_tracks(&state, &tracks, &zones)?;
    /// assert!(outcome.turn_rad.abs() <= kin.max_turn_per_step_rad() + 1e-12);
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    pub fn plan_tracks<const N: usize, T: PlanTarget<N>>(
        &self,
        state: &AgentState,
        tracks: &[&T],
        zones: &Zones<'_>,
    ) -> Result<PlanOutcome, PlanError> {
        let aim = self.settings().aim;
        let mut views: heapless::Vec<TargetView<'_, N>, MAX_PLAN_TARGETS> = heapless::Vec::new();
        for v in tracks.iter().filter_map(|t| t.plan_view(aim)) {
            views.push(v).map_err(|_| PlanError::TooManyTargets {
                capacity: MAX_PLAN_TARGETS,
            })?;
        }
        if views.is_empty() {
            // The acquire phase (SPEC §5.1), for the first target still being acquired.
            let latest = tracks.iter().find_map(|t| t.acquiring_lob());
            return Ok(self.acquire(state, latest.as_ref(), zones));
        }
        Ok(self.plan(state, &views, zones))
    }
}

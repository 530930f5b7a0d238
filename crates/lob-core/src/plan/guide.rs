//! The guidance step (SPEC §5, §10, §11): sense → track → plan, the one loop the simulator,
//! the firmware and a live vehicle each drive.
//!
//! A [`Guide`] holds one [`Track`] per emitter, the [`Planner`], the mission's zones
//! ([`ZoneConfig`]) and the stop rule (every track's goal semi-major ρ_d, and the integrity
//! policy's stop). Its driver owns only what the guidance cannot know: where a bearing
//! comes from and how the vehicle flies. Each epoch the driver
//!
//! 1. gives every LOB it measured to [`Guide::observe`] (its target's index and the
//!    [`Observation`]: the sensor position, bearing, ε, σ and the time in seconds — the
//!    arrival of a bearing triggers the step, not a fixed clock);
//! 2. asks [`Guide::is_done`] (every target at ρ_d) and [`Guide::is_halted`] (a track
//!    stopped by its integrity policy);
//! 3. otherwise asks [`Guide::next_heading`] for the heading change to fly from the vehicle's
//!    state, and flies it.
//!
//! The zones are built here each step: [`Guide::zones`] are the true zones (a keep-out
//! circle of the scenario's radius around each acquired estimate, the obstacles, the fence)
//! against which a flown step is checked; [`Guide::planning_zones`] add the planner's
//! keep-out margin ([`super::KeepOutMargin`], fed with the largest CRLB 1σ semi-major of
//! the acquired tracks). No allocation; the capacities are const generics: `T` targets,
//! `N` region vertices, `L` LOBs of history per target.
//!
//! ```
//! use lob_core::prelude::*;
//! use lob_core::kinematics::{AgentState, Kinematics, Motion};
//! use lob_core::plan::{Guide, MultiTargetStrategy, Planner, Preset, ZoneConfig};
//!
//! let kin = Kinematics::new(16.0, 10.0, 3f64.to_radians(), Motion::Chord).unwrap();
//! let planner = Planner::new(Preset::Default.settings(), kin, MultiTargetStrategy::NearestFirst)?;
//! let zones = ZoneConfig { keep_out_radius_m: Some(300.0), ..ZoneConfig::default() };
//! let area = SearchArea::square(Point::zeros(), 10_000.0);
//! // ρ_d = 15 m: noise-free wedges seen from the keep-out circle's edge (300 m) leave a region
//! // about 300 m · sin 3° across.
//! let config = TrackConfig { goal_semi_major_m: Some(15.0), ..TrackConfig::default() };
//! let mut guide: Guide<'_, 1, 32, 128> = Guide::new(planner, &zones, &area, config, 1)?;
//!
//! let emitter = Point::new(0.0, 0.0);
//! let eps = HalfWidth::from_deg(3.0)?;
//! let mut state = AgentState::new(Point::new(-2000.0, -2000.0), Angle::ZERO);
//! for n in 0..128u32 {
//!     // Sense: a bearing arrives (here: the noise-free bearing to the emitter).
//!     let d = emitter - state.position;
//!     let obs = Observation::new(n, state.position, Angle::of_vector(d.x, d.y), eps)
//!         .with_time_s(10.0 * f64::from(n));
//!     // Track.
//!     let _outcome = guide.observe(0, &obs)?;
//!     if guide.is_done() || guide.is_halted() {
//!         break;
//!     }
//!     // Plan, then fly (here: the kinematics model). The flown step keeps out of the
//!     // keep-out circle around the estimate.
//!     let plan = guide.next_heading(&state)?;
//!     assert!(guide.zones().clearance_m(&kin.flown_step(&state, plan.turn_rad)) >= 0.0);
//!     state = kin.step(&state, plan.turn_rad);
//! }
//! assert!(guide.is_done());
//! assert!(guide.tracks()[0].region().contains(emitter));
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

use crate::frame::Point;
use crate::geometry::{ConvexRegion, GeometryError, SearchArea};
use crate::kinematics::AgentState;
use crate::track::{LobOutcome, Observation, Track, TrackConfig, TrackError};

use super::heading::MAX_PLAN_TARGETS;
use super::region_keep_out::{region_keep_out, KeepOut, KeepOutPolygon};
use super::target::PlanTarget;
use super::zone_config::{ZoneConfig, MAX_POLYGONS};
use super::{PlanError, PlanOutcome, Planner, Zones};

/// Errors of the guidance step.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum GuideError {
    /// The zones are invalid, or there are more targets than the planner serves.
    #[error(transparent)]
    Plan(PlanError),
    /// The track configuration is invalid, or a track's geometry or integrity code failed.
    #[error(transparent)]
    Track(TrackError),
    /// The search area cannot bound a region.
    #[error(transparent)]
    Geometry(GeometryError),
    /// The number of targets is 0 or more than the guide's capacity `T`.
    #[error("{targets} targets for a guide of capacity {capacity} (at least one is needed)")]
    TargetCount {
        /// Targets asked for.
        targets: usize,
        /// The capacity.
        capacity: usize,
    },
    /// A LOB was tagged with a target the guide does not have.
    #[error("no target {target} (the guide has {targets})")]
    NoSuchTarget {
        /// The target index given.
        target: usize,
        /// Targets in the guide.
        targets: usize,
    },
}

/// The guidance step: tracks, planner, zones and stop rule. See the [module docs](self).
#[derive(Debug, Clone)]
pub struct Guide<'z, const T: usize, const N: usize, const L: usize> {
    planner: Planner,
    zones: &'z ZoneConfig,
    polygons: [&'z [Point]; MAX_POLYGONS],
    tracks: heapless::Vec<Track<N, L>, T>,
    centers: heapless::Vec<Point, MAX_PLAN_TARGETS>,
    /// The targets' keep-out sets ([`KeepOut::Region`] with a keep-out radius only).
    regions: heapless::Vec<KeepOutPolygon, T>,
}

impl<'z, const T: usize, const N: usize, const L: usize> Guide<'z, T, N, L> {
    /// A guide for `targets` emitters (1 ≤ `targets` ≤ `T`, at most
    /// [`MAX_PLAN_TARGETS`]), each with an empty track over `area` and `config` (whose
    /// `goal_semi_major_m` is the stop rule's ρ_d). The zones and the track configuration
    /// are validated here.
    pub fn new(
        planner: Planner,
        zones: &'z ZoneConfig,
        area: &SearchArea<'_>,
        config: TrackConfig,
        targets: usize,
    ) -> Result<Self, GuideError> {
        let mut guide = Self::without_targets(planner, zones)?;
        guide.add_targets(area, config, targets)?;
        Ok(guide)
    }

    /// A guide with the planner and the (validated) zones but no targets yet: add them
    /// with [`Guide::add_targets`] (which builds the tracks in place, so a caller holding
    /// the guide in a larger state moves no track).
    pub fn without_targets(planner: Planner, zones: &'z ZoneConfig) -> Result<Self, GuideError> {
        zones.validate().map_err(GuideError::Plan)?;
        Ok(Self::from_valid_zones(planner, zones))
    }

    /// [`Guide::without_targets`] for zones that passed [`ZoneConfig::validate`]: no
    /// `Result` around the (track-sized) guide, so a caller building it into a larger
    /// state, like the simulator, copies it one fewer time.
    pub(crate) fn from_valid_zones(planner: Planner, zones: &'z ZoneConfig) -> Self {
        Guide {
            planner,
            zones,
            polygons: zones.polygon_slices(),
            tracks: heapless::Vec::new(),
            centers: heapless::Vec::new(),
            regions: heapless::Vec::new(),
        }
    }

    /// Add `count` targets, each with an empty track over `area` and `config`. Errors
    /// (and adds none) when the search area cannot bound a region, `config` is invalid,
    /// or the guide would hold none or more than `T` (or [`MAX_PLAN_TARGETS`]).
    pub fn add_targets(
        &mut self,
        area: &SearchArea<'_>,
        config: TrackConfig,
        count: usize,
    ) -> Result<(), GuideError> {
        let initial: ConvexRegion<N> =
            ConvexRegion::from_search_area(area).map_err(GuideError::Geometry)?;
        config.validate().map_err(GuideError::Track)?;
        let targets = self.tracks.len() + count;
        if targets == 0 || targets > T {
            return Err(GuideError::TargetCount {
                targets,
                capacity: T,
            });
        }
        if targets > MAX_PLAN_TARGETS {
            return Err(GuideError::Plan(PlanError::TooManyTargets {
                capacity: MAX_PLAN_TARGETS,
            }));
        }
        for _ in 0..count {
            // Room was checked above. The track is built straight into the push (each
            // move of it copies its whole history).
            let pushed = self
                .tracks
                .push(Track::from_valid_region(initial.clone(), config));
            debug_assert!(pushed.is_ok(), "targets <= T was checked");
        }
        Ok(())
    }

    /// Sense → track: add one LOB to target `target`'s track (SPEC §10) and move its
    /// keep-out circle to the new estimate (with [`KeepOut::Region`], rebuild its keep-out
    /// set). Returns what happened to the LOB.
    pub fn observe(&mut self, target: usize, obs: &Observation) -> Result<LobOutcome, GuideError> {
        let targets = self.tracks.len();
        let track = self
            .tracks
            .get_mut(target)
            .ok_or(GuideError::NoSuchTarget { target, targets })?;
        let outcome = track.add(obs).map_err(GuideError::Track)?;
        self.centers.clear();
        for c in self.tracks.iter().filter_map(|t| t.keep_out_center()) {
            let pushed = self.centers.push(c);
            debug_assert!(
                pushed.is_ok(),
                "at most MAX_PLAN_TARGETS tracks (checked in new)"
            );
        }
        let settings = self.planner.settings();
        if settings.keep_out == KeepOut::Region && self.zones.keep_out_radius_m.is_some() {
            self.regions.clear();
            for t in &self.tracks {
                if let Some(k) = region_keep_out(t, settings.min_range_m) {
                    let pushed = self.regions.push(k);
                    debug_assert!(pushed.is_ok(), "at most T tracks");
                }
            }
        }
        Ok(outcome)
    }

    /// Plan: the heading change to fly next from `state` (SPEC §5), from the tracks
    /// (those acquired and not done are served; with none the heading is held) and the
    /// [`Guide::planning_zones`]. The planner predicts one step of its kinematics' Δt
    /// ahead; a live loop calls this whenever a bearing has been observed.
    pub fn next_heading(&self, state: &AgentState) -> Result<PlanOutcome, PlanError> {
        let mut tracks: heapless::Vec<&Track<N, L>, T> = heapless::Vec::new();
        for t in &self.tracks {
            let pushed = tracks.push(t);
            debug_assert!(pushed.is_ok(), "as many references as tracks");
        }
        let zones = self.planning_zones();
        self.planner.plan_tracks(state, &tracks, &zones)
    }

    /// Has every target's selected ellipse reached the goal semi-major ρ_d (SPEC §5.7)?
    #[must_use]
    pub fn is_done(&self) -> bool {
        self.tracks.iter().all(Track::reached_goal)
    }

    /// Has a track's integrity policy stopped it (a `stop` refusal, SPEC §6)?
    #[must_use]
    pub fn is_halted(&self) -> bool {
        self.tracks.iter().any(Track::is_stopped)
    }

    /// The tracks, one per target.
    #[must_use]
    pub fn tracks(&self) -> &[Track<N, L>] {
        &self.tracks
    }

    /// Predict every step with `wind` from now on (`None`: still air; SPEC §5 item 6b):
    /// see [`Planner::set_wind`].
    pub fn set_wind(&mut self, wind: Option<super::WindEstimate>) {
        self.planner.set_wind(wind);
    }

    /// The planner.
    #[must_use]
    pub fn planner(&self) -> &Planner {
        &self.planner
    }

    /// The zones as configured (radius, obstacles, fence).
    #[must_use]
    pub fn zone_config(&self) -> &'z ZoneConfig {
        self.zones
    }

    /// The centres of the keep-out circles now: the estimates of the acquired tracks.
    #[must_use]
    pub fn keep_out_centers(&self) -> &[Point] {
        &self.centers
    }

    /// The true zones now (SPEC §5.6): a keep-out circle of the configured radius around
    /// each acquired estimate, the obstacles and the fence. A flown step that enters them
    /// is a zone entry.
    #[must_use]
    pub fn zones(&self) -> Zones<'_> {
        self.zones.zones(&self.centers, &self.polygons)
    }

    /// The targets' keep-out sets now ([`KeepOut::Region`] with a keep-out radius; else
    /// empty).
    #[must_use]
    pub fn keep_out_regions(&self) -> &[KeepOutPolygon] {
        &self.regions
    }

    /// The zones the planner plans with (SPEC §5.6): [`Guide::zones`] with the keep-out
    /// radius and margin of the preset's [`super::KeepOutMargin`], fed with the largest
    /// CRLB 1σ semi-major of the acquired tracks at their estimates (the circles follow
    /// the estimates, which move with every LOB; entries are still counted at the true
    /// radius). With [`KeepOut::Region`] the keep-out sets are added
    /// ([`Zones::keep_out_regions`], kept at the keep-out radius: every flown step is
    /// checked against them), and the margin is at least the largest distance from an
    /// acquired estimate to a vertex of its region, so the circle stand-off guidance
    /// orbits contains the region grown by the radius.
    #[must_use]
    pub fn planning_zones(&self) -> Zones<'_> {
        let zones = self.estimate_planning_zones();
        if self.regions.is_empty() {
            return zones;
        }
        // The circle stand-off guidance orbits (and the optimizer keeps out of) holds the
        // region grown by the radius: the margin is at least the largest distance from an
        // acquired estimate to a vertex of its bounded region.
        let mut extent: f64 = 0.0;
        for t in self.tracks.iter().filter(|t| t.region().is_bounded()) {
            if let Some(c) = t.keep_out_center() {
                for v in t.region().vertices() {
                    extent = extent.max((v - c).norm());
                }
            }
        }
        Zones {
            keep_out_regions: &self.regions,
            keep_out_margin_m: zones.keep_out_margin_m.max(extent),
            ..zones
        }
    }

    /// [`Guide::planning_zones`] of the estimates alone.
    fn estimate_planning_zones(&self) -> Zones<'_> {
        let margin = self.planner.settings().keep_out_margin;
        let uncertainty = if margin.needs_uncertainty() {
            crate::track::largest_acquired_crlb_semi_major_m(&self.tracks)
        } else {
            0.0
        };
        self.zones().with_keep_out_margin(margin, uncertainty)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::angle::{Angle, HalfWidth};
    use crate::kinematics::{Kinematics, Motion};
    use crate::plan::{MultiTargetStrategy, Preset};

    fn guide(zones: &ZoneConfig, targets: usize) -> Result<Guide<'_, 2, 32, 64>, GuideError> {
        let kin = Kinematics::new(16.0, 10.0, 3f64.to_radians(), Motion::Chord).unwrap();
        let planner = Planner::new(
            Preset::Default.settings(),
            kin,
            MultiTargetStrategy::NearestFirst,
        )
        .unwrap();
        let area = SearchArea::square(Point::zeros(), 10_000.0);
        Guide::new(planner, zones, &area, TrackConfig::default(), targets)
    }

    #[test]
    fn target_count_and_index_are_checked() {
        let zones = ZoneConfig::default();
        assert!(matches!(
            guide(&zones, 0),
            Err(GuideError::TargetCount { targets: 0, .. })
        ));
        assert!(matches!(
            guide(&zones, 3),
            Err(GuideError::TargetCount {
                targets: 3,
                capacity: 2
            })
        ));
        let mut g = guide(&zones, 2).unwrap();
        let eps = HalfWidth::from_deg(3.0).unwrap();
        let obs = Observation::new(0, Point::new(-1000.0, 0.0), Angle::ZERO, eps);
        assert_eq!(
            g.observe(2, &obs),
            Err(GuideError::NoSuchTarget {
                target: 2,
                targets: 2
            })
        );
        assert!(g.observe(1, &obs).is_ok());
        assert_eq!(g.tracks()[1].submitted(), 1);
        assert_eq!(g.tracks()[0].submitted(), 0);
    }

    #[test]
    fn invalid_zones_are_refused() {
        let zones = ZoneConfig {
            keep_out_radius_m: Some(-1.0),
            ..ZoneConfig::default()
        };
        assert!(matches!(
            guide(&zones, 1),
            Err(GuideError::Plan(PlanError::InvalidZone { .. }))
        ));
    }

    #[test]
    fn keep_out_circles_follow_the_acquired_estimates() {
        let zones = ZoneConfig {
            keep_out_radius_m: Some(300.0),
            ..ZoneConfig::default()
        };
        let mut g = guide(&zones, 1).unwrap();
        assert!(g.zones().is_empty());
        let eps = HalfWidth::from_deg(3.0).unwrap();
        for (i, x) in [-2000.0, -1840.0, -1680.0, -1520.0].into_iter().enumerate() {
            let p = Point::new(x, -2000.0);
            let obs = Observation::new(i as u32, p, Angle::of_vector(-p.x, -p.y), eps);
            let _ = g.observe(0, &obs).unwrap();
        }
        assert!(g.tracks()[0].is_acquired());
        assert_eq!(g.keep_out_centers().len(), 1);
        let e = g.tracks()[0].point_estimate().unwrap().position;
        assert_eq!(g.keep_out_centers()[0], e);
        assert!(g.planning_zones().keep_out_radius_m.unwrap() >= 300.0);
        assert!(!g.is_done());
    }
}

//! The zones of a mission (SPEC §5.6), owned with fixed capacities: the keep-out radius
//! around each *estimated* target, circular and polygonal no-fly zones, and the fence.
//!
//! A [`ZoneConfig`] is what a scenario's `[zones]` table describes; [`ZoneConfig::validate`]
//! is its one validator. Each step the guidance ([`super::guide::Guide`]) lends it out as
//! borrowed [`super::Zones`] with the keep-out circles at the current estimates.

use crate::frame::{self, Point, MAX_COORDINATE_M};

use super::zones::{Circle, Zones};
use super::PlanError;

/// Most circular obstacles.
pub const MAX_CIRCLES: usize = 16;
/// Most polygonal obstacles.
pub const MAX_POLYGONS: usize = 8;
/// Most vertices of one polygon (obstacle, fence or search area).
pub const MAX_POLYGON_VERTICES: usize = 32;

/// A polygon with a fixed capacity, vertices in order (either orientation), metres.
pub type Polygon = heapless::Vec<Point, MAX_POLYGON_VERTICES>;

/// A circular no-fly zone of a scenario: the planner's [`Circle`].
pub type CircleZone = Circle;

/// The zones of a scenario (SPEC §5.6): a keep-out circle around each *estimated* target,
/// circular and polygonal no-fly zones, and a fence the path must stay inside.
#[derive(Debug, Clone, PartialEq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(default, deny_unknown_fields))]
pub struct ZoneConfig {
    /// Keep-out radius around each *estimated* target, metres (thesis Eq. 4.1: 300).
    pub keep_out_radius_m: Option<f64>,
    /// Circular no-fly zones.
    pub obstacles: heapless::Vec<CircleZone, MAX_CIRCLES>,
    /// Polygonal no-fly zones (simple polygons, convex or not).
    pub polygon_obstacles: heapless::Vec<Polygon, MAX_POLYGONS>,
    /// The operating area the path must stay inside (a simple polygon).
    pub fence: Option<Polygon>,
}

impl ZoneConfig {
    /// Check every zone: finite, within [`MAX_COORDINATE_M`], radii > 0 (the keep-out
    /// radius ≥ 0), polygons of at least three vertices.
    ///
    /// ```
    /// use lob_core::frame::Point;
    /// use lob_core::plan::zone_config::{CircleZone, ZoneConfig};
    /// let mut zones = ZoneConfig { keep_out_radius_m: Some(300.0), ..ZoneConfig::default() };
    /// assert!(zones.validate().is_ok());
    /// zones.obstacles.push(CircleZone { center: Point::new(0.0, 0.0), radius_m: -1.0 }).unwrap();
    /// assert!(zones.validate().is_err());
    /// ```
    pub fn validate(&self) -> Result<(), PlanError> {
        let far = |p: Point| !frame::is_within_bounds(p);
        for z in &self.obstacles {
            if !(frame::is_finite(z.center) && z.radius_m.is_finite() && z.radius_m > 0.0) {
                return Err(invalid("zones.obstacles: centre finite and radius_m > 0"));
            }
            if far(z.center) || !(z.radius_m <= MAX_COORDINATE_M) {
                return Err(invalid(
                    "zones.obstacles: |x|, |y| of the centre and radius_m must be at most 1e9 m",
                ));
            }
        }
        for poly in &self.polygon_obstacles {
            if poly.len() < 3 || poly.iter().any(|p| !frame::is_finite(*p)) {
                return Err(invalid(
                    "zones.polygon_obstacles: at least 3 finite vertices each",
                ));
            }
            if poly.iter().any(|p| far(*p)) {
                return Err(invalid(
                    "zones.polygon_obstacles: |x| and |y| must be at most 1e9 m",
                ));
            }
        }
        if let Some(f) = &self.fence {
            if f.len() < 3 || f.iter().any(|p| !frame::is_finite(*p)) {
                return Err(invalid("zones.fence: at least 3 finite vertices"));
            }
            if f.iter().any(|p| far(*p)) {
                return Err(invalid("zones.fence: |x| and |y| must be at most 1e9 m"));
            }
        }
        if let Some(r) = self.keep_out_radius_m {
            if !(r.is_finite() && r >= 0.0) {
                return Err(invalid("zones.keep_out_radius_m must be >= 0"));
            }
            if r > MAX_COORDINATE_M {
                return Err(invalid("zones.keep_out_radius_m must be at most 1e9 m"));
            }
        }
        Ok(())
    }
}

impl ZoneConfig {
    /// The polygonal obstacles as borrowed slices, the form [`ZoneConfig::zones`] takes
    /// (slots past [`ZoneConfig::polygon_obstacles`]' length are empty).
    #[must_use]
    pub fn polygon_slices(&self) -> [&[Point]; MAX_POLYGONS] {
        let mut polygons: [&[Point]; MAX_POLYGONS] = [&[]; MAX_POLYGONS];
        for (slot, poly) in polygons.iter_mut().zip(self.polygon_obstacles.iter()) {
            *slot = poly.as_slice();
        }
        polygons
    }

    /// The true zones (SPEC §5.6) with the keep-out circles at `estimates`: the configured
    /// keep-out radius, the obstacles and the fence, no planning margin (add it with
    /// [`Zones::with_keep_out_margin`]). `polygons` is [`ZoneConfig::polygon_slices`].
    ///
    /// ```
    /// use lob_core::frame::Point;
    /// use lob_core::plan::{KeepOutMargin, ZoneConfig};
    /// let config = ZoneConfig { keep_out_radius_m: Some(300.0), ..ZoneConfig::default() };
    /// let polygons = config.polygon_slices();
    /// let estimates = [Point::new(0.0, 0.0)];
    /// let zones = config.zones(&estimates, &polygons);
    /// assert_eq!(zones.keep_out_radius_m, Some(300.0));
    /// let planning = zones.with_keep_out_margin(KeepOutMargin::Fixed { margin_m: 50.0 }, 0.0);
    /// assert_eq!(planning.keep_out_radius_m, Some(350.0));
    /// ```
    #[must_use]
    pub fn zones<'a>(
        &'a self,
        estimates: &'a [Point],
        polygons: &'a [&'a [Point]; MAX_POLYGONS],
    ) -> Zones<'a> {
        Zones {
            keep_out_radius_m: self.keep_out_radius_m,
            estimates,
            circles: &self.obstacles,
            polygons: &polygons[..self.polygon_obstacles.len()],
            fence: self.fence.as_ref().map(|f| f.as_slice()),
            keep_out_margin_m: 0.0,
            keep_out_regions: &[],
        }
    }
}

fn invalid(what: &'static str) -> PlanError {
    PlanError::InvalidZone { what }
}

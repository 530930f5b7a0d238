//! The geodetic origin of a scenario: WGS84 lat/lon ↔ the local ENU frame (SPEC §2).
//!
//! One seam for every lat/lon conversion of the scenario format and the CLI's map and
//! autopilot outputs. The tangent-plane (ENU) maths is done by the maintained `map_3d` crate.

use crate::model::{LatLonDeg, Xy};

/// A local east-north frame around a WGS84 origin (height 0).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GeoFrame {
    origin: LatLonDeg,
}

impl GeoFrame {
    /// The frame around `origin` (lat/lon assumed checked by the caller).
    pub fn new(origin: LatLonDeg) -> Self {
        GeoFrame { origin }
    }

    /// The origin.
    pub fn origin(&self) -> LatLonDeg {
        self.origin
    }

    /// Lat/lon → local `[x east, y north]`, metres.
    pub fn to_local(&self, p: LatLonDeg) -> Xy {
        let (e, n, _u) = map_3d::geodetic2enu(
            p.lat_deg.to_radians(),
            p.lon_deg.to_radians(),
            0.0,
            self.origin.lat_deg.to_radians(),
            self.origin.lon_deg.to_radians(),
            0.0,
            map_3d::Ellipsoid::WGS84,
        );
        [e, n]
    }

    /// Local `[x, y]` → lat/lon of the point on the ellipsoid (height 0) whose east and north
    /// coordinates are `x` and `y`; the exact inverse of [`GeoFrame::to_local`].
    pub fn to_latlon(&self, p: Xy) -> LatLonDeg {
        let (lat0, lon0) = (
            self.origin.lat_deg.to_radians(),
            self.origin.lon_deg.to_radians(),
        );
        // The up coordinate of the ellipsoid below (x, y) is found by a few fixed-point steps
        // (the ellipsoid drops by ≈ d²/2R below the tangent plane).
        let mut up = 0.0;
        let mut out = (lat0, lon0);
        for _ in 0..6 {
            let (lat, lon, h) =
                map_3d::enu2geodetic(p[0], p[1], up, lat0, lon0, 0.0, map_3d::Ellipsoid::WGS84);
            out = (lat, lon);
            if h.abs() < 1e-9 {
                break;
            }
            up -= h;
        }
        LatLonDeg {
            lat_deg: out.0.to_degrees(),
            lon_deg: wrap_lon_deg(out.1.to_degrees()),
        }
    }

    /// An azimuth measured at `at` (degrees clockwise from true north there) → the math
    /// bearing in the local frame, degrees. Rotates by the meridian convergence between the
    /// sensor and the origin: the local direction is that of a short step along the azimuth.
    pub fn azimuth_to_local_bearing_deg(&self, at: LatLonDeg, azimuth_deg: f64) -> f64 {
        let here = self.to_local(at);
        // A 10 m step along the azimuth in the sensor's own ENU frame, carried into this frame.
        let step_m = 10.0;
        let az = azimuth_deg.to_radians();
        let (lat, lon, _h) = map_3d::enu2geodetic(
            step_m * az.sin(),
            step_m * az.cos(),
            0.0,
            at.lat_deg.to_radians(),
            at.lon_deg.to_radians(),
            0.0,
            map_3d::Ellipsoid::WGS84,
        );
        let there = self.to_local(LatLonDeg {
            lat_deg: lat.to_degrees(),
            lon_deg: lon.to_degrees(),
        });
        (there[1] - here[1]).atan2(there[0] - here[0]).to_degrees()
    }
}

impl GeoFrame {
    /// The inverse of [`GeoFrame::azimuth_to_local_bearing_deg`]: the azimuth at `at`
    /// (degrees clockwise from true north, in [0, 360)) of a local math bearing.
    pub fn local_bearing_to_azimuth_deg(&self, at: LatLonDeg, bearing_deg: f64) -> f64 {
        let mut az = 90.0 - bearing_deg;
        for _ in 0..3 {
            let back = self.azimuth_to_local_bearing_deg(at, az);
            let err = (back - bearing_deg + 180.0).rem_euclid(360.0) - 180.0;
            az += err;
        }
        az.rem_euclid(360.0)
    }
}

/// Wraps a longitude into [−180°, 180°).
pub fn wrap_lon_deg(lon: f64) -> f64 {
    (lon + 180.0).rem_euclid(360.0) - 180.0
}

#[cfg(test)]
mod tests {
    use super::*;

    fn frame() -> GeoFrame {
        GeoFrame::new(LatLonDeg {
            lat_deg: 47.0,
            lon_deg: 8.0,
        })
    }

    #[test]
    fn round_trip_is_exact_to_a_millimetre() {
        let f = frame();
        for p in [[0.0, 0.0], [1500.0, -2000.0], [-30_000.0, 40_000.0]] {
            let back = f.to_local(f.to_latlon(p));
            assert!((back[0] - p[0]).abs() < 1e-3 && (back[1] - p[1]).abs() < 1e-3);
        }
    }

    #[test]
    fn one_km_north_is_about_0_009_degrees() {
        let ll = frame().to_latlon([0.0, 1000.0]);
        assert!((ll.lat_deg - 47.0 - 0.008_99).abs() < 1e-4, "{ll:?}");
        assert!((ll.lon_deg - 8.0).abs() < 1e-9);
    }

    #[test]
    fn azimuth_at_origin_is_90_minus_azimuth() {
        let f = frame();
        let b = f.azimuth_to_local_bearing_deg(f.origin(), 30.0);
        assert!((b - 60.0).abs() < 1e-6, "{b}");
    }

    #[test]
    fn azimuth_conversion_round_trips_away_from_the_origin() {
        let f = frame();
        let at = f.to_latlon([40_000.0, -25_000.0]);
        for b in [-170.0, -45.0, 0.0, 33.0, 179.0] {
            let az = f.local_bearing_to_azimuth_deg(at, b);
            let back = f.azimuth_to_local_bearing_deg(at, az);
            let d = (back - b + 180.0f64).rem_euclid(360.0) - 180.0;
            assert!(d.abs() < 1e-9, "{b} -> {az} -> {back}");
        }
    }

    #[test]
    fn meridian_convergence_rotates_north_away_from_the_origin() {
        // 50 km east of the origin at 47° N, true north is rotated by ≈ Δλ·sin φ ≈ 0.48°.
        let f = frame();
        let east = f.to_latlon([50_000.0, 0.0]);
        let b = f.azimuth_to_local_bearing_deg(east, 0.0);
        assert!(b > 90.3 && b < 90.7, "{b}");
    }
}

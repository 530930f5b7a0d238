//! The geodetic origin of a scenario: WGS84 lat/lon ↔ the local ENU frame (SPEC §2).
//!
//! One seam for every lat/lon conversion of the scenario format and the CLI's map and
//! autopilot outputs. The maths is the core's [`lob_core::geodesy::LocalFrame`] (ENU
//! tangent plane, meridian convergence at the sensor); this wrapper works in plain degree
//! pairs and stays infallible for the points a scenario or a mission can produce.

use crate::model::{LatLonDeg, Xy};
use lob_core::angle::{Angle, Azimuth};
use lob_core::frame::Point;
use lob_core::geodesy::{GeodesyError, LatLon, LocalFrame};

/// A local east-north frame around a WGS84 origin (height 0).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GeoFrame {
    origin: LatLonDeg,
    /// `None` only for a non-finite origin: then every conversion is NaN.
    frame: Option<LocalFrame>,
}

impl GeoFrame {
    /// The frame around `origin`; errors at a pole or for lat/lon out of range.
    pub fn try_new(origin: LatLonDeg) -> Result<Self, GeodesyError> {
        let frame = LocalFrame::new(LatLon::new(origin.lat_deg, origin.lon_deg)?)?;
        Ok(GeoFrame {
            origin,
            frame: Some(frame),
        })
    }

    /// The frame around `origin`. An origin the core cannot use (a pole, or out of range:
    /// scenario and log origins are checked before) is moved to the nearest usable one.
    pub fn new(origin: LatLonDeg) -> Self {
        let usable = LatLonDeg {
            lat_deg: origin.lat_deg.clamp(-89.999_999, 89.999_999),
            lon_deg: wrap_lon_deg(origin.lon_deg),
        };
        let frame = Self::try_new(origin)
            .or_else(|_| Self::try_new(usable))
            .ok()
            .and_then(|f| f.frame);
        GeoFrame { origin, frame }
    }

    /// The origin.
    pub fn origin(&self) -> LatLonDeg {
        self.origin
    }

    fn latlon(p: LatLonDeg) -> Option<LatLon> {
        LatLon::new(p.lat_deg, wrap_lon_deg(p.lon_deg)).ok()
    }

    /// Lat/lon → local `[x east, y north]`, metres (NaN for a lat/lon out of range).
    pub fn to_local(&self, p: LatLonDeg) -> Xy {
        match (self.frame, Self::latlon(p)) {
            (Some(f), Some(ll)) => {
                let v = f.to_local(ll);
                [v.x, v.y]
            }
            _ => [f64::NAN; 2],
        }
    }

    /// The straight-line (chord) distance of `p` from the origin through the ellipsoid, m:
    /// equal to the geodesic distance to within 0.01 % up to a few hundred km and, unlike
    /// the local frame's east/north norm, growing all the way to the antipode (NaN for a
    /// lat/lon out of range).
    pub fn distance_m(&self, p: LatLonDeg) -> f64 {
        match (self.frame, Self::latlon(p)) {
            (Some(f), Some(ll)) => f.chord_distance_m(ll),
            _ => f64::NAN,
        }
    }

    /// [`GeoFrame::to_local`] for a point within
    /// [`MAX_ORIGIN_DISTANCE_M`](crate::limits::MAX_ORIGIN_DISTANCE_M) of the origin; farther
    /// points are refused (the tangent-plane frame would distort them), with a message
    /// stating the distance and the limit.
    pub fn to_local_checked(&self, p: LatLonDeg) -> Result<Xy, String> {
        let d = self.distance_m(p);
        let limit = crate::limits::MAX_ORIGIN_DISTANCE_M;
        if !(d <= limit) {
            return Err(format!(
                "[{}, {}] is {} from the origin [{}, {}], beyond the local frame's limit of {:.0} km",
                p.lat_deg,
                p.lon_deg,
                km(d),
                self.origin.lat_deg,
                self.origin.lon_deg,
                limit / 1000.0
            ));
        }
        let xy = self.to_local(p);
        if xy[0].is_finite() && xy[1].is_finite() {
            Ok(xy)
        } else {
            Err(format!(
                "[{}, {}] cannot be mapped to the local frame",
                p.lat_deg, p.lon_deg
            ))
        }
    }

    /// Local `[x, y]` → lat/lon of the point on the ellipsoid (height 0) with these east
    /// and north coordinates; the inverse of [`GeoFrame::to_local`]. Beyond the core's
    /// 1000 km frame limit the tangent-plane point itself is converted (height dropped).
    pub fn to_latlon(&self, p: Xy) -> LatLonDeg {
        match self.frame.map(|f| f.to_latlon(Point::new(p[0], p[1]))) {
            Some(Ok(ll)) => LatLonDeg {
                lat_deg: ll.lat_deg(),
                lon_deg: ll.lon_deg(),
            },
            _ => {
                let (lat, lon, _h) = map_3d::enu2geodetic(
                    p[0],
                    p[1],
                    0.0,
                    self.origin.lat_deg.to_radians(),
                    self.origin.lon_deg.to_radians(),
                    0.0,
                    map_3d::Ellipsoid::WGS84,
                );
                LatLonDeg {
                    lat_deg: lat.to_degrees(),
                    lon_deg: wrap_lon_deg(lon.to_degrees()),
                }
            }
        }
    }

    /// An azimuth measured at `at` (degrees clockwise from true north there) → the math
    /// bearing in the local frame, degrees (meridian convergence applied).
    pub fn azimuth_to_local_bearing_deg(&self, at: LatLonDeg, azimuth_deg: f64) -> f64 {
        match (self.frame, Self::latlon(at)) {
            (Some(f), Some(ll)) => f.bearing_at(ll, Azimuth::from_deg(azimuth_deg)).deg(),
            _ => 90.0 - azimuth_deg,
        }
    }

    /// The inverse of [`GeoFrame::azimuth_to_local_bearing_deg`]: the azimuth at `at`
    /// (degrees clockwise from true north, in [0, 360)) of a local math bearing.
    pub fn local_bearing_to_azimuth_deg(&self, at: LatLonDeg, bearing_deg: f64) -> f64 {
        self.frame
            .zip(Self::latlon(at))
            .and_then(|(f, ll)| f.azimuth_at(ll, Angle::from_deg(bearing_deg)).ok())
            .map_or((90.0 - bearing_deg).rem_euclid(360.0), |a| {
                a.deg().rem_euclid(360.0)
            })
    }
}

/// A distance for a message: `"2979 km"`, or `"1.000e97 km"` when absurdly large.
pub fn km(d_m: f64) -> String {
    let k = d_m / 1000.0;
    if k.abs() < 1e9 {
        format!("{k:.0} km")
    } else {
        format!("{k:.3e} km")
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

    /// Issue 11: origin 45° N with a point at 72° N used to land at 69.4° N; now any point
    /// beyond the stated limit is refused, and the antipode (whose east/north offset is ≈ 0)
    /// is measured as far, not near.
    #[test]
    fn far_points_are_refused_not_mis_mapped() {
        let f = GeoFrame::new(LatLonDeg {
            lat_deg: 45.0,
            lon_deg: 8.0,
        });
        let far = LatLonDeg {
            lat_deg: 72.0,
            lon_deg: 8.0,
        };
        let e = f.to_local_checked(far).unwrap_err();
        assert!(
            e.contains("limit of 200 km") && e.contains("2979 km"),
            "{e}"
        );
        let antipode = LatLonDeg {
            lat_deg: -45.0,
            lon_deg: -172.0,
        };
        assert!(f.distance_m(antipode) > 12_000_000.0);
        assert!(f.to_local_checked(antipode).is_err());
        let near = LatLonDeg {
            lat_deg: 45.9,
            lon_deg: 8.0,
        };
        let xy = f.to_local_checked(near).unwrap();
        let back = f.to_latlon(xy);
        assert!((back.lat_deg - 45.9).abs() < 1e-9 && (back.lon_deg - 8.0).abs() < 1e-9);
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

//! WGS84 latitude/longitude ↔ the local ENU frame, and azimuth rotation at the sensor (SPEC §2).
//!
//! The local frame is the east–north–up tangent plane at an origin on the WGS84 ellipsoid
//! (height 0), with `up` dropped: a point's local coordinates (x = east, y = north) are the
//! first two ENU components of its ECEF offset from the origin — an orthographic projection
//! onto the tangent plane. The inverse lifts (x, y) back onto the ellipsoid along the
//! origin's `up` axis. Both directions are exact (no small-distance approximation); over
//! 50 km the plane distances differ from geodesic distances by ≈ s³/(6R²) ≈ 0.5 m.
//!
//! Conversions use the [`map_3d`](https://docs.rs/map_3d) crate (WGS84 geodetic ↔ ECEF ↔ ENU,
//! a port of pymap3d; pure Rust, no dependencies of its own). It was chosen over
//! `geographiclib-rs` because the tangent-plane (ENU) conversion is what the core needs and
//! `geographiclib-rs` provides geodesics only; `geographiclib-rs` serves instead as the
//! independent reference in this module's tests.
//!
//! Direction finders report azimuths clockwise from *true north at the sensor*. Away from
//! the origin, true north is rotated in the local frame (meridian convergence, ≈ Δλ·sin φ:
//! 0.47° at 30 km east of an origin at 60° N). [`GeoFrame::bearing_at`] rotates an azimuth
//! exactly: the unit vector along the azimuth in the sensor's own ENU frame is carried
//! through ECEF into the origin's ENU frame, which is the direction the geodesic leaving the
//! sensor at that azimuth takes in the local frame.

use crate::angle::{Angle, Azimuth};
use crate::frame::{self, Point};
use map_3d::Ellipsoid;

/// Errors of the geodesy area.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum GeodesyError {
    /// Latitude outside [−90°, 90°] (or not finite).
    #[error("latitude must be within [-90, 90] degrees, got {lat_deg}")]
    LatitudeOutOfRange {
        /// The offending value, degrees.
        lat_deg: f64,
    },
    /// Longitude outside [−180°, 180°] (or not finite).
    #[error("longitude must be within [-180, 180] degrees, got {lon_deg}")]
    LongitudeOutOfRange {
        /// The offending value, degrees.
        lon_deg: f64,
    },
    /// A local frame cannot be centred on a pole (east is undefined there).
    #[error("a local frame origin cannot be at a pole (latitude {lat_deg})")]
    OriginAtPole {
        /// The origin latitude, degrees.
        lat_deg: f64,
    },
    /// A local point is too far from the origin to map back onto the ellipsoid.
    #[error("local point {distance_m} m from the origin is beyond the frame's {limit_m} m range")]
    OutOfFrame {
        /// Distance of the point from the origin in the plane, metres.
        distance_m: f64,
        /// The largest distance accepted, metres.
        limit_m: f64,
    },
    /// A position is farther than the stated limit from the frame's origin
    /// ([`MAX_ORIGIN_DISTANCE_M`]).
    #[error("[{lat_deg}, {lon_deg}] is {} from the origin [{origin_lat_deg}, {origin_lon_deg}], beyond the local frame's limit of {:.0} km", Km(*.distance_m), .limit_m / 1000.0)]
    BeyondOriginLimit {
        /// Latitude of the position, degrees.
        lat_deg: f64,
        /// Longitude of the position, degrees.
        lon_deg: f64,
        /// Its chord distance from the origin, m (NaN when out of range).
        distance_m: f64,
        /// Latitude of the origin, degrees.
        origin_lat_deg: f64,
        /// Longitude of the origin, degrees.
        origin_lon_deg: f64,
        /// The limit, m.
        limit_m: f64,
    },
    /// A position within the limit that still cannot be mapped to the local frame.
    #[error("[{lat_deg}, {lon_deg}] cannot be mapped to the local frame")]
    NotMappable {
        /// Latitude, degrees.
        lat_deg: f64,
        /// Longitude, degrees.
        lon_deg: f64,
    },
    /// A number that must be finite was NaN or infinite.
    #[error("{what} must be finite")]
    NonFinite {
        /// Which input.
        what: &'static str,
    },
}

/// Largest distance of a geodetic point from a scenario's or a replay's origin, m: beyond it
/// the local tangent-plane frame is refused (bearings and distances would be distorted). See
/// [`GeoFrame::to_local_checked`].
pub const MAX_ORIGIN_DISTANCE_M: f64 = 200_000.0;

/// A WGS84 position, degrees: latitude north and longitude east.
///
/// The fields are a plain degree pair (a scenario or a log may hold any numbers);
/// [`LatLon::new`] is the checked constructor (latitude in [−90°, 90°], longitude in
/// [−180°, 180°], both finite), and every [`GeoFrame`] conversion checks the positions it is
/// given.
///
/// ```
/// use lob_core::geodesy::LatLon;
/// assert!(LatLon::new(60.0, 24.9).is_ok());
/// assert!(LatLon::new(91.0, 0.0).is_err());
/// assert!(LatLon::new(0.0, f64::NAN).is_err());
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct LatLon {
    /// Latitude, degrees north.
    pub lat_deg: f64,
    /// Longitude, degrees east.
    pub lon_deg: f64,
}

impl LatLon {
    /// A checked position (degrees).
    pub fn new(lat_deg: f64, lon_deg: f64) -> Result<Self, GeodesyError> {
        if !(lat_deg.is_finite() && (-90.0..=90.0).contains(&lat_deg)) {
            return Err(GeodesyError::LatitudeOutOfRange { lat_deg });
        }
        if !(lon_deg.is_finite() && (-180.0..=180.0).contains(&lon_deg)) {
            return Err(GeodesyError::LongitudeOutOfRange { lon_deg });
        }
        Ok(LatLon { lat_deg, lon_deg })
    }

    /// Latitude, degrees north.
    #[must_use]
    pub fn lat_deg(&self) -> f64 {
        self.lat_deg
    }

    /// Longitude, degrees east.
    #[must_use]
    pub fn lon_deg(&self) -> f64 {
        self.lon_deg
    }

    fn lat_rad(&self) -> f64 {
        self.lat_deg.to_radians()
    }

    fn lon_rad(&self) -> f64 {
        self.lon_deg.to_radians()
    }

    /// This position checked, its longitude first wrapped into [−180°, 180°); `None` when
    /// it is out of range.
    fn wrapped(self) -> Option<LatLon> {
        LatLon::new(self.lat_deg, wrap_lon_deg(self.lon_deg)).ok()
    }
}

/// The local ENU tangent-plane frame around a WGS84 origin (SPEC §2): x = east, y = north,
/// metres, height 0. The one geodetic frame of lob: scenarios, logs, the live loop and
/// Python all convert through it.
///
/// Two families of conversions:
/// * checked ([`GeoFrame::try_new`], [`GeoFrame::local_point`], [`GeoFrame::try_to_latlon`],
///   [`GeoFrame::bearing_at`], [`GeoFrame::azimuth_at`]): positions are [`LatLon::new`]-valid
///   and failures are [`GeodesyError`]s;
/// * infallible in plain degrees and `[x, y]` pairs ([`GeoFrame::new`], [`GeoFrame::to_local`],
///   [`GeoFrame::to_latlon`], [`GeoFrame::azimuth_to_local_bearing_deg`], …) for the points a
///   scenario or a mission produces (checked before): a position out of range gives NaN.
///
/// ```
/// use lob_core::geodesy::{GeoFrame, LatLon};
/// use lob_core::frame::Point;
///
/// let frame = GeoFrame::try_new(LatLon::new(47.0, 8.0)?)?;
/// let p = Point::new(12_345.0, -6_789.0);
/// let back = frame.local_point(frame.try_to_latlon(p)?);
/// assert!((back - p).norm() < 1e-6);
/// let xy = frame.to_local(frame.to_latlon([12_345.0, -6_789.0]));
/// assert!((xy[0] - 12_345.0).abs() < 1e-6 && (xy[1] + 6_789.0).abs() < 1e-6);
/// # Ok::<(), lob_core::geodesy::GeodesyError>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct GeoFrame {
    /// The origin as given.
    origin: LatLon,
    /// The origin the maths uses: `origin` itself for [`GeoFrame::try_new`], the nearest
    /// usable one for [`GeoFrame::new`]; `None` only for a non-finite origin (then every
    /// conversion is NaN).
    center: Option<LatLon>,
}

impl GeoFrame {
    /// Local points farther than this from the origin are rejected by
    /// [`GeoFrame::try_to_latlon`] (metres): the orthographic lift becomes ill-conditioned
    /// toward the horizon, and a tangent plane is no sensible frame at that scale.
    pub const MAX_RANGE_M: f64 = 1_000_000.0;

    /// A frame centred on `origin`: errors at a pole or for a lat/lon out of range.
    pub fn try_new(origin: LatLon) -> Result<Self, GeodesyError> {
        let origin = LatLon::new(origin.lat_deg, origin.lon_deg)?;
        if origin.lat_deg.abs() >= 90.0 {
            return Err(GeodesyError::OriginAtPole {
                lat_deg: origin.lat_deg,
            });
        }
        Ok(GeoFrame {
            origin,
            center: Some(origin),
        })
    }

    /// The frame around `origin`. An origin the maths cannot use (a pole, or out of range:
    /// scenario and log origins are checked before) is moved to the nearest usable one;
    /// [`GeoFrame::origin`] is still `origin` as given.
    #[must_use]
    pub fn new(origin: LatLon) -> Self {
        let usable = LatLon {
            lat_deg: origin.lat_deg.clamp(-89.999_999, 89.999_999),
            lon_deg: wrap_lon_deg(origin.lon_deg),
        };
        let center = Self::try_new(origin)
            .or_else(|_| Self::try_new(usable))
            .ok()
            .and_then(|f| f.center);
        GeoFrame { origin, center }
    }

    /// The origin.
    #[must_use]
    pub fn origin(&self) -> LatLon {
        self.origin
    }

    // ---- checked conversions -------------------------------------------------------

    /// The (east, north, up) offset of `position` (height 0) from the centre, metres.
    fn enu(center: LatLon, position: LatLon) -> (f64, f64, f64) {
        map_3d::geodetic2enu(
            position.lat_rad(),
            position.lon_rad(),
            0.0,
            center.lat_rad(),
            center.lon_rad(),
            0.0,
            Ellipsoid::WGS84,
        )
    }

    /// The local (east, north) coordinates of `position` (height 0), metres.
    #[must_use]
    pub fn local_point(&self, position: LatLon) -> Point {
        match self.center {
            Some(c) => {
                let (e, n, _up) = Self::enu(c, position);
                Point::new(e, n)
            }
            None => Point::new(f64::NAN, f64::NAN),
        }
    }

    /// The straight-line (chord) distance from the origin to `position` (height 0), metres:
    /// the full 3-D ENU offset, so unlike the east/north norm of [`GeoFrame::local_point`]
    /// it grows all the way to the antipode. Within a few hundred km it equals the geodesic
    /// distance to better than 0.01 %.
    #[must_use]
    pub fn chord_distance_m(&self, position: LatLon) -> f64 {
        match self.center {
            Some(c) => {
                let (e, n, u) = Self::enu(c, position);
                crate::math::sqrt(e * e + n * n + u * u)
            }
            None => f64::NAN,
        }
    }

    /// The WGS84 position (height 0) whose local coordinates are `point`: the inverse of
    /// [`GeoFrame::local_point`] within [`GeoFrame::MAX_RANGE_M`] of the origin.
    pub fn try_to_latlon(&self, point: Point) -> Result<LatLon, GeodesyError> {
        if !frame::is_finite(point) {
            return Err(GeodesyError::NonFinite {
                what: "local point",
            });
        }
        let Some(center) = self.center else {
            return Err(GeodesyError::NonFinite { what: "origin" });
        };
        let distance_m = point.norm();
        if distance_m > Self::MAX_RANGE_M {
            return Err(GeodesyError::OutOfFrame {
                distance_m,
                limit_m: Self::MAX_RANGE_M,
            });
        }
        let (lat0, lon0) = (center.lat_rad(), center.lon_rad());
        // Find `up` such that (east, north, up) lies on the ellipsoid: the height error h
        // shrinks by a factor (1 − cos θ) per step (θ the angle between the two verticals,
        // ≈ 0.5° at 50 km), so a few steps reach sub-nanometre.
        let mut up =
            -distance_m * distance_m / (2.0 * map_3d::get_radius_normal(lat0, Ellipsoid::WGS84));
        let (mut lat, mut lon) = (lat0, lon0);
        for _ in 0..20 {
            let (la, lo, h) =
                map_3d::enu2geodetic(point.x, point.y, up, lat0, lon0, 0.0, Ellipsoid::WGS84);
            lat = la;
            lon = lo;
            if !h.is_finite() {
                return Err(GeodesyError::NonFinite {
                    what: "height in the inverse projection",
                });
            }
            if h.abs() < 1e-9 {
                break;
            }
            up -= h;
        }
        let lon_deg = wrap_lon_deg_closed(lon.to_degrees());
        LatLon::new(lat.to_degrees().clamp(-90.0, 90.0), lon_deg)
    }

    /// The local-frame direction (math convention) of the true-north azimuth `azimuth`
    /// measured at `sensor`, corrected for meridian convergence.
    ///
    /// ```
    /// use lob_core::angle::Azimuth;
    /// use lob_core::geodesy::{GeoFrame, LatLon};
    ///
    /// let frame = GeoFrame::try_new(LatLon::new(60.0, 10.0)?)?;
    /// // At the origin an azimuth maps exactly to β = 90° − azimuth.
    /// let at_origin = frame.bearing_at(frame.origin(), Azimuth::from_deg(30.0));
    /// assert!((at_origin.deg() - 60.0).abs() < 1e-9);
    /// // 30 km east, true north leans west (counter-clockwise) by ≈ Δλ·sin φ ≈ 0.47°.
    /// let east = frame.try_to_latlon(lob_core::frame::Point::new(30_000.0, 0.0))?;
    /// let north_there = frame.bearing_at(east, Azimuth::from_deg(0.0));
    /// assert!((north_there.deg() - 90.0 - 0.466).abs() < 0.01);
    /// # Ok::<(), lob_core::geodesy::GeodesyError>(())
    /// ```
    #[must_use]
    pub fn bearing_at(&self, sensor: LatLon, azimuth: Azimuth) -> Angle {
        let (sin_az, cos_az) = crate::math::sin_cos(azimuth.deg().to_radians());
        // The azimuth's unit vector in the sensor's ENU frame, carried through ECEF into
        // the origin's ENU frame and projected on its east–north plane.
        let d = self.sensor_to_local(sensor) * Point::new(sin_az, cos_az);
        // Keep the unwrapped value close to the plain conversion β = 90° − azimuth.
        let plain = azimuth.to_angle();
        let local = Angle::of_vector(d.x, d.y);
        plain + local.diff(plain)
    }

    /// The true-north azimuth at `sensor` of the local-frame direction `bearing`
    /// (the inverse of [`GeoFrame::bearing_at`]), degrees in [0, 360).
    pub fn azimuth_at(&self, sensor: LatLon, bearing: Angle) -> Result<Azimuth, GeodesyError> {
        let m = self.sensor_to_local(sensor);
        let inv = m.try_inverse().ok_or(GeodesyError::OutOfFrame {
            distance_m: self.local_point(sensor).norm(),
            limit_m: Self::MAX_RANGE_M,
        })?;
        let d = inv * bearing.unit();
        // d = (east, north) at the sensor.
        Ok(Azimuth::from_deg(crate::math::rem_euclid(
            crate::math::atan2(d.x, d.y).to_degrees(),
            360.0,
        )))
    }

    /// The linear map from the sensor's horizontal (east, north) directions to the local
    /// frame's (x, y): columns are the sensor's east and north unit vectors as seen in the
    /// origin's ENU frame, `up` dropped (NaN without a usable centre).
    fn sensor_to_local(&self, sensor: LatLon) -> crate::frame::Matrix2 {
        let center = self.center.unwrap_or(LatLon {
            lat_deg: f64::NAN,
            lon_deg: f64::NAN,
        });
        let (lat_s, lon_s) = (sensor.lat_rad(), sensor.lon_rad());
        let (lat0, lon0) = (center.lat_rad(), center.lon_rad());
        let column = |e: f64, n: f64| {
            let (u, v, w) = map_3d::enu2uvw(e, n, 0.0, lat_s, lon_s);
            let (x, y, _up) = map_3d::uvw2enu(u, v, w, lat0, lon0);
            Point::new(x, y)
        };
        crate::frame::Matrix2::from_columns(&[column(1.0, 0.0), column(0.0, 1.0)])
    }

    // ---- infallible conversions in degrees and [x, y] pairs --------------------------

    /// Lat/lon → local `[x east, y north]`, metres (NaN for a lat/lon out of range; the
    /// longitude is wrapped first).
    #[must_use]
    pub fn to_local(&self, p: LatLon) -> [f64; 2] {
        match (self.center, p.wrapped()) {
            (Some(_), Some(ll)) => {
                let v = self.local_point(ll);
                [v.x, v.y]
            }
            _ => [f64::NAN; 2],
        }
    }

    /// The straight-line (chord) distance of `p` from the origin through the ellipsoid, m:
    /// [`GeoFrame::chord_distance_m`] for any degree pair (NaN for a lat/lon out of range).
    #[must_use]
    pub fn distance_m(&self, p: LatLon) -> f64 {
        match (self.center, p.wrapped()) {
            (Some(_), Some(ll)) => self.chord_distance_m(ll),
            _ => f64::NAN,
        }
    }

    /// [`GeoFrame::to_local`] for a point within [`MAX_ORIGIN_DISTANCE_M`] of the origin;
    /// farther points are refused (the tangent-plane frame would distort them) with
    /// [`GeodesyError::BeyondOriginLimit`], stating the distance and the limit.
    pub fn to_local_checked(&self, p: LatLon) -> Result<[f64; 2], GeodesyError> {
        let d = self.distance_m(p);
        let limit = MAX_ORIGIN_DISTANCE_M;
        if !(d <= limit) {
            return Err(GeodesyError::BeyondOriginLimit {
                lat_deg: p.lat_deg,
                lon_deg: p.lon_deg,
                distance_m: d,
                origin_lat_deg: self.origin.lat_deg,
                origin_lon_deg: self.origin.lon_deg,
                limit_m: limit,
            });
        }
        let xy = self.to_local(p);
        if xy[0].is_finite() && xy[1].is_finite() {
            Ok(xy)
        } else {
            Err(GeodesyError::NotMappable {
                lat_deg: p.lat_deg,
                lon_deg: p.lon_deg,
            })
        }
    }

    /// Local `[x, y]` → lat/lon of the point on the ellipsoid (height 0) with these east
    /// and north coordinates; the inverse of [`GeoFrame::to_local`]. Beyond
    /// [`GeoFrame::MAX_RANGE_M`] the tangent-plane point itself is converted (height
    /// dropped).
    #[must_use]
    pub fn to_latlon(&self, p: [f64; 2]) -> LatLon {
        match self
            .center
            .map(|_| self.try_to_latlon(Point::new(p[0], p[1])))
        {
            Some(Ok(ll)) => ll,
            _ => {
                let (lat, lon, _h) = map_3d::enu2geodetic(
                    p[0],
                    p[1],
                    0.0,
                    self.origin.lat_deg.to_radians(),
                    self.origin.lon_deg.to_radians(),
                    0.0,
                    Ellipsoid::WGS84,
                );
                LatLon {
                    lat_deg: lat.to_degrees(),
                    lon_deg: wrap_lon_deg(lon.to_degrees()),
                }
            }
        }
    }

    /// An azimuth measured at `at` (degrees clockwise from true north there) → the math
    /// bearing in the local frame, degrees (meridian convergence applied).
    #[must_use]
    pub fn azimuth_to_local_bearing_deg(&self, at: LatLon, azimuth_deg: f64) -> f64 {
        match (self.center, at.wrapped()) {
            (Some(_), Some(ll)) => self.bearing_at(ll, Azimuth::from_deg(azimuth_deg)).deg(),
            _ => 90.0 - azimuth_deg,
        }
    }

    /// The inverse of [`GeoFrame::azimuth_to_local_bearing_deg`]: the azimuth at `at`
    /// (degrees clockwise from true north, in [0, 360)) of a local math bearing.
    #[must_use]
    pub fn local_bearing_to_azimuth_deg(&self, at: LatLon, bearing_deg: f64) -> f64 {
        self.center
            .zip(at.wrapped())
            .and_then(|(_, ll)| self.azimuth_at(ll, Angle::from_deg(bearing_deg)).ok())
            .map_or(rem_euclid_exact(90.0 - bearing_deg, 360.0), |a| {
                rem_euclid_exact(a.deg(), 360.0)
            })
    }
}

/// A distance for a message in kilometres: `"2979 km"`, or `"1.000e97 km"` when absurdly
/// large.
///
/// ```
/// use lob_core::geodesy::Km;
/// assert_eq!(format!("{}", Km(2_979_000.0)), "2979 km");
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Km(pub f64);

impl core::fmt::Display for Km {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        let k = self.0 / 1000.0;
        if k.abs() < 1e9 {
            write!(f, "{k:.0} km")
        } else {
            write!(f, "{k:.3e} km")
        }
    }
}

/// `x` modulo `m` in [0, m), as `f64::rem_euclid` (the remainder `%` is exact).
fn rem_euclid_exact(x: f64, m: f64) -> f64 {
    let r = x % m;
    if r < 0.0 {
        r + m
    } else {
        r
    }
}

/// Wraps a longitude into [−180°, 180°).
#[must_use]
pub fn wrap_lon_deg(lon_deg: f64) -> f64 {
    rem_euclid_exact(lon_deg + 180.0, 360.0) - 180.0
}

/// Longitude wrapped to [−180°, 180°], values already in range kept as they are.
fn wrap_lon_deg_closed(lon_deg: f64) -> f64 {
    if (-180.0..=180.0).contains(&lon_deg) {
        lon_deg
    } else {
        crate::math::rem_euclid(lon_deg + 180.0, 360.0) - 180.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use geographiclib_rs::{DirectGeodesic, Geodesic, InverseGeodesic};

    fn geodesic_distance(a: LatLon, b: LatLon) -> f64 {
        let s: f64 = Geodesic::wgs84().inverse(a.lat_deg, a.lon_deg, b.lat_deg, b.lon_deg);
        s
    }

    fn destination(from: LatLon, azimuth_deg: f64, distance_m: f64) -> LatLon {
        let (lat, lon): (f64, f64) =
            Geodesic::wgs84().direct(from.lat_deg, from.lon_deg, azimuth_deg, distance_m);
        LatLon::new(lat, lon).unwrap()
    }

    #[test]
    fn validation() {
        assert!(matches!(
            LatLon::new(-90.5, 0.0),
            Err(GeodesyError::LatitudeOutOfRange { .. })
        ));
        assert!(matches!(
            LatLon::new(0.0, 180.5),
            Err(GeodesyError::LongitudeOutOfRange { .. })
        ));
        assert!(LatLon::new(f64::INFINITY, 0.0).is_err());
        assert!(matches!(
            GeoFrame::try_new(LatLon::new(90.0, 0.0).unwrap()),
            Err(GeodesyError::OriginAtPole { .. })
        ));
        let frame = GeoFrame::try_new(LatLon::new(10.0, 10.0).unwrap()).unwrap();
        assert!(matches!(
            frame.try_to_latlon(Point::new(2.0e6, 0.0)),
            Err(GeodesyError::OutOfFrame { .. })
        ));
        assert!(frame.try_to_latlon(Point::new(f64::NAN, 0.0)).is_err());
    }

    #[test]
    fn round_trip_below_a_millimetre_at_50_km() {
        for (lat0, lon0) in [
            (0.0, 0.0),
            (47.4, 8.5),
            (-33.9, 151.2),
            (60.0, 179.9),
            (78.0, -20.0),
        ] {
            let origin = LatLon::new(lat0, lon0).unwrap();
            let frame = GeoFrame::try_new(origin).unwrap();
            for k in 0..16 {
                let az = 22.5 * k as f64;
                let far = destination(origin, az, 50_000.0);
                let local = frame.local_point(far);
                let back = frame.try_to_latlon(local).unwrap();
                let miss = geodesic_distance(far, back);
                assert!(miss < 1e-3, "origin ({lat0},{lon0}) az {az}: {miss} m");
                // And the plane round trip.
                let again = frame.local_point(back);
                assert!((again - local).norm() < 1e-3);
                // The plane distance is a little shorter than the geodesic (≈ s³/6R²).
                let shortfall = 50_000.0 - local.norm();
                assert!((0.0..2.0).contains(&shortfall), "{shortfall}");
            }
        }
    }

    #[test]
    fn local_axes_point_east_and_north() {
        let origin = LatLon::new(35.0, 139.0).unwrap();
        let frame = GeoFrame::try_new(origin).unwrap();
        let north = frame.local_point(destination(origin, 0.0, 1000.0));
        assert!(
            north.x.abs() < 1e-6 && (north.y - 1000.0).abs() < 1e-3,
            "{north:?}"
        );
        let east = frame.local_point(destination(origin, 90.0, 1000.0));
        assert!(
            east.y.abs() < 0.1 && (east.x - 1000.0).abs() < 1e-3,
            "{east:?}"
        );
        assert!(frame.local_point(origin).norm() < 1e-9);
    }

    #[test]
    fn meridian_convergence_30_km_east_at_60_north() {
        let origin = LatLon::new(60.0, 0.0).unwrap();
        let frame = GeoFrame::try_new(origin).unwrap();
        let sensor = frame.try_to_latlon(Point::new(30_000.0, 0.0)).unwrap();
        let correction =
            frame.bearing_at(sensor, Azimuth::from_deg(0.0)).rad() - crate::math::FRAC_PI_2;
        // Spherical estimate Δγ ≈ Δλ sin φ.
        let spherical = sensor.lon_deg.to_radians() * origin.lat_deg.to_radians().sin();
        eprintln!(
            "convergence 30 km east at 60° N: {:.5}° (spherical Δλ·sin φ: {:.5}°)",
            correction.to_degrees(),
            spherical.to_degrees()
        );
        assert!(correction > 0.0, "true north leans west east of the origin");
        assert!(
            (correction / spherical - 1.0).abs() < 0.01,
            "{} vs {} deg",
            correction.to_degrees(),
            spherical.to_degrees()
        );
        assert!((correction.to_degrees() - 0.466).abs() < 0.01);
        // West of the origin the sign flips; on the origin's meridian there is none.
        let west = frame.try_to_latlon(Point::new(-30_000.0, 0.0)).unwrap();
        let c_west = frame.bearing_at(west, Azimuth::from_deg(0.0)).rad() - crate::math::FRAC_PI_2;
        assert!((c_west + correction).abs() < 1e-6 * correction.abs().max(1.0));
        let north = frame.try_to_latlon(Point::new(0.0, 30_000.0)).unwrap();
        let c_north =
            frame.bearing_at(north, Azimuth::from_deg(0.0)).rad() - crate::math::FRAC_PI_2;
        assert!(c_north.abs() < 1e-12);
    }

    #[test]
    fn bearing_at_follows_the_geodesic() {
        let frame = GeoFrame::try_new(LatLon::new(52.0, 5.0).unwrap()).unwrap();
        let sensor = frame
            .try_to_latlon(Point::new(-42_000.0, 27_000.0))
            .unwrap();
        let at = frame.local_point(sensor);
        for az in [0.0, 33.0, 90.0, 145.0, 200.0, 271.0, 359.0] {
            let step = frame.local_point(destination(sensor, az, 10.0)) - at;
            let expected = Angle::of_vector(step.x, step.y);
            let got = frame.bearing_at(sensor, Azimuth::from_deg(az));
            assert!(
                got.diff(expected).rad().abs() < 1e-5,
                "az {az}: {} vs {}",
                got.deg(),
                expected.deg()
            );
            // Close to the plain conversion, unwrapped consistently with it.
            assert!((got - Azimuth::from_deg(az).to_angle()).rad().abs() < 0.02);
            // The inverse.
            let back = frame.azimuth_at(sensor, got).unwrap().deg();
            let d = crate::angle::wrap_pi((back - az).to_radians());
            assert!(d.abs() < 1e-9, "az {az} -> {back}");
        }
    }

    #[test]
    fn antimeridian_origin_wraps_longitude() {
        let frame = GeoFrame::try_new(LatLon::new(-10.0, 179.99).unwrap()).unwrap();
        let p = frame.try_to_latlon(Point::new(20_000.0, 0.0)).unwrap();
        assert!(p.lon_deg < -179.0, "{p:?}");
        assert!((frame.local_point(p) - Point::new(20_000.0, 0.0)).norm() < 1e-3);
    }

    // ---- the infallible degree-pair conversions ----

    fn frame() -> GeoFrame {
        GeoFrame::new(LatLon {
            lat_deg: 47.0,
            lon_deg: 8.0,
        })
    }

    #[test]
    fn degree_pairs_round_trip_to_a_millimetre() {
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
        let f = GeoFrame::new(LatLon {
            lat_deg: 45.0,
            lon_deg: 8.0,
        });
        let far = LatLon {
            lat_deg: 72.0,
            lon_deg: 8.0,
        };
        let e = f.to_local_checked(far).unwrap_err();
        let e = e.to_string();
        assert!(
            e.contains("limit of 200 km") && e.contains("2979 km"),
            "{e}"
        );
        let antipode = LatLon {
            lat_deg: -45.0,
            lon_deg: -172.0,
        };
        assert!(f.distance_m(antipode) > 12_000_000.0);
        assert!(f.to_local_checked(antipode).is_err());
        let near = LatLon {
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
    fn degree_azimuth_at_origin_is_90_minus_azimuth() {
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

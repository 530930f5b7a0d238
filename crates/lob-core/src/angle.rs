//! Angles and the two bearing conventions (SPEC §2).
//!
//! * [`Angle`] — the core's *math* convention: counter-clockwise from +x (east), radians,
//!   any real value. Bearings β and headings ψ are both [`Angle`]s.
//! * [`Azimuth`] — what direction finders report: clockwise from true north, degrees.
//!   β = 90° − azimuth.
//! * [`HalfWidth`] — the wedge half-width ε, validated to 0 < ε < 90°.
//!
//! Degrees and radians never mix by accident: every constructor names its unit.

use crate::lob::InputError;
use crate::math;

/// A math-convention angle (counter-clockwise from +x = east), stored in radians.
///
/// Any real value is allowed; compare directions with [`Angle::diff`], which wraps.
///
/// ```
/// use lob_core::angle::Angle;
/// let a = Angle::from_deg(-179.0);
/// let b = Angle::from_deg(181.0);
/// assert!(a.diff(b).rad().abs() < 1e-12); // the same line
/// ```
#[derive(Debug, Clone, Copy, PartialEq, PartialOrd, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(transparent))]
pub struct Angle(f64);

impl Angle {
    /// Zero (pointing east).
    pub const ZERO: Angle = Angle(0.0);

    /// From radians (math convention).
    #[inline]
    #[must_use]
    pub const fn from_rad(rad: f64) -> Self {
        Angle(rad)
    }

    /// From degrees (math convention).
    #[inline]
    #[must_use]
    pub fn from_deg(deg: f64) -> Self {
        Angle(deg.to_radians())
    }

    /// The direction of the vector (x, y).
    #[inline]
    #[must_use]
    pub fn of_vector(x: f64, y: f64) -> Self {
        Angle(math::atan2(y, x))
    }

    /// Radians, as stored (not wrapped).
    #[inline]
    #[must_use]
    pub const fn rad(self) -> f64 {
        self.0
    }

    /// Degrees, as stored (not wrapped).
    #[inline]
    #[must_use]
    pub fn deg(self) -> f64 {
        self.0.to_degrees()
    }

    /// Wrapped to (−π, π].
    #[inline]
    #[must_use]
    pub fn wrapped(self) -> Self {
        Angle(wrap_pi(self.0))
    }

    /// Wrapped to [0, 2π).
    #[inline]
    #[must_use]
    pub fn wrapped_positive(self) -> Self {
        Angle(math::rem_euclid(self.0, math::TAU))
    }

    /// The signed smallest rotation from `other` to `self`, in (−π, π].
    #[inline]
    #[must_use]
    pub fn diff(self, other: Angle) -> Angle {
        Angle(wrap_pi(self.0 - other.0))
    }

    /// (sin, cos) of the angle.
    #[inline]
    #[must_use]
    pub fn sin_cos(self) -> (f64, f64) {
        math::sin_cos(self.0)
    }

    /// Unit vector (cos, sin) pointing along the angle.
    #[inline]
    #[must_use]
    pub fn unit(self) -> crate::frame::Point {
        let (s, c) = self.sin_cos();
        crate::frame::Point::new(c, s)
    }

    /// The equivalent azimuth (clockwise from north, degrees, in [0, 360)).
    #[inline]
    #[must_use]
    pub fn to_azimuth(self) -> Azimuth {
        Azimuth(math::rem_euclid(90.0 - self.deg(), 360.0))
    }

    /// Is the angle a finite number?
    #[inline]
    #[must_use]
    pub fn is_finite(self) -> bool {
        self.0.is_finite()
    }
}

impl core::ops::Add for Angle {
    type Output = Angle;
    fn add(self, rhs: Angle) -> Angle {
        Angle(self.0 + rhs.0)
    }
}

impl core::ops::Sub for Angle {
    type Output = Angle;
    fn sub(self, rhs: Angle) -> Angle {
        Angle(self.0 - rhs.0)
    }
}

impl core::ops::Neg for Angle {
    type Output = Angle;
    fn neg(self) -> Angle {
        Angle(-self.0)
    }
}

impl core::ops::Mul<f64> for Angle {
    type Output = Angle;
    fn mul(self, rhs: f64) -> Angle {
        Angle(self.0 * rhs)
    }
}

/// Wrap radians to (−π, π].
#[inline]
#[must_use]
pub fn wrap_pi(rad: f64) -> f64 {
    let r = math::rem_euclid(rad + math::PI, math::TAU) - math::PI;
    if r <= -math::PI {
        r + math::TAU
    } else {
        r
    }
}

/// An azimuth: clockwise from true north, degrees (the direction-finder convention).
///
/// ```
/// use lob_core::angle::{Angle, Azimuth};
/// let east = Azimuth::from_deg(90.0).to_angle();
/// assert!(east.diff(Angle::ZERO).rad().abs() < 1e-12);
/// ```
#[derive(Debug, Clone, Copy, PartialEq, PartialOrd, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(transparent))]
pub struct Azimuth(f64);

impl Azimuth {
    /// From degrees clockwise from north.
    #[inline]
    #[must_use]
    pub const fn from_deg(deg: f64) -> Self {
        Azimuth(deg)
    }

    /// Degrees clockwise from north, as given.
    #[inline]
    #[must_use]
    pub const fn deg(self) -> f64 {
        self.0
    }

    /// The math-convention angle: β = 90° − azimuth (SPEC §2).
    #[inline]
    #[must_use]
    pub fn to_angle(self) -> Angle {
        Angle::from_deg(90.0 - self.0)
    }
}

/// The half-width ε of a wedge: 0 < ε < 90° (SPEC §2).
///
/// ```
/// use lob_core::angle::HalfWidth;
/// assert!(HalfWidth::from_deg(3.0).is_ok());
/// assert!(HalfWidth::from_deg(90.0).is_err());
/// assert!(HalfWidth::from_deg(f64::NAN).is_err());
/// ```
#[derive(Debug, Clone, Copy, PartialEq, PartialOrd)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
#[cfg_attr(feature = "serde", serde(transparent))]
pub struct HalfWidth(f64);

impl HalfWidth {
    /// The largest allowed half-width is just below this (exclusive), in radians.
    pub const MAX_RAD: f64 = math::FRAC_PI_2;

    /// From radians; errors unless 0 < ε < π/2.
    pub fn from_rad(rad: f64) -> Result<Self, InputError> {
        if rad.is_finite() && rad > 0.0 && rad < Self::MAX_RAD {
            Ok(HalfWidth(rad))
        } else {
            Err(InputError::HalfWidthOutOfRange {
                deg: rad.to_degrees(),
            })
        }
    }

    /// From degrees; errors unless 0 < ε < 90°.
    pub fn from_deg(deg: f64) -> Result<Self, InputError> {
        Self::from_rad(deg.to_radians())
    }

    /// Radians.
    #[inline]
    #[must_use]
    pub const fn rad(self) -> f64 {
        self.0
    }

    /// Degrees.
    #[inline]
    #[must_use]
    pub fn deg(self) -> f64 {
        self.0.to_degrees()
    }
}

#[cfg(feature = "serde")]
impl<'de> serde::Deserialize<'de> for HalfWidth {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let rad = <f64 as serde::Deserialize>::deserialize(d)?;
        HalfWidth::from_rad(rad).map_err(serde::de::Error::custom)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wrap_pi_is_half_open() {
        assert!((wrap_pi(math::PI) - math::PI).abs() < 1e-15);
        assert!((wrap_pi(-math::PI) - math::PI).abs() < 1e-15);
        assert!((wrap_pi(3.0 * math::PI / 2.0) + math::FRAC_PI_2).abs() < 1e-15);
    }

    #[test]
    fn azimuth_round_trip() {
        for az in [0.0, 45.0, 90.0, 180.0, 270.0, 359.0] {
            let back = Azimuth::from_deg(az).to_angle().to_azimuth().deg();
            assert!((back - az).abs() < 1e-9, "{az} -> {back}");
        }
        // North is +y.
        let north = Azimuth::from_deg(0.0).to_angle().unit();
        assert!(north.x.abs() < 1e-12 && (north.y - 1.0).abs() < 1e-12);
    }

    #[test]
    fn half_width_rejects_out_of_range() {
        for bad in [0.0, -1.0, 90.0, 120.0, f64::INFINITY, f64::NAN] {
            assert!(HalfWidth::from_deg(bad).is_err(), "{bad}");
        }
    }
}

//! A line of bearing (LOB) and input validation (SPEC §2, §6).

use crate::angle::{Angle, HalfWidth};
use crate::frame::{self, Point};

/// Errors in input data: what was wrong and which value.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "snake_case"))]
#[non_exhaustive]
pub enum InputError {
    /// A number that must be finite was NaN or infinite.
    #[error("{what} must be a finite number")]
    NonFinite {
        /// Which input.
        what: &'static str,
    },
    /// ε outside 0 < ε < 90°.
    #[error("wedge half-width must satisfy 0 < ε < 90°, got {deg}°")]
    HalfWidthOutOfRange {
        /// The offending value, degrees.
        deg: f64,
    },
    /// σ must be positive.
    #[error("bearing noise σ must be positive and finite, got {deg}°")]
    SigmaOutOfRange {
        /// The offending value, degrees.
        deg: f64,
    },
    /// A value that must be strictly positive was not.
    #[error("{what} must be positive, got {value}")]
    NotPositive {
        /// Which input.
        what: &'static str,
        /// The offending value.
        value: f64,
    },
}

/// One line of bearing: the agent's position, the measured bearing β (math convention) and
/// the half-width ε of the wedge that bounds the error, plus the 1σ noise when known.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Lob {
    /// Sensor position in the local frame, metres.
    pub position: Point,
    /// Measured bearing β from the sensor toward the emitter (math convention).
    pub bearing: Angle,
    /// Half-width ε: the error bound of the bearing.
    pub half_width: HalfWidth,
    /// 1σ bearing noise, radians (defaults to ε/3).
    pub sigma_rad: f64,
}

impl Lob {
    /// A LOB with σ = ε/3. Errors on non-finite position or bearing.
    ///
    /// ```
    /// use lob_core::prelude::*;
    /// let lob = Lob::new(Point::new(0.0, 0.0), Angle::from_deg(45.0), HalfWidth::from_deg(3.0)?)?;
    /// assert!((lob.sigma_rad.to_degrees() - 1.0).abs() < 1e-12);
    /// # Ok::<(), lob_core::lob::InputError>(())
    /// ```
    pub fn new(position: Point, bearing: Angle, half_width: HalfWidth) -> Result<Self, InputError> {
        Self::with_sigma(position, bearing, half_width, half_width.rad() / 3.0)
    }

    /// A LOB with an explicit 1σ noise (radians).
    pub fn with_sigma(
        position: Point,
        bearing: Angle,
        half_width: HalfWidth,
        sigma_rad: f64,
    ) -> Result<Self, InputError> {
        if !frame::is_finite(position) {
            return Err(InputError::NonFinite {
                what: "LOB position",
            });
        }
        if !bearing.is_finite() {
            return Err(InputError::NonFinite {
                what: "LOB bearing",
            });
        }
        if !(sigma_rad.is_finite() && sigma_rad > 0.0) {
            return Err(InputError::SigmaOutOfRange {
                deg: sigma_rad.to_degrees(),
            });
        }
        Ok(Lob {
            position,
            bearing,
            half_width,
            sigma_rad,
        })
    }

    /// The unit vector along the bearing.
    #[inline]
    #[must_use]
    pub fn direction(&self) -> Point {
        self.bearing.unit()
    }
}

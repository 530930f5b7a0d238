//! The search area that bounds the region before the LOBs do (SPEC §3).

use crate::frame::Point;

/// Where the emitter is assumed to be before any LOB: an axis-aligned square or a user
/// convex polygon. The default is a square of ±100 km around the first fix.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum SearchArea<'a> {
    /// An axis-aligned square: centre and half the side, metres.
    Square {
        /// Centre of the square.
        center: Point,
        /// Half of the side length, metres.
        half_side_m: f64,
    },
    /// A convex polygon, vertices in order (either orientation).
    Polygon(&'a [Point]),
}

impl SearchArea<'static> {
    /// Half the side of the default square: 100 km.
    pub const DEFAULT_HALF_SIDE_M: f64 = 100_000.0;

    /// An axis-aligned square of half-side `half_side_m` around `center`.
    #[must_use]
    pub const fn square(center: Point, half_side_m: f64) -> Self {
        SearchArea::Square {
            center,
            half_side_m,
        }
    }

    /// The default search area: ±100 km around the first fix.
    #[must_use]
    pub const fn default_around(first_fix: Point) -> Self {
        Self::square(first_fix, Self::DEFAULT_HALF_SIDE_M)
    }
}

impl<'a> SearchArea<'a> {
    /// A user polygon (convex; either orientation). Validated when a region is built.
    #[must_use]
    pub const fn polygon(vertices: &'a [Point]) -> Self {
        SearchArea::Polygon(vertices)
    }
}

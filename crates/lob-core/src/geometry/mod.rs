//! Wedges and the feasible region (SPEC §3).
//!
//! One LOB is a [`Wedge`]: the intersection of two [`HalfPlane`]s through the sensor at
//! β − ε and β + ε. The feasible region F = ∩ Wᵢ ∩ (search area) is a [`ConvexRegion`],
//! kept incrementally: each LOB clips it in O(V) with no allocation.

pub mod grown;
mod halfplane;
pub mod predicates;
mod region;
#[cfg(test)]
mod region_tests;
mod ring;
mod search_area;
mod simplify;
mod wedge;

pub use halfplane::HalfPlane;
pub use region::{
    ClipOutcome, ConvexRegion, EdgeSource, WedgeSide, DEFAULT_TOLERANCE_M, MIN_CAPACITY,
};
pub use search_area::SearchArea;
pub use wedge::Wedge;

/// Errors of the geometry area.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum GeometryError {
    /// A constraint would leave the region empty: the LOBs are inconsistent (SPEC §6).
    /// The region is left as it was before the constraint.
    #[error("LOB #{lob_index} leaves the feasible region empty (inconsistent with earlier LOBs)")]
    WouldEmpty {
        /// Sequence number (0-based) the offending LOB would have had.
        lob_index: u32,
    },
    /// A polygon has more vertices than the region's fixed capacity.
    #[error("polygon has {len} vertices but the region holds at most {capacity}")]
    Capacity {
        /// Vertices requested.
        len: usize,
        /// The const-generic capacity.
        capacity: usize,
    },
    /// The search area is not a usable convex polygon.
    #[error("search area is invalid: {reason}")]
    InvalidSearchArea {
        /// What is wrong.
        reason: &'static str,
    },
    /// A coordinate was NaN or infinite.
    #[error("{what} must be finite")]
    NonFinite {
        /// Which input.
        what: &'static str,
    },
}
